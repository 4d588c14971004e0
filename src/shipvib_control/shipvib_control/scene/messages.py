"""The scene's ROS messages: its inputs decoded from CDR bytes, its shapes into one visualization_msgs/MarkerArray.

Decoders run on due samples only (the scene subscribes raw). :class:`MarkerMessages` builds each marker once
and updates it in place: a fixed shape (the same :class:`~shipvib_control.scene.markers.Shape` object as last
time) only gets its new stamp.
"""

from __future__ import annotations

import numpy as np
from geometry_msgs.msg import Point
from rclpy.serialization import deserialize_message
from std_msgs.msg import Float64MultiArray
from visualization_msgs.msg import Marker, MarkerArray

from shipvib_common import contract
from shipvib_common.multiarray import table_of
from shipvib_common.pose import stamp_from_ns
from shipvib_common.rotation import euler_from_quaternion, rotation_matrix
from shipvib_control.bag.cdr import pose_of_cdr
from shipvib_control.scene.markers import Shape

MARKER_TYPES = {"cube": Marker.CUBE, "cylinder": Marker.CYLINDER, "line_strip": Marker.LINE_STRIP,
                "sphere_list": Marker.SPHERE_LIST}


def platform_of(raw: bytes) -> tuple[np.ndarray, np.ndarray]:
    """Position [m] and top -> base rotation matrix of a serialized /platform/pose."""
    _, _, position, quaternion = pose_of_cdr(raw)
    return np.array(position), rotation_matrix(*euler_from_quaternion(quaternion))


def eta_of(raw: bytes) -> np.ndarray:
    """The elevation row ``eta_m`` [m] at the hull points of a serialized /waves/elevation."""
    return table_of(deserialize_message(raw, Float64MultiArray), contract.WAVE_FIELDS)[0].copy()


def _fill(marker: Marker, shape: Shape) -> None:
    """Write a shape's geometry and colour into its marker."""
    (px, py, pz), (qx, qy, qz, qw) = shape.position_m.tolist(), shape.orientation.tolist()
    pose = marker.pose
    pose.position.x, pose.position.y, pose.position.z = px, py, pz
    pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w = qx, qy, qz, qw
    marker.scale.x, marker.scale.y, marker.scale.z = shape.scale_m.tolist()
    marker.color.r, marker.color.g, marker.color.b, marker.color.a = shape.rgba.tolist()
    if shape.points_m is not None:
        if len(marker.points) != len(shape.points_m):
            marker.points = [Point() for _ in range(len(shape.points_m))]
        for point, (x, y, z) in zip(marker.points, shape.points_m.tolist(), strict=True):
            point.x, point.y, point.z = x, y, z


class MarkerMessages:
    """Shapes -> MarkerArray: ADD, lifetime 0, one marker per (namespace, id), kept and updated in place."""

    def __init__(self) -> None:
        self._markers: dict[tuple[str, int], Marker] = {}
        self._shown: dict[tuple[str, int], Shape] = {}  # the shape each marker holds now

    def array(self, shapes: list[Shape], t_ns: int) -> MarkerArray:
        """The markers of ``shapes``, every one stamped ``t_ns`` [ns].

        The markers are this object's, updated by the next call: publish the array before it.
        """
        stamp = stamp_from_ns(t_ns)
        markers = []
        for shape in shapes:
            key = (shape.ns, shape.id)
            marker = self._markers.get(key)
            if marker is None:
                marker = self._markers[key] = Marker(ns=shape.ns, id=shape.id, type=MARKER_TYPES[shape.kind],
                                                     action=Marker.ADD, frame_locked=shape.frame_locked)
                marker.header.frame_id = shape.frame
            if self._shown.get(key) is not shape:
                _fill(marker, shape)
                self._shown[key] = shape
            marker.header.stamp = stamp
            markers.append(marker)
        return MarkerArray(markers=markers)
