"""ship_motion publishes the motion of the point on board (/ship/point/*) with each pose; a bad point_m is refused."""

import numpy as np
import pytest
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock

from shipvib_common import contract
from shipvib_common.errors import ConfigError
from shipvib_common.manifest import GRAPH
from shipvib_common.multiarray import labelled_table
from shipvib_common.pose import accel_of, ns_from_stamp, pose_of, stamp_from_ns, twist_of
from shipvib_control.signal_conditioner import SignalConditioner
from shipvib_ship.config import ShipConfig
from shipvib_ship.motion import ShipMotion
from shipvib_ship.sampling import SampledShip
from shipvib_ship.ship_motion import ShipMotionNode

POINT_M = [-50.0, 6.0, 14.0]


@pytest.fixture
def ship_node(context):
    node = ShipMotionNode(context=context, parameter_overrides=[Parameter("point_m", value=POINT_M)])
    yield node
    node.destroy_node()


def type_name(cls: type) -> str:
    """``package/msg/Name`` of a message class, as in the contract."""
    return f"{cls.__module__.split('.')[0]}/msg/{cls.__name__}"


def test_ship_motion_publishes_the_pose_and_the_point_topics(ship_node):
    types = {p.topic_name: type_name(p.msg_type) for p in ship_node.publishers}
    assert types[contract.SHIP_POINT_POSE] == "geometry_msgs/msg/PoseStamped"
    assert types[contract.SHIP_POINT_TWIST] == "geometry_msgs/msg/TwistStamped"
    assert types[contract.SHIP_POINT_ACCEL] == "geometry_msgs/msg/AccelStamped"
    (spec,) = [s for s in GRAPH if s.name == "ship_motion"]
    assert {t: types[t] for t in spec.outputs} == {t: contract.TOPIC_TYPES[t] for t in spec.outputs}  # the manifest's
    assert list(ship_node.get_parameter("point_m").value) == POINT_M


def test_each_sample_publishes_the_pose_then_the_point_with_the_same_stamp(ship_node, monkeypatch):
    published = []
    for name in ("pose_pub", "point_pose_pub", "point_twist_pub", "point_accel_pub"):
        monkeypatch.setattr(getattr(ship_node, name), "publish", lambda msg, name=name: published.append((name, msg)))
    reference = SampledShip(ShipMotion(ShipConfig(point_m=POINT_M)))
    wave = np.zeros((4, reference.motion.n_points))
    wave[0], wave[2] = 0.5, 0.02  # a risen, sloping sea: the ship heaves, rolls and pitches
    for k in range(3):
        t_ns = k * 10_000_000
        ship_node.on_sample(Clock(clock=stamp_from_ns(t_ns)), labelled_table(wave, contract.WAVE_FIELDS, "point"))
        reference.sample(t_ns, wave)
        expected = reference.point_motion()
        names = [name for name, _ in published[4 * k:4 * k + 4]]
        assert names == ["pose_pub", "point_pose_pub", "point_twist_pub", "point_accel_pub"]
        msgs = [msg for _, msg in published[4 * k:4 * k + 4]]
        assert all(ns_from_stamp(m.header.stamp) == t_ns and m.header.frame_id == contract.WORLD_FRAME for m in msgs)
        pose, point_pose, twist, accel = msgs
        position, rpy = pose_of(point_pose)
        np.testing.assert_array_equal(position, expected.position_m)
        assert point_pose.pose.orientation == pose.pose.orientation  # the ship's orientation
        for got, want in zip((*twist_of(twist), *accel_of(accel)), (expected.velocity_m_s, expected.omega_rad_s,
                                                                    expected.acceleration_m_s2, expected.alpha_rad_s2),
                             strict=True):
            np.testing.assert_array_equal(got, want)
    assert np.abs(expected.alpha_rad_s2).max() > 0.0  # it does move


@pytest.mark.parametrize("node_cls", [ShipMotionNode, SignalConditioner])
@pytest.mark.parametrize("value", [[0.0, 1.0], [0.0, 0.0, 2000.0], [0.0, float("nan"), 0.0]])
def test_a_bad_point_is_refused_by_name(context, node_cls, value):
    with pytest.raises(ConfigError, match=r"point_m must be 3 finite numbers \[m\]"):
        node_cls(context=context, parameter_overrides=[Parameter("point_m", value=value)])
