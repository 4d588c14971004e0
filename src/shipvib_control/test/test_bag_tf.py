"""TF in the bag: the fast TFMessage packing against rosbags' serializer, the sink's /tf and /tf_static, the new
topics' bag times, and the recorder's own topics and point on board."""

import struct
from importlib.metadata import version

import numpy as np
import pytest
import yaml
from mcap.reader import make_reader
from rosbags.rosbag2 import Reader

from shipvib_common import contract
from shipvib_common.errors import ConfigError
from shipvib_common.param_files import param_file_text
from shipvib_control.bag.cdr import MARKER_ARRAY_TYPE, TYPESTORE, first_marker_stamp_ns, pose_message, ros_time
from shipvib_control.bag.metadata import RECORDER_KEY, SYNTHESISED_KEY, custom_data
from shipvib_control.bag.recorder_config import RecorderConfig
from shipvib_control.bag.run_info import stored_sections
from shipvib_control.bag.sink import BagSink, bag_qos
from shipvib_control.bag.tf import (
    POSE_CHILD_FRAMES,
    TF_TYPE,
    PoseTransforms,
    has_point_on_board,
    pose_transform,
    pose_transform_readable,
    static_transforms,
)

T = TYPESTORE.types
PERIOD_NS = 10_000_000
DATA, LATCHED = bag_qos(100, reliable=True, transient_local=True), bag_qos(1, reliable=True, transient_local=True)
#: Frame names of every length 0..17: every residue of the string's end modulo 4 and 8 (the alignments that follow).
NAMES = ["", *("abcdefghijklmnopq"[:n] for n in range(1, 18)), "world", "platform_base", "platform_reference"]


def random_values(rng) -> list[float]:
    """Seven doubles over the whole range (magnitudes 1e-300 .. 1e300, either sign), with a few special ones."""
    values = list(rng.standard_normal(7) * 10.0 ** rng.integers(-300, 300, 7))
    values[rng.integers(7)] = rng.choice([-0.0, 5e-324, -1.7976931348623157e308, 1.0])
    return values


def expected_tf(t_ns: int, parent: str, child: str, values: list[float]) -> bytes:
    """The TFMessage of one transform, built field by field and serialised by rosbags."""
    x, y, z, qx, qy, qz, qw = values
    transform = T["geometry_msgs/msg/TransformStamped"](
        header=T["std_msgs/msg/Header"](stamp=ros_time(t_ns), frame_id=parent), child_frame_id=child,
        transform=T["geometry_msgs/msg/Transform"](translation=T["geometry_msgs/msg/Vector3"](x=x, y=y, z=z),
                                                   rotation=T["geometry_msgs/msg/Quaternion"](x=qx, y=qy, z=qz, w=qw)))
    return bytes(TYPESTORE.serialize_cdr(T[TF_TYPE](transforms=[transform]), TF_TYPE))


def bits(values) -> bytes:
    return struct.pack("<7d", *values)


def test_the_fast_transform_is_rosbags_serializer_byte_for_byte():
    rng = np.random.default_rng(20240611)
    for parent in NAMES:
        for child in (*NAMES[::3], *POSE_CHILD_FRAMES.values()):
            t_ns = int(rng.integers(0, 2**31)) * 1_000_000_000 + int(rng.integers(0, 1_000_000_000))
            values = random_values(rng)
            pose = pose_message(t_ns, parent, values[:3], values[3:])
            fast = pose_transform(pose, child)
            assert fast == expected_tf(t_ns, parent, child, values), (parent, child)
            assert pose_transform_readable(pose, child) == fast
            (back,) = TYPESTORE.deserialize_cdr(fast, TF_TYPE).transforms
            assert (back.header.stamp.sec * 1_000_000_000 + back.header.stamp.nanosec, back.header.frame_id,
                    back.child_frame_id) == (t_ns, parent, child)
            tr, rot = back.transform.translation, back.transform.rotation
            assert bits([tr.x, tr.y, tr.z, rot.x, rot.y, rot.z, rot.w]) == bits(values)


def test_the_fast_transform_reads_rclpy_s_bytes_whose_padding_is_not_zero():
    from geometry_msgs.msg import PoseStamped
    from rclpy.serialization import serialize_message

    rng = np.random.default_rng(7)
    for parent in NAMES:
        values = random_values(rng)
        msg = PoseStamped()
        msg.header.stamp.sec, msg.header.stamp.nanosec, msg.header.frame_id = 12, 345, parent
        p, o = msg.pose.position, msg.pose.orientation
        p.x, p.y, p.z, o.x, o.y, o.z, o.w = (float(v) for v in values)
        assert pose_transform(serialize_message(msg), "ship") == expected_tf(12 * 10**9 + 345, parent, "ship", values)


def test_a_truncated_or_big_endian_pose_is_refused():
    pose = pose_message(0, "world", (1.0, 2.0, 3.0), (0.0, 0.0, 0.0, 1.0))
    with pytest.raises(ValueError, match="too short"):
        pose_transform(pose[:-1], "ship")
    with pytest.raises(ValueError, match="little-endian"):
        pose_transform(b"\x00\x00" + pose[2:], "ship")


def test_the_static_transforms_are_world_lab_platform_base_at_zero():
    msg = TYPESTORE.deserialize_cdr(static_transforms(), TF_TYPE)
    assert [(t.header.frame_id, t.child_frame_id) for t in msg.transforms] == [
        (contract.WORLD_FRAME, contract.LAB_FRAME), (contract.LAB_FRAME, contract.PLATFORM_BASE_FRAME)]
    for t, offset in zip(msg.transforms, (contract.LAB_IN_WORLD_M, contract.PLATFORM_BASE_IN_LAB_M), strict=True):
        assert (t.header.stamp.sec, t.header.stamp.nanosec) == (0, 0)
        assert (t.transform.translation.x, t.transform.translation.y, t.transform.translation.z) == offset
        r = t.transform.rotation
        assert (r.x, r.y, r.z, r.w) == (0.0, 0.0, 0.0, 1.0)


def marker_array(stamps_ns: list[int], frame: str = "world") -> bytes:
    markers = [T["visualization_msgs/msg/Marker"](
        header=T["std_msgs/msg/Header"](stamp=ros_time(t), frame_id=frame), ns=f"m{i}", id=i, type=1, action=0,
        pose=T["geometry_msgs/msg/Pose"](position=T["geometry_msgs/msg/Point"](x=1.0, y=2.0, z=3.0),
                                        orientation=T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0)),
        scale=T["geometry_msgs/msg/Vector3"](x=1.0, y=1.0, z=1.0),
        color=T["std_msgs/msg/ColorRGBA"](r=1.0, g=0.0, b=0.0, a=1.0),
        lifetime=T["builtin_interfaces/msg/Duration"](sec=0, nanosec=0), frame_locked=False, points=[], colors=[],
        texture_resource="", texture=T["sensor_msgs/msg/CompressedImage"](
            header=T["std_msgs/msg/Header"](stamp=ros_time(0), frame_id=""), format="", data=np.zeros(0, np.uint8)),
        uv_coordinates=[], text="", mesh_resource="", mesh_file=T["visualization_msgs/msg/MeshFile"](
            filename="", data=np.zeros(0, np.uint8)), mesh_use_embedded_materials=False)
        for i, t in enumerate(stamps_ns)]
    return bytes(TYPESTORE.serialize_cdr(T[MARKER_ARRAY_TYPE](markers=markers), MARKER_ARRAY_TYPE))


def test_a_marker_array_s_stamp_is_its_first_marker_s():
    from rclpy.serialization import serialize_message
    from visualization_msgs.msg import Marker, MarkerArray

    assert first_marker_stamp_ns(marker_array([3 * 10**9 + 7, 5])) == 3 * 10**9 + 7
    assert first_marker_stamp_ns(marker_array([])) is None
    first, second = Marker(), Marker()
    first.header.stamp.sec, first.header.stamp.nanosec, first.header.frame_id = 4, 99, "platform_base"
    second.header.stamp.sec = 8
    assert first_marker_stamp_ns(serialize_message(MarkerArray(markers=[first, second]))) == 4 * 10**9 + 99


def ship_motion_parameters(point_m) -> str:
    return param_file_text({"ship_motion": {"point_m": list(point_m)}, "hexapod_plant": {"controller": "pid"}})


def test_a_point_on_board_is_ship_motion_s_point_m_when_not_zero():
    def point(parameters: str) -> bool:
        return has_point_on_board(stored_sections(parameters))  # as the recorder reads its run's parameters

    assert point(ship_motion_parameters([10.0, 0.0, 5.0]))
    assert point(ship_motion_parameters([0.0, -1e-3, 0.0]))
    assert not point(ship_motion_parameters([0.0, 0.0, 0.0]))
    assert not point(param_file_text({"signal_conditioner": {"point_m": [1.0, 0.0, 0.0]}}))  # a replay
    assert not point("")
    assert contract.SHIP_POINT_POSE in PoseTransforms.of_run({"ship_motion": {"point_m": [1.0, 2.0, 3.0]}}).children
    assert contract.SHIP_POINT_POSE not in PoseTransforms.of_run({"ship_motion": {"point_m": [0, 0, 0]}}).children


def joint_state(t_ns: int, k: int) -> bytes:
    msg = T["sensor_msgs/msg/JointState"](
        header=T["std_msgs/msg/Header"](stamp=ros_time(t_ns), frame_id=""), name=list(contract.JOINT_NAMES),
        position=np.full(6, 1.6 + k), velocity=np.zeros(6), effort=np.arange(6.0))
    return bytes(TYPESTORE.serialize_cdr(msg, "sensor_msgs/msg/JointState"))


#: The poses of sample k: topic -> (frame_id, seven values).
def sample_poses(k: int) -> dict[str, tuple[str, list[float]]]:
    rng = np.random.default_rng(k)
    return {
        contract.SHIP_POSE: (contract.WORLD_FRAME, list(rng.standard_normal(7))),
        contract.SHIP_POINT_POSE: (contract.WORLD_FRAME, list(rng.standard_normal(7))),
        contract.PLATFORM_REFERENCE: (contract.PLATFORM_BASE_FRAME, list(rng.standard_normal(7))),
        contract.PLATFORM_POSE: (contract.PLATFORM_BASE_FRAME, list(rng.standard_normal(7))),
    }


N = 5
TOPICS = (*POSE_CHILD_FRAMES, contract.JOINT_STATES, contract.SCENE_MARKERS, contract.HULL_BOX,
          *contract.SYNTHESISED_TOPICS)


@pytest.fixture(scope="module")
def sink_bag(tmp_path_factory):
    """A bag written as the recorder writes one: N samples of poses and joint states, markers every other sample."""
    bag = tmp_path_factory.mktemp("sink") / "bag"
    latched = {contract.HULL_BOX, contract.TF_STATIC, contract.RUN_PARAMETERS}
    sink = BagSink(bag, {t: LATCHED if t in latched else DATA for t in TOPICS}, stamped_at_zero=frozenset(latched),
                   transforms=PoseTransforms(point_on_board=True), tool="recorder")
    sink.synthesise(contract.RUN_PARAMETERS, 0, bytes(TYPESTORE.serialize_cdr(
        T["std_msgs/msg/String"](data="ship_motion: {}"), "std_msgs/msg/String")))
    for k in range(N):
        t_ns = (k + 1) * PERIOD_NS
        for topic, (frame, values) in sample_poses(k).items():
            sink.write(topic, pose_message(t_ns, frame, values[:3], values[3:]))
        sink.write(contract.JOINT_STATES, joint_state(t_ns, k))
        if k % 2 == 0:
            sink.write(contract.SCENE_MARKERS, marker_array([t_ns, 0]))
    sink.write(contract.SCENE_MARKERS, marker_array([]))  # empty: at the last stamp seen
    sink.close()
    return bag


def test_the_sink_s_bag_reads_back_with_tf_at_every_pose(sink_bag):
    times: dict[str, list[int]] = {}
    tf = []
    with Reader(sink_bag) as reader:
        assert reader.ros_distro == "jazzy"
        for conn, t_ns, raw in reader.messages():
            msg = TYPESTORE.deserialize_cdr(raw, conn.msgtype)  # every message deserialises
            times.setdefault(conn.topic, []).append(t_ns)
            if conn.topic == contract.TF:
                tf.append((t_ns, msg.transforms))
            if conn.topic == contract.TF_STATIC:
                assert t_ns == 0 and len(msg.transforms) == 2
            if conn.topic == contract.JOINT_STATES:
                assert t_ns == msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec
    assert times[contract.TF_STATIC] == [0] and times[contract.RUN_PARAMETERS] == [0]
    stamps = [(k + 1) * PERIOD_NS for k in range(N)]
    assert times[contract.JOINT_STATES] == stamps
    assert times[contract.SCENE_MARKERS] == [*stamps[::2], stamps[-1]]
    expected = [(t, frame, POSE_CHILD_FRAMES[topic], values) for k, t in enumerate(stamps)
                for topic, (frame, values) in sample_poses(k).items()]
    assert len(tf) == len(expected) == 4 * N
    for (t_ns, (transform,)), (t, parent, child, values) in zip(tf, expected, strict=True):
        stamp = transform.header.stamp
        assert (t_ns, stamp.sec * 10**9 + stamp.nanosec, transform.header.frame_id, transform.child_frame_id) == (
            t, t, parent, child)
        tr, rot = transform.transform.translation, transform.transform.rotation
        assert bits([tr.x, tr.y, tr.z, rot.x, rot.y, rot.z, rot.w]) == bits(values)


def test_the_sink_s_bag_names_its_own_topics_and_its_tool(sink_bag):
    data = custom_data(sink_bag)
    assert data[SYNTHESISED_KEY].split(",") == [contract.TF_STATIC, contract.TF, contract.RUN_PARAMETERS]
    assert set(data[SYNTHESISED_KEY].split(",")) == set(contract.SYNTHESISED_TOPICS)
    assert data[RECORDER_KEY] == f"shipvib recorder {version('shipvib_control')} (rosbags {version('rosbags')})"
    info = yaml.safe_load((sink_bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert info["ros_distro"] == "jazzy"


def test_the_sink_s_bag_reads_back_with_the_mcap_library(sink_bag):
    (path,) = sink_bag.glob("*.mcap")
    with open(path, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        seen: dict[str, int] = {}
        for schema, channel, _ in reader.iter_messages():
            assert channel.message_encoding == "cdr" and schema.encoding == "ros2msg"
            seen[channel.topic] = seen.get(channel.topic, 0) + 1
        summary = reader.get_summary()
        assert summary is not None and summary.statistics.message_count == sum(seen.values())
        (meta,) = [m for m in reader.iter_metadata() if m.name == "rosbag2"]
        assert yaml.safe_load(meta.metadata["serialized_metadata"])["ros_distro"] == "jazzy"
    assert seen[contract.TF] == 4 * N and seen[contract.TF_STATIC] == 1


def test_a_bag_with_transforms_needs_the_tf_topics(tmp_path):
    with pytest.raises(ValueError, match="needs /tf and /tf_static"):
        BagSink(tmp_path / "bag", {contract.SHIP_POSE: DATA}, transforms=PoseTransforms(point_on_board=False))


@pytest.mark.parametrize("topic", contract.SYNTHESISED_TOPICS)
def test_the_recorder_refuses_to_subscribe_to_its_own_topics(topic):
    with pytest.raises(ConfigError, match=f"record_topics: {topic} is written by the recorder itself"):
        RecorderConfig(record_topics=(contract.SHIP_POSE, topic)).check()
    RecorderConfig(record_topics=(contract.SHIP_POSE, contract.JOINT_STATES, contract.SCENE_MARKERS)).check()


def recorded_tf(context, tmp_path, point_m) -> tuple[list, dict, list]:
    """/tf, custom_data and subscriptions of a recorder (built, not spun) fed one sample by hand."""
    from rclpy.parameter import Parameter

    from shipvib_control.bag.recorder import Recorder

    tmp_path.mkdir()
    params = tmp_path / "params.yaml"
    params.write_text(ship_motion_parameters(point_m))
    bag = tmp_path / "bag"
    recorder = Recorder(context=context, parameter_overrides=[
        Parameter("bag_path", value=str(bag)), Parameter("params_files", value=[str(params)])])
    try:
        subscribed = sorted(s.topic_name for s in recorder.subscriptions)
        for topic, (frame, values) in sample_poses(0).items():
            recorder._on_message(topic, pose_message(PERIOD_NS, frame, values[:3], values[3:]))
    finally:
        recorder.destroy_node()  # closes the bag
    with Reader(bag) as reader:
        tf = [TYPESTORE.deserialize_cdr(raw, c.msgtype).transforms[0]
              for c, _, raw in reader.messages([c for c in reader.connections if c.topic == contract.TF])]
    return tf, custom_data(bag), subscribed


def test_the_recorder_writes_ship_point_only_with_a_point_on_board(context, tmp_path):
    tf, data, subscribed = recorded_tf(context, tmp_path / "set", [10.0, 0.0, 5.0])
    assert [t.child_frame_id for t in tf] == [contract.SHIP_FRAME, contract.SHIP_POINT_FRAME,
                                              contract.PLATFORM_REFERENCE_FRAME, contract.PLATFORM_TOP_FRAME]
    assert set(data[SYNTHESISED_KEY].split(",")) == set(contract.SYNTHESISED_TOPICS)
    assert data[RECORDER_KEY].startswith("shipvib recorder ")
    assert not set(subscribed) & set(contract.SYNTHESISED_TOPICS)
    assert {contract.JOINT_STATES, contract.SCENE_MARKERS, contract.HULL_BOX} <= set(subscribed)
    tf, _, _ = recorded_tf(context, tmp_path / "cg", [0.0, 0.0, 0.0])
    assert [t.child_frame_id for t in tf] == [contract.SHIP_FRAME, contract.PLATFORM_REFERENCE_FRAME,
                                              contract.PLATFORM_TOP_FRAME]
