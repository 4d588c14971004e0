"""Roll-pitch-yaw (ZYX) rotations, quaternions and Euler-rate kinematics.

One convention for the whole project (REP 103 frames, body x forward,
y left, z up): ``R = Rz(yaw) @ Ry(pitch) @ Rx(roll)`` maps body coordinates
to the parent frame. This is the matrix printed in seed eq. (4) (ship) and
seed eq. (14) (platform). Quaternions are ``[x, y, z, w]`` as in
geometry_msgs/Quaternion.

Every function accepts scalars or arrays; leading dimensions broadcast.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

_SCALARS = (float, int, np.floating, np.integer)


def rotation_matrix(roll: ArrayLike, pitch: ArrayLike, yaw: ArrayLike) -> np.ndarray:
    """Body-to-parent rotation matrix, seed eq. (4) / eq. (14).

    Parameters
    ----------
    roll, pitch, yaw : rad
        ZYX Euler angles (phi, theta, psi).

    Returns
    -------
    ndarray, shape (..., 3, 3)

    """
    if isinstance(roll, _SCALARS) and isinstance(pitch, _SCALARS) and isinstance(yaw, _SCALARS):
        return np.array(rotation_rows(roll, pitch, yaw)).reshape(3, 3)
    e = _zyx_entries(np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw))
    return np.stack([np.stack(e[0:3], axis=-1), np.stack(e[3:6], axis=-1), np.stack(e[6:9], axis=-1)], axis=-2)


def rotation_rows(roll: float, pitch: float, yaw: float) -> tuple[float, ...]:
    """The nine entries of :func:`rotation_matrix` for scalar angles, row by row (hot loops)."""
    return _zyx_entries(math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch), math.cos(yaw), math.sin(yaw))


def _zyx_entries(cr, sr, cp, sp, cy, sy) -> tuple:
    """Entries of Rz Ry Rx from the cosines and sines of roll, pitch, yaw (seed eq. (4)/(14))."""
    return (
        cy * cp, cy * sp * sr - cr * sy, sy * sr + cr * cy * sp,
        cp * sy, cy * cr + sy * sp * sr, cr * sy * sp - cy * sr,
        -sp, cp * sr, cp * cr,
    )  # fmt: skip


def euler_from_matrix(rot: ArrayLike) -> np.ndarray:
    """ZYX Euler angles ``[roll, pitch, yaw]`` [rad] of a rotation matrix (inverse of eq. (4))."""
    r = np.asarray(rot, dtype=float)
    roll = np.arctan2(r[..., 2, 1], r[..., 2, 2])
    pitch = -np.arcsin(np.clip(r[..., 2, 0], -1.0, 1.0))
    yaw = np.arctan2(r[..., 1, 0], r[..., 0, 0])
    return np.stack([roll, pitch, yaw], axis=-1)


def quaternion_from_euler(roll: ArrayLike, pitch: ArrayLike, yaw: ArrayLike) -> np.ndarray:
    """Unit quaternion ``[x, y, z, w]`` of the ZYX rotation ``Rz(yaw) Ry(pitch) Rx(roll)``."""
    cr, sr = np.cos(np.multiply(roll, 0.5)), np.sin(np.multiply(roll, 0.5))
    cp, sp = np.cos(np.multiply(pitch, 0.5)), np.sin(np.multiply(pitch, 0.5))
    cy, sy = np.cos(np.multiply(yaw, 0.5)), np.sin(np.multiply(yaw, 0.5))
    return np.stack(
        [
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy,
        ],
        axis=-1,
    )


def euler_from_quaternion(quat: ArrayLike) -> np.ndarray:
    """ZYX Euler angles ``[roll, pitch, yaw]`` [rad] of a quaternion ``[x, y, z, w]``."""
    q = np.asarray(quat, dtype=float)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    x, y, z, w = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    roll = np.arctan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2.0 * (w * y - z * x), -1.0, 1.0))
    yaw = np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return np.stack([roll, pitch, yaw], axis=-1)


def euler_rate_matrix(roll: float, pitch: float) -> np.ndarray:
    """T(roll, pitch) with ``d[roll, pitch, yaw]/dt = T @ omega_body``, seed eq. (7).

    The seed prints the third row as ``[0, cos/cos(theta), cos/cos(theta)]``;
    the correct row (an erratum of the seed, docs/models.md) is ``[0, sin(phi)/cos(theta), cos(phi)/cos(theta)]``.
    Singular at pitch = +-pi/2.
    """
    cr, sr = math.cos(roll), math.sin(roll)
    cp, tp = math.cos(pitch), math.tan(pitch)
    return np.array(
        [
            [1.0, sr * tp, cr * tp],
            [0.0, cr, -sr],
            [0.0, sr / cp, cr / cp],
        ]
    )


def skew(v: ArrayLike) -> np.ndarray:
    """Cross-product matrix: ``skew(a) @ b == cross(a, b)``."""
    a = np.asarray(v, dtype=float)
    z = np.zeros_like(a[..., 0])
    return np.stack(
        [
            np.stack([z, -a[..., 2], a[..., 1]], axis=-1),
            np.stack([a[..., 2], z, -a[..., 0]], axis=-1),
            np.stack([-a[..., 1], a[..., 0], z], axis=-1),
        ],
        axis=-2,
    )


def rotation_angle(rot_a: ArrayLike, rot_b: ArrayLike) -> np.ndarray:
    """Angle [rad] of the relative rotation ``rot_a^T rot_b`` (geodesic distance on SO(3))."""
    a = np.asarray(rot_a, dtype=float)
    b = np.asarray(rot_b, dtype=float)
    rel = np.swapaxes(a, -1, -2) @ b
    cos = (np.trace(rel, axis1=-2, axis2=-1) - 1.0) * 0.5
    axis = np.stack([rel[..., 2, 1] - rel[..., 1, 2], rel[..., 0, 2] - rel[..., 2, 0], rel[..., 1, 0] - rel[..., 0, 1]])
    sin = 0.5 * np.linalg.norm(axis, axis=0)
    return np.arctan2(sin, cos)  # atan2: accurate at small angles too, unlike arccos


def wire_rpy(rpy_rad: ArrayLike) -> np.ndarray:
    """The roll-pitch-yaw a receiver decodes after the quaternion round trip of a pose message.

    Poses travel as quaternions (``quaternion_from_euler``, then each component as a Python
    float); the offline runner applies this so that its samples equal the graph's bit for bit.
    """
    q = np.array([float(v) for v in quaternion_from_euler(*rpy_rad)])
    return euler_from_quaternion(q)


def wrapped_angle(angle_rad: ArrayLike) -> np.ndarray | float:
    """Angles [rad] mapped into (-pi, pi] (differences of angles: tracking errors); exact inside the interval.

    a - 2 pi round(a / 2 pi): round gives 0 for every a in (-pi, pi] (half to even at +-pi), so such an angle
    comes back unchanged, bit for bit; -pi becomes pi.
    """
    a = np.asarray(angle_rad, dtype=float)
    r = a - 2.0 * math.pi * np.round(a / (2.0 * math.pi))
    r = np.where(r <= -math.pi, r + 2.0 * math.pi, r)
    return float(r) if r.ndim == 0 else r


def rotation_vector(rot: ArrayLike) -> np.ndarray:
    """Rotation vector [rad] of one rotation matrix: unit axis times angle in [0, pi] (to rounding), SO(3)'s log map.

    Through the quaternion [x, y, z, w] by Shepperd's method (S. W. Shepperd, "Quaternion from rotation
    matrix", J. Guidance and Control 1(3), 1978): of 4w^2 = 1 + tr R, 4x^2 = 1 + 2 R_xx - tr R, ... the
    largest is the pivot p, and 4 q_p q follows from sums and differences of entries, with no cancellation
    at any angle; then angle = 2 atan2(|v|, |w|), a ratio, so the quaternion needs no normalising. Accurate
    near 0 (atan2) and near pi (where the antisymmetric part of R alone loses the axis); at exactly pi the
    axis and its opposite are the same rotation. Its norm is the :func:`rotation_angle` of I and ``rot``.
    Plain floats: a 3x3 matrix per call (per-sample hot path).
    """
    (m00, m01, m02), (m10, m11, m12), (m20, m21, m22) = np.asarray(rot, dtype=float).tolist()
    trace = m00 + m11 + m22
    pivot = max(trace, m00, m11, m22)  # 4 q_p^2 = 1 + 2 pivot - trace, q_p = w for the trace
    if pivot == trace:
        x, y, z, w = m21 - m12, m02 - m20, m10 - m01, 1.0 + trace
    elif pivot == m00:
        x, y, z, w = 1.0 + 2.0 * m00 - trace, m01 + m10, m02 + m20, m21 - m12
    elif pivot == m11:
        x, y, z, w = m01 + m10, 1.0 + 2.0 * m11 - trace, m12 + m21, m02 - m20
    else:
        x, y, z, w = m02 + m20, m12 + m21, 1.0 + 2.0 * m22 - trace, m10 - m01
    norm = math.hypot(x, y, z)
    if norm == 0.0:
        return np.zeros(3)
    scale = math.copysign(2.0 * math.atan2(norm, abs(w)) / norm, w)  # q and -q: the same rotation, take w >= 0
    return np.array([scale * x, scale * y, scale * z])
