"""Lockstep flow control of the wave generator, driven by hand: no sample gets further ahead
than the window, of the returning platform pose or of the recorder."""

import numpy as np
import pytest
from rclpy.parameter import Parameter
from std_msgs.msg import Bool, UInt64

from shipvib_common import contract
from shipvib_common.multiarray import labelled_table
from shipvib_common.pose import pose_stamped
from shipvib_waves.wave_generator import WaveGenerator

PERIOD_NS = 10_000_000  # 100 Hz


@pytest.fixture
def started_generator(context):
    """Build a started wave generator (hull points and recorder readiness fed by hand)."""
    nodes = []

    def build(window: int, wait_for_recorder: bool) -> WaveGenerator:
        overrides = [Parameter("lockstep_window", value=window), Parameter("duration_s", value=1.0),
                     Parameter("wait_for_recorder", value=wait_for_recorder)]
        node = WaveGenerator(context=context, parameter_overrides=overrides)
        nodes.append(node)
        node.on_hull_points(labelled_table(np.zeros((2, 3)), contract.HULL_POINT_FIELDS, "point"))
        node.on_recorder_ready(Bool(data=True))
        return node

    yield build
    for node in nodes:
        node.destroy_node()


def pose_back(node: WaveGenerator, k: int) -> None:
    node.on_platform_pose(pose_stamped(k * PERIOD_NS, contract.PLATFORM_BASE_FRAME, np.zeros(3), np.zeros(3)))


def test_the_window_slides_with_the_returning_pose(started_generator):
    node = started_generator(window=4, wait_for_recorder=False)
    assert node.pacer.published == 4
    pose_back(node, 0)
    assert node.pacer.published == 5
    pose_back(node, 2)  # the pose of sample 2 says that samples 0..2 are through
    assert node.pacer.published == 7


def test_a_recorder_that_lags_holds_the_window(started_generator):
    node = started_generator(window=4, wait_for_recorder=True)
    assert node.pacer.published == 4
    for k in range(4):
        pose_back(node, k)
    assert node.pacer.published == 4  # every pose is back, but the recorder holds no sample yet
    node.on_recorded(UInt64(data=3))
    assert node.pacer.published == 7
    for k in range(4, 7):
        pose_back(node, k)
    node.on_recorded(UInt64(data=7))
    assert node.pacer.published == 11
