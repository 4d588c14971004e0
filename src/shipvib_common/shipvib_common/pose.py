"""geometry_msgs stamped messages <-> numpy, the legs' sensor_msgs/JointState, and integer-nanosecond stamps.

PoseStamped <-> (position, ZYX roll-pitch-yaw); TwistStamped and AccelStamped <-> (linear, angular)
vectors; the plant's leg-state table -> JointState (/platform/joint_states). Every field is written
as a Python float (a float64 passes unchanged), so a receiver decodes exactly the numbers the sender
computed (angles apart: they travel as a quaternion).
"""

from __future__ import annotations

from typing import Any, TypeVar

import numpy as np
from builtin_interfaces.msg import Time
from geometry_msgs.msg import AccelStamped, PoseStamped, TwistStamped
from numpy.typing import ArrayLike
from sensor_msgs.msg import JointState

from shipvib_common import contract
from shipvib_common.constants import NS_PER_S
from shipvib_common.rotation import euler_from_quaternion, quaternion_from_euler

M = TypeVar("M")


def stamp_from_ns(t_ns: int) -> Time:
    """builtin_interfaces/Time of an integer time in nanoseconds (exact)."""
    return Time(sec=t_ns // NS_PER_S, nanosec=t_ns % NS_PER_S)


def ns_from_stamp(stamp: Time) -> int:
    """Integer nanoseconds of a builtin_interfaces/Time (exact)."""
    return stamp.sec * NS_PER_S + stamp.nanosec


def _stamped(msg: M, t_ns: int, frame_id: str) -> M:
    """``msg`` with its header set: stamp ``t_ns`` [ns], ``frame_id``."""
    msg.header.stamp = stamp_from_ns(t_ns)
    msg.header.frame_id = frame_id
    return msg


def _set_xyz(target: Any, values: ArrayLike) -> None:
    """Write three values into the ``x``, ``y``, ``z`` fields of a Point or Vector3, as Python floats."""
    target.x, target.y, target.z = (float(v) for v in values)


def _xyz(source: Any) -> np.ndarray:
    """The ``x``, ``y``, ``z`` fields of a Point or Vector3, shape (3,)."""
    return np.array([source.x, source.y, source.z])


def pose_stamped(t_ns: int, frame_id: str, position_m: np.ndarray, rpy_rad: np.ndarray) -> PoseStamped:
    """A PoseStamped at time ``t_ns`` [ns]: position [m] and ZYX roll-pitch-yaw [rad] as a quaternion."""
    msg = _stamped(PoseStamped(), t_ns, frame_id)
    _set_xyz(msg.pose.position, position_m)
    qx, qy, qz, qw = quaternion_from_euler(*rpy_rad)
    o = msg.pose.orientation
    o.x, o.y, o.z, o.w = float(qx), float(qy), float(qz), float(qw)
    return msg


def pose_of(msg: PoseStamped) -> tuple[np.ndarray, np.ndarray]:
    """Position [m] and ZYX roll-pitch-yaw [rad] of a PoseStamped."""
    o = msg.pose.orientation
    return _xyz(msg.pose.position), euler_from_quaternion([o.x, o.y, o.z, o.w])


def twist_stamped(t_ns: int, frame_id: str, linear_m_s: ArrayLike, angular_rad_s: ArrayLike) -> TwistStamped:
    """A TwistStamped at time ``t_ns`` [ns]: linear velocity [m/s] and angular velocity [rad/s]."""
    msg = _stamped(TwistStamped(), t_ns, frame_id)
    _set_xyz(msg.twist.linear, linear_m_s)
    _set_xyz(msg.twist.angular, angular_rad_s)
    return msg


def accel_stamped(t_ns: int, frame_id: str, linear_m_s2: ArrayLike, angular_rad_s2: ArrayLike) -> AccelStamped:
    """An AccelStamped at time ``t_ns`` [ns]: linear acceleration [m/s^2] and angular acceleration [rad/s^2]."""
    msg = _stamped(AccelStamped(), t_ns, frame_id)
    _set_xyz(msg.accel.linear, linear_m_s2)
    _set_xyz(msg.accel.angular, angular_rad_s2)
    return msg


def twist_of(msg: TwistStamped) -> tuple[np.ndarray, np.ndarray]:
    """Linear [m/s] and angular [rad/s] velocity of a TwistStamped."""
    return _xyz(msg.twist.linear), _xyz(msg.twist.angular)


def accel_of(msg: AccelStamped) -> tuple[np.ndarray, np.ndarray]:
    """Linear [m/s^2] and angular [rad/s^2] acceleration of an AccelStamped."""
    return _xyz(msg.accel.linear), _xyz(msg.accel.angular)


#: Rows of the leg-state table (``contract.LEG_STATE_FIELDS``) that are a JointState's position, velocity, effort.
_JOINT_ROWS = tuple(contract.LEG_STATE_FIELDS.index(f) for f in ("length_m", "velocity_m_s", "force_n"))


def leg_joint_state(t_ns: int, leg_state: ArrayLike) -> JointState:
    """/platform/joint_states at time ``t_ns`` [ns] of a leg-state table (rows ``contract.LEG_STATE_FIELDS``).

    Joints ``contract.JOINT_NAMES`` (legs 1..6), no frame: position = leg length [m], velocity [m/s],
    effort = the force the leg's drive delivers [N], each the table's value as a Python float.
    """
    table = np.asarray(leg_state, dtype=float)
    if table.shape != (len(contract.LEG_STATE_FIELDS), contract.N_LEGS):
        raise ValueError(f"leg_state must have shape ({len(contract.LEG_STATE_FIELDS)}, {contract.N_LEGS}), "
                         f"got {table.shape}")
    msg = _stamped(JointState(), t_ns, "")
    msg.name = list(contract.JOINT_NAMES)
    msg.position, msg.velocity, msg.effort = ([float(v) for v in table[row]] for row in _JOINT_ROWS)
    return msg
