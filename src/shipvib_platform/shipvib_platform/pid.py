"""Per-leg PID force law (seed sec. 3): one compiled kernel, and ``LegPid``, the plant's default controller.

Input: leg-length error e = l_set - l [m] and its rate e_dot = l_set_dot - l_dot [m/s].
Output: leg force F [N] along the leg (positive pushes the top away from the base)

    F = clip(Kp e + I + Kd e_dot, -F_max, F_max),   I = integral of Ki e dt   [N]

The integrator state I is kept in newtons, so it can be preloaded with the static leg forces
(bumpless start) even when Ki = 0, where it then acts as a constant feed-forward. Anti-windup
by conditional integration: a step of I is skipped on a leg whose unsaturated output exceeds
F_max and whose error has the same sign as that output (integrating would only wind up).
The integrator is forward Euler at the control period.

:func:`pid_law` is the law, compiled with numba (no fastmath: IEEE arithmetic, the operation
order as written) so that the plant can call it once per control period; it is the
``Controller.law`` of :class:`LegPid` (see ``controller``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit
from numpy.typing import ArrayLike

from shipvib_common.schema import Config, param


@dataclass(frozen=True)
class PidGains(Config):
    """PID gains per leg (seed sec. 3.3) and force saturation.

    ``max_force_n``: not published for the eMotion-1500; default 5e4 N, a generous bound (the
    static leg load at full payload is about 7.3 kN) so saturation only acts on gross errors.
    """

    kp_n_per_m: float = param(5.0e4, "proportional gain per leg [N/m] (seed: 5e4)", "N/m", low=0.0, high=1e9)
    ki_n_per_m_s: float = param(2.0e4, "integral gain per leg [N/(m s)] (seed: 2e4)", "N/(m s)", low=0.0, high=1e9)
    kd_n_s_per_m: float = param(4.0e3, "derivative gain per leg [N s/m] (seed: 4e3)", "N s/m", low=0.0, high=1e9)
    max_force_n: float = param(5.0e4, "force limit of one leg [N]", "N", low=0.0, high=1e9, low_open=True)


@njit(cache=True)
def pid_law(error_m: np.ndarray, error_rate_m_s: np.ndarray, dt_s: float, gains: np.ndarray,
            integral_n: np.ndarray, force_n: np.ndarray) -> None:
    """One control period of the leg PIDs: forces into ``force_n``, integrators updated in place.

    Parameters
    ----------
    error_m : (n,) m
        e = l_set - l.
    error_rate_m_s : (n,) m/s
        e_dot = l_set_dot - l_dot.
    dt_s : s
        Control period.
    gains : (4,)
        Kp [N/m], Ki [N/(m s)], Kd [N s/m], F_max [N] (:meth:`LegPid.__init__` builds it from ``PidGains``).
    integral_n : (n,) N
        Integrators I, advanced in place (forward Euler, conditional integration).
    force_n : (n,) N
        Output: the saturated leg forces.
    """
    kp, ki, kd, fmax = gains[0], gains[1], gains[2], gains[3]
    ki_dt = ki * dt_s
    for k in range(error_m.shape[0]):
        e = error_m[k]
        ed = error_rate_m_s[k]
        held = integral_n[k]
        stepped = held + ki_dt * e                              # forward-Euler integral of Ki e
        f = kp * e + stepped + kd * ed                          # seed sec. 3: PID on e and e_dot
        if (f > fmax and e > 0.0) or (f < -fmax and e < 0.0):   # conditional integration: hold I
            f = kp * e + held + kd * ed
        else:
            integral_n[k] = stepped
        force_n[k] = fmax if f > fmax else (-fmax if f < -fmax else f)


class LegPid:
    """Six independent PID controllers with saturation and conditional-integration anti-windup.

    A ``controller.Controller``: ``law`` is :func:`pid_law`, ``params`` the gains as an array,
    ``state`` the integrators I [N].
    """

    def __init__(self, gains: PidGains | None = None) -> None:
        self.gains = PidGains() if gains is None else gains
        if not isinstance(self.gains, PidGains):
            raise ValueError(f"gains must be a PidGains, got {type(self.gains).__name__}")
        g = self.gains
        self.law = pid_law
        self.params = np.array([g.kp_n_per_m, g.ki_n_per_m_s, g.kd_n_s_per_m, g.max_force_n])
        self.state = np.zeros(6)
        self.force_n = np.zeros(6)

    @property
    def integral_n(self) -> np.ndarray:
        """Integrator states I [N], shape (6,) (the controller state, updated in place)."""
        return self.state

    def reset(self, preload_force_n: ArrayLike | None = None) -> np.ndarray:
        """Zero the integrators, or preload them with forces [N], shape (6,) (bumpless start).

        Returns the output at zero error, the preload clipped to +-F_max [N] (a copy).
        """
        if preload_force_n is None:
            self.state[:] = 0.0
        else:
            f = np.asarray(preload_force_n, dtype=float)
            if f.shape != (6,) or not np.all(np.isfinite(f)):
                raise ValueError(f"preload_force_n must be 6 finite forces in N, got {preload_force_n!r}")
            self.state[:] = f
        np.clip(self.state, -self.gains.max_force_n, self.gains.max_force_n, out=self.force_n)
        return self.force_n.copy()

    def update(self, error_m: ArrayLike, error_rate_m_s: ArrayLike, dt_s: float) -> np.ndarray:
        """One control period: leg forces [N], shape (6,) (a view, valid until the next call).

        Parameters
        ----------
        error_m : (6,) m
            l_set - l.
        error_rate_m_s : (6,) m/s
            l_set_dot - l_dot.
        dt_s : s
            Control period.
        """
        if not (math.isfinite(dt_s) and dt_s > 0.0):
            raise ValueError(f"dt_s must be in (0, inf) s, got {dt_s!r}")
        e = np.ascontiguousarray(error_m, dtype=float)
        ed = np.ascontiguousarray(error_rate_m_s, dtype=float)
        if e.shape != (6,) or ed.shape != (6,):
            raise ValueError(f"error_m and error_rate_m_s must be 6 values each, got shapes {e.shape}, {ed.shape}")
        pid_law(e, ed, float(dt_s), self.params, self.state, self.force_n)
        return self.force_n
