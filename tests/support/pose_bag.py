"""A small bag of /clock and /ship/pose for player tests, written without ROS (rosbags' typestore)."""

from __future__ import annotations

from pathlib import Path

from shipvib_common import contract
from shipvib_common.rotation import quaternion_from_euler
from shipvib_control.bag.cdr import clock_message
from shipvib_control.bag.cdr import pose_message as cdr_pose
from shipvib_control.bag.sink import BagSink, bag_qos


def pose_message(t_ns: int, z_m: float, roll_rad: float) -> bytes:
    """A serialized /ship/pose at ``t_ns``: heave ``z_m`` and roll ``roll_rad``."""
    quaternion = tuple(quaternion_from_euler(roll_rad, 0.0, 0.0).tolist())
    return cdr_pose(t_ns, contract.WORLD_FRAME, (0.0, 0.0, z_m), quaternion)


def write_pose_bag(path: Path, n: int, rate_hz: float = 100.0, with_clock: bool = True) -> Path:
    """``n`` samples of a slow heave-and-roll motion, one /ship/pose (and /clock) per sample."""
    qos = bag_qos(100, reliable=True, transient_local=True)
    topics = {contract.SHIP_POSE: qos, **({contract.CLOCK: qos} if with_clock else {})}
    sink = BagSink(path, topics)
    period_ns = round(1e9 / rate_hz)
    for k in range(n):
        t_ns = k * period_ns
        if with_clock:
            sink.write(contract.CLOCK, clock_message(t_ns))
        sink.write(contract.SHIP_POSE, pose_message(t_ns, 0.5 * k / n, 0.05 * k / n))
    sink.close()
    return path
