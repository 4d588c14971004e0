"""shipvib-play as a user runs it: wall-paced play, bad input in one line, Ctrl-C."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import rclpy
from geometry_msgs.msg import PoseStamped
from pose_bag import write_pose_bag
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter

from shipvib_common import contract
from shipvib_common.pose import ns_from_stamp
from shipvib_common.qos import DATA_QOS
from shipvib_control.bag.player import Player

pytestmark = pytest.mark.integration

PLAY = Path(sys.executable).with_name("shipvib-play")


@pytest.fixture(scope="module")
def bag(tmp_path_factory):
    return write_pose_bag(tmp_path_factory.mktemp("bag") / "bag", 50)


def test_a_wall_paced_play_publishes_every_message_in_order_at_the_rate(bag):
    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        player = Player(context=context, parameter_overrides=[
            Parameter("source_bag", value=str(bag)), Parameter("rate", value=2.0),
            Parameter("topics", value=[contract.SHIP_POSE]), Parameter("wait_for_subscribers", value=True)])
        listener = Node("listener", context=context)
        stamps = []
        listener.create_subscription(PoseStamped, contract.SHIP_POSE, lambda m: stamps.append(
            ns_from_stamp(m.header.stamp)), DATA_QOS)
        executor = EventsExecutor(context=context)
        for node in (player, listener):
            executor.add_node(node)
        start = time.monotonic()
        executor.spin_until_future_complete(player.done, timeout_sec=30.0)
        wall_s = time.monotonic() - start
        deadline = time.monotonic() + 10.0
        while len(stamps) < 50 and time.monotonic() < deadline:  # the last messages still on their way
            executor.spin_once(timeout_sec=0.1)
        assert player.done.done()
        assert stamps == [k * 10_000_000 for k in range(50)]
        assert wall_s >= 0.49 / 2.0  # 0.49 s of bag at twice the recorded speed cannot take less
        for node in (player, listener):
            node.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)


@pytest.mark.parametrize(("args", "message"), [
    (["{tmp}"], "is not a rosbag2 bag"),
    (["{bag}", "--topics", "/nope"], "topic /nope is not in the bag"),
    (["{bag}", "--remap", "/ship/pose=/x"], "remap must be OLD:=NEW"),
    (["{bag}", "--start-offset", "-1"], "start_offset_s must be in [0, 1e+09] s"),
    (["{bag}", "--lockstep", "--loop"], "loop must be false with lockstep"),
    (["{bag}", "--rate", "abc"], "argument --rate: invalid float value: 'abc'"),
])
def test_bad_input_is_one_line_and_exit_2(bag, tmp_path, args, message):
    argv = [a.format(bag=bag, tmp=tmp_path) for a in args]
    result = subprocess.run([str(PLAY), *argv], capture_output=True, text=True, timeout=60)
    assert result.returncode == 2, result.stderr
    assert message in result.stderr and "Traceback" not in result.stderr, result.stderr
    assert len(result.stderr.strip().splitlines()) == 1, result.stderr


def test_ctrl_c_stops_a_looping_play_with_130(bag):
    proc = subprocess.Popen([str(PLAY), str(bag), "--loop", "--rate", "0.5"], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    try:
        for line in proc.stdout:
            if "playing" in line:
                break
        os.kill(proc.pid, signal.SIGINT)
        out, _ = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, out
    assert "Traceback" not in out
