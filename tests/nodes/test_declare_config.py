"""declare_config: schema fields as read-only ROS parameters, validated by the schema before rcl's range check."""

import dataclasses

import pytest
import rclpy
from rclpy.node import Node
from rclpy.parameter import Parameter

from shipvib_common.errors import ConfigError
from shipvib_common.parameters import declare_config
from shipvib_common.schema import Config, param


@dataclasses.dataclass(frozen=True)
class Demo(Config):
    gain: float = param(2.0, "a gain [N/m]", "N/m", low=0.0, high=10.0, low_open=True)
    count: int = param(3, "a count", low=1, high=50)
    name: str = param("bretschneider", "a name", choices=("bretschneider", "jonswap"))
    points: tuple = param((), "a list")


@pytest.fixture(scope="module")
def context():
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    yield ctx
    rclpy.try_shutdown(context=ctx)


def make(context, overrides=()):
    node = Node("demo", context=context, parameter_overrides=list(overrides))
    return node, declare_config(node, Demo)


def test_defaults_become_parameters(context):
    node, cfg = make(context)
    assert cfg == Demo()
    assert node.get_parameter("gain").value == 2.0 and node.get_parameter("name").value == "bretschneider"
    node.destroy_node()


def test_integer_for_a_float_and_arrays_are_coerced(context):
    node, cfg = make(context, [Parameter("gain", value=5), Parameter("points", value=[1.0, 2.5])])
    assert cfg.gain == 5.0 and isinstance(cfg.gain, float) and cfg.points == (1.0, 2.5)
    node.destroy_node()


@pytest.mark.parametrize(("name", "value", "message"), [
    ("gain", 11.0, r"gain must be in \(0, 10\] N/m, got 11.0"),  # beyond rcl's range too: ours speaks first
    ("gain", 0.0, r"gain must be in \(0, 10\] N/m, got 0.0"),  # an open bound rcl cannot express
    ("count", 2.5, r"count must be an integer in \[1, 50\], got 2.5"),
    ("name", "gauss", "name must be one of bretschneider, jonswap, got 'gauss'"),
])
def test_bad_start_value_names_the_parameter_and_what_it_allows(context, name, value, message):
    with pytest.raises(ConfigError, match=f"^demo: {message}$"):
        make(context, [Parameter(name, value=value)])


def test_parameters_are_read_only_with_the_range_rcl_can_check(context):
    node, _ = make(context)
    refused = node.set_parameters([Parameter("gain", value=3.0)])[0]
    assert not refused.successful and "read-only" in refused.reason
    gain = node.describe_parameter("gain")
    assert gain.read_only and gain.description == "a gain [N/m]"
    assert gain.additional_constraints == "allowed: in (0, 10] N/m"
    assert (gain.floating_point_range[0].from_value, gain.floating_point_range[0].to_value) == (0.0, 10.0)
    count = node.describe_parameter("count").integer_range[0]
    assert (count.from_value, count.to_value) == (1, 50)
    node.destroy_node()


RCL_SCALARS = ["1_000", "1:30", "0x10", "0o10", "010", "08", "1e3", ".5", "1_0.5", ".inf", "-.inf", "yes", "on",
               "True", "y", "N", "off", "+5", "1.", "TRUE", "2.5e6", "'quoted'", "text"]


def test_parameter_files_are_typed_as_rcl_types_them(tmp_path):
    # the checker reads the files the nodes get: a value must have the same type and value in both
    from shipvib_common.param_files import node_values

    path = tmp_path / "scalars.yaml"
    path.write_text("probe:\n  ros__parameters:\n" + "".join(f"    p{i}: {v}\n" for i, v in enumerate(RCL_SCALARS)))
    ours = node_values([path], "probe")
    ctx = rclpy.Context()
    rclpy.init(context=ctx, args=["--ros-args", "--params-file", str(path)])
    try:
        node = Node("probe", context=ctx, automatically_declare_parameters_from_overrides=True)
        for i, text in enumerate(RCL_SCALARS):
            theirs = node.get_parameter(f"p{i}").value
            assert type(ours[f"p{i}"]) is type(theirs) and ours[f"p{i}"] == theirs, (text, ours[f"p{i}"], theirs)
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=ctx)
