"""The player forwards the bag's /ship/hull_box once, latched, whatever it plays; a bag without one gives none."""

from pathlib import Path

import numpy as np
import pytest
import rclpy
from geometry_msgs.msg import PoseStamped
from pose_bag import pose_message
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.serialization import serialize_message
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Float64MultiArray

from shipvib_common import contract
from shipvib_common.multiarray import labelled_table
from shipvib_common.qos import DATA_QOS, LATCHED_QOS
from shipvib_control.bag.cdr import clock_message
from shipvib_control.bag.player import Player, first_message
from shipvib_control.bag.sink import BagSink, bag_qos

pytestmark = pytest.mark.integration

N = 30
PERIOD_NS = 10_000_000
HULL_BOX = serialize_message(labelled_table(np.array([[120.0], [18.0], [11.0], [4.5]]), contract.HULL_BOX_FIELDS,
                                            "hull"))


def write_bag(path: Path, with_hull_box: bool) -> Path:
    """``N`` samples of /clock and /ship/pose, and (as the recorder writes it: latched, at t = 0) a hull box."""
    data, latched = bag_qos(100, reliable=True, transient_local=True), bag_qos(1, reliable=True, transient_local=True)
    topics = {contract.CLOCK: data, contract.SHIP_POSE: data, **({contract.HULL_BOX: latched} if with_hull_box else {})}
    sink = BagSink(path, topics, stamped_at_zero=frozenset({contract.HULL_BOX}))
    if with_hull_box:
        sink.write(contract.HULL_BOX, HULL_BOX)
    for k in range(N):
        sink.write(contract.CLOCK, clock_message(k * PERIOD_NS))
        sink.write(contract.SHIP_POSE, pose_message(k * PERIOD_NS, 0.01 * k, 0.0))
    sink.close()
    return path


@pytest.fixture(scope="module")
def bags(tmp_path_factory):
    root = tmp_path_factory.mktemp("bags")
    return {True: write_bag(root / "with", True), False: write_bag(root / "without", False)}


def play(bag: Path, topics: list[str], start_offset_s: float) -> tuple[list[bytes], list[int], bool]:
    """Play ``bag`` at 10x; what a listener got on /ship/hull_box, how many poses, whether the player has the
    publisher."""
    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        listener = Node("listener", context=context)
        boxes, poses = [], []
        listener.create_subscription(Float64MultiArray, contract.HULL_BOX, boxes.append, LATCHED_QOS, raw=True)
        listener.create_subscription(PoseStamped, contract.SHIP_POSE, poses.append, DATA_QOS)
        listener.create_subscription(Clock, contract.CLOCK, lambda _: None, DATA_QOS)
        player = Player(context=context, parameter_overrides=[
            Parameter("source_bag", value=str(bag)), Parameter("rate", value=10.0),
            Parameter("topics", value=topics), Parameter("start_offset_s", value=start_offset_s),
            Parameter("wait_for_subscribers", value=True)])
        has_publisher = contract.HULL_BOX in {p.topic_name for p in player.publishers}
        executor = EventsExecutor(context=context)
        for node in (player, listener):
            executor.add_node(node)
        executor.spin_until_future_complete(player.done, timeout_sec=30.0)
        expected = N - round(start_offset_s * 1e9 / PERIOD_NS)
        for _ in range(100):  # the last poses still on their way
            if len(poses) >= expected:
                break
            executor.spin_once(timeout_sec=0.1)
        assert player.done.done() and len(poses) == expected
        for node in (player, listener):
            node.destroy_node()
        return boxes, poses, has_publisher
    finally:
        rclpy.try_shutdown(context=context)


@pytest.mark.parametrize(("topics", "start_offset_s"), [
    ([], 0.0),  # every topic of the bag: the hull box is taken out of the stream and latched once
    ([contract.SHIP_POSE], 0.1),  # as a replay plays it (/ship/pose only), and from past the hull box's bag time
], ids=["all-topics", "ship-pose-from-0.1-s"])
def test_the_bag_s_hull_box_is_forwarded_once_latched_unchanged(bags, topics, start_offset_s):
    boxes, _, has_publisher = play(bags[True], topics, start_offset_s)
    assert has_publisher
    assert [bytes(b) for b in boxes] == [HULL_BOX]


def test_a_bag_without_a_hull_box_gives_none_but_the_publisher_is_there(bags):
    assert first_message(str(bags[False]), contract.HULL_BOX) is None
    assert first_message(str(bags[True]), contract.HULL_BOX) == HULL_BOX
    boxes, _, has_publisher = play(bags[False], [], 0.0)
    assert has_publisher and boxes == []
