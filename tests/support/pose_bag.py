"""A small bag of /clock and /ship/pose for player tests, written without ROS (rosbags' typestore)."""

from __future__ import annotations

from pathlib import Path

from shipvib_common import contract
from shipvib_common.rotation import quaternion_from_euler
from shipvib_control.bag.sink import TYPESTORE, BagSink, bag_qos

POSE = "geometry_msgs/msg/PoseStamped"


def pose_message(t_ns: int, z_m: float, roll_rad: float) -> bytes:
    """A serialized /ship/pose at ``t_ns``: heave ``z_m`` and roll ``roll_rad``."""
    t = TYPESTORE.types
    x, y, z, w = (float(v) for v in quaternion_from_euler(roll_rad, 0.0, 0.0))
    msg = t[POSE](
        header=t["std_msgs/msg/Header"](stamp=t["builtin_interfaces/msg/Time"](sec=t_ns // 10**9,
                                                                                 nanosec=t_ns % 10**9),
                                        frame_id=contract.WORLD_FRAME),
        pose=t["geometry_msgs/msg/Pose"](position=t["geometry_msgs/msg/Point"](x=0.0, y=0.0, z=z_m),
                                         orientation=t["geometry_msgs/msg/Quaternion"](x=x, y=y, z=z, w=w)))
    return bytes(TYPESTORE.serialize_cdr(msg, POSE))


def write_pose_bag(path: Path, n: int, rate_hz: float = 100.0, with_clock: bool = True) -> Path:
    """``n`` samples of a slow heave-and-roll motion, one /ship/pose (and /clock) per sample."""
    from shipvib_control.bag.playback import clock_message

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
