"""The graph's bag holds TF: one /tf transform per recorded pose with its exact values, /tf_static once, and
world -> ship_point only when ship_motion has a point on board."""

import struct

import pytest
from harness import PARAMS, run_graph_in_process, write_overrides
from rosbags.rosbag2 import Reader

from shipvib_common import contract
from shipvib_common.param_files import param_file_text
from shipvib_control.bag.cdr import TYPESTORE
from shipvib_control.bag.metadata import SYNTHESISED_KEY, custom_data

pytestmark = pytest.mark.integration

DURATION_S = 2.0  # the shared recorded run's too (conftest.py, RECORDED_RUN_S)
N = int(DURATION_S * 100) + 1
#: The pose topics and the frames of their transforms (parent, child).
FRAMES = {
    contract.SHIP_POSE: (contract.WORLD_FRAME, contract.SHIP_FRAME),
    contract.SHIP_POINT_POSE: (contract.WORLD_FRAME, contract.SHIP_POINT_FRAME),
    contract.PLATFORM_REFERENCE: (contract.PLATFORM_BASE_FRAME, contract.PLATFORM_REFERENCE_FRAME),
    contract.PLATFORM_POSE: (contract.PLATFORM_BASE_FRAME, contract.PLATFORM_TOP_FRAME),
}


def _entry(t_ns: int, header, position, rotation) -> tuple:
    """Bag time, stamp [ns], frame_id and the bits of the position (translation) and rotation."""
    p, o = position, rotation
    return t_ns, header.stamp.sec * 1_000_000_000 + header.stamp.nanosec, header.frame_id, struct.pack(
        "<7d", p.x, p.y, p.z, o.x, o.y, o.z, o.w)


@pytest.fixture(scope="module")
def bags(recorded_run, tmp_path_factory):
    """Two short runs: the point on board at the CG (the shared run, conftest.py), and ship_motion's point_m set
    (10 m forward, 5 m up)."""
    tmp = tmp_path_factory.mktemp("point")
    files = [PARAMS / "graph.yaml", PARAMS / "case1.yaml",
             write_overrides(tmp / "overrides.yaml", duration_s=DURATION_S, seed=3),
             tmp / "point.yaml"]  # ship_motion's only (write_overrides would set the conditioner's point_m too)
    files[-1].write_text(param_file_text({"ship_motion": {"point_m": [10.0, 0.0, 5.0]}}))
    state = run_graph_in_process(files, tmp / "bag")
    assert state["done"] and state["counts"][contract.PLATFORM_POSE] == N
    return {"cg": recorded_run, "point": tmp / "bag"}


def tf_and_poses(bag):
    """Every pose by topic and every /tf transform by child frame (``_entry``); /tf_static as (bag time, transforms)."""
    poses, tf, static = {}, {}, []
    with Reader(bag) as reader:
        for conn, t_ns, raw in reader.messages():
            if conn.topic in FRAMES:
                m = TYPESTORE.deserialize_cdr(raw, conn.msgtype)
                poses.setdefault(conn.topic, []).append(_entry(t_ns, m.header, m.pose.position, m.pose.orientation))
            elif conn.topic == contract.TF:
                (t,) = TYPESTORE.deserialize_cdr(raw, conn.msgtype).transforms
                tf.setdefault(t.child_frame_id, []).append(
                    _entry(t_ns, t.header, t.transform.translation, t.transform.rotation))
            elif conn.topic == contract.TF_STATIC:
                static.append((t_ns, TYPESTORE.deserialize_cdr(raw, conn.msgtype).transforms))
    return poses, tf, static


@pytest.mark.parametrize("run", ["cg", "point"])
def test_every_pose_has_its_transform_with_its_exact_values(bags, run):
    poses, tf, static = tf_and_poses(bags[run])
    for topic in (contract.SHIP_POSE, contract.PLATFORM_REFERENCE, contract.PLATFORM_POSE):
        parent, child = FRAMES[topic]
        assert len(poses[topic]) == N
        assert {frame for _, _, frame, _ in poses[topic]} == {parent}
        assert tf[child] == poses[topic], child  # same bag time, stamp, parent and values, message for message
    assert len(static) == 1 and static[0][0] == 0
    assert [(t.header.frame_id, t.child_frame_id) for t in static[0][1]] == [
        (contract.WORLD_FRAME, contract.LAB_FRAME), (contract.LAB_FRAME, contract.PLATFORM_BASE_FRAME)]
    assert set(custom_data(bags[run])[SYNTHESISED_KEY].split(",")) == set(contract.SYNTHESISED_TOPICS)


def test_ship_point_is_in_tf_only_with_a_point_on_board(bags):
    poses, tf, _ = tf_and_poses(bags["point"])
    assert len(poses[contract.SHIP_POINT_POSE]) == N
    assert tf[contract.SHIP_POINT_FRAME] == poses[contract.SHIP_POINT_POSE]
    assert poses[contract.SHIP_POINT_POSE] != poses[contract.SHIP_POSE]  # the point is not the CG
    poses, tf, _ = tf_and_poses(bags["cg"])
    assert len(poses[contract.SHIP_POINT_POSE]) == N  # still recorded: the CG's motion
    assert contract.SHIP_POINT_FRAME not in tf
    assert set(tf) == {child for _, child in FRAMES.values()} - {contract.SHIP_POINT_FRAME}
