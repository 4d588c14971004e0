"""The ship in the time domain: Cummins' equation on a hydrodynamic database, at anchor.

For the 6 DOF x = [surge, sway, heave, roll, pitch, yaw] of the CG about its mean position (linear theory;
Cummins 1962; Fossen 2011, ch. 5):

    (M + A_inf) x_dd + mu(t) + B_ext x_d + (C + K_moor) x = F_exc(t) + F_q,
    mu(t) = int_0^t K(t - tau) x_d(tau) d tau ~ C_r z,   z_d = A_r z + B_r x_d        (``radiation``)

- A_inf and the state space (A_r, B_r, C_r) of the memory: ``radiation.radiation_memory`` (A_inf by Ogilvie's
  relation, K(t) from B(omega), a Hankel-SVD realisation of each coupled K_ij).
- F_exc(t) = r(t) Re sum_j X(omega_j, beta_j) a_j e^{i (omega_j t + eps_j)}: ``excitation.HarmonicSum`` of the
  database's excitation interpolated at each component (``HydroDatabase.at_headings``); the sea's ramp r(t).
- B_ext, K_moor: mooring springs and damping and the linear viscous roll damping
  (``frequency_domain.external_matrices``, shared with the frequency-domain response).
- F_q = -B44q |p| p on roll, B44q = ``quadratic_roll_damping`` rho V B^2 (V the displaced volume, B = beam_m).
  ``barge_quadratic_roll_damping`` gives Ikeda's estimate for a sharp-cornered barge (Ikeda, Fujiwara &
  Katayama 1993): 0.69 for the seed box.

Integration: the linear part is discretised exactly for an excitation linear in time over each substep
(first-order hold: x_{k+1} = Phi x_k + Gamma_0 u_k + Gamma_1 (u_{k+1} - u_k), Phi, Gamma from one matrix
exponential of the augmented system; Franklin, Powell & Workman, "Digital Control of Dynamic Systems", 1998:
triangle hold); the quadratic roll damping enters the hold as an input, with one predictor-corrector pass.
Substeps are at most 1/20 of the shortest natural period (heave, roll, pitch and the mooring) and of the
period 2 pi/|p| of the fastest radiation pole. The error is that of the hold on the excitation, about
(omega h)^2 / 12 relative at frequency omega for substep h.

Pose and rates: the position is x[0:3] (world ENU: at the mean position the body axes are the world's), the
roll, pitch, yaw the linear angles x[3:6], read as ZYX Euler angles. The world angular velocity is exactly
the derivative of that orientation, omega = R(Theta) T(Theta)^-1 Theta_d (Fossen 2011, ch. 2), and its
acceleration alpha = d omega / dt exactly (``euler_rates_to_world``); ``nu`` are the body velocities
[R^T x_d[0:3], T^-1 Theta_d]. Left out: large-angle (nonlinear) restoring and Froude-Krylov, drift forces,
current and wind, forward speed.
"""

from __future__ import annotations

import math
import weakref

import numpy as np
from numpy.typing import ArrayLike
from scipy.linalg import expm

from shipvib_common.errors import ConfigError, DivergedError
from shipvib_common.rotation import euler_rate_matrix, rotation_rows
from shipvib_ship.config import ShipConfig
from shipvib_ship.excitation import HarmonicSum, SeaComponents
from shipvib_ship.frequency_domain import external_matrices, natural_periods_s
from shipvib_ship.motion import MAX_DT_S, MAX_SUBSTEP_PER_PERIOD, WorldRates
from shipvib_ship.radiation import RadiationMemory, radiation_memory

#: Discretisations kept per ship (one per distinct substep length).
_MAX_CACHED_STEPS = 8
_MEMORY_CACHE: dict[int, tuple[weakref.ref, RadiationMemory]] = {}


def memory_of(database) -> RadiationMemory:
    """The radiation memory of a database, fitted once per database object."""
    key = id(database)
    hit = _MEMORY_CACHE.get(key)
    if hit is not None and hit[0]() is database:
        return hit[1]
    memory = radiation_memory(database)
    _MEMORY_CACHE[key] = (weakref.ref(database, lambda _: _MEMORY_CACHE.pop(key, None)), memory)
    return memory


def barge_quadratic_roll_damping(length_m: float, beam_m: float, draft_m: float, og_m: float, rho_kg_m3: float,
                                 volume_m3: float) -> float:
    """B44q / (rho V B^2) of a sharp-cornered barge's eddy-making roll damping (Ikeda, Fujiwara & Katayama 1993).

    Ikeda's equivalent linear damping B_E = (2/pi) rho L d^4 (H0^2 + 1 - OG/d) (H0^2 + (1 - OG/d)^2) phi_a omega,
    H0 = B/(2 d), OG the roll axis below the still waterline (negative above), equals the energy-equivalent
    linearisation (8 / (3 pi)) omega phi_a B44q of -B44q |p| p; so B44q = (3/4) rho L d^4 (...)(...).
    """
    h0 = beam_m / (2.0 * draft_m)
    g = 1.0 - og_m / draft_m
    b44q = 0.75 * rho_kg_m3 * length_m * draft_m**4 * (h0 * h0 + g) * (h0 * h0 + g * g)
    return b44q / (rho_kg_m3 * volume_m3 * beam_m**2)


def euler_rates_to_world(rpy: ArrayLike, rpy_d: ArrayLike, rpy_dd: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """World angular velocity omega = R T^-1 Theta_d and its exact derivative alpha for ZYX angles (floats).

    omega = psi_d e_z + theta_d a + phi_d b with a = Rz(psi) e_y, b = Rz(psi) Ry(theta) e_x; then
    alpha = psi_dd e_z + theta_dd a + theta_d psi_d (e_z x a) + phi_dd b + phi_d ((psi_d e_z + theta_d a) x b).
    """
    _, theta, psi = rpy
    phi_d, theta_d, psi_d = rpy_d
    phi_dd, theta_dd, psi_dd = rpy_dd
    cp, sp, ct, st = math.cos(psi), math.sin(psi), math.cos(theta), math.sin(theta)
    ax, ay = -sp, cp  # a = (-sin psi, cos psi, 0)
    bx, by, bz = cp * ct, sp * ct, -st
    omega = np.array([theta_d * ax + phi_d * bx, theta_d * ay + phi_d * by, psi_d + phi_d * bz])
    wx, wy, wz = theta_d * ax, theta_d * ay, psi_d  # psi_d e_z + theta_d a
    cx, cy, cz = wy * bz - wz * by, wz * bx - wx * bz, wx * by - wy * bx
    alpha = np.array([theta_dd * ax + theta_d * psi_d * (-cp) + phi_dd * bx + phi_d * cx,
                      theta_dd * ay + theta_d * psi_d * (-sp) + phi_dd * by + phi_d * cy,
                      psi_dd + phi_dd * bz + phi_d * cz])
    return omega, alpha


def body_velocities(rpy: ArrayLike, velocity: ArrayLike, rpy_d: ArrayLike) -> np.ndarray:
    """Body velocities nu = [R^T v, T^-1 Theta_d] (body FLU) for ZYX angles ``rpy`` (Fossen 2011, ch. 2)."""
    phi, theta, psi = (float(v) for v in rpy)
    r = rotation_rows(phi, theta, psi)
    vx, vy, vz = (float(v) for v in velocity)
    nu2 = np.linalg.solve(euler_rate_matrix(phi, theta), np.asarray(rpy_d, float))  # Theta_d = T nu2
    return np.array([r[0] * vx + r[3] * vy + r[6] * vz, r[1] * vx + r[4] * vy + r[7] * vz,
                     r[2] * vx + r[5] * vy + r[8] * vz, *nu2])


def world_rates_of(x: np.ndarray, x_d: np.ndarray, x_dd: np.ndarray) -> WorldRates:
    """``WorldRates`` of a linear 6-DOF motion read as world position and ZYX angles."""
    omega, alpha = euler_rates_to_world(x[3:6].tolist(), x_d[3:6].tolist(), x_dd[3:6].tolist())
    return WorldRates(np.array(x_d[0:3]), omega, np.array(x_dd[0:3]), alpha)


class CumminsShip:
    """Cummins' equation on a hydrodynamic database, driven by the sea's component table.

    Parameters
    ----------
    database : HydroDatabase
        With added mass, damping, excitation, C and M (``has_coefficients``).
    config : ShipConfig
        Mooring, viscous and quadratic roll damping (``mooring_*``, ``viscous_roll_damping_ratio``,
        ``quadratic_roll_damping``, ``beam_m`` for the latter).
    sea : SeaComponents
        The wave components; the excitation at time t of this model's own clock.
    """

    def __init__(self, database, config: ShipConfig, sea: SeaComponents) -> None:
        if not database.has_coefficients:
            raise ConfigError(f"{database.name}: the bem model needs added_mass, radiation_damping, excitation, "
                              f"hydrostatic_stiffness and mass_matrix (use model rao for an RAO table)")
        self.database, self.config, self.sea = database, config, sea
        self.memory = memory_of(database)
        m = np.asarray(database.mass_matrix, float) + self.memory.a_inf
        b_ext, k_moor = external_matrices(database, config)
        stiffness = np.asarray(database.hydrostatic_stiffness, float) + k_moor
        a_r, b_r, c_r = self.memory.state_matrices()
        nr = a_r.shape[0]
        self.n_states = n = 12 + nr
        m_inv = np.linalg.inv(m)
        a = np.zeros((n, n))
        a[0:6, 6:12] = np.eye(6)
        a[6:12, 0:6] = -m_inv @ stiffness
        a[6:12, 6:12] = -m_inv @ b_ext
        a[6:12, 12:] = -m_inv @ c_r
        a[12:, 6:12] = b_r
        a[12:, 12:] = a_r
        b = np.zeros((n, 6))
        b[6:12] = m_inv
        self._a, self._b, self._m_inv = a, b, m_inv
        self._accel_rows = a[6:12]  # x_dd = A[6:12] x + M^-1 u
        volume = database.displacement_m3 if math.isfinite(database.displacement_m3) else (
            float(database.mass_matrix[0, 0]) / database.rho_kg_m3)
        self.quadratic_roll_damping_n_m_s2 = float(config.quadratic_roll_damping * database.rho_kg_m3 * volume
                                                   * config.beam_m**2)
        excitation = database.at_headings(database.excitation, sea.omega_rad_s, sea.direction_rad)
        self._excitation = HarmonicSum(sea, excitation)
        self.natural_periods_s = natural_periods_s(database)
        periods = [*self.natural_periods_s.values(), config.mooring_period_s]
        if self.memory.fastest_pole_rad_s > 0:
            periods.append(2.0 * math.pi / self.memory.fastest_pole_rad_s)
        self.max_substep_s = MAX_SUBSTEP_PER_PERIOD * min(periods)
        w = np.asarray(database.omega_rad_s, float)
        self.energy_outside_grid = sea.energy_outside(float(w[0]), float(w[-1]))
        self._steps: dict[float, np.ndarray] = {}
        self.reset()

    # ------------------------------------------------------------------ state

    def reset(self, position_m: ArrayLike = (0.0, 0.0, 0.0), rpy_rad: ArrayLike = (0.0, 0.0, 0.0),
              nu: ArrayLike = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)) -> None:
        """Set the pose (relative to the mean position) and body velocities, memory at rest, time 0."""
        pos, rpy, vel = (np.asarray(v, float).reshape(-1) for v in (position_m, rpy_rad, nu))
        for name, arr, size in (("position_m", pos, 3), ("rpy_rad", rpy, 3), ("nu", vel, 6)):
            if arr.size != size or not np.all(np.isfinite(arr)):
                raise ValueError(f"{name} must be {size} finite values, got {arr.tolist()}")
        if not abs(rpy[1]) < 0.5 * math.pi:
            raise ValueError(f"rpy_rad[1] (pitch) must be in (-pi/2, pi/2) rad, got {rpy[1]!r}")
        r = np.array(rotation_rows(*rpy.tolist())).reshape(3, 3)
        t_mat = euler_rate_matrix(float(rpy[0]), float(rpy[1]))  # Theta_d = T(phi, theta) nu2
        self._x = np.zeros(self.n_states)
        self._x[0:3], self._x[3:6] = pos, rpy
        self._x[6:9], self._x[9:12] = r @ vel[0:3], t_mat @ vel[3:6]
        self._time_s = 0.0
        self._u = self._force(0.0)
        self._work = np.zeros(self.n_states + 12)

    @property
    def time_s(self) -> float:
        """Simulated time [s] since the last ``reset``."""
        return self._time_s

    @property
    def state(self) -> np.ndarray:
        """The full state [x, x_d, z] (a copy)."""
        return self._x.copy()

    @property
    def position_m(self) -> np.ndarray:
        """CG position [m] relative to its mean position, world ENU, shape (3,)."""
        return self._x[0:3].copy()

    @property
    def rpy_rad(self) -> np.ndarray:
        """Roll, pitch, yaw [rad] (the linear angles, read as ZYX), shape (3,)."""
        return self._x[3:6].copy()

    @property
    def nu(self) -> np.ndarray:
        """Body velocities [u, v, w, p, q, r] [m/s, rad/s], body FLU: [R^T x_d[0:3], T^-1 Theta_d]."""
        return body_velocities(self._x[3:6], self._x[6:9], self._x[9:12])

    @property
    def cg_above_waterline_m(self) -> float:
        """Height of the CG above the still waterline at rest [m]."""
        return float(self.database.reference_point_m[2])

    @property
    def velocity_m_s(self) -> np.ndarray:
        """CG velocity [m/s], world ENU."""
        return self._x[6:9].copy()

    def acceleration(self) -> np.ndarray:
        """x_dd at the current state and time (6,): the equation of motion itself."""
        u = self._u.copy()
        u[3] += self._quadratic(self._x[9])
        return self._accel_rows @ self._x + self._m_inv @ u

    def world_rates(self, wave: ArrayLike | None = None) -> WorldRates:
        """CG velocity and acceleration, angular velocity and acceleration (world) at the current state.

        ``wave`` (the graph's wave sample) is ignored: the excitation comes from the component table.
        """
        return world_rates_of(self._x[0:6], self._x[6:12], self.acceleration())

    # ------------------------------------------------------------- dynamics

    def _force(self, t_s: float) -> np.ndarray:
        """Excitation force at t (ramped), a new (6,) array."""
        return self._excitation.value(t_s)

    def _quadratic(self, roll_rate: float) -> float:
        return -self.quadratic_roll_damping_n_m_s2 * abs(roll_rate) * roll_rate

    def _discrete(self, h: float) -> np.ndarray:
        """[Phi | Gamma_0 - Gamma_1 | Gamma_1] of the first-order hold for substep h (cached)."""
        step = self._steps.get(h)
        if step is None:
            n = self.n_states
            aug = np.zeros((n + 12, n + 12))
            aug[:n, :n] = self._a * h
            aug[:n, n:n + 6] = self._b * h
            aug[n:n + 6, n + 6:] = np.eye(6)  # (u_{k+1} - u_k)/h * h
            e = expm(aug)
            phi, g0, g1 = e[:n, :n], e[:n, n:n + 6], e[:n, n + 6:]
            step = np.ascontiguousarray(np.hstack([phi, g0 - g1, g1]))
            if len(self._steps) >= _MAX_CACHED_STEPS:
                self._steps.pop(next(iter(self._steps)))
            self._steps[h] = step
        return step

    def step(self, wave_start: ArrayLike | None, wave_end: ArrayLike | None, dt_s: float) -> None:
        """Advance by ``dt_s`` in (0, 1] s (the wave samples are ignored; own time advances)."""
        if not (0.0 < dt_s <= MAX_DT_S):
            raise ValueError(f"dt_s must be in (0, {MAX_DT_S:g}] s, got {dt_s!r}")
        n_sub = max(1, math.ceil(dt_s / self.max_substep_s - 1e-9))
        h = dt_s / n_sub
        step = self._discrete(h)
        n = self.n_states
        v = self._work
        quad = self.quadratic_roll_damping_n_m_s2 > 0.0
        for _ in range(n_sub):
            u1 = self._force(self._time_s + h)
            v[:n] = self._x
            v[n:n + 6] = self._u
            v[n + 6:] = u1
            if quad:
                q0 = self._quadratic(self._x[9])
                v[n + 3] += q0
                v[n + 9] += q0
                predicted = step @ v
                v[n + 9] += self._quadratic(predicted[9]) - q0
            x = step @ v
            if not math.isfinite(float(x.sum())):
                raise DivergedError(f"ship state diverged at t = {self._time_s:.3f} s")
            self._x = x
            self._u = u1
            self._time_s += h
