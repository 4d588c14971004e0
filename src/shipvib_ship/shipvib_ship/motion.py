"""Stepping 6-DOF ship-motion simulator at anchor (seed section 1.2, eq. (3)-(9)).

State: pose of the CG relative to its mean position in world ENU
(``[x, y, z]`` m, ZYX ``[roll, pitch, yaw]`` rad) and body velocities
``nu = [u, v, w, p, q, r]`` (body FLU, m/s and rad/s). At the mean position the
CG is at the world origin horizontally and the ship heads along world +x, so
body x, y of the hull sample points equal their world x, y.

Equations (seed eq. (9)): ``M nu_dot + C(nu) nu + D nu = tau`` with

- ``tau``: hydrostatic restoring + Froude-Krylov wave load (``wave_forces``)
  plus a weak mooring: horizontal springs on world x, y and on yaw, each with
  stiffness ``M_i (2 pi / mooring_period_s)^2`` so the moored ship does not
  drift (seed section 3.2: X and Y change little). Forces and moments are
  mapped to the body by virtual work with pose rate = J nu: ``R^T`` for world
  forces and torque vectors, ``T^T`` for the yaw spring acting on the Euler angle.
- ``D = diag(d_i)``, ``d_i = 2 zeta_i sqrt(K_i M_i)`` (fraction of critical damping):
  K = mooring stiffness in surge, sway, yaw; C33, C44, C55 in heave, roll, pitch.
- ``C(nu)``: Coriolis-centripetal matrix of M (Fossen 2011, Theorem 3.2).

Gravity and the equilibrium buoyancy cancel at the equilibrium draft; the
restoring acts through the relative-immersion integral. Integration: classic
RK4 with the wave sample linearly interpolated between the step's start and end
(substeps of at most 1/20 of the shortest natural period).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from shipvib_common.errors import DivergedError
from shipvib_common.rotation import euler_rate_matrix, rotation_matrix, rotation_rows
from shipvib_ship.config import ShipConfig
from shipvib_ship.hull import BoxHull
from shipvib_ship.rigid_body import coriolis_force, kinematics
from shipvib_ship.wave_forces import WaveLoads

#: Largest RK4 substep as a fraction of the shortest undamped natural period.
MAX_SUBSTEP_PER_PERIOD = 1.0 / 20.0
#: Largest step [s] accepted by ``ShipMotion.step`` (split into substeps internally).
MAX_DT_S = 1.0


class WorldRates(NamedTuple):
    """Velocities and accelerations of the CG and of the rotation, world ENU, each shape (3,)."""

    velocity_m_s: np.ndarray  # v = R nu1 (seed eq. (3))
    omega_rad_s: np.ndarray  # omega = R nu2
    acceleration_m_s2: np.ndarray  # a = R (nu1_dot + nu2 x nu1)
    alpha_rad_s2: np.ndarray  # alpha = R nu2_dot


class ShipMotion:
    """6-DOF motion of the moored box hull in a given wave field.

    Parameters
    ----------
    config : ShipConfig, optional
        Ship parameters (default: the seed ship).
    """

    def __init__(self, config: ShipConfig | None = None) -> None:
        self.config = ShipConfig() if config is None else config
        self.hull = BoxHull(self.config)
        self.loads = WaveLoads(self.hull)
        hull, cfg = self.hull, self.config

        md = hull.mass_matrix_diag
        self._mass_diag = tuple(float(v) for v in md)
        self._inv_mass = tuple(1.0 / float(v) for v in md)
        omega_m = 2.0 * math.pi / cfg.mooring_period_s
        k_surge, k_sway, k_yaw = md[0] * omega_m**2, md[1] * omega_m**2, md[5] * omega_m**2
        self.mooring_stiffness = (float(k_surge), float(k_sway), float(k_yaw))  # N/m, N/m, N m/rad
        stiffness = (k_surge, k_sway, hull.c33_n_m, hull.c44_n_m_rad, hull.c55_n_m_rad, k_yaw)
        zeta = (
            cfg.mooring_damping_ratio,
            cfg.mooring_damping_ratio,
            cfg.heave_damping_ratio,
            cfg.roll_damping_ratio,
            cfg.pitch_damping_ratio,
            cfg.mooring_damping_ratio,
        )
        # Fraction of critical damping: d = 2 zeta sqrt(K M) (Rao, Mechanical Vibrations, ch. 2).
        self.damping = tuple(
            float(2.0 * z * math.sqrt(k * m)) for z, k, m in zip(zeta, stiffness, md, strict=True)
        )
        self.max_substep_s = MAX_SUBSTEP_PER_PERIOD * min(hull.natural_periods_s().values())
        self._wave_shape = self.loads.wave_shape
        self._state = [0.0] * 12
        self._time_s = 0.0

    # ------------------------------------------------------------------ state

    def reset(
        self,
        position_m: ArrayLike = (0.0, 0.0, 0.0),
        rpy_rad: ArrayLike = (0.0, 0.0, 0.0),
        nu: ArrayLike = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    ) -> None:
        """Set the state (default: at rest in the mean position) and the time to 0.

        Parameters
        ----------
        position_m : (3,) m
            CG position relative to its mean position, world ENU.
        rpy_rad : (3,) rad
            Roll, pitch, yaw; ``|pitch|`` must be < pi/2.
        nu : (6,) m/s, rad/s
            Body velocities [u, v, w, p, q, r].
        """
        pos = np.asarray(position_m, dtype=float).reshape(-1)
        rpy = np.asarray(rpy_rad, dtype=float).reshape(-1)
        vel = np.asarray(nu, dtype=float).reshape(-1)
        for name, arr, size in (("position_m", pos, 3), ("rpy_rad", rpy, 3), ("nu", vel, 6)):
            if arr.size != size or not np.all(np.isfinite(arr)):
                raise ValueError(f"{name} must be {size} finite values, got {arr.tolist()}")
        if not abs(rpy[1]) < 0.5 * math.pi:
            raise ValueError(f"rpy_rad[1] (pitch) must be in (-pi/2, pi/2) rad, got {rpy[1]!r}")
        self._state = [float(v) for v in (*pos, *rpy, *vel)]
        self._time_s = 0.0

    @property
    def position_m(self) -> np.ndarray:
        """CG position [m] relative to its mean position, world ENU, shape (3,)."""
        return np.array(self._state[0:3])

    @property
    def rpy_rad(self) -> np.ndarray:
        """Roll, pitch, yaw [rad] (ZYX, seed eq. (4)), shape (3,)."""
        return np.array(self._state[3:6])

    @property
    def nu(self) -> np.ndarray:
        """Body velocities [u, v, w, p, q, r] [m/s, rad/s], body FLU, shape (6,)."""
        return np.array(self._state[6:12])

    @property
    def velocity_m_s(self) -> np.ndarray:
        """CG velocity [m/s] in world ENU, R nu1 (seed eq. (3)), shape (3,)."""
        return rotation_matrix(*self._state[3:6]) @ np.array(self._state[6:9])

    def world_rates(self, wave: ArrayLike) -> WorldRates:
        """CG velocity and acceleration, angular velocity and acceleration (world) at the current state.

        The derivative of the state itself, not a difference of samples: with R = R(Theta) of seed
        eq. (4), v = R nu1 (seed eq. (3)) and omega = R nu2 (omega body -> world); nu_dot from the
        equations of motion (seed eq. (9)) under ``wave`` (4, N), the wave sample of the current
        time; and, from dR/dt = R S(nu2) (Fossen 2011, ch. 2), a = d(R nu1)/dt = R (nu1_dot + nu2 x nu1),
        alpha = d(R nu2)/dt = R nu2_dot (S(nu2) nu2 = 0).
        """
        rates = self._rates(self._state, self.loads.wave_moments(self._checked_wave(wave, "wave")).tolist())
        r = rotation_rows(*self._state[3:6])  # seed eq. (4), on floats (per sample: numpy costs more here)

        def rotate(a: float, b: float, c: float) -> np.ndarray:
            return np.array([r[0] * a + r[1] * b + r[2] * c, r[3] * a + r[4] * b + r[5] * c,
                             r[6] * a + r[7] * b + r[8] * c])

        u, v, w, p, q, s = self._state[6:12]
        du, dv, dw, dp, dq, ds = rates[6:12]
        return WorldRates(rotate(u, v, w), rotate(p, q, s),
                          rotate(du + (q * w - s * v), dv + (s * u - p * w), dw + (p * v - q * u)),  # nu2 x nu1
                          rotate(dp, dq, ds))

    @property
    def cg_above_waterline_m(self) -> float:
        """Height of the CG above the still waterline at rest [m]: KG - T."""
        return -self.hull.z_waterplane_m

    @property
    def time_s(self) -> float:
        """Simulated time [s] since the last ``reset``."""
        return self._time_s

    @property
    def n_points(self) -> int:
        """Number of hull sample points N (columns of the wave arrays)."""
        return self.hull.n_points

    def sample_points(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Hull sample points ``(x_m, y_m, area_m2)``, see ``BoxHull.sample_points``."""
        return self.hull.sample_points()

    def relative_immersion_m(self, wave: ArrayLike) -> np.ndarray:
        """Relative immersion [m] at the sample points for the current state (diagnostic)."""
        w = self._checked_wave(wave, "wave")
        return self.loads.relative_immersion_m(self._state[0:3], self._state[3:6], w[0])

    # ------------------------------------------------------------- dynamics

    def _checked_wave(self, wave: ArrayLike, name: str) -> np.ndarray:
        w = np.asarray(wave, dtype=float)
        if w.shape != self._wave_shape:
            raise ValueError(
                f"{name} must have shape {self._wave_shape} (WAVE_FIELDS x points), got {w.shape}"
            )
        return w

    def _rates(self, s: list[float], wm: list[float]) -> list[float]:
        """Time derivative of the 12-state for the interpolated wave moments ``wm``."""
        x, y, z, roll, pitch, yaw = s[0:6]
        nu = s[6:12]
        rot = rotation_matrix(roll, pitch, yaw).tolist()  # seed eq. (4)
        tmat = euler_rate_matrix(roll, pitch).tolist()  # seed eq. (7), corrected third row
        fx, fy, fz, mx, my, mz = self.loads.world_load(rot, z, wm)
        k_surge, k_sway, k_yaw = self.mooring_stiffness
        fx -= k_surge * x  # mooring springs on the world position
        fy -= k_sway * y
        (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = rot
        m_yaw = -k_yaw * yaw  # yaw spring on the Euler angle: body moment T[2, :]^T m_yaw (virtual work)
        tau = (
            r00 * fx + r10 * fy + r20 * fz,  # R^T F
            r01 * fx + r11 * fy + r21 * fz,
            r02 * fx + r12 * fy + r22 * fz,
            r00 * mx + r10 * my + r20 * mz,  # R^T M
            r01 * mx + r11 * my + r21 * mz + tmat[2][1] * m_yaw,
            r02 * mx + r12 * my + r22 * mz + tmat[2][2] * m_yaw,
        )
        c_nu = coriolis_force(self._mass_diag, nu)
        d, inv_m = self.damping, self._inv_mass
        out = kinematics(rot, tmat, nu)  # seed eq. (3), (6)
        # seed eq. (9): nu_dot = M^-1 (tau - C(nu) nu - D nu), M diagonal
        out.extend((tau[i] - c_nu[i] - d[i] * nu[i]) * inv_m[i] for i in range(6))
        return out

    def step(self, wave_start: ArrayLike, wave_end: ArrayLike, dt_s: float) -> None:
        """Advance the state by ``dt_s`` with RK4 (seed eq. (3), (6), (9)).

        Steps longer than ``max_substep_s`` (1/20 of the shortest natural period)
        are split into equal RK4 substeps; the wave stays linearly interpolated.

        Parameters
        ----------
        wave_start, wave_end : ndarray (4, N)
            Wave samples at t and t + dt, rows in the order of ``contract.WAVE_FIELDS``
            (eta [m], d(eta)/dt [m/s], d(eta)/dx, d(eta)/dy), columns the hull sample
            points. Linearly interpolated in time between the two.
        dt_s : s
            Step, in (0, ``MAX_DT_S``].
        """
        if not (0.0 < dt_s <= MAX_DT_S):
            raise ValueError(f"dt_s must be in (0, {MAX_DT_S:g}] s, got {dt_s!r}")
        w0 = self.loads.wave_moments(self._checked_wave(wave_start, "wave_start"))
        w1 = self.loads.wave_moments(self._checked_wave(wave_end, "wave_end"))
        if not (np.all(np.isfinite(w0)) and np.all(np.isfinite(w1))):
            raise ValueError("wave_start and wave_end must be finite")
        n_sub = max(1, math.ceil(dt_s / self.max_substep_s - 1e-9))
        if n_sub == 1:
            self._rk4(w0.tolist(), (0.5 * (w0 + w1)).tolist(), w1.tolist(), float(dt_s))
        else:
            dw = (w1 - w0) / n_sub
            for i in range(n_sub):
                a = w0 + i * dw
                self._rk4(a.tolist(), (a + 0.5 * dw).tolist(), (a + dw).tolist(), dt_s / n_sub)

    def _rk4(self, wm0: list[float], wmh: list[float], wm1: list[float], h: float) -> None:
        """One classic fourth-order Runge-Kutta step of length h [s], wave moments at t, t + h/2, t + h."""
        s = self._state
        hh = 0.5 * h
        k1 = self._rates(s, wm0)
        k2 = self._rates([a + hh * b for a, b in zip(s, k1, strict=True)], wmh)
        k3 = self._rates([a + hh * b for a, b in zip(s, k2, strict=True)], wmh)
        k4 = self._rates([a + h * b for a, b in zip(s, k3, strict=True)], wm1)
        h6 = h / 6.0
        new = [
            a + h6 * (b1 + 2.0 * (b2 + b3) + b4) for a, b1, b2, b3, b4 in zip(s, k1, k2, k3, k4, strict=True)
        ]
        if not all(math.isfinite(v) for v in new) or not abs(new[4]) < 0.5 * math.pi:
            raise DivergedError(f"ship state diverged at t = {self._time_s:.3f} s: {new}")
        self._state = new
        self._time_s += h
