"""hexapod_plant publishes, with each /platform/pose, the legs as a JointState and the tracking error.

The first test spins the node in process with a probe node that feeds it references and their IK leg
set-points and collects its four outputs over the middleware; the others call its callbacks by hand
(the park's watchdog takes its wall time as an argument), so nothing waits.
"""

import time

import numpy as np
import pytest
from geometry_msgs.msg import PoseStamped
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from shipvib_common import contract
from shipvib_common.multiarray import labelled_vector, table_of
from shipvib_common.pose import ns_from_stamp, pose_of, pose_stamped
from shipvib_common.qos import DATA_QOS
from shipvib_platform.geometry import emotion_1500
from shipvib_platform.hexapod_plant import HexapodPlantNode
from shipvib_platform.kinematics import inverse_kinematics
from shipvib_platform.tracking_error import tracking_error

GEOMETRY = emotion_1500().geometry
PERIOD_NS = 10_000_000  # 100 Hz, the plant's default sample rate
N = 6
OUTPUTS = {contract.PLATFORM_POSE: PoseStamped, contract.LEG_STATE: Float64MultiArray,
           contract.JOINT_STATES: JointState, contract.TRACKING_ERROR: Float64MultiArray}
LEG = {name: i for i, name in enumerate(contract.LEG_STATE_FIELDS)}
SPIN_GUARD_S = 60.0  # only a guard against a hang: the loop ends when every message is in


def reference(k: int) -> tuple[np.ndarray, np.ndarray]:
    """Sample k of a smooth motion away from the neutral pose: position [m] and roll-pitch-yaw [rad]."""
    s = 1.0 - np.cos(2.0 * np.pi * k / 20)
    return GEOMETRY.neutral_position_m + np.array([0.01, -0.005, 0.02]) * s, np.array([0.01, -0.008, 0.015]) * s


def feed_messages(k: int) -> tuple[PoseStamped, Float64MultiArray]:
    """Sample k's /platform/reference and its /platform/leg_setpoints: the reference's inverse kinematics."""
    position, rpy = reference(k)
    return (pose_stamped(k * PERIOD_NS, contract.PLATFORM_BASE_FRAME, position, rpy),
            labelled_vector(inverse_kinematics(GEOMETRY, position, rpy), "leg"))


def check_sample(pose: PoseStamped, legs: Float64MultiArray, joints: JointState, error: Float64MultiArray,
                 fed: PoseStamped) -> None:
    """One sample's four outputs agree with each other and with the reference fed for it."""
    t_ns = ns_from_stamp(pose.header.stamp)
    assert t_ns == ns_from_stamp(fed.header.stamp)
    assert ns_from_stamp(joints.header.stamp) == t_ns and joints.header.frame_id == ""
    assert list(joints.name) == list(contract.JOINT_NAMES) == [f"leg_{i}" for i in range(1, 7)]
    table = table_of(legs, contract.LEG_STATE_FIELDS)
    for field, row in (("position", "length_m"), ("velocity", "velocity_m_s"), ("effort", "force_n")):
        np.testing.assert_array_equal(np.asarray(getattr(joints, field)), table[LEG[row]])
    dims = error.layout.dim
    assert [(d.label, d.size) for d in dims] == [("position_m,rotation_rad,euler_rad", 3), ("component", 3)]
    assert (dims[0].stride, dims[1].stride, error.layout.data_offset) == (9, 3, 0)
    position, rpy = pose_of(pose)
    fed_position, fed_rpy = pose_of(fed)
    np.testing.assert_allclose(table_of(error, contract.TRACKING_ERROR_FIELDS),
                               tracking_error(position, rpy, fed_position, fed_rpy), rtol=0.0, atol=1e-12)


def test_each_sample_brings_a_pose_leg_state_joint_states_and_tracking_error_over_the_middleware(context):
    plant = HexapodPlantNode(context=context)
    probe = Node("plant_outputs_probe", context=context)
    executor = SingleThreadedExecutor(context=context)
    try:
        got = {topic: [] for topic in OUTPUTS}
        for topic, msg_type in OUTPUTS.items():
            probe.create_subscription(msg_type, topic, got[topic].append, DATA_QOS)
        reference_pub = probe.create_publisher(PoseStamped, contract.PLATFORM_REFERENCE, DATA_QOS)
        setpoint_pub = probe.create_publisher(Float64MultiArray, contract.LEG_SETPOINTS, DATA_QOS)
        fed = [feed_messages(k) for k in range(N)]
        for ref, setpoints in fed:  # transient local: the history waits for the plant to match
            reference_pub.publish(ref)
            setpoint_pub.publish(setpoints)
        executor.add_node(plant)
        executor.add_node(probe)
        guard = time.monotonic() + SPIN_GUARD_S
        while any(len(msgs) < N for msgs in got.values()) and time.monotonic() < guard:
            executor.spin_once(timeout_sec=0.1)
        assert {topic: len(msgs) for topic, msgs in got.items()} == dict.fromkeys(OUTPUTS, N)
        assert plant.core.samples == N
        for k in range(N):
            check_sample(*(got[topic][k] for topic in OUTPUTS), fed=fed[k][0])
        errors = np.array([table_of(m, contract.TRACKING_ERROR_FIELDS) for m in got[contract.TRACKING_ERROR]])
        assert np.abs(errors[1:, 0]).max() > 1e-6  # the platform lags its moving reference: a real error
    finally:
        executor.shutdown()
        probe.destroy_node()
        plant.destroy_node()


@pytest.fixture
def recorded(monkeypatch):
    """Record, in order, what each of a plant node's four output publishers is asked to publish."""
    def record(node: HexapodPlantNode) -> list[tuple[str, object]]:
        published = []
        for topic, publisher in (("pose", node.pose_pub), ("legs", node.leg_pub), ("joints", node.joint_pub),
                                 ("error", node.error_pub)):
            monkeypatch.setattr(publisher, "publish", lambda msg, topic=topic: published.append((topic, msg)))
        return published

    return record


def test_the_four_outputs_go_out_in_order_once_per_sample_against_that_sample_s_reference(context, recorded):
    node = HexapodPlantNode(context=context)
    try:
        published = recorded(node)
        for k in range(N):
            ref, setpoints = feed_messages(k)
            node.pairer.stamped(ref)
            node.pairer.data(setpoints)
            assert [topic for topic, _ in published] == ["pose", "legs", "joints", "error"] * (k + 1)
            check_sample(*(msg for _, msg in published[-4:]), fed=ref)
            # the legs in the JointState are the plant's own, bit for bit
            np.testing.assert_array_equal(np.asarray(published[-2][1].position), node.core.plant.leg_lengths_m)
    finally:
        node.destroy_node()


def test_during_the_park_on_lost_setpoints_the_error_is_against_the_park_s_pose(context, recorded):
    node = HexapodPlantNode(context=context, parameter_overrides=[
        Parameter("mode", value="realtime"), Parameter("setpoint_timeout_s", value=0.5),
        Parameter("setpoint_park_s", value=1.0)])
    try:
        for k in range(20):
            ref, setpoints = feed_messages(k)
            node.pairer.stamped(ref)
            node.pairer.data(setpoints)
        published = recorded(node)
        start = node.last_arrival_s
        for i in range(5):
            node.on_tick(start + 0.5 + 0.01 * i)
            assert node.parking is not None
            assert [topic for topic, _ in published] == ["pose", "legs", "joints", "error"] * (i + 1)
            pose, legs, joints, error = (msg for _, msg in published[-4:])
            park_pose = node.parking.envelope.pose  # the reference the plant was given for this sample
            park = pose_stamped(node.parking.t_ns, contract.PLATFORM_BASE_FRAME, park_pose[:3], park_pose[3:])
            check_sample(pose, legs, joints, error, fed=park)
            # and not against the last reference that came (the park has moved on from it)
            position, rpy = pose_of(pose)
            stale = tracking_error(position, rpy, *reference(19))
            assert np.abs(table_of(error, contract.TRACKING_ERROR_FIELDS) - stale).max() > 1e-9
    finally:
        node.destroy_node()


def test_a_leg_state_table_of_the_wrong_shape_is_refused():
    from shipvib_common.pose import leg_joint_state

    with pytest.raises(ValueError, match=r"leg_state must have shape \(10, 6\), got \(3, 6\)"):
        leg_joint_state(0, np.zeros((3, 6)))
