"""The recorder records /ship/point/* at their own stamps, /platform/conditioning at the reference's, and the reader
reads them back; older bags still read.

The recorder is built without spinning and fed serialized messages by hand, as its raw subscriptions would.
"""

import numpy as np
import pytest
from rclpy.parameter import Parameter
from rclpy.serialization import serialize_message
from rosbags.rosbag2 import Reader
from rosgraph_msgs.msg import Clock
from std_msgs.msg import UInt64
from visualization_msgs.msg import Marker, MarkerArray

from shipvib_common import contract
from shipvib_common.multiarray import labelled_table, labelled_vector
from shipvib_common.pose import accel_stamped, leg_joint_state, pose_stamped, stamp_from_ns, twist_stamped
from shipvib_control.bag.reader import read_run
from shipvib_control.bag.recorder import DEFAULT_TOPICS, Recorder
from shipvib_control.bag.sink import BagSink, bag_qos

N = 3
PERIOD_NS = 10_000_000
QOS = bag_qos(100, reliable=True, transient_local=True)  # the data profile


def sample_messages(k: int, with_point: bool = True) -> dict:
    """One sample's messages on every per-sample topic (the point's: sample-dependent values)."""
    t_ns = k * PERIOD_NS
    ship = np.array([0.1 * k, 0.0, 1.3])
    msgs = {
        contract.CLOCK: Clock(clock=stamp_from_ns(t_ns)),
        contract.WAVE_ELEVATION: labelled_table(np.full((4, 2), float(k)), contract.WAVE_FIELDS, "point"),
        contract.SHIP_POSE: pose_stamped(t_ns, contract.WORLD_FRAME, ship, np.array([0.01 * k, 0.0, 0.0])),
        contract.PLATFORM_REFERENCE: pose_stamped(t_ns, contract.PLATFORM_BASE_FRAME, np.zeros(3), np.zeros(3)),
        contract.LEG_SETPOINTS: labelled_vector(np.ones(6), "leg"),
        contract.PLATFORM_POSE: pose_stamped(t_ns, contract.PLATFORM_BASE_FRAME, np.zeros(3), np.zeros(3)),
        contract.LEG_STATE: labelled_table(np.zeros((len(contract.LEG_STATE_FIELDS), 6)), contract.LEG_STATE_FIELDS,
                                           "leg"),
        contract.PLATFORM_CONDITIONING: labelled_table(np.full((len(contract.CONDITIONING_FIELDS), 6), float(k)),
                                                       contract.CONDITIONING_FIELDS, "axis"),
        contract.JOINT_STATES: leg_joint_state(t_ns, np.zeros((len(contract.LEG_STATE_FIELDS), 6))),
        contract.TRACKING_ERROR: labelled_table(np.zeros((len(contract.TRACKING_ERROR_FIELDS), 3)),
                                                contract.TRACKING_ERROR_FIELDS, "component"),
    }
    if with_point:
        msgs[contract.SHIP_POINT_POSE] = pose_stamped(t_ns, contract.WORLD_FRAME, ship + [5.0, 0.0, 2.0],
                                                      np.array([0.01 * k, 0.0, 0.0]))
        msgs[contract.SHIP_POINT_TWIST] = twist_stamped(t_ns, contract.WORLD_FRAME, [k, 2.0 * k, 1 / 3], [0.0, k, 0.5])
        msgs[contract.SHIP_POINT_ACCEL] = accel_stamped(t_ns, contract.WORLD_FRAME, [-k, 0.25, 0.0], [k / 7, 0.0, 1.0])
    return msgs


def test_the_point_topics_are_recorded_and_read_back(context, tmp_path):
    bag = tmp_path / "bag"
    unseen = [t for t in DEFAULT_TOPICS if t != contract.SCENE_MARKERS]  # no scene in this run
    recorder = Recorder(context=context, parameter_overrides=[Parameter("bag_path", value=str(bag)),
                                                              Parameter("record_topics", value=unseen)])
    try:
        for k in range(N):
            for topic, msg in sample_messages(k).items():
                recorder._on_message(topic, serialize_message(msg))
        assert recorder.held() == N  # every per-sample topic, the point's included
        recorder._on_message(contract.RUN_COMPLETE, serialize_message(UInt64(data=N)))
        assert recorder.done.done() and recorder.exit_code == 0
    finally:
        recorder.destroy_node()
    record = read_run(bag)
    k = np.arange(N)[:, None]
    np.testing.assert_array_equal(record.conditioning, np.broadcast_to(k[:, :, None], (N, 5, 6)))
    np.testing.assert_array_equal(record.point_position_m, record.ship_position_m + [5.0, 0.0, 2.0])
    np.testing.assert_array_equal(record.point_velocity_m_s, np.hstack([k, 2.0 * k, np.full((N, 1), 1 / 3)]))
    np.testing.assert_array_equal(record.point_omega_rad_s, np.hstack([0.0 * k, k, np.full((N, 1), 0.5)]))
    np.testing.assert_array_equal(record.point_acceleration_m_s2, np.hstack([-k, np.full((N, 1), 0.25), 0.0 * k]))
    np.testing.assert_array_equal(record.point_alpha_rad_s2, np.hstack([k / 7, 0.0 * k, np.ones((N, 1))]))


def test_the_recorder_waits_for_the_scene_of_every_due_sample(context, tmp_path):
    """With the scene in the run, the bag closes once the scene of each due sample is in (here t = 0 only)."""
    recorder = Recorder(context=context, parameter_overrides=[Parameter("bag_path", value=str(tmp_path / "bag"))])
    try:
        for k in range(N):  # 0, 10, 20 ms: at the scene's default 10 Hz only t = 0 is due
            for topic, msg in sample_messages(k).items():
                recorder._on_message(topic, serialize_message(msg))
        recorder._on_message(contract.RUN_COMPLETE, serialize_message(UInt64(data=N)))
        assert recorder.held() == N and not recorder.done.done()  # every sample, but not the scene yet
        scene = MarkerArray(markers=[Marker()])
        scene.markers[0].header.stamp = stamp_from_ns(0)
        recorder._on_message(contract.SCENE_MARKERS, serialize_message(scene))
        assert recorder.done.done() and recorder.exit_code == 0
    finally:
        recorder.destroy_node()


def test_a_scene_that_does_not_come_is_a_warning_after_the_grace_not_a_loss(context, tmp_path, monkeypatch):
    from types import SimpleNamespace

    import shipvib_control.bag.recorder as recorder_module

    clock = [100.0]  # the recorder's wall clock [s], driven by hand
    monkeypatch.setattr(recorder_module, "time", SimpleNamespace(monotonic=lambda: clock[0],
                                                                 strftime=recorder_module.time.strftime,
                                                                 gmtime=recorder_module.time.gmtime))
    recorder = Recorder(context=context, parameter_overrides=[Parameter("bag_path", value=str(tmp_path / "bag"))])
    try:
        for k in range(N):
            for topic, msg in sample_messages(k).items():
                recorder._on_message(topic, serialize_message(msg))
        recorder._on_message(contract.RUN_COMPLETE, serialize_message(UInt64(data=N)))
        clock[0] += recorder_module.SCENE_GRACE_S - 0.1
        recorder._poll()
        assert not recorder.done.done()  # still within the grace
        clock[0] += 0.2
        recorder._poll()
        assert recorder.done.done() and recorder.exit_code == 0  # closed, the run not failed
    finally:
        recorder.destroy_node()
    with Reader(tmp_path / "bag") as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
    assert counts[contract.SCENE_MARKERS] == 0 and counts[contract.PLATFORM_POSE] == N


def test_a_bag_without_the_point_topics_reads_with_empty_point_signals(tmp_path):
    # a bag recorded before /ship/point/* and /platform/conditioning existed: the seven contract topics only
    seven = [t for t in contract.PER_SAMPLE_TOPICS
             if t not in (*contract.SHIP_POINT_TOPICS, contract.PLATFORM_CONDITIONING)]
    sink = BagSink(tmp_path / "bag", dict.fromkeys(seven, QOS))
    for k in range(N):
        for topic, msg in sample_messages(k, with_point=False).items():
            if topic in seven:
                sink.write(topic, serialize_message(msg))
    sink.close()
    record = read_run(tmp_path / "bag")
    assert len(record) == N
    for name in ("point_position_m", "point_velocity_m_s", "point_omega_rad_s", "point_acceleration_m_s2",
                 "point_alpha_rad_s2"):
        assert getattr(record, name).shape == (0, 3), name
    assert record.conditioning.shape == (0, 5, 6)


def test_point_stamps_that_do_not_line_up_with_the_poses_are_refused(tmp_path):
    sink = BagSink(tmp_path / "bag", dict.fromkeys(contract.PER_SAMPLE_TOPICS, QOS))
    for k in range(N):
        msgs = sample_messages(k)
        msgs[contract.SHIP_POINT_TWIST] = twist_stamped(k * PERIOD_NS + 1, contract.WORLD_FRAME, np.zeros(3),
                                                        np.zeros(3))
        for topic, msg in msgs.items():
            sink.write(topic, serialize_message(msg))
    sink.close()
    with pytest.raises(ValueError, match=r"stamps of /ship/point/\* and /ship/pose do not line up"):
        read_run(tmp_path / "bag")
