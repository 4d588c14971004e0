"""Motion of a point fixed on a rigid body: the lever-arm transform.

A point P sits at ``r`` (body frame, e.g. FLU from the ship's CG) on a body whose reference point
G moves with position p, velocity v and acceleration a (world frame), rotation R (body -> world),
angular velocity omega and angular acceleration alpha (world frame). With rho = R r, the point's
position, velocity and acceleration are (Fossen 2011, eqs. (2.93), (2.94); any rigid-body
kinematics text):

    p_P = p + rho
    v_P = v + omega x rho
    a_P = a + alpha x rho + omega x (omega x rho)      (Euler and centripetal terms)

Its orientation is the body's. Every function takes arrays with leading dimensions (samples).
The point itself is a parameter, ``point_m``, declared here once for every configuration that
takes it (the ship's and the conditioner's: one launcher option sets both).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from shipvib_common.errors import ConfigError
from shipvib_common.schema import param


def lever(rotation: ArrayLike, point_body_m: ArrayLike) -> np.ndarray:
    """The lever rho = R r [m]: the point relative to the reference point, in the world frame, shape (..., 3)."""
    return np.einsum("...ij,j->...i", np.asarray(rotation, dtype=float), np.asarray(point_body_m, dtype=float))


def point_position(position_m: ArrayLike, rotation: ArrayLike, point_body_m: ArrayLike) -> np.ndarray:
    """p_P = p + R r [m], world frame."""
    return np.asarray(position_m, dtype=float) + lever(rotation, point_body_m)


def point_velocity(velocity_m_s: ArrayLike, omega_rad_s: ArrayLike, rotation: ArrayLike,
                   point_body_m: ArrayLike) -> np.ndarray:
    """v_P = v + omega x (R r) [m/s], world frame (omega in the world frame)."""
    return np.asarray(velocity_m_s, dtype=float) + np.cross(omega_rad_s, lever(rotation, point_body_m))


def point_acceleration(acceleration_m_s2: ArrayLike, omega_rad_s: ArrayLike, alpha_rad_s2: ArrayLike,
                       rotation: ArrayLike, point_body_m: ArrayLike) -> np.ndarray:
    """a_P = a + alpha x rho + omega x (omega x rho) [m/s^2], rho = R r, world frame."""
    rho = lever(rotation, point_body_m)
    omega = np.asarray(omega_rad_s, dtype=float)
    return (np.asarray(acceleration_m_s2, dtype=float) + np.cross(alpha_rad_s2, rho)
            + np.cross(omega, np.cross(omega, rho)))


def point_motion_rows(position_m: tuple, rotation_rows: tuple, point_body_m: tuple, velocity_m_s: tuple,
                      omega_rad_s: tuple, acceleration_m_s2: tuple, alpha_rad_s2: tuple) -> tuple[tuple, tuple, tuple]:
    """p_P, v_P, a_P of one sample on plain floats: the per-sample form of the three laws above.

    ``rotation_rows`` holds R's nine entries row by row (``rotation.rotation_rows``); every vector is
    3 floats, world frame. A test pins it to :func:`point_position`, :func:`point_velocity` and
    :func:`point_acceleration` (numpy on 3-vectors costs ten times the arithmetic here).
    """
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rotation_rows
    x, y, z = point_body_m
    h0, h1, h2 = r00 * x + r01 * y + r02 * z, r10 * x + r11 * y + r12 * z, r20 * x + r21 * y + r22 * z  # rho = R r
    w0, w1, w2 = omega_rad_s
    b0, b1, b2 = alpha_rad_s2
    c0, c1, c2 = w1 * h2 - w2 * h1, w2 * h0 - w0 * h2, w0 * h1 - w1 * h0  # omega x rho
    position = (position_m[0] + h0, position_m[1] + h1, position_m[2] + h2)
    velocity = (velocity_m_s[0] + c0, velocity_m_s[1] + c1, velocity_m_s[2] + c2)
    acceleration = (acceleration_m_s2[0] + (b1 * h2 - b2 * h1) + (w1 * c2 - w2 * c1),  # + alpha x rho
                    acceleration_m_s2[1] + (b2 * h0 - b0 * h2) + (w2 * c0 - w0 * c2),  # + omega x (omega x rho)
                    acceleration_m_s2[2] + (b0 * h1 - b1 * h0) + (w0 * c1 - w1 * c0))
    return position, velocity, acceleration


#: Largest coordinate [m] of the point on board (``point_m``), well beyond any hull.
MAX_POINT_M = 1000.0


def point_param() -> Any:
    """The ``point_m`` field, declared once for every configuration that takes it (ship and conditioner)."""
    return param((0.0, 0.0, 0.0), "point on board where the motion is reproduced: x, y, z in the ship body frame "
                 "(FLU) from the CG [m]", "m", rule=f"3 finite numbers, each in [-{MAX_POINT_M:g}, {MAX_POINT_M:g}] m")


def check_point(value: tuple) -> None:
    """The rule of ``point_m``: exactly 3 finite numbers in [-MAX_POINT_M, MAX_POINT_M] m; ConfigError if not."""
    if not (len(value) == 3 and all(isinstance(v, float) and math.isfinite(v) and abs(v) <= MAX_POINT_M
                                    for v in value)):
        raise ConfigError(f"point_m must be 3 finite numbers [m], each in [-{MAX_POINT_M:g}, {MAX_POINT_M:g}] "
                          f"(x, y, z in the ship body frame FLU from the CG), got {list(value)!r}")
