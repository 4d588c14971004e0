"""The legs at one state, compiled for the plant's control loop: lengths, rates, Jacobian and J^T F.

For leg i with base joint a_i (base frame) and top joint b_i (top frame), at the top-frame origin
position p, rotation R, origin velocity v_o and angular velocity omega (``rigid_body_step.top_motion``):

    l_i = p + R b_i - a_i,   u_i = l_i / |l_i|                       seed eq. (16)
    l_dot_i = u_i . (v_o + omega x R b_i)  = J_i [v_o; omega]
    J_i = [u_i^T, (R b_i x u_i)^T]                                     (Jacobian row)
    (f, n_o) = J^T F = sum_i F_i [u_i; R b_i x u_i]                    seed eq. (19), about the origin

The numpy forms of the same quantities are in ``kinematics`` (``leg_vectors_from_rotation``,
``jacobian_from_rotation``); these kernels keep the floating-point operation order of the plant
loop they replace (bit-identical results; compiled without fastmath, do not reassociate).
Like every compiled module here, this one calls no compiled function of another module: numba's
cache only notices changes to a kernel's own source file.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def leg_kinematics(motion: np.ndarray, joints_m: np.ndarray, lengths_m: np.ndarray, rates_m_s: np.ndarray,
                   jacobian: np.ndarray) -> None:
    """Leg lengths, rates and Jacobian rows at the top's pose and twist (outputs written in place).

    Parameters
    ----------
    motion : (18,)
        Origin position p [m], R (row-major), origin velocity v_o [m/s], omega [rad/s], base frame.
    joints_m : (6, 6) m
        Row i: base joint a_i (base frame), then top joint b_i (top frame).
    lengths_m : (6,) m
        Output |l_i|.
    rates_m_s : (6,) m/s
        Output l_dot_i.
    jacobian : (6, 6)
        Output rows J_i = [u_i, R b_i x u_i].
    """
    px, py, pz = motion[0], motion[1], motion[2]
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = (motion[3], motion[4], motion[5], motion[6], motion[7],
                                                   motion[8], motion[9], motion[10], motion[11])
    vx, vy, vz = motion[12], motion[13], motion[14]
    wx, wy, wz = motion[15], motion[16], motion[17]
    for i in range(joints_m.shape[0]):
        ax, ay, az, bx, by, bz = (joints_m[i, 0], joints_m[i, 1], joints_m[i, 2],
                                  joints_m[i, 3], joints_m[i, 4], joints_m[i, 5])
        qx = r00 * bx + r01 * by + r02 * bz                            # R b_i
        qy = r10 * bx + r11 * by + r12 * bz
        qz = r20 * bx + r21 * by + r22 * bz
        lx = px + qx - ax                                              # seed eq. (16)
        ly = py + qy - ay
        lz = pz + qz - az
        length = math.sqrt(lx * lx + ly * ly + lz * lz)
        inv = 1.0 / length
        ux = lx * inv
        uy = ly * inv
        uz = lz * inv
        lengths_m[i] = length
        rates_m_s[i] = (ux * (vx + wy * qz - wz * qy) + uy * (vy + wz * qx - wx * qz)   # u . (v_o + omega x R b)
                        + uz * (vz + wx * qy - wy * qx))
        jacobian[i, 0] = ux
        jacobian[i, 1] = uy
        jacobian[i, 2] = uz
        jacobian[i, 3] = qy * uz - qz * uy                             # R b_i x u_i
        jacobian[i, 4] = qz * ux - qx * uz
        jacobian[i, 5] = qx * uy - qy * ux


@njit(cache=True)
def leg_errors(setpoints_m: np.ndarray, setpoint_rates_m_s: np.ndarray, lengths_m: np.ndarray,
               rates_m_s: np.ndarray, error_m: np.ndarray, error_rate_m_s: np.ndarray) -> None:
    """E = l_set - l [m] and e_dot = l_set_dot - l_dot [m/s] per leg, written into the last two arrays."""
    for i in range(lengths_m.shape[0]):
        error_m[i] = setpoints_m[i] - lengths_m[i]
        error_rate_m_s[i] = setpoint_rates_m_s[i] - rates_m_s[i]


@njit(cache=True)
def leg_wrench(forces_n: np.ndarray, jacobian: np.ndarray, wrench: np.ndarray) -> None:
    """J^T F, seed eq. (19): force [N] and moment [N m] about the top-frame origin, base frame, into ``wrench`` (6,).

    Parameters
    ----------
    forces_n : (6,) N
        Leg forces, positive pushing the top away from the base.
    jacobian : (6, 6)
        Rows J_i from :func:`leg_kinematics`.
    wrench : (6,)
        Output [f; n_o].
    """
    for k in range(6):
        wrench[k] = 0.0
    for i in range(forces_n.shape[0]):
        f = forces_n[i]
        for k in range(6):
            wrench[k] += f * jacobian[i, k]
