"""The parameter reference, ``docs/parameters.md``, generated from the manifest and the schema.

``python -m shipvib_control.graph.parameter_docs > docs/parameters.md`` (``make docs``); a test
fails when the committed file differs from what this prints.
"""

from __future__ import annotations

import dataclasses
import math

from shipvib_common.manifest import ALL_NODES, NodeSpec
from shipvib_common.schema import field_default, spec_of
from shipvib_control.graph.configuration import RCLPY_PARAMETERS, RUN_WIDE
from shipvib_control.graph.launcher import LAUNCHER_MAKE_VARIABLES, OPTIONS, declared_specs

HEADER = """# Parameters

Generated from the parameter schema by `make docs` (`python -m shipvib_control.graph.parameter_docs`);
do not edit by hand. Every parameter is declared once, in its node's configuration dataclass, with
its default, unit, description and allowed values; the nodes validate their start-up values with
it (a bad value stops the node with one line naming the parameter and what it allows), the ROS
parameter descriptors carry it (`ros2 param describe`: description, allowed values, and the
interval as a floating-point or integer range where rcl can express one), and `shipvib-run` /
`shipvib-offline --check` check every parameter file against it before any node starts (a name
that no node declares is refused with the closest known name: rcl would silently ignore it).

Parameters are fixed at start-up (read-only: the cores are built from them). Units are SI, angles in
radians. An integer is accepted for a float. The run-wide parameters ({run_wide}) are set in `/**`: every node
that declares one must run with the same value ([time.md](time.md#run-wide-parameters)). Every node also takes
rclpy's own {rclpy} and `qos_overrides.*`.
"""


def _value(value: object) -> str:
    """A default as a parameter file would state it."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return ".inf" if math.isinf(value) else f"{value:g}"
    if isinstance(value, tuple):
        return "[" + ", ".join(map(str, value)) + "]"
    if isinstance(value, str):
        return f"'{value}'"
    return str(value)


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def node_section(node: NodeSpec) -> str:
    """The table of one node's parameters."""
    classes = node.config_classes()
    lines = [f"## `{node.name}`", "",
             f"`ros2 run {node.package} {node.executable}`; configuration: "
             + ", ".join(f"`{c.__module__}.{c.__name__}`" for c in classes) + ".", "",
             "| parameter | type | default | allowed | meaning |", "|---|---|---|---|---|"]
    for cls in classes:
        for f in dataclasses.fields(cls):
            spec = spec_of(f)
            kind = {float: "float", int: "integer", bool: "bool", str: "text", tuple: "list"}[spec.kind]
            lines.append(f"| `{f.name}` | {kind} | `{_value(field_default(f))}` | {_cell(spec.allowed)} | "
                         f"{_cell(spec.description)} |")
    return "\n".join(lines) + "\n"


def options_section() -> str:
    """The launcher's options and make variables, with the parameter each sets."""
    known = declared_specs()
    lines = ["## Launcher options and make variables", "",
             "`shipvib-run` (and `ros2_ws/run_graph.sh`, `make run`) options that set a parameter; the value is "
             "checked against the parameter's schema before any node starts.", "",
             "| option | make variable | parameter | meaning |", "|---|---|---|---|"]
    for option in OPTIONS:
        unit = f" (in {option.unit})" if option.unit else ""
        lines.append(f"| `{option.flag}` | {f'`{option.make_variable}`' if option.make_variable else '–'} | "
                     f"`{option.parameter}`{unit} | {_cell(option.help)}; parameter allows "
                     f"{_cell(known[option.parameter].allowed)} |")
    lines += ["", "Launcher options of their own: " + ", ".join(f"`{flag}` (`{var}`)" for var, flag in
                                                                LAUNCHER_MAKE_VARIABLES.items())
              + ", `--view-port`, `--report`, `--print-commands`, `--workspace`, `--log-dir`."]
    return "\n".join(lines) + "\n"


def render(graph: tuple[NodeSpec, ...] = ALL_NODES) -> str:
    """The whole reference."""
    header = HEADER.format(rclpy=", ".join(f"`{name}`" for name in sorted(RCLPY_PARAMETERS)),
                           run_wide=", ".join(f"`{name}`" for name in RUN_WIDE))
    return "\n".join([header, options_section(), *(node_section(n) for n in graph)])


if __name__ == "__main__":
    print(render(), end="")
