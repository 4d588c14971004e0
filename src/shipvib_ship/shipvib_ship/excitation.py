"""Linear superposition over the sea's components: a complex 6-vector per component, summed in time.

For components (omega_j, a_j, eps_j) whose crests pass the CG as eta_j(t) = a_j cos(omega_j t + eps_j),
a linear quantity with complex amplitude Z_j per metre of wave amplitude (an excitation force X, or a
motion RAO H; conventions in ``hydro.database``) is

    z(t) = r(t) Re sum_j Z_j a_j e^{i (omega_j t + eps_j)},    r the start-up ramp of the sea.

With P_j = Z_j a_j e^{i eps_j} and e^{i omega t} = c + i s: Re(P e^{i omega t}) = Re(P) c - Im(P) s, so z
is one product of a precomputed (6, 2K) matrix with [c; s], as the wave evaluator does for the
elevation. Its time derivatives multiply P by (i omega)^n, precomputed the same way, plus the ramp's
product-rule terms. Linear theory: every component acts at the ship's mean position.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from shipvib_common.constants import STANDARD_GRAVITY_M_S2
from shipvib_common.contract import WAVE_COMPONENT_FIELDS
from shipvib_common.dispersion import wavenumber
from shipvib_common.errors import ConfigError
from shipvib_common.ramp import ramp_factor


@dataclass(frozen=True)
class SeaComponents:
    """The ship's view of /waves/components: arrays of shape (K,), rows of ``contract.WAVE_COMPONENT_FIELDS``.

    ``direction_rad`` is the world direction of travel; the ship's mean heading is world +x, so it is also
    the heading relative to the bow of the hydrodynamic database.
    """

    omega_rad_s: np.ndarray
    k_rad_m: np.ndarray
    direction_rad: np.ndarray
    amplitude_m: np.ndarray
    phase_rad: np.ndarray
    ramp_s: float = 0.0

    @classmethod
    def from_rows(cls, rows: ArrayLike) -> SeaComponents:
        """From the (6, K) table of /waves/components (``table_of(msg, WAVE_COMPONENT_FIELDS)``)."""
        table = np.asarray(rows, dtype=float)
        if table.ndim != 2 or table.shape[0] != len(WAVE_COMPONENT_FIELDS) or table.shape[1] < 1:
            raise ConfigError(f"the wave components must be a ({len(WAVE_COMPONENT_FIELDS)}, K >= 1) table, "
                              f"got shape {table.shape}")
        if not np.all(np.isfinite(table)) or np.any(table[0] <= 0) or np.any(table[3] < 0):
            raise ConfigError("the wave components must be finite, with omega_rad_s > 0 and amplitude_m >= 0")
        ramp = table[5]
        if np.any(ramp != ramp[0]) or ramp[0] < 0:
            raise ConfigError(f"the wave components' ramp_s must be one value >= 0, got {np.unique(ramp)}")
        return cls(*(table[i].copy() for i in range(5)), ramp_s=float(ramp[0]))

    @property
    def n_components(self) -> int:
        """Number of components K."""
        return int(self.omega_rad_s.size)

    def energy_outside(self, omega_min_rad_s: float, omega_max_rad_s: float) -> float:
        """Fraction of the variance sum a^2/2 in components with omega outside [omega_min, omega_max] (0 if none)."""
        var = 0.5 * self.amplitude_m**2
        total = float(np.sum(var))
        if total == 0.0:
            return 0.0
        out = (self.omega_rad_s < omega_min_rad_s * (1 - 1e-12)) | (self.omega_rad_s > omega_max_rad_s * (1 + 1e-12))
        return float(np.sum(var[out]) / total)

    @classmethod
    def regular(cls, omega_rad_s: float, amplitude_m: float, direction_rad: float, phase_rad: float = 0.0,
                gravity_m_s2: float = STANDARD_GRAVITY_M_S2, ramp_s: float = 0.0) -> SeaComponents:
        """One deep-water component: a regular wave."""
        return cls(np.array([omega_rad_s], float), wavenumber(np.array([omega_rad_s], float), math.inf, gravity_m_s2),
                   np.array([direction_rad], float), np.array([amplitude_m], float), np.array([phase_rad], float),
                   ramp_s=float(ramp_s))


class HarmonicSum:
    """z(t) = r(t) Re sum_j P_j e^{i omega_j t} for fixed complex 6-vectors P_j = Z_j a_j e^{i eps_j}.

    Parameters
    ----------
    sea : SeaComponents
        Frequencies, amplitudes, phases and ramp.
    per_metre : array_like (K, 6) complex
        Z_j, the complex amplitude per metre of wave amplitude of each component.
    """

    def __init__(self, sea: SeaComponents, per_metre: ArrayLike) -> None:
        z = np.asarray(per_metre, dtype=complex)
        k = sea.n_components
        if z.shape != (k, 6):
            raise ValueError(f"per_metre must have shape ({k}, 6), got {z.shape}")
        p = z * (sea.amplitude_m * np.exp(1j * sea.phase_rad))[:, None]  # (K, 6)
        iw = 1j * sea.omega_rad_s[:, None]
        # Rows 0..5: z, 6..11: dz/dt, 12..17: d2z/dt2 (before the ramp), each Re(Q) c - Im(Q) s.
        q = np.concatenate([p, iw * p, iw * iw * p], axis=1).T  # (18, K)
        self._matrix = np.ascontiguousarray(np.hstack([q.real, -q.imag]))  # (18, 2K)
        self._omega = np.ascontiguousarray(sea.omega_rad_s, dtype=float)
        self._phase = np.empty(k)
        self._trig = np.empty(2 * k)
        self._out = np.empty(18)
        self.ramp_s = float(sea.ramp_s)
        self.n_components = k

    def _evaluate(self, t_s: float, rows: int) -> np.ndarray:
        k = self.n_components
        np.multiply(self._omega, t_s, out=self._phase)
        np.cos(self._phase, out=self._trig[:k])
        np.sin(self._phase, out=self._trig[k:])
        np.matmul(self._matrix[:rows], self._trig, out=self._out[:rows])
        return self._out[:rows]

    def value(self, t_s: float) -> np.ndarray:
        """z(t), shape (6,) (a new array)."""
        z = self._evaluate(t_s, 6).copy()
        if self.ramp_s > 0.0 and t_s < self.ramp_s:
            z *= float(ramp_factor(t_s, self.ramp_s)[0])
        return z

    def with_rates(self, t_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """z, dz/dt and d2z/dt2 at t, each shape (6,) (new arrays); the ramp by the product rule."""
        out = self._evaluate(t_s, 18)
        z, dz, ddz = out[0:6].copy(), out[6:12].copy(), out[12:18].copy()
        if self.ramp_s > 0.0 and t_s < self.ramp_s:
            r, r_dot, r_ddot = _ramp_with_second_derivative(t_s, self.ramp_s)
            ddz = r * ddz + 2.0 * r_dot * dz + r_ddot * z
            dz = r * dz + r_dot * z
            z = r * z
        return z, dz, ddz


def _ramp_with_second_derivative(t_s: float, ramp_s: float) -> tuple[float, float, float]:
    """r, dr/dt (``ramp.ramp_factor``) and d2r/dt2 = 0.5 (pi/T)^2 cos(pi t/T) inside the ramp."""
    r, r_dot = (float(v) for v in ramp_factor(t_s, ramp_s))
    if not 0.0 < t_s < ramp_s:
        return r, r_dot, 0.0
    w = np.pi / ramp_s
    return r, r_dot, float(0.5 * w * w * np.cos(w * t_s))
