"""Messages as CDR bytes without ROS (rosbags' typestore): what the bag tools read and write.

A stamped message (``STAMPED_TYPES``) starts, after the 4-byte encapsulation header, with its
``builtin_interfaces/Time``: :func:`stamp_ns_of_cdr` reads it and :func:`with_stamp` rewrites it.
A visualization_msgs/MarkerArray starts with its sequence length, then the first marker's header:
:func:`first_marker_stamp_ns` reads that stamp.
:func:`clock_message` and :func:`pose_message` build the two messages a replay or an imported
motion record needs, as the nodes would publish them.
"""

from __future__ import annotations

import struct

from rosbags.typesys import Stores, get_typestore

from shipvib_common.constants import NS_PER_S
from shipvib_common.contract import CLOCK, SCENE_MARKERS, SHIP_POSE, TOPIC_TYPES

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
#: The 4-byte encapsulation header of little-endian plain CDR, no options; CDR alignment counts from after it.
ENCAPSULATION = b"\x00\x01\x00\x00"
_STAMP = struct.Struct("<iI")
_U32 = struct.Struct("<I")
STAMPED_TYPES = ("geometry_msgs/msg/PoseStamped", "geometry_msgs/msg/TwistStamped", "geometry_msgs/msg/AccelStamped",
                 "rosgraph_msgs/msg/Clock", "sensor_msgs/msg/JointState")
MARKER_ARRAY_TYPE = TOPIC_TYPES[SCENE_MARKERS]
CLOCK_TYPE = TOPIC_TYPES[CLOCK]
POSE_TYPE = TOPIC_TYPES[SHIP_POSE]
_T = TYPESTORE.types


def check_little_endian(data: bytes | memoryview) -> None:
    """ValueError unless ``data`` is little-endian plain CDR (encapsulation 0x0001, as ROS 2 writes it)."""
    if bytes(data[:2]) != ENCAPSULATION[:2]:
        raise ValueError("only little-endian CDR (encapsulation 0x0001) is supported")


def stamp_ns_of_cdr(data: bytes | memoryview) -> int:
    """Header stamp [ns] of a little-endian CDR message whose first field is a Time."""
    check_little_endian(data)
    sec, nanosec = _STAMP.unpack_from(data, 4)
    return sec * NS_PER_S + nanosec


def first_marker_stamp_ns(data: bytes | memoryview) -> int | None:
    """Header stamp [ns] of the first marker of a little-endian CDR MarkerArray; None if it has no marker.

    Payload (after the encapsulation header): uint32 number of markers at 0, then the first
    ``visualization_msgs/Marker``, whose header's Time is at 4 (4-byte aligned already).
    """
    check_little_endian(data)
    (count,) = _U32.unpack_from(data, 4)
    if count == 0:
        return None
    sec, nanosec = _STAMP.unpack_from(data, 8)
    return sec * NS_PER_S + nanosec


#: The seven float64 of a geometry_msgs/Pose: position x, y, z, orientation x, y, z, w.
POSE_VALUES = struct.Struct("<7d")


def pose_layout(data: bytes | memoryview) -> tuple[int, int]:
    """Where a little-endian CDR PoseStamped's header ends and its seven float64 start (offsets into ``data``).

    Payload (after the encapsulation header; CDR aligns each primitive to its size from there): the
    header's Time at 0, its ``frame_id`` at 8 (uint32 length n, the NUL included, then n bytes), so the
    header ends at 12 + n; the pose's float64 follow at 12 + n rounded up to a multiple of 8.
    """
    check_little_endian(data)
    (n,) = _U32.unpack_from(data, 4 + 8)
    header_end = 12 + n
    values = 4 + header_end + -header_end % 8
    if len(data) < values + POSE_VALUES.size:
        raise ValueError(f"a PoseStamped of {len(data)} bytes is too short for its frame_id of {n} bytes")
    return 4 + header_end, values


def own_stamp_ns(msgtype: str, data: bytes | memoryview) -> int | None:
    """The simulation time [ns] a message of ``msgtype`` carries itself, None if it carries none.

    A stamped message (``STAMPED_TYPES``: its header's stamp, /clock's time), a MarkerArray (its first
    marker's stamp; an empty one has none). The bag and the live view log every message at this time,
    else at its header-less partner's or at the latest time seen.
    """
    if msgtype in STAMPED_TYPES:
        return stamp_ns_of_cdr(data)
    if msgtype == MARKER_ARRAY_TYPE:
        return first_marker_stamp_ns(data)
    return None


def pose_of_cdr(data: bytes | memoryview) -> tuple[int, str, tuple[float, float, float],
                                                    tuple[float, float, float, float]]:
    """Stamp [ns], frame_id, position [m] and quaternion [x, y, z, w] of a little-endian CDR PoseStamped.

    The layout is :func:`pose_layout`'s; the frame_id's bytes start at offset 16 (after the
    encapsulation header, the Time and its uint32 length) and end with a NUL.
    """
    header_end, values = pose_layout(data)
    x, y, z, qx, qy, qz, qw = POSE_VALUES.unpack_from(data, values)
    return stamp_ns_of_cdr(data), bytes(data[16:header_end - 1]).decode(), (x, y, z), (qx, qy, qz, qw)


def with_stamp(data: bytes, t_ns: int) -> bytes:
    """A little-endian CDR message whose first field is a Time, with that Time set to ``t_ns``."""
    out = bytearray(data)
    _STAMP.pack_into(out, 4, t_ns // NS_PER_S, t_ns % NS_PER_S)
    return bytes(out)


def ros_time(t_ns: int) -> object:
    """A builtin_interfaces/Time (rosbags' class) of ``t_ns`` [ns]."""
    return _T["builtin_interfaces/msg/Time"](sec=t_ns // NS_PER_S, nanosec=t_ns % NS_PER_S)


def clock_message(t_ns: int) -> bytes:
    """A serialized rosgraph_msgs/Clock at ``t_ns``."""
    return bytes(TYPESTORE.serialize_cdr(_T[CLOCK_TYPE](clock=ros_time(t_ns)), CLOCK_TYPE))


def pose_message(t_ns: int, frame_id: str, position_m: tuple, quaternion_xyzw: tuple) -> bytes:
    """A serialized geometry_msgs/PoseStamped: position [m] and unit quaternion [x, y, z, w], as floats."""
    (x, y, z), (qx, qy, qz, qw) = position_m, quaternion_xyzw
    msg = _T[POSE_TYPE](header=_T["std_msgs/msg/Header"](stamp=ros_time(t_ns), frame_id=frame_id),
                        pose=_T["geometry_msgs/msg/Pose"](
                            position=_T["geometry_msgs/msg/Point"](x=x, y=y, z=z),
                            orientation=_T["geometry_msgs/msg/Quaternion"](x=qx, y=qy, z=qz, w=qw)))
    return bytes(TYPESTORE.serialize_cdr(msg, POSE_TYPE))
