"""ROS parameters declared from a configuration dataclass: validated by the schema before rcl sees a range.

A node calls :func:`declare_config` once per configuration class. Each field becomes a ROS
parameter of the same name and default. The start-up values (parameter files, ``-p``) are
validated by the schema first (``shipvib_common.schema``: its message, naming the parameter and
what it allows, is the one the user sees); only then does each parameter get its full
descriptor: the description, the allowed values in words (``additional_constraints``), the
interval as ``floating_point_range``/``integer_range`` where rcl can express it (closed, the
"not given" value included), and ``read_only``: the cores are built at start-up, so every
parameter is fixed for the life of the node (``ros2 param set`` is refused as read-only).
"""

from __future__ import annotations

import dataclasses
from typing import Any, TypeVar

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.node import Node

from shipvib_common.errors import ConfigError
from shipvib_common.schema import Spec, field_default, spec_of

C = TypeVar("C")


def _ros_value(default: Any) -> Any:
    """The value to declare: tuples become lists; an empty list is declared unset (any array type)."""
    if isinstance(default, (tuple, list)):
        return list(default) or None
    return default


def descriptor(spec: Spec) -> ParameterDescriptor:
    """The ROS parameter descriptor of a field: description, constraints, range where rcl has one; read-only."""
    desc = ParameterDescriptor(description=spec.description, additional_constraints=f"allowed: {spec.allowed}",
                               dynamic_typing=True, read_only=True)
    bounds = spec.ros_range()
    if bounds is not None and spec.kind is int:
        desc.integer_range = [IntegerRange(from_value=int(bounds[0]), to_value=int(bounds[1]), step=0)]
    elif bounds is not None:
        desc.floating_point_range = [FloatingPointRange(from_value=float(bounds[0]), to_value=float(bounds[1]),
                                                        step=0.0)]
    return desc


def declare_config(node: Node, cls: type[C]) -> C:
    """Declare one read-only ROS parameter per field of ``cls`` and return the validated configuration.

    Raises ConfigError (naming the node and the parameter) when a start-up value is not allowed.
    """
    fields = dataclasses.fields(cls)
    values = {}
    for f in fields:
        default = field_default(f)
        # declared without a range, so that rcl does not refuse a value before the schema names it
        untyped = ParameterDescriptor(description=spec_of(f).description, dynamic_typing=True)
        declared = node.declare_parameter(f.name, _ros_value(default), untyped)
        values[f.name] = default if declared.value is None else declared.value
    try:
        config = cls(**values)
    except ConfigError as err:
        raise ConfigError(f"{node.get_name()}: {err}") from None
    for f in fields:
        node.set_descriptor(f.name, descriptor(spec_of(f)))
    return config
