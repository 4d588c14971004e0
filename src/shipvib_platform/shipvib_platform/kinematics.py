"""Inverse kinematics, leg Jacobian, forward kinematics and reachability of the hexapod.

Pose: position [m] of the top-frame origin in ``platform_base`` and roll, pitch, yaw [rad]
(ZYX, ``R = Rz Ry Rx`` top -> base, seed eq. (14)). Twist: ``[v; omega]``, the linear velocity
[m/s] of the top-frame origin and the angular velocity [rad/s] of the top, both in
``platform_base``. See ``geometry`` for frames and joint numbering.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from shipvib_common.rotation import euler_from_matrix, rotation_matrix

from .geometry import HexapodGeometry


class ForwardKinematicsError(RuntimeError):
    """Newton-Raphson forward kinematics did not converge."""


def leg_vectors_from_rotation(geometry: HexapodGeometry, position_m: ArrayLike,
                              rotation: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Leg vectors l_i = p + R b_i - a_i [m], seed eq. (16).

    Parameters
    ----------
    geometry : HexapodGeometry
        Joint layout.
    position_m : (..., 3) m
        Top-frame origin in ``platform_base``.
    rotation : (..., 3, 3)
        Top -> base rotation matrix.

    Returns
    -------
    legs : (..., 6, 3) m
        Leg vectors from B_i to P_i in ``platform_base``.
    rb : (..., 6, 3) m
        R b_i, the top joints relative to the top origin, in ``platform_base``.
    """
    p = np.asarray(position_m, dtype=float)
    r = np.asarray(rotation, dtype=float)
    rb = np.einsum("...jk,ik->...ij", r, geometry.top_joints_m)
    legs = p[..., None, :] + rb - geometry.base_joints_m  # seed eq. (16)
    return legs, rb


def inverse_kinematics(geometry: HexapodGeometry, position_m: ArrayLike, rpy_rad: ArrayLike) -> np.ndarray:
    """Leg lengths |l_i| [m] of a pose, seed eq. (16) (eq. (18) is garbled, an erratum of the seed, docs/models.md).

    Parameters
    ----------
    geometry : HexapodGeometry
        Joint layout.
    position_m : (..., 3) m
        Top-frame origin in ``platform_base``.
    rpy_rad : (..., 3) rad
        Roll, pitch, yaw; leading dimensions broadcast with ``position_m``.

    Returns
    -------
    (..., 6) m
    """
    a = np.asarray(rpy_rad, dtype=float)
    legs, _ = leg_vectors_from_rotation(geometry, position_m, rotation_matrix(a[..., 0], a[..., 1], a[..., 2]))
    return np.linalg.norm(legs, axis=-1)


def jacobian_from_rotation(geometry: HexapodGeometry, position_m: ArrayLike, rotation: ArrayLike) -> np.ndarray:
    """Leg Jacobian J with ``l_dot = J @ [v; omega]``; rows ``[u_i^T, (R b_i x u_i)^T]``.

    Differentiating seed eq. (16): ``l_dot_i = u_i . (v + omega x R b_i)`` with the unit leg
    vector ``u_i = l_i / |l_i|``. ``J^T F`` is the wrench (force [N], moment about the top origin
    [N m], base frame) of leg forces F_i along u_i.

    Returns
    -------
    (..., 6, 6)
    """
    legs, rb = leg_vectors_from_rotation(geometry, position_m, rotation)
    u = legs / np.linalg.norm(legs, axis=-1, keepdims=True)
    return np.concatenate([u, np.cross(rb, u)], axis=-1)


def jacobian(geometry: HexapodGeometry, position_m: ArrayLike, rpy_rad: ArrayLike) -> np.ndarray:
    """Leg Jacobian (see ``jacobian_from_rotation``) at a pose given by roll, pitch, yaw [rad]."""
    a = np.asarray(rpy_rad, dtype=float)
    return jacobian_from_rotation(geometry, position_m, rotation_matrix(a[..., 0], a[..., 1], a[..., 2]))


def _expm_so3(rotvec: np.ndarray) -> np.ndarray:
    """Rodrigues' formula: rotation matrix of a rotation vector [rad]."""
    theta = math.sqrt(float(rotvec @ rotvec))
    k = np.array([[0.0, -rotvec[2], rotvec[1]], [rotvec[2], 0.0, -rotvec[0]], [-rotvec[1], rotvec[0], 0.0]])
    if theta < 1e-8:
        return np.eye(3) + k + 0.5 * (k @ k)
    return np.eye(3) + (math.sin(theta) / theta) * k + ((1.0 - math.cos(theta)) / theta ** 2) * (k @ k)


def forward_kinematics(geometry: HexapodGeometry, lengths_m: ArrayLike, initial_position_m: ArrayLike | None = None,
                       initial_rpy_rad: ArrayLike = (0.0, 0.0, 0.0), tol_m: float = 1e-12,
                       max_iterations: int = 50) -> tuple[np.ndarray, np.ndarray]:
    """Pose from six leg lengths by Newton-Raphson on seed eq. (16) with the leg Jacobian.

    Each step solves ``J dx = l - IK(x)`` for the twist increment ``dx = [dp; dtheta]`` and
    updates ``p += dp``, ``R = exp(dtheta^) R`` (rotation state, no Euler singularity).

    Parameters
    ----------
    geometry : HexapodGeometry
        Joint layout.
    lengths_m : (6,) m
        Leg lengths, legs 1..6.
    initial_position_m : (3,) m
        Initial guess; default the neutral position.
    initial_rpy_rad : (3,) rad
        Initial guess of roll, pitch, yaw.
    tol_m : m
        Convergence when every leg-length residual is below this.
    max_iterations : int
        Newton steps allowed.

    Returns
    -------
    position_m : (3,) m
    rpy_rad : (3,) rad

    Raises
    ------
    ForwardKinematicsError
        When the residual is not below ``tol_m`` after ``max_iterations`` steps or J is singular.
    """
    lengths = np.asarray(lengths_m, dtype=float)
    if lengths.shape != (6,) or not np.all(np.isfinite(lengths)) or np.any(lengths <= 0.0):
        raise ValueError(f"lengths_m must be 6 finite lengths > 0 m, got {lengths_m!r}")
    if not (tol_m > 0.0):
        raise ValueError(f"tol_m must be > 0 m, got {tol_m!r}")
    if int(max_iterations) < 1:
        raise ValueError(f"max_iterations must be >= 1, got {max_iterations!r}")
    p = np.array(geometry.neutral_position_m if initial_position_m is None else initial_position_m, dtype=float)
    rpy0 = np.asarray(initial_rpy_rad, dtype=float)
    if p.shape != (3,) or rpy0.shape != (3,):
        raise ValueError("initial_position_m and initial_rpy_rad must have shape (3,)")
    r = rotation_matrix(rpy0[0], rpy0[1], rpy0[2])
    hint = "(lengths unreachable or initial guess too far)"
    for it in range(int(max_iterations)):
        legs, rb = leg_vectors_from_rotation(geometry, p, r)
        norms = np.linalg.norm(legs, axis=-1)
        err = lengths - norms
        residual = float(np.max(np.abs(err)))
        if residual < tol_m:
            return p, euler_from_matrix(r)
        if not np.isfinite(residual) or residual > 10.0 * float(np.max(lengths)):
            raise ForwardKinematicsError(f"forward kinematics did not converge: Newton iteration diverged at step "
                                         f"{it} (max leg-length residual {residual:.3g} m) {hint}")
        u = legs / norms[:, None]
        jac = np.concatenate([u, np.cross(rb, u)], axis=-1)
        try:
            dx = np.linalg.solve(jac, err)
        except np.linalg.LinAlgError as exc:
            raise ForwardKinematicsError(f"forward kinematics did not converge: singular Jacobian at step {it} "
                                         f"(max leg-length residual {residual:.3g} m) {hint}") from exc
        p = p + dx[:3]
        r = _expm_so3(dx[3:]) @ r
    legs, _ = leg_vectors_from_rotation(geometry, p, r)
    residual = float(np.max(np.abs(lengths - np.linalg.norm(legs, axis=-1))))
    if residual < tol_m:
        return p, euler_from_matrix(r)
    raise ForwardKinematicsError(
        f"forward kinematics did not converge in {int(max_iterations)} iterations: max leg-length residual "
        f"{residual:.3g} m > tol_m {tol_m:g} m {hint}")


def lengths_within_stroke(geometry: HexapodGeometry, lengths_m: ArrayLike, tol_m: float = 0.0) -> np.ndarray:
    """True where every one of the six leg lengths [m] lies in [l_min - tol, l_max + tol].

    Parameters
    ----------
    geometry : HexapodGeometry
        Joint layout (stroke).
    lengths_m : (..., 6) m
        Leg lengths.
    tol_m : m
        Allowed excess beyond either stroke end.

    Returns
    -------
    bool array of shape (...)
    """
    lengths = np.asarray(lengths_m, dtype=float)
    ok = (lengths >= geometry.min_leg_length_m - tol_m) & (lengths <= geometry.max_leg_length_m + tol_m)
    return np.all(ok, axis=-1)


def pose_reachable(geometry: HexapodGeometry, position_m: ArrayLike, rpy_rad: ArrayLike,
                   tol_m: float = 0.0) -> np.ndarray:
    """True where a pose's leg lengths (seed eq. (16)) are all within the stroke [l_min, l_max]."""
    return lengths_within_stroke(geometry, inverse_kinematics(geometry, position_m, rpy_rad), tol_m)
