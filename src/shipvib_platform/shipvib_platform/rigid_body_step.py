"""One semi-implicit Euler step of the hexapod top's Newton-Euler equations (compiled kernels).

The state of the top is one float64 array ``x`` of :data:`STATE_SIZE` values, all in ``platform_base``:

    x[0:3]   c     centre-of-mass position [m]
    x[3:6]   v     centre-of-mass velocity [m/s]
    x[6:15]  R     rotation top -> base, row-major
    x[15:18] L     angular momentum about the centre of mass [N m s], L = I_w omega

with the body inertia I about the CoM (top frame), I_w = R I R^T and so the angular velocity

    omega = I_w^-1 L = R I^-1 R^T L.                                              (1)

Newton about the CoM decouples from Euler's equation dL/dt = n_c, the base-frame form of
``I_w omega_dot + omega x I_w omega = n_c`` (seed eq. (19) about the CoM, gyroscopic term); a
torque-free body keeps L exactly. One step of length dt (:func:`rigid_body_step`) first "kicks" the
momenta with the wrench of the sampled state, then "drifts" the configuration with the new momenta:

    v += f / m dt - g e_z dt,   L += n_c dt,   n_c = n_o - r_c x f,   r_c = R c_top     (2)
    c += v dt
    R <- exp([theta]x) R,  theta = (omega + dt/2 I_w^-1 (L x omega)) dt                 (3)

(3) takes omega of (1) with the new L at the half step of the torque-free motion, whose rate is
d(omega)/dt = I_w^-1 (L x omega): a second-order rotation update, an exact rotation (Rodrigues).
The wrench (f, n_o) acts about the top-frame origin (``leg_jacobian.leg_wrench``, seed eq. (19)).

Each expression keeps the floating-point operation order of the loop it replaces, so that results
are bit-identical to it: compiled without fastmath (IEEE arithmetic as CPython floats), evaluated
left to right as written; do not reassociate. Rotations are 9-tuples (row-major) inside a kernel.
The helpers are local to this module on purpose: numba's cache only notices changes to a kernel's
own source file, so no kernel here calls a compiled function of another module.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

STATE_SIZE = 18  # c, v, R (row-major), L


@njit(cache=True)
def _rotation(x: np.ndarray) -> tuple:
    """R (row-major 9-tuple) of the state ``x``."""
    return (x[6], x[7], x[8], x[9], x[10], x[11], x[12], x[13], x[14])


@njit(cache=True)
def _rotate(r: tuple, a0: float, a1: float, a2: float) -> tuple:
    """R a (top -> base)."""
    return (r[0] * a0 + r[1] * a1 + r[2] * a2,
            r[3] * a0 + r[4] * a1 + r[5] * a2,
            r[6] * a0 + r[7] * a1 + r[8] * a2)


@njit(cache=True)
def _rotate_back(r: tuple, a0: float, a1: float, a2: float) -> tuple:
    """R^T a (base -> top)."""
    return (r[0] * a0 + r[3] * a1 + r[6] * a2,
            r[1] * a0 + r[4] * a1 + r[7] * a2,
            r[2] * a0 + r[5] * a1 + r[8] * a2)


@njit(cache=True)
def _inverse_inertia_top(inv_inertia: np.ndarray, a: tuple) -> tuple:
    """I^-1 a in the top frame (``inv_inertia`` (3, 3) [1/(kg m^2)])."""
    j = inv_inertia
    return (j[0, 0] * a[0] + j[0, 1] * a[1] + j[0, 2] * a[2],
            j[1, 0] * a[0] + j[1, 1] * a[1] + j[1, 2] * a[2],
            j[2, 0] * a[0] + j[2, 1] * a[1] + j[2, 2] * a[2])


@njit(cache=True)
def _cross(a: tuple, b: tuple) -> tuple:
    """A x b."""
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@njit(cache=True)
def _angular_velocity(r: tuple, inv_inertia: np.ndarray, h0: float, h1: float, h2: float) -> tuple:
    """Omega = R I^-1 R^T L [rad/s], eq. (1)."""
    s = _inverse_inertia_top(inv_inertia, _rotate_back(r, h0, h1, h2))
    return _rotate(r, s[0], s[1], s[2])


@njit(cache=True)
def _exp_rotation(t0: float, t1: float, t2: float) -> tuple:
    """exp([theta]x) (Rodrigues) of a rotation vector theta [rad], row-major 9-tuple."""
    th2 = t0 * t0 + t1 * t1 + t2 * t2
    if th2 < 1e-4:                                     # series, error < theta^6/5040
        sa = 1.0 - th2 * (1.0 / 6.0 - th2 * (1.0 / 120.0))
        ca = 0.5 - th2 * (1.0 / 24.0 - th2 * (1.0 / 720.0))
    else:
        th = math.sqrt(th2)
        sa = math.sin(th) / th
        ca = (1.0 - math.cos(th)) / th2
    cxy = ca * t0 * t1
    cxz = ca * t0 * t2
    cyz = ca * t1 * t2
    return (1.0 + ca * (t0 * t0 - th2), cxy - sa * t2, cxz + sa * t1,
            cxy + sa * t2, 1.0 + ca * (t1 * t1 - th2), cyz - sa * t0,
            cxz - sa * t1, cyz + sa * t0, 1.0 + ca * (t2 * t2 - th2))


@njit(cache=True)
def top_motion(x: np.ndarray, com_top_m: np.ndarray, inv_inertia: np.ndarray, motion: np.ndarray) -> None:
    """Pose and twist of the top-frame origin from the state ``x``, written into ``motion`` (18,).

    Parameters
    ----------
    x : (STATE_SIZE,)
        State, see the module docstring.
    com_top_m : (3,) m
        Centre of mass in the top frame.
    inv_inertia : (3, 3) 1/(kg m^2)
        Inverse of the inertia about the CoM, top frame.
    motion : (18,)
        Output: origin position p [m], R (row-major), origin velocity v_o [m/s], omega [rad/s].
    """
    r = _rotation(x)
    w = _angular_velocity(r, inv_inertia, x[15], x[16], x[17])          # eq. (1)
    rc = _rotate(r, com_top_m[0], com_top_m[1], com_top_m[2])           # r_c = R c_top
    wrc = _cross(w, rc)
    for k in range(3):
        motion[k] = x[k] - rc[k]                                        # p = c - r_c
        motion[12 + k] = x[3 + k] - wrc[k]                              # v_o = v - omega x r_c
        motion[15 + k] = w[k]
    for k in range(9):
        motion[3 + k] = r[k]


@njit(cache=True)
def rigid_body_step(x: np.ndarray, wrench: np.ndarray, com_top_m: np.ndarray, inv_inertia: np.ndarray,
                    mass_kg: float, gravity_m_s2: float, dt_s: float) -> None:
    """Advance the state ``x`` in place by one semi-implicit Euler step of length ``dt_s``, eqs. (2), (3).

    Parameters
    ----------
    x : (STATE_SIZE,)
        State, see the module docstring.
    wrench : (6,) [N, N m]
        Force f and moment n_o about the top-frame origin, base frame, held over the step.
    com_top_m : (3,) m
        Centre of mass in the top frame.
    inv_inertia : (3, 3) 1/(kg m^2)
        Inverse of the inertia about the CoM, top frame.
    mass_kg : kg
        Mass of the top.
    gravity_m_s2 : m/s^2
        Gravity, along -z.
    dt_s : s
        Step.
    """
    r = _rotation(x)
    f = (wrench[0], wrench[1], wrench[2])
    rc = _rotate(r, com_top_m[0], com_top_m[1], com_top_m[2])           # r_c = R c_top
    rcf = _cross(rc, f)
    dt_over_mass = dt_s / mass_kg
    x[3] += f[0] * dt_over_mass                                         # kick, eq. (2)
    x[4] += f[1] * dt_over_mass
    x[5] += f[2] * dt_over_mass - gravity_m_s2 * dt_s
    for k in range(3):
        x[15 + k] += (wrench[3 + k] - rcf[k]) * dt_s                    # dL/dt = n_o - r_c x f
    for k in range(3):                                                  # drift
        x[k] += x[3 + k] * dt_s
    h = (x[15], x[16], x[17])
    w = _angular_velocity(r, inv_inertia, h[0], h[1], h[2])             # eq. (1) with the new L
    g = _cross(h, w)                                                    # L x omega
    s = _inverse_inertia_top(inv_inertia, _rotate_back(r, g[0], g[1], g[2]))
    half_dt = 0.5 * dt_s
    s0, s1, s2 = s[0] * half_dt, s[1] * half_dt, s[2] * half_dt        # R s = dt/2 I_w^-1 (L x omega)
    # theta = (omega + R s) dt, eq. (3), summed left to right
    e = _exp_rotation((w[0] + r[0] * s0 + r[1] * s1 + r[2] * s2) * dt_s,
                      (w[1] + r[3] * s0 + r[4] * s1 + r[5] * s2) * dt_s,
                      (w[2] + r[6] * s0 + r[7] * s1 + r[8] * s2) * dt_s)
    for i in range(3):                                                  # R <- exp([theta]x) R
        for k in range(3):
            x[6 + 3 * i + k] = e[3 * i] * r[k] + e[3 * i + 1] * r[3 + k] + e[3 * i + 2] * r[6 + k]


@njit(cache=True)
def orthonormalise(x: np.ndarray) -> None:
    """Re-orthonormalise R of the state ``x`` in place (Gram-Schmidt on columns 0, 1, then z = x cross y)."""
    r = _rotation(x)
    n0 = 1.0 / math.sqrt(r[0] * r[0] + r[3] * r[3] + r[6] * r[6])
    c0 = (r[0] * n0, r[3] * n0, r[6] * n0)
    d = c0[0] * r[1] + c0[1] * r[4] + c0[2] * r[7]
    y0, y1, y2 = r[1] - d * c0[0], r[4] - d * c0[1], r[7] - d * c0[2]
    n1 = 1.0 / math.sqrt(y0 * y0 + y1 * y1 + y2 * y2)
    c1 = (y0 * n1, y1 * n1, y2 * n1)
    c2 = _cross(c0, c1)
    for i in range(3):
        x[6 + 3 * i] = c0[i]
        x[7 + 3 * i] = c1[i]
        x[8 + 3 * i] = c2[i]
