"""The hexapod as seven bodies: the top and six two-body legs, with drives and end stops (compiled kernels).

Coordinates. The generalised velocity is the twist of the top, ``Xd = [v; omega]``: the velocity
[m/s] of the top-frame origin and the angular velocity [rad/s] of the top, both in
``platform_base``. The state ``x`` (:data:`STATE_SIZE` float64) holds

    x[0:3]   p      top-frame origin [m]
    x[3:7]   q      orientation of the top, unit quaternion (x, y, z, w), top -> base
    x[7:10]  v      origin velocity [m/s]
    x[10:13] omega  angular velocity [rad/s]
    x[13:19] F_d    force [N] the six drives deliver (the state of their force lag)

Legs. Leg i joins the base joint a_i (universal joint) to the top joint p + R b_i (spherical
joint). With l_i = p + R b_i - a_i, L = |l_i|, u = l_i / L and the top-joint velocity
v_b = v + omega x R b_i (seed eq. (16) and its rate):

    L_dot = u . v_b,   omega_l = u x v_b / L,   u_dot = omega_l x u.

The leg is a cylinder (mass m1, centre of mass e1 from the base joint) and a rod (m2, centre
e2 from the top joint), both turning with omega_l; I1, I2 are their moments of inertia about
their centres, transverse to the leg. Their spin about the leg axis is neglected (slender,
axisymmetric legs: the axial moment is a small fraction of the transverse one), so the
universal joint's spin constraint does not enter; this is the leg model of Tsai, "Solving the
dynamics of the Gough-Stewart platform by virtual work" (ASME J. Mech. Des. 122, 2000). The
accelerations, with a_b the top-joint acceleration:

    L_ddot  = u . a_b + (|v_b|^2 - L_dot^2) / L
    alpha_l = (u x a_b - 2 L_dot omega_l) / L
    u_ddot  = alpha_l x u - |omega_l|^2 u
    a_1 = e1 u_ddot,   a_2 = L_ddot u + 2 L_dot u_dot + (L - e2) u_ddot.

Equations of motion (virtual power, Kane's method). Each body's velocity is linear in Xd, its
acceleration is that map of Xdd plus a velocity-product term (the accelerations above with
Xdd = 0, where a_b = omega x (omega x R b_i)). Summing every body's inertia and gravity through
its map gives

    M(X) Xdd + h(X, Xd) = J^T F,   M = M_top + sum_i B_i^T S_i B_i,   h = h_top + sum_i B_i^T f_i   (1)

with B_i = [1, -[R b_i]x] (v_b = B_i Xd), the leg's effective mass at its top joint

    S_i = m2 u u^T + ((m1 e1^2 + I1 + I2) / L^2 + m2 (1 - e2/L)^2) (1 - u u^T)

and the leg's velocity-product and gravity force at the top joint, g = (0, 0, -g),

    f_i = (m1 e1 / L) P (a_1 - g) + m2 (u u^T + (1 - e2/L) P) (a_2 - g) + ((I1 + I2) / L) alpha_l x u,
    P = 1 - u u^T.

M_top, h_top are the rigid top's (``dynamics``: Newton-Euler about the CoM moved to the origin,
gravity included). With m1 = I1 = I2 = 0 and e2 = 0 a leg is a point mass m2 at the top joint
(S = m2 1, f = m2 (a_b - g)): the lumped model of the seed-era plant. J^T F is seed eq. (19)'s
leg wrench, J_i = [u^T, (R b_i x u)^T].

Leg force. F_i = drive force after the speed limiter + end-stop force, along u_i (positive pushes
the top away from the base):

- drive: the commanded force clipped to +-F_max, delivered through a first-order lag
  dF_d/dt = (F_c - F_d) / tau (tau = 0: F_d = F_c);
- speed limiter: beyond the velocity limit the drive brakes, F_d - k_v (|L_dot| - v_max) sign(L_dot),
  clipped to +-F_max (k_v: ``actuator.drive_array``);
- end stops: below l_min, max(0, k_s (l_min - L) - c_s L_dot); above l_max,
  min(0, -k_s (L - l_max) - c_s L_dot) (stiff spring and damper that can push, never pull).

Integrator: classical Runge-Kutta 4 over one control period with the command held (zero-order
hold), the quaternion renormalised after the step; fourth order (checked by an energy
convergence test) and, at the control period of 1 ms, stable for the stiffest mode here (end
stops on the lightest leg mode, about 270 rad/s; RK4 is stable for |lambda| dt < 2.8).

Kernels take their parameters as arrays packed by ``plant`` (layouts below), compiled without
fastmath; like every compiled module here this one calls no compiled function of another
module (numba's cache only notices changes to a kernel's own source file).

    joints (6, 6): row i = a_i (base frame), b_i (top frame) [m]
    top (13,):     mass [kg], centre of mass (3, top frame) [m], inertia about it (3x3, top frame) [kg m^2]
    legs (6,):     m1 [kg], e1 [m], I1 [kg m^2], m2 [kg], e2 [m], I2 [kg m^2]
    drive (9,):    tau [s], F_max [N], v_max [m/s], k_v [N s/m], k_s [N/m], c_s [N s/m], l_min [m],
                   l_max [m], gravity [m/s^2]
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

STATE_SIZE = 19
DRIVE_SIZE = 9
#: rows of the workspace ``work`` the step kernel needs, each STATE_SIZE long
WORK_ROWS = 6
#: rows of the scratch of one derivative, each 6 long (M, J, then seven 6-vectors)
SCRATCH_ROWS = 19


@njit(cache=True)
def _rotation(x: np.ndarray) -> tuple:
    """R (row-major 9-tuple) of the unit quaternion x[3:7] (x, y, z, w)."""
    qx, qy, qz, qw = x[3], x[4], x[5], x[6]
    return (1.0 - 2.0 * (qy * qy + qz * qz), 2.0 * (qx * qy - qz * qw), 2.0 * (qx * qz + qy * qw),
            2.0 * (qx * qy + qz * qw), 1.0 - 2.0 * (qx * qx + qz * qz), 2.0 * (qy * qz - qx * qw),
            2.0 * (qx * qz - qy * qw), 2.0 * (qy * qz + qx * qw), 1.0 - 2.0 * (qx * qx + qy * qy))


@njit(cache=True)
def _cross(a0: float, a1: float, a2: float, b0: float, b1: float, b2: float) -> tuple:
    """A x b."""
    return (a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0)


@njit(cache=True)
def _rir(r: tuple, top: np.ndarray, i: int, j: int) -> float:
    """Entry (i, j) of R I R^T, with I the top's inertia (top frame, row-major in ``top[4:13]``)."""
    s = 0.0
    for k in range(3):
        for n in range(3):
            s += r[3 * i + k] * top[4 + 3 * k + n] * r[3 * j + n]
    return s


@njit(cache=True)
def _solve(a: np.ndarray, b: np.ndarray, out: np.ndarray) -> None:
    """Solve a out = b (6x6, Gaussian elimination with partial pivoting); ``a`` and ``b`` are overwritten."""
    n = b.shape[0]
    for k in range(n):
        piv = k
        for i in range(k + 1, n):
            if abs(a[i, k]) > abs(a[piv, k]):
                piv = i
        if piv != k:
            for j in range(n):
                a[k, j], a[piv, j] = a[piv, j], a[k, j]
            b[k], b[piv] = b[piv], b[k]
        for i in range(k + 1, n):
            f = a[i, k] / a[k, k]
            for j in range(k, n):
                a[i, j] -= f * a[k, j]
            b[i] -= f * b[k]
    for i in range(n - 1, -1, -1):
        s = b[i]
        for j in range(i + 1, n):
            s -= a[i, j] * out[j]
        out[i] = s / a[i, i]


@njit(cache=True)
def equations(x: np.ndarray, joints: np.ndarray, top: np.ndarray, legs: np.ndarray, gravity: float,
              mass: np.ndarray, bias: np.ndarray, jac: np.ndarray, lengths: np.ndarray, rates: np.ndarray) -> None:
    """M(X), h(X, Xd) of eq. (1), the leg Jacobian J, leg lengths L and rates L_dot at the state ``x``.

    Outputs (written in place): ``mass`` (6, 6) [kg, kg m, kg m^2], ``bias`` (6,) [N, N m] (gravity
    included), ``jac`` (6, 6) rows J_i, ``lengths`` (6,) [m], ``rates`` (6,) [m/s].
    """
    r = _rotation(x)
    px, py, pz = x[0], x[1], x[2]
    vx, vy, vz = x[7], x[8], x[9]
    wx, wy, wz = x[10], x[11], x[12]
    g = gravity
    # --- the rigid top (dynamics.mass_matrix, dynamics.bias_vector) ---------------------------
    m = top[0]
    cx = r[0] * top[1] + r[1] * top[2] + r[2] * top[3]               # r_c = R c
    cy = r[3] * top[1] + r[4] * top[2] + r[5] * top[3]
    cz = r[6] * top[1] + r[7] * top[2] + r[8] * top[3]
    iw = (_rir(r, top, 0, 0), _rir(r, top, 0, 1), _rir(r, top, 0, 2),   # I_w = R I R^T
          _rir(r, top, 1, 0), _rir(r, top, 1, 1), _rir(r, top, 1, 2),
          _rir(r, top, 2, 0), _rir(r, top, 2, 1), _rir(r, top, 2, 2))
    sk = (0.0, -cz, cy, cz, 0.0, -cx, -cy, cx, 0.0)                  # [r_c]x
    for i in range(3):
        for j in range(3):
            ss = sk[3 * i] * sk[j] + sk[3 * i + 1] * sk[3 + j] + sk[3 * i + 2] * sk[6 + j]
            mass[i, j] = m if i == j else 0.0
            mass[i, 3 + j] = -m * sk[3 * i + j]
            mass[3 + i, j] = m * sk[3 * i + j]
            mass[3 + i, 3 + j] = iw[3 * i + j] - m * ss              # parallel axes
    wrc = _cross(wx, wy, wz, cx, cy, cz)
    cen = _cross(wx, wy, wz, wrc[0], wrc[1], wrc[2])                 # omega x (omega x r_c)
    gyro = _cross(wx, wy, wz, iw[0] * wx + iw[1] * wy + iw[2] * wz, iw[3] * wx + iw[4] * wy + iw[5] * wz,
                  iw[6] * wx + iw[7] * wy + iw[8] * wz)              # omega x I_w omega
    fc = (m * cen[0], m * cen[1], m * (cen[2] + g))                 # m (omega x (omega x r_c) - g)
    mc = _cross(cx, cy, cz, fc[0], fc[1], fc[2])
    for k in range(3):
        bias[k] = fc[k]
        bias[3 + k] = gyro[k] + mc[k]
    # --- the legs ----------------------------------------------------------------------------
    m1, e1, i1, m2, e2, i2 = legs[0], legs[1], legs[2], legs[3], legs[4], legs[5]
    for i in range(joints.shape[0]):
        bx, by, bz = joints[i, 3], joints[i, 4], joints[i, 5]
        qx = r[0] * bx + r[1] * by + r[2] * bz                       # R b_i
        qy = r[3] * bx + r[4] * by + r[5] * bz
        qz = r[6] * bx + r[7] * by + r[8] * bz
        lx, ly, lz = px + qx - joints[i, 0], py + qy - joints[i, 1], pz + qz - joints[i, 2]   # seed eq. (16)
        length = math.sqrt(lx * lx + ly * ly + lz * lz)
        inv = 1.0 / length
        u = (lx * inv, ly * inv, lz * inv)
        wq = _cross(wx, wy, wz, qx, qy, qz)
        vb = (vx + wq[0], vy + wq[1], vz + wq[2])                    # v_b = v + omega x R b
        ld = u[0] * vb[0] + u[1] * vb[1] + u[2] * vb[2]
        lengths[i] = length
        rates[i] = ld
        bu = _cross(qx, qy, qz, u[0], u[1], u[2])
        for k in range(3):
            jac[i, k] = u[k]
            jac[i, 3 + k] = bu[k]
        if m1 == 0.0 and m2 == 0.0 and i1 == 0.0 and i2 == 0.0:
            continue
        ab = _cross(wx, wy, wz, wq[0], wq[1], wq[2])                 # a_b at Xdd = 0: omega x (omega x R b)
        wl0, wl1, wl2 = _cross(u[0], u[1], u[2], vb[0], vb[1], vb[2])
        wl = (wl0 * inv, wl1 * inv, wl2 * inv)                       # omega_l
        ud = _cross(wl[0], wl[1], wl[2], u[0], u[1], u[2])          # u_dot
        vb2 = vb[0] * vb[0] + vb[1] * vb[1] + vb[2] * vb[2]
        ldd = u[0] * ab[0] + u[1] * ab[1] + u[2] * ab[2] + (vb2 - ld * ld) * inv
        uab = _cross(u[0], u[1], u[2], ab[0], ab[1], ab[2])
        al = ((uab[0] - 2.0 * ld * wl[0]) * inv, (uab[1] - 2.0 * ld * wl[1]) * inv,
              (uab[2] - 2.0 * ld * wl[2]) * inv)                     # alpha_l
        alu = _cross(al[0], al[1], al[2], u[0], u[1], u[2])
        wl2n = wl[0] * wl[0] + wl[1] * wl[1] + wl[2] * wl[2]
        udd = (alu[0] - wl2n * u[0], alu[1] - wl2n * u[1], alu[2] - wl2n * u[2])
        c = 1.0 - e2 * inv
        rod = length - e2
        mu_t = (m1 * e1 * e1 + i1 + i2) * inv * inv + m2 * c * c
        mu_a = m2
        # f_i: cylinder, rod and the legs' rotary inertia, as a force at the top joint
        a1 = (e1 * udd[0], e1 * udd[1], e1 * udd[2] + g)             # a_1 - g
        a2 = (ldd * u[0] + 2.0 * ld * ud[0] + rod * udd[0],          # a_2 - g
              ldd * u[1] + 2.0 * ld * ud[1] + rod * udd[1],
              ldd * u[2] + 2.0 * ld * ud[2] + rod * udd[2] + g)
        ua1 = u[0] * a1[0] + u[1] * a1[1] + u[2] * a1[2]
        ua2 = u[0] * a2[0] + u[1] * a2[1] + u[2] * a2[2]
        k1 = m1 * e1 * inv                                           # f_i = k1 P (a_1 - g) + m2 (u u^T + c P) (a_2 - g)
        k3 = (i1 + i2) * inv                                         #       + k3 alpha_l x u,  P = 1 - u u^T
        f0 = k1 * (a1[0] - ua1 * u[0]) + m2 * (ua2 * u[0] + c * (a2[0] - ua2 * u[0])) + k3 * alu[0]
        f1 = k1 * (a1[1] - ua1 * u[1]) + m2 * (ua2 * u[1] + c * (a2[1] - ua2 * u[1])) + k3 * alu[1]
        f2 = k1 * (a1[2] - ua1 * u[2]) + m2 * (ua2 * u[2] + c * (a2[2] - ua2 * u[2])) + k3 * alu[2]
        fm = _cross(qx, qy, qz, f0, f1, f2)
        bias[0] += f0
        bias[1] += f1
        bias[2] += f2
        for k in range(3):
            bias[3 + k] += fm[k]
        # B^T S B with B = [1, -K], K = [R b]x, S = mu_t 1 + d u u^T (d = mu_a - mu_t), w = u x R b (u^T K = w^T):
        # S K = mu_t K + d u w^T and K S K = mu_t (q q^T - |q|^2 1) - d w w^T, q = R b
        d = mu_a - mu_t
        w = _cross(u[0], u[1], u[2], qx, qy, qz)
        kb = (0.0, -qz, qy, qz, 0.0, -qx, -qy, qx, 0.0)
        q = (qx, qy, qz)
        q2 = qx * qx + qy * qy + qz * qz
        for a in range(3):
            for b in range(3):
                sab = d * u[a] * u[b] + (mu_t if a == b else 0.0)
                skb = mu_t * kb[3 * a + b] + d * u[a] * w[b]
                ksk = mu_t * (q[a] * q[b] - (q2 if a == b else 0.0)) - d * w[a] * w[b]
                mass[a, b] += sab
                mass[a, 3 + b] -= skb
                mass[3 + b, a] -= skb
                mass[3 + a, 3 + b] -= ksk


@njit(cache=True)
def leg_forces(x: np.ndarray, lengths: np.ndarray, rates: np.ndarray, drive: np.ndarray,
               out: np.ndarray, stop: np.ndarray) -> None:
    """Leg forces [N] along u_i: drive (``x[13:19]``) after the speed limiter, plus the end stops (``stop``)."""
    fmax, vmax, kv, ks, cs, lmin, lmax = drive[1], drive[2], drive[3], drive[4], drive[5], drive[6], drive[7]
    for i in range(lengths.shape[0]):
        f = x[13 + i]
        ld = rates[i]
        if ld > vmax:                                                # speed limiter brakes
            f -= kv * (ld - vmax)
        elif ld < -vmax:
            f -= kv * (ld + vmax)
        f = fmax if f > fmax else (-fmax if f < -fmax else f)
        e = 0.0
        if lengths[i] < lmin:                                        # end stops push, never pull
            e = max(0.0, ks * (lmin - lengths[i]) - cs * ld)
        elif lengths[i] > lmax:
            e = min(0.0, -ks * (lengths[i] - lmax) - cs * ld)
        stop[i] = e
        out[i] = f + e


@njit(cache=True)
def derivative(x: np.ndarray, command: np.ndarray, joints: np.ndarray, top: np.ndarray, legs: np.ndarray,
               drive: np.ndarray, dx: np.ndarray) -> None:
    """dx/dt of the state at ``x`` under the drive command ``command`` (6,) [N], clipped to +-F_max."""
    _derivative(x, command, joints, top, legs, drive, dx, np.empty((SCRATCH_ROWS, 6)))


@njit(cache=True)
def _derivative(x: np.ndarray, command: np.ndarray, joints: np.ndarray, top: np.ndarray, legs: np.ndarray,
                drive: np.ndarray, dx: np.ndarray, scratch: np.ndarray) -> None:
    """:func:`derivative` in a caller's ``scratch`` (SCRATCH_ROWS, 6): M, J, then h, L, L_dot, F, stop, rhs, Xdd."""
    mass, jac = scratch[0:6], scratch[6:12]
    bias, lengths, rates, force, stop, rhs, acc = (scratch[12], scratch[13], scratch[14], scratch[15], scratch[16],
                                                   scratch[17], scratch[18])
    equations(x, joints, top, legs, drive[8], mass, bias, jac, lengths, rates)
    leg_forces(x, lengths, rates, drive, force, stop)
    for k in range(6):
        s = -bias[k]
        for i in range(6):
            s += jac[i, k] * force[i]                                # J^T F - h
        rhs[k] = s
    _solve(mass, rhs, acc)                                           # eq. (1)
    wx, wy, wz = x[10], x[11], x[12]
    qx, qy, qz, qw = x[3], x[4], x[5], x[6]
    for k in range(3):
        dx[k] = x[7 + k]                                             # p_dot = v
        dx[7 + k] = acc[k]
        dx[10 + k] = acc[3 + k]
    wq = _cross(wx, wy, wz, qx, qy, qz)
    dx[3] = 0.5 * (qw * wx + wq[0])                                  # q_dot = 1/2 (omega, 0) (x) q
    dx[4] = 0.5 * (qw * wy + wq[1])
    dx[5] = 0.5 * (qw * wz + wq[2])
    dx[6] = -0.5 * (wx * qx + wy * qy + wz * qz)
    tau, fmax = drive[0], drive[1]
    for i in range(6):
        c = command[i]
        c = fmax if c > fmax else (-fmax if c < -fmax else c)
        dx[13 + i] = 0.0 if tau == 0.0 else (c - x[13 + i]) / tau  # force lag


@njit(cache=True)
def rk4_step(x: np.ndarray, command: np.ndarray, joints: np.ndarray, top: np.ndarray, legs: np.ndarray,
             drive: np.ndarray, dt: float, work: np.ndarray) -> None:
    """Advance ``x`` in place by one RK4 step of ``dt`` [s], ``command`` [N] held; ``work``: (WORK_ROWS, STATE_SIZE).

    ``work[0]`` is left holding dx/dt at the start of the step.
    """
    fmax = drive[1]
    if drive[0] == 0.0:                                              # no lag: the drive delivers the command
        for i in range(6):
            c = command[i]
            x[13 + i] = fmax if c > fmax else (-fmax if c < -fmax else c)
    k1, k2, k3, k4, xt = work[0], work[1], work[2], work[3], work[4]
    scratch = np.empty((SCRATCH_ROWS, 6))
    n = x.shape[0]
    _derivative(x, command, joints, top, legs, drive, k1, scratch)
    for j in range(n):
        xt[j] = x[j] + 0.5 * dt * k1[j]
    _derivative(xt, command, joints, top, legs, drive, k2, scratch)
    for j in range(n):
        xt[j] = x[j] + 0.5 * dt * k2[j]
    _derivative(xt, command, joints, top, legs, drive, k3, scratch)
    for j in range(n):
        xt[j] = x[j] + dt * k3[j]
    _derivative(xt, command, joints, top, legs, drive, k4, scratch)
    for j in range(n):
        x[j] += dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])
    qn = 1.0 / math.sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6])
    for j in range(3, 7):
        x[j] *= qn


@njit(cache=True)
def control_period(x: np.ndarray, command: np.ndarray, joints: np.ndarray, top: np.ndarray, legs: np.ndarray,
                   drive: np.ndarray, max_accel: float, dt: float, work: np.ndarray, tally: np.ndarray,
                   contact: np.ndarray, lengths: np.ndarray, rates: np.ndarray) -> None:
    """One control period: :func:`rk4_step`, then the limit tallies per leg, ``tally`` (4, 6), added in place.

    Rows: periods with the command beyond +-F_max; periods ending beyond the velocity limit;
    periods starting beyond the acceleration limit ``max_accel`` [m/s^2]; end-stop contacts
    (each entry into a stop counts once; ``contact`` (6,) holds 1.0 while a leg is in a stop).
    Leaves the leg lengths [m] and rates [m/s] of the new state in ``lengths`` and ``rates``.
    """
    fmax, vmax, lmin, lmax = drive[1], drive[2], drive[6], drive[7]
    x0 = work[5]
    for j in range(x.shape[0]):
        x0[j] = x[j]
    rk4_step(x, command, joints, top, legs, drive, dt, work)
    accel = np.empty(6)
    leg_accelerations(x0, work[0], joints, accel)
    leg_motion(x, joints, lengths, rates)
    for i in range(6):
        if abs(command[i]) > fmax:
            tally[0, i] += 1.0
        if abs(rates[i]) > vmax:
            tally[1, i] += 1.0
        if abs(accel[i]) > max_accel:
            tally[2, i] += 1.0
        inside = lmin <= lengths[i] <= lmax
        if not inside and contact[i] == 0.0:
            tally[3, i] += 1.0
        contact[i] = 0.0 if inside else 1.0


@njit(cache=True)
def _leg(x: np.ndarray, r: tuple, joints: np.ndarray, i: int) -> tuple:
    """Leg i at the state ``x`` as (q, l, length, omega x q).

    q = R b_i, the leg vector l = p + R b_i - a_i (seed eq. (16)), its length, and omega x R b_i (the
    top joint's velocity relative to the top origin's).
    """
    bx, by, bz = joints[i, 3], joints[i, 4], joints[i, 5]
    qx = r[0] * bx + r[1] * by + r[2] * bz
    qy = r[3] * bx + r[4] * by + r[5] * bz
    qz = r[6] * bx + r[7] * by + r[8] * bz
    lx, ly, lz = x[0] + qx - joints[i, 0], x[1] + qy - joints[i, 1], x[2] + qz - joints[i, 2]
    return ((qx, qy, qz), (lx, ly, lz), math.sqrt(lx * lx + ly * ly + lz * lz),
            _cross(x[10], x[11], x[12], qx, qy, qz))


@njit(cache=True)
def leg_motion(x: np.ndarray, joints: np.ndarray, lengths: np.ndarray, rates: np.ndarray) -> None:
    """Leg lengths L [m] and rates L_dot [m/s] at the state ``x`` (seed eq. (16) and its rate)."""
    r = _rotation(x)
    for i in range(joints.shape[0]):
        _, (lx, ly, lz), length, wq = _leg(x, r, joints, i)
        lengths[i] = length
        rates[i] = (lx * (x[7] + wq[0]) + ly * (x[8] + wq[1]) + lz * (x[9] + wq[2])) / length


@njit(cache=True)
def inverse_dynamics(x: np.ndarray, accel: np.ndarray, joints: np.ndarray, top: np.ndarray, legs: np.ndarray,
                     gravity: float, forces: np.ndarray, lengths: np.ndarray, rates: np.ndarray) -> None:
    """Leg forces F [N] that give the twist rate ``accel`` (6,) at the state ``x``: J^T F = M Xdd + h, eq. (1).

    Also writes the leg lengths [m] and rates [m/s] of that state.
    """
    scratch = np.empty((SCRATCH_ROWS, 6))
    mass, jac, bias, w = scratch[0:6], scratch[6:12], scratch[12], scratch[13]
    equations(x, joints, top, legs, gravity, mass, bias, jac, lengths, rates)
    for k in range(6):
        s = bias[k]
        for j in range(6):
            s += mass[k, j] * accel[j]
        w[k] = s
    for i in range(6):                                               # J^T into M's rows (M is used)
        for k in range(6):
            mass[k, i] = jac[i, k]
    _solve(mass, w, forces)


@njit(cache=True)
def leg_accelerations(x: np.ndarray, dx: np.ndarray, joints: np.ndarray, out: np.ndarray) -> None:
    """Leg accelerations L_ddot [m/s^2] at the state ``x`` with the twist rate dx[7:13] (``derivative``'s output)."""
    r = _rotation(x)
    wx, wy, wz = x[10], x[11], x[12]
    for i in range(joints.shape[0]):
        (qx, qy, qz), (lx, ly, lz), length, wq = _leg(x, r, joints, i)
        u = (lx / length, ly / length, lz / length)
        vb = (x[7] + wq[0], x[8] + wq[1], x[9] + wq[2])
        aq = _cross(dx[10], dx[11], dx[12], qx, qy, qz)
        ww = _cross(wx, wy, wz, wq[0], wq[1], wq[2])
        ab = (dx[7] + aq[0] + ww[0], dx[8] + aq[1] + ww[1], dx[9] + aq[2] + ww[2])   # top-joint acceleration
        ld = u[0] * vb[0] + u[1] * vb[1] + u[2] * vb[2]
        vb2 = vb[0] * vb[0] + vb[1] * vb[1] + vb[2] * vb[2]
        out[i] = u[0] * ab[0] + u[1] * ab[1] + u[2] * ab[2] + (vb2 - ld * ld) / length
