"""The 3D scene's geometry as plain data (no rclpy): what each marker of /scene/markers is, where, and its colour.

One sample's scene is a list of :class:`Shape` (one per marker, in the marker's own frame):

- ``platform/base`` (id 0): LINE_STRIP through the six base joints B1..B6 and back to B1, ``platform_base``;
- ``platform/top`` (id 0): LINE_STRIP through the six top joints P1..P6 and back, ``platform_top`` (the frame
  the recorder's TF gives for /platform/pose; the shape is fixed in it, the TF moves it);
- ``platform/legs`` (ids 1..6, leg_1..leg_6): CYLINDER from B_i to the top joint p + R P_i at the actual pose,
  in ``platform_base``: positioned at the midpoint, turned by the shortest rotation taking z onto the leg axis,
  scale z the joint-to-joint length, x = y = :data:`LEG_DIAMETER_M`; coloured by the stroke that length uses
  (:func:`stroke_rgba`); it is the plant's leg length (/platform/leg_state ``length_m``, /platform/joint_states
  ``position``) to rounding;
- ``ship/hull`` (id 0): CUBE, the box hull in ``ship`` (origin at the CG, FLU): keel to deck, semi-transparent;
- ``sea/elevation`` (id 0): SPHERE_LIST in ``world`` at (x_j, y_j, eta_j) of the hull points j.

Every marker is ADD with lifetime 0 (until replaced), so a viewer updates each (namespace, id) in place.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import ArrayLike

from shipvib_common import contract
from shipvib_platform.geometry import HexapodGeometry
from shipvib_platform.kinematics import leg_vectors_from_rotation

# Namespaces (one per kind of object; ids inside them are stable).
NS_BASE = "platform/base"
NS_TOP = "platform/top"
NS_LEGS = "platform/legs"
NS_HULL = "ship/hull"
NS_SEA = "sea/elevation"

#: Marker kinds (visualization_msgs/Marker types) a :class:`Shape` may be.
KINDS = ("cube", "cylinder", "line_strip", "sphere_list")

#: Display sizes [m] (drawing choices, not model data): the legs' diameter (the eMotion-1500's actuators are of
#: this order), the plates' outline width, the sea spheres' diameter (a fraction of the hull grid's spacing).
LEG_DIAMETER_M = 0.12
PLATE_LINE_M = 0.04
SEA_SPHERE_M = 0.6
#: Colours, RGBA in [0, 1].
BASE_RGBA = (0.45, 0.45, 0.45, 1.0)
TOP_RGBA = (0.25, 0.45, 0.85, 1.0)
HULL_RGBA = (0.55, 0.55, 0.6, 0.35)  # semi-transparent: the ship's CG frame and the sea show through
SEA_RGBA = (0.1, 0.45, 0.9, 0.8)
IDENTITY = (0.0, 0.0, 0.0, 1.0)


@dataclasses.dataclass(frozen=True, eq=False)
class Shape:
    """One marker as plain data, in its own frame.

    Attributes
    ----------
    ns, id : the marker's namespace and id (stable: a viewer replaces it in place)
    kind : one of :data:`KINDS`
    frame : frame_id of the marker
    position_m : (3,) m, the marker's pose: position ...
    orientation : (4,) ... and unit quaternion [x, y, z, w]
    scale_m : (3,) m: size (cube, cylinder: x, y diameters and z height), line width (x), sphere diameters
    rgba : (4,) colour in [0, 1]
    points_m : (n, 3) m, or None: the vertices of a line strip, the centres of a sphere list
    frame_locked : the shape is fixed in its (moving) frame: a viewer moves it with the frame's TF
    """

    ns: str
    id: int
    kind: str
    frame: str
    position_m: np.ndarray
    orientation: np.ndarray
    scale_m: np.ndarray
    rgba: np.ndarray
    points_m: np.ndarray | None = None
    frame_locked: bool = False


def _shape(ns: str, id_: int, kind: str, frame: str, position_m: ArrayLike, orientation: ArrayLike,
           scale_m: ArrayLike, rgba: ArrayLike, points_m: ArrayLike | None = None, frame_locked: bool = False) -> Shape:
    return Shape(ns, id_, kind, frame, np.asarray(position_m, dtype=float), np.asarray(orientation, dtype=float),
                 np.asarray(scale_m, dtype=float), np.asarray(rgba, dtype=float),
                 None if points_m is None else np.asarray(points_m, dtype=float), frame_locked)


def plate(joints_m: ArrayLike, ns: str, frame: str, rgba: ArrayLike, frame_locked: bool = False) -> Shape:
    """A closed LINE_STRIP through the six joints of a plate, in their order (by angle), back to the first."""
    joints = np.asarray(joints_m, dtype=float)
    return _shape(ns, 0, "line_strip", frame, (0.0, 0.0, 0.0), IDENTITY, (PLATE_LINE_M, 0.0, 0.0), rgba,
                  np.vstack([joints, joints[:1]]), frame_locked)


def z_to_axis_quaternion(axis: ArrayLike) -> np.ndarray:
    """Unit quaternions [x, y, z, w] of the shortest rotation taking +z onto each unit vector ``axis`` (..., 3).

    Half-way construction: q = (z x u, 1 + z . u) / |.| = (-u_y, u_x, 0, 1 + u_z) / sqrt(2 (1 + u_z)); for
    u = -z (no unique shortest rotation) a half turn about x.
    """
    u = np.asarray(axis, dtype=float)
    q = np.stack([-u[..., 1], u[..., 0], np.zeros(u.shape[:-1]), 1.0 + u[..., 2]], axis=-1)
    norm = np.linalg.norm(q, axis=-1, keepdims=True)
    return np.where(norm > 1e-12, q / np.maximum(norm, 1e-12), np.array([1.0, 0.0, 0.0, 0.0]))


def stroke_rgba(geometry: HexapodGeometry, lengths_m: ArrayLike) -> np.ndarray:
    """Colours (..., 4) of legs by the stroke they use: green at mid-stroke, red at either end.

    u = (l - l_min) / (l_max - l_min), clipped to [0, 1]; red share r = |2u - 1| (0 at mid-stroke, 1 at an end),
    green 1 - r, blue 0, opaque. A quarter of the stroke from an end is half red, half green (olive).
    """
    lengths = np.asarray(lengths_m, dtype=float)
    u = np.clip((lengths - geometry.min_leg_length_m) / geometry.stroke_m, 0.0, 1.0)
    red = np.abs(2.0 * u - 1.0)
    return np.stack([red, 1.0 - red, np.zeros_like(red), np.ones_like(red)], axis=-1)


@dataclasses.dataclass(frozen=True, eq=False)
class LegCylinders:
    """The six legs at a pose, in ``platform_base``: from base joint B_i to top joint p + R P_i.

    Attributes
    ----------
    midpoints_m : (6, 3) m, the cylinders' centres (B_i + l_i / 2)
    orientations : (6, 4) quaternions [x, y, z, w] taking z onto the leg axis l_i / |l_i|
    lengths_m : (6,) m, |l_i| (the inverse kinematics' leg lengths, seed eq. (16))
    """

    midpoints_m: np.ndarray
    orientations: np.ndarray
    lengths_m: np.ndarray


def leg_cylinders(geometry: HexapodGeometry, position_m: ArrayLike, rotation: ArrayLike) -> LegCylinders:
    """The legs of the top at ``position_m`` [m] and top -> base ``rotation`` (leg vectors of seed eq. (16))."""
    legs, _ = leg_vectors_from_rotation(geometry, position_m, rotation)
    lengths = np.linalg.norm(legs, axis=-1)
    return LegCylinders(geometry.base_joints_m + 0.5 * legs, z_to_axis_quaternion(legs / lengths[:, None]), lengths)


def leg_shapes(geometry: HexapodGeometry, position_m: ArrayLike, rotation: ArrayLike) -> list[Shape]:
    """The six leg cylinders (ids 1..6) at a pose, coloured by the stroke their joint-to-joint lengths use.

    The plant's leg lengths are the joint-to-joint lengths at its pose, so these are the lengths of
    /platform/joint_states (to 4.4e-16 m over 60 s of seed Case 2 through the graph).
    """
    legs = leg_cylinders(geometry, position_m, rotation)
    colours = stroke_rgba(geometry, legs.lengths_m)
    return [_shape(NS_LEGS, i + 1, "cylinder", contract.PLATFORM_BASE_FRAME, legs.midpoints_m[i], legs.orientations[i],
                   (LEG_DIAMETER_M, LEG_DIAMETER_M, legs.lengths_m[i]), colours[i]) for i in range(contract.N_LEGS)]


def hull_shape(length_m: float, beam_m: float, height_m: float, kg_m: float) -> Shape:
    """The box hull as a CUBE in ``ship``: keel at z = -KG, deck at H - KG, so its centre is at H / 2 - KG."""
    return _shape(NS_HULL, 0, "cube", contract.SHIP_FRAME, (0.0, 0.0, 0.5 * height_m - kg_m), IDENTITY,
                  (length_m, beam_m, height_m), HULL_RGBA, frame_locked=True)


def sea_shape(x_m: ArrayLike, y_m: ArrayLike, eta_m: ArrayLike) -> Shape:
    """The sea surface at the hull points: a SPHERE_LIST in ``world`` at (x_j, y_j, eta_j)."""
    points = np.stack([np.asarray(x_m, dtype=float), np.asarray(y_m, dtype=float), np.asarray(eta_m, dtype=float)],
                      axis=-1)
    return _shape(NS_SEA, 0, "sphere_list", contract.WORLD_FRAME, (0.0, 0.0, 0.0), IDENTITY, (SEA_SPHERE_M,) * 3,
                  SEA_RGBA, points)


class SceneShapes:
    """One sample's shapes from its parts; the fixed ones (plates, hull) built once, the same objects every time."""

    def __init__(self, geometry: HexapodGeometry) -> None:
        self.geometry = geometry
        self.base = plate(geometry.base_joints_m, NS_BASE, contract.PLATFORM_BASE_FRAME, BASE_RGBA)
        self.top = plate(geometry.top_joints_m, NS_TOP, contract.PLATFORM_TOP_FRAME, TOP_RGBA, frame_locked=True)
        self.hull: Shape | None = None
        self.hull_points_m: np.ndarray | None = None  # (2, n): x, y of the hull points [m]

    def set_hull_box(self, box: ArrayLike) -> None:
        """The hull's box: length, beam, height (keel to deck) and KG [m] (the fields ``contract.HULL_BOX_FIELDS``)."""
        self.hull = hull_shape(*(float(v) for v in np.asarray(box, dtype=float).ravel()[:4]))

    def set_hull_points(self, xy_m: ArrayLike) -> None:
        """The hull points' x and y [m] in ``world``, shape (2, n) (the fields ``contract.HULL_POINT_FIELDS``)."""
        self.hull_points_m = np.array(xy_m, dtype=float)

    def shapes(self, platform: tuple[np.ndarray, np.ndarray] | None = None,
               eta_m: np.ndarray | None = None) -> list[Shape]:
        """The shapes of one sample: the platform, the hull once its box is known, the sea.

        Parameters
        ----------
        platform : (position_m, rotation) or None
            Position [m] and top -> base rotation matrix of the sample's /platform/pose.
        eta_m : (n,) m or None
            The sample's sea elevation at the hull points (/waves/elevation); drawn once the hull points are known.

        The hull needs no per-sample input: it is fixed in the frame ``ship``, which the TF moves.
        """
        out = []
        if platform is not None:
            out += [self.base, self.top, *leg_shapes(self.geometry, *platform)]
        if self.hull is not None:
            out.append(self.hull)
        points = self.hull_points_m
        if eta_m is not None and points is not None and points.shape[1] == np.size(eta_m):
            out.append(sea_shape(points[0], points[1], eta_m))
        return out
