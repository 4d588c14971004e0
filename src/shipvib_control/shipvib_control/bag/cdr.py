"""Messages as CDR bytes without ROS (rosbags' typestore): what the bag tools read and write.

A stamped message (``STAMPED_TYPES``) starts, after the 4-byte encapsulation header, with its
``builtin_interfaces/Time``: :func:`stamp_ns_of_cdr` reads it and :func:`with_stamp` rewrites it.
:func:`clock_message` and :func:`pose_message` build the two messages a replay or an imported
motion record needs, as the nodes would publish them.
"""

from __future__ import annotations

import struct

from rosbags.typesys import Stores, get_typestore

from shipvib_common.constants import NS_PER_S
from shipvib_common.contract import CLOCK, SHIP_POSE, TOPIC_TYPES

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
_STAMP = struct.Struct("<iI")
STAMPED_TYPES = ("geometry_msgs/msg/PoseStamped", "geometry_msgs/msg/TwistStamped", "geometry_msgs/msg/AccelStamped",
                 "rosgraph_msgs/msg/Clock")
CLOCK_TYPE = TOPIC_TYPES[CLOCK]
POSE_TYPE = TOPIC_TYPES[SHIP_POSE]
_T = TYPESTORE.types


def stamp_ns_of_cdr(data: bytes | memoryview) -> int:
    """Header stamp [ns] of a little-endian CDR message whose first field is a Time."""
    if bytes(data[:2]) != b"\x00\x01":
        raise ValueError("only little-endian CDR (encapsulation 0x0001) is supported")
    sec, nanosec = _STAMP.unpack_from(data, 4)
    return sec * NS_PER_S + nanosec


def with_stamp(data: bytes, t_ns: int) -> bytes:
    """A little-endian CDR message whose first field is a Time, with that Time set to ``t_ns``."""
    out = bytearray(data)
    _STAMP.pack_into(out, 4, t_ns // NS_PER_S, t_ns % NS_PER_S)
    return bytes(out)


def _time(t_ns: int) -> object:
    return _T["builtin_interfaces/msg/Time"](sec=t_ns // NS_PER_S, nanosec=t_ns % NS_PER_S)


def clock_message(t_ns: int) -> bytes:
    """A serialized rosgraph_msgs/Clock at ``t_ns``."""
    return bytes(TYPESTORE.serialize_cdr(_T[CLOCK_TYPE](clock=_time(t_ns)), CLOCK_TYPE))


def pose_message(t_ns: int, frame_id: str, position_m: tuple, quaternion_xyzw: tuple) -> bytes:
    """A serialized geometry_msgs/PoseStamped: position [m] and unit quaternion [x, y, z, w], as floats."""
    (x, y, z), (qx, qy, qz, qw) = position_m, quaternion_xyzw
    msg = _T[POSE_TYPE](header=_T["std_msgs/msg/Header"](stamp=_time(t_ns), frame_id=frame_id),
                        pose=_T["geometry_msgs/msg/Pose"](
                            position=_T["geometry_msgs/msg/Point"](x=x, y=y, z=z),
                            orientation=_T["geometry_msgs/msg/Quaternion"](x=qx, y=qy, z=qz, w=qw)))
    return bytes(TYPESTORE.serialize_cdr(msg, POSE_TYPE))
