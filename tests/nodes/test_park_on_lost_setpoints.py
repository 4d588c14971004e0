"""In realtime mode the plant parks when its set-points stop before the run's end; never in lockstep.

The node is built without spinning and fed its input pairs by hand, as its subscriptions would; the
watchdog's wall time is passed in, so nothing here waits.
"""

import numpy as np
import pytest
from rclpy.parameter import Parameter

from shipvib_common import contract
from shipvib_common.multiarray import labelled_vector
from shipvib_common.pose import pose_stamped
from shipvib_control.conditioning import Conditioner, ConditionerConfig
from shipvib_platform.actuator import ActuatorLimits
from shipvib_platform.envelope import EnvelopeConfig
from shipvib_platform.geometry import emotion_1500
from shipvib_platform.hexapod_plant import HexapodPlantNode

GEOMETRY = emotion_1500().geometry
RATE_HZ = 100.0
PERIOD_NS = 10_000_000
TIMEOUT_S = 0.5
PARK_S = 2.0


def _node(context, mode: str, duration_s: float = 20.0) -> HexapodPlantNode:
    return HexapodPlantNode(context=context, parameter_overrides=[
        Parameter("mode", value=mode), Parameter("duration_s", value=duration_s),
        Parameter("setpoint_timeout_s", value=TIMEOUT_S), Parameter("setpoint_park_s", value=PARK_S)])


def _feed(node: HexapodPlantNode, n: int) -> None:
    """``n`` samples of a conditioned heave-and-roll motion, as /platform/reference + /platform/leg_setpoints."""
    conditioner = Conditioner(ConditionerConfig(park_s=0.0, engage_s=1.0), GEOMETRY)
    for k in range(n):
        t = k / RATE_HZ
        ref = conditioner.step(k * PERIOD_NS, np.array([0.0, 0.0, 2.0 * np.sin(0.8 * t)]),
                               np.array([0.1 * np.sin(0.8 * t), 0.0, 0.0]))
        node.pairer.stamped(pose_stamped(k * PERIOD_NS, contract.PLATFORM_BASE_FRAME, ref.position_m, ref.rpy_rad))
        node.pairer.data(labelled_vector(ref.legs_m, "leg"))


def _park(node: HexapodPlantNode) -> list:
    """Tick the watchdog past its timeout until the park is over; the park's set-points."""
    start = node.last_arrival_s
    node.on_tick(start + 0.9 * TIMEOUT_S)
    assert node.parking is None  # not yet
    legs = []
    for i in range(int(PARK_S * RATE_HZ) + 50):
        node.on_tick(start + TIMEOUT_S + i / RATE_HZ)
        legs.append(node.parking.envelope.legs_m.copy())  # the set-point the plant was given
    return legs


def test_lost_setpoints_in_realtime_park_the_platform_smoothly_inside_the_envelope(context):
    node = _node(context, "realtime")
    try:
        _feed(node, 300)  # 3 s, mid-motion
        before = node.core.last_references[0]
        assert abs(before[2] - GEOMETRY.neutral_height_m) > 1e-3  # moving, away from neutral
        legs = np.array(_park(node))
        parking = node.parking
        assert parking is not None and parking.done
        # done once its time is over and the set-point is the neutral pose at rest (two equal samples there)
        park_end_ns = 299 * PERIOD_NS + round(PARK_S * RATE_HZ) * PERIOD_NS
        assert park_end_ns <= node.core.t_ns <= park_end_ns + 5 * PERIOD_NS
        np.testing.assert_array_equal(parking.envelope.pose, GEOMETRY.neutral_pose)
        np.testing.assert_array_equal(parking.envelope.leg_rates_m_s, 0.0)
        np.testing.assert_allclose(node.core.plant.position_m, GEOMETRY.neutral_position_m, atol=2e-3)
        # inside the envelope all the way, its velocity and acceleration limits included
        limits, margin = ActuatorLimits(), EnvelopeConfig().leg_margin_m
        assert legs.min() >= GEOMETRY.min_leg_length_m + margin - 1e-12
        assert legs.max() <= GEOMETRY.max_leg_length_m - margin + 1e-12
        rates = np.diff(legs, axis=0) * RATE_HZ
        assert np.abs(rates).max() <= limits.max_velocity_m_s
        assert np.abs(np.diff(rates, axis=0) * RATE_HZ).max() <= limits.max_acceleration_m_s2 * (1 + 1e-9)
        # a set-point after the park is ignored: the platform stays parked
        samples = node.core.samples
        node.pairer.stamped(pose_stamped(10**10, contract.PLATFORM_BASE_FRAME, GEOMETRY.neutral_position_m,
                                         np.zeros(3)))
        node.pairer.data(labelled_vector(np.full(6, GEOMETRY.mid_leg_length_m), "leg"))
        assert node.core.samples == samples
    finally:
        node.destroy_node()


def test_the_park_continues_the_last_reference_without_a_jump(context):
    node = _node(context, "realtime")
    try:
        _feed(node, 300)
        last, previous = node.core.last_references
        rate = (last - previous) * RATE_HZ
        node.on_tick(node.last_arrival_s + TIMEOUT_S)
        first = node.parking.envelope.pose
        # one sample on at the last rate, to within what the blend adds in one period (O(dt^2))
        np.testing.assert_allclose(first, last + rate / RATE_HZ, atol=1e-4)
    finally:
        node.destroy_node()


@pytest.mark.parametrize("mode", ["lockstep", "realtime"])
def test_no_park_in_lockstep_nor_after_the_run_s_last_sample(context, mode):
    node = _node(context, mode, duration_s=2.0)
    try:
        assert (len(list(node.timers)) == 1) == (mode == "realtime")  # the watchdog runs in realtime only
        _feed(node, 201)  # the whole run: 0 .. 2 s
        node.on_tick(node.last_arrival_s + 10.0)
        assert node.parking is None
    finally:
        node.destroy_node()


def test_a_watchdog_shorter_than_ten_wall_sample_periods_is_refused():
    # at realtime_factor 0.01 a sample takes 1 s of wall time: a 1 s watchdog would park between samples
    from shipvib_common.errors import ConfigError
    from shipvib_platform.sampling import PlantSettings

    with pytest.raises(ConfigError, match=r"setpoint_timeout_s must be 0 or at least 10 sample periods of wall "
                                          r"time, 10 / \(sample_rate_hz \* realtime_factor\) = 10 s, got 1.0"):
        PlantSettings(mode="realtime", realtime_factor=0.01, setpoint_timeout_s=1.0)
    assert PlantSettings(mode="realtime", realtime_factor=0.01, setpoint_timeout_s=10.0).setpoint_timeout_s == 10.0
    # no watchdog in lockstep: any timeout is accepted
    assert PlantSettings(mode="lockstep", realtime_factor=0.01, setpoint_timeout_s=1.0).setpoint_timeout_s == 1.0
