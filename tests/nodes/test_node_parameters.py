"""Each node refuses a bad start-up parameter by name and range; its parameters are read-only afterwards."""

import pytest
from rclpy.parameter import Parameter

from shipvib_common.errors import ConfigError
from shipvib_control.bag.recorder import Recorder
from shipvib_control.signal_conditioner import SignalConditioner
from shipvib_platform.hexapod_plant import HexapodPlantNode
from shipvib_ship.ship_motion import ShipMotionNode
from shipvib_waves.wave_generator import WaveGenerator

CASES = [
    (WaveGenerator, "hs_m", -1.0, "hs_m must be 0 (from level) or in (0, 30] m"),
    (WaveGenerator, "spectrum", "gauss", "spectrum must be one of bretschneider"),
    (WaveGenerator, "duration_s", -5.0, "duration_s must be in (0, 86400] s"),
    (ShipMotionNode, "mass_kg", -1.0, "mass_kg must be in (0,"),
    (SignalConditioner, "z_scale", 2.0, "z_scale must be in [0, 1]"),
    (HexapodPlantNode, "payload_kg", 2000.0, "payload_kg must be in [0, 1500] kg"),
]


@pytest.mark.parametrize(("node_cls", "name", "value", "message"), CASES)
def test_bad_start_value_is_refused_by_name(context, node_cls, name, value, message):
    # the schema's message, not rcl's range check (which would say "out of range" first)
    with pytest.raises(ConfigError, match="must be") as err:
        node_cls(context=context, parameter_overrides=[Parameter(name, value=value)])
    assert message in str(err.value)


@pytest.mark.parametrize(("node_cls", "name", "value", "message"), CASES)
def test_parameters_are_read_only_once_the_node_runs_and_describe_their_range(context, node_cls, name, value,
                                                                             message):
    node = node_cls(context=context)
    try:
        before = node.get_parameter(name).value
        result = node.set_parameters([Parameter(name, value=value)])[0]
        assert not result.successful and "read-only" in result.reason and name in result.reason
        assert node.get_parameter(name).value == before
        described = node.describe_parameter(name)
        assert described.read_only and described.description
        assert message.split(" must be ")[1] in described.additional_constraints
    finally:
        node.destroy_node()


def test_descriptors_carry_the_range_rcl_can_enforce(context):
    node = WaveGenerator(context=context)
    try:
        hs = node.describe_parameter("hs_m").floating_point_range[0]
        assert (hs.from_value, hs.to_value) == (0.0, 30.0)  # (0, 30] with 0 = "from level": rcl's closed [0, 30]
        level = node.describe_parameter("level").integer_range[0]
        assert (level.from_value, level.to_value) == (-1, 9)  # -1 = not given
        assert not node.describe_parameter("spectrum").floating_point_range
    finally:
        node.destroy_node()


def test_recorder_refuses_a_bag_path_it_cannot_create_by_name(context, tmp_path):
    with pytest.raises(ConfigError, match="bag_path: cannot create the bag .* exists already"):
        Recorder(context=context, parameter_overrides=[Parameter("bag_path", value=str(tmp_path))])


def test_recorder_refuses_a_missing_parameter_file_by_name_before_creating_the_bag(context, tmp_path):
    bag = tmp_path / "bag"
    missing = str(tmp_path / "missing.yaml")
    overrides = [Parameter("bag_path", value=str(bag)), Parameter("params_files", value=[missing])]
    with pytest.raises(ConfigError, match=f"params_files: {missing}: cannot read the parameter file"):
        Recorder(context=context, parameter_overrides=overrides)
    assert not bag.exists()
