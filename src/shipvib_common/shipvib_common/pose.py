"""geometry_msgs/PoseStamped <-> (position, roll-pitch-yaw) and integer-nanosecond stamps."""

from __future__ import annotations

import numpy as np
from builtin_interfaces.msg import Time
from geometry_msgs.msg import PoseStamped

from shipvib_common.rotation import euler_from_quaternion, quaternion_from_euler

NS_PER_S = 1_000_000_000


def stamp_from_ns(t_ns: int) -> Time:
    """builtin_interfaces/Time of an integer time in nanoseconds (exact)."""
    return Time(sec=t_ns // NS_PER_S, nanosec=t_ns % NS_PER_S)


def ns_from_stamp(stamp: Time) -> int:
    """Integer nanoseconds of a builtin_interfaces/Time (exact)."""
    return stamp.sec * NS_PER_S + stamp.nanosec


def pose_stamped(t_ns: int, frame_id: str, position_m: np.ndarray, rpy_rad: np.ndarray) -> PoseStamped:
    """A PoseStamped at time ``t_ns`` [ns]: position [m] and ZYX roll-pitch-yaw [rad] as a quaternion."""
    msg = PoseStamped()
    msg.header.stamp = stamp_from_ns(t_ns)
    msg.header.frame_id = frame_id
    p = msg.pose.position
    p.x, p.y, p.z = (float(v) for v in position_m)
    qx, qy, qz, qw = quaternion_from_euler(*rpy_rad)
    o = msg.pose.orientation
    o.x, o.y, o.z, o.w = float(qx), float(qy), float(qz), float(qw)
    return msg


def pose_of(msg: PoseStamped) -> tuple[np.ndarray, np.ndarray]:
    """Position [m] and ZYX roll-pitch-yaw [rad] of a PoseStamped."""
    p = msg.pose.position
    o = msg.pose.orientation
    return np.array([p.x, p.y, p.z]), euler_from_quaternion([o.x, o.y, o.z, o.w])
