"""TF of a run's bag: the transforms the recorder writes from the poses it records (tf2_msgs/TFMessage, CDR).

Nothing on the graph publishes TF (there is no tf2 here); the recorder writes it into every bag so
that a ROS tool shows the run's frames: /tf_static once, at t = 0, with the two fixed transforms
world -> lab -> platform_base (:func:`static_transforms`), and on /tf one TFMessage per recorded
pose, at the pose's stamp (:class:`PoseTransforms`). Its one transform is the pose: the pose's
header (stamp, and frame_id, the parent), the child frame of its topic (``POSE_CHILD_FRAMES``), and
the pose's position and orientation as translation and rotation, bit for bit.

Two forms build that TFMessage. :func:`pose_transform` packs it from the PoseStamped's CDR bytes
with ``struct``, in a few slices: the recorder does it for every pose it records, on the run's
critical path. :func:`pose_transform_readable` builds the same message with rosbags' typestore
(deserialise the pose, serialise the transform): the definition the fast form is tested against,
byte for byte.

CDR as ROS 2 writes it (OMG CDR, little endian): after the 4-byte encapsulation header each
primitive is aligned to its own size, counted from the start of the payload; a string is a uint32
length (the NUL included) and its bytes; a sequence is a uint32 count and its elements. Padding is
written as zeros (rclpy leaves whatever was in memory there: it is never copied).
"""

from __future__ import annotations

import functools
import struct
from collections.abc import Mapping
from typing import Any

from shipvib_common import contract
from shipvib_control.bag.cdr import ENCAPSULATION, POSE_TYPE, POSE_VALUES, TYPESTORE, pose_layout, ros_time

TF_TYPE = contract.TOPIC_TYPES[contract.TF]
_T = TYPESTORE.types
_U32 = struct.Struct("<I")
_HEADER = len(ENCAPSULATION)
_ZEROS = bytes(8)
_ONE_TRANSFORM = ENCAPSULATION + _U32.pack(1)  # a TFMessage's start: the sequence count, 1

#: The child frame of the transform each recorded pose gives; its parent is the pose's frame_id
#: (world for the ship's poses, platform_base for the platform's).
POSE_CHILD_FRAMES = {
    contract.SHIP_POSE: contract.SHIP_FRAME,
    contract.SHIP_POINT_POSE: contract.SHIP_POINT_FRAME,
    contract.PLATFORM_POSE: contract.PLATFORM_TOP_FRAME,
    contract.PLATFORM_REFERENCE: contract.PLATFORM_REFERENCE_FRAME,
}
#: The fixed frames of /tf_static: (parent, child, translation [m]), axes parallel (identity rotation).
STATIC_FRAMES = (
    (contract.WORLD_FRAME, contract.LAB_FRAME, contract.LAB_IN_WORLD_M),
    (contract.LAB_FRAME, contract.PLATFORM_BASE_FRAME, contract.PLATFORM_BASE_IN_LAB_M),
)


@functools.cache
def _cdr_string(text: str) -> bytes:
    """``text`` as a CDR string: its uint32 length (the NUL included), its UTF-8 bytes and the NUL."""
    raw = text.encode() + b"\0"
    return _U32.pack(len(raw)) + raw


def pose_transform(pose: bytes | memoryview, child: str) -> bytes:
    """The TFMessage (CDR) of one transform, ``pose``'s frame_id -> ``child``, from a PoseStamped's CDR bytes.

    The same bytes as :func:`pose_transform_readable`, without deserialising. Payload offsets
    (after the encapsulation header; n, m: the lengths of the two frame names, NUL included)::

        PoseStamped                          TFMessage
        0   stamp sec, nanosec               0        transforms: count (1)
        8   frame_id: uint32 n, n bytes      4        header: stamp, frame_id (the pose's, copied)
        h = 12 + n, padded to 8: 7 float64   16 + n   padded to 4: child_frame_id, uint32 m, m bytes
                                             then     padded to 8: translation, rotation (the 7 float64)
    """
    header_end, values = pose_layout(pose)
    child_at = 4 + header_end - _HEADER  # payload offset of the TFMessage after the count and the copied header
    child_cdr = _cdr_string(child)
    values_at = child_at + -child_at % 4 + len(child_cdr)
    return b"".join((_ONE_TRANSFORM, pose[_HEADER:header_end], _ZEROS[:-child_at % 4], child_cdr,
                     _ZEROS[:-values_at % 8], pose[values:values + POSE_VALUES.size]))


def _transform(header: object, child: str, translation: object, rotation: object) -> object:
    """A geometry_msgs/TransformStamped (rosbags' class)."""
    return _T["geometry_msgs/msg/TransformStamped"](
        header=header, child_frame_id=child, transform=_T["geometry_msgs/msg/Transform"](
            translation=translation, rotation=rotation))


def _tf_message(transforms: list) -> bytes:
    """A tf2_msgs/TFMessage of ``transforms`` (rosbags' TransformStamped), serialised."""
    return bytes(TYPESTORE.serialize_cdr(_T[TF_TYPE](transforms=transforms), TF_TYPE))


def pose_transform_readable(pose: bytes | memoryview, child: str) -> bytes:
    """:func:`pose_transform` by rosbags' typestore: deserialise the PoseStamped, serialise its TFMessage."""
    msg = TYPESTORE.deserialize_cdr(bytes(pose), POSE_TYPE)
    p = msg.pose.position
    return _tf_message([_transform(msg.header, child, _T["geometry_msgs/msg/Vector3"](x=p.x, y=p.y, z=p.z),
                                   msg.pose.orientation)])


def static_transforms() -> bytes:
    """The TFMessage (CDR) of /tf_static: the transforms of ``STATIC_FRAMES``, stamped 0, in one message."""
    return _tf_message([
        _transform(_T["std_msgs/msg/Header"](stamp=ros_time(0), frame_id=parent), child,
                   _T["geometry_msgs/msg/Vector3"](x=x, y=y, z=z),
                   _T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0))
        for parent, child, (x, y, z) in STATIC_FRAMES])


def has_point_on_board(sections: Mapping[str, Mapping[str, Any]]) -> bool:
    """Whether ship_motion's ``point_m`` is not 0 0 0, in every node's parameters (``run_info.stored_sections``).

    A run without ship_motion (a replay) has none.
    """
    point = sections.get("ship_motion", {}).get("point_m", (0.0, 0.0, 0.0))
    return any(float(v) != 0.0 for v in point)


class PoseTransforms:
    """Which recorded poses give a transform on /tf, and its TFMessage.

    /ship/point/pose gives world -> ship_point only with a point on board set (``point_on_board``):
    at 0 0 0 the point is the CG, the frame ``ship`` already.
    """

    def __init__(self, point_on_board: bool) -> None:
        self.children = {topic: child for topic, child in POSE_CHILD_FRAMES.items()
                         if point_on_board or topic != contract.SHIP_POINT_POSE}

    @classmethod
    def of_run(cls, sections: Mapping[str, Mapping[str, Any]]) -> PoseTransforms:
        """The transforms of a run, from every node's parameters as it resolved them (node -> name -> value)."""
        return cls(has_point_on_board(sections))

    def message(self, topic: str, data: bytes | memoryview) -> bytes | None:
        """The TFMessage (CDR) of the message ``data`` of ``topic``; None if that topic gives no transform."""
        child = self.children.get(topic)
        return None if child is None else pose_transform(data, child)
