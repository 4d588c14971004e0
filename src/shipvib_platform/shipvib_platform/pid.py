"""Per-leg PID force controller, vectorised over the six legs (seed sec. 3).

Input: leg-length error e = l_set - l [m] and its rate e_dot = l_set_dot - l_dot [m/s].
Output: leg force F [N] along the leg (positive pushes the top away from the base)

    F = clip(Kp e + I + Kd e_dot, -F_max, F_max),   I = integral of Ki e dt   [N]

The integrator state I is kept in newtons, so it can be preloaded with the static leg forces
(bumpless start) even when Ki = 0, where it then acts as a constant feed-forward. Anti-windup
by conditional integration: a step of I is skipped on a leg whose unsaturated output exceeds
F_max and whose error has the same sign as that output (integrating would only wind up).
The integrator is forward Euler at the control period.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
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


class LegPid:
    """Six independent PID controllers with saturation and conditional-integration anti-windup."""

    def __init__(self, gains: PidGains | None = None) -> None:
        self.gains = PidGains() if gains is None else gains
        if not isinstance(self.gains, PidGains):
            raise ValueError(f"gains must be a PidGains, got {type(self.gains).__name__}")
        self.integral_n = np.zeros(6)
        self.force_n = np.zeros(6)
        self._tentative = np.empty(6)
        self._out = np.empty(6)
        self._hold = np.empty(6, dtype=bool)

    def reset(self, preload_force_n: ArrayLike | None = None) -> None:
        """Zero the integrators, or preload them with forces [N], shape (6,) (bumpless start)."""
        if preload_force_n is None:
            self.integral_n[:] = 0.0
        else:
            f = np.asarray(preload_force_n, dtype=float)
            if f.shape != (6,) or not np.all(np.isfinite(f)):
                raise ValueError(f"preload_force_n must be 6 finite forces in N, got {preload_force_n!r}")
            self.integral_n[:] = f
        self.force_n[:] = 0.0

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
        g = self.gains
        e = np.asarray(error_m, dtype=float)
        ed = np.asarray(error_rate_m_s, dtype=float)
        tentative = self._tentative
        out = self._out
        hold = self._hold
        np.multiply(e, g.ki_n_per_m_s * dt_s, out=tentative)
        tentative += self.integral_n                      # forward-Euler integral of Ki e
        np.multiply(e, g.kp_n_per_m, out=out)
        out += tentative
        out += g.kd_n_s_per_m * ed                        # seed sec. 3: PID on e and e_dot
        # Conditional integration: hold I where saturated and e pushes further into saturation.
        np.greater(np.abs(out), g.max_force_n, out=hold)
        hold &= (e * out) > 0.0
        np.copyto(self.integral_n, tentative, where=~hold)
        np.multiply(e, g.kp_n_per_m, out=out)
        out += self.integral_n
        out += g.kd_n_s_per_m * ed
        np.clip(out, -g.max_force_n, g.max_force_n, out=self.force_n)
        return self.force_n
