"""The frames of a run as Foxglove ``FrameTransforms``: one transform per pose message, and the fixed ones.

The same tree as the bag's /tf and /tf_static (``shipvib_control.bag.tf``; docs/topics.md, "Frames"):
each pose of ``POSE_CHILD_FRAMES`` places its child frame in its own ``frame_id`` (world -> ship,
world -> ship_point, platform_base -> platform_top, platform_base -> platform_reference), and
``STATIC_FRAMES`` fixes world -> lab -> platform_base. Unlike the bag, the live view always
gives ship_point (at the default point 0 0 0 it is the frame ``ship``): it does not know
ship_motion's parameters.

A pose is read straight from its CDR bytes (``bag.cdr.pose_of_cdr``): the live view forwards the bytes
unchanged and needs only the stamp, the frame and the pose.
"""

from __future__ import annotations

from foxglove.messages import FrameTransform, FrameTransforms, Quaternion, Timestamp, Vector3

from shipvib_common.constants import NS_PER_S
from shipvib_control.bag.cdr import pose_of_cdr
from shipvib_control.bag.tf import POSE_CHILD_FRAMES, STATIC_FRAMES


def transform(t_ns: int, parent: str, child: str, position: tuple, quaternion: tuple = (0.0, 0.0, 0.0, 1.0)
              ) -> FrameTransform:
    """The pose of frame ``child`` in ``parent`` at ``t_ns`` [ns]: translation [m], rotation [x, y, z, w]."""
    (x, y, z), (qx, qy, qz, qw) = position, quaternion
    return FrameTransform(timestamp=Timestamp(t_ns // NS_PER_S, t_ns % NS_PER_S), parent_frame_id=parent,
                          child_frame_id=child, translation=Vector3(x=x, y=y, z=z),
                          rotation=Quaternion(x=qx, y=qy, z=qz, w=qw))


def pose_transforms(topic: str, data: bytes) -> FrameTransforms:
    """The transform one pose message of ``topic`` (a key of ``POSE_CHILD_FRAMES``) places, at its stamp."""
    t_ns, parent, position, quaternion = pose_of_cdr(data)
    return FrameTransforms(transforms=[transform(t_ns, parent, POSE_CHILD_FRAMES[topic], position, quaternion)])


def fixed_transforms(t_ns: int) -> FrameTransforms:
    """The fixed frames, world -> lab and lab -> platform_base, stamped ``t_ns`` [ns]."""
    return FrameTransforms(transforms=[transform(t_ns, parent, child, at) for parent, child, at in STATIC_FRAMES])
