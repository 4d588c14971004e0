"""A set of harmonic wave components and their superposition (direct sum, FFT, point evaluator).

Seed eq. (1), with the amplitude typo fixed (a_i = sqrt(2 S(omega_i) d_omega), so that the
variance is sum a_i^2 / 2 = m0) and the phase written for propagation towards mu_i:

    eta(x, y, t) = sum_i a_i cos(omega_i t - k_i (x cos mu_i + y sin mu_i) + eps_i)

Two single-point time-series paths: the direct sum, and an FFT path for long records that
reproduces the direct sum of the *same* (off-grid) components to round-off (see
``WaveComponents.elevation_fft``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike
from scipy import fft as sp_fft

from shipvib_common.ramp import ramp_factor
from shipvib_waves.evaluator import PointEvaluator

_DIRECT_CHUNK = 1 << 21  # max (samples x components) per block of the direct sum


@dataclass(frozen=True)
class WaveComponents:
    """Harmonic wave components, all arrays of shape (K,).

    Attributes
    ----------
    omega_rad_s : ndarray
        Angular frequency [rad/s].
    k_rad_m : ndarray
        Wave number [rad/m] (from the dispersion relation).
    amplitude_m : ndarray
        Amplitude a_i [m].
    direction_rad : ndarray
        Propagation direction in the world frame [rad], CCW from world +x (ENU east).
    phase_rad : ndarray
        Random phase eps_i [rad].
    ramp_s : float
        Start-up ramp duration [s] applied by every evaluation path (0 = none).
    """

    omega_rad_s: np.ndarray
    k_rad_m: np.ndarray
    amplitude_m: np.ndarray
    direction_rad: np.ndarray
    phase_rad: np.ndarray
    ramp_s: float = 0.0
    info: dict = field(default_factory=dict, compare=False)

    def table(self) -> np.ndarray:
        """The (6, K) table of /waves/components, rows in ``contract.WAVE_COMPONENT_FIELDS`` order."""
        return np.vstack([self.omega_rad_s, self.k_rad_m, self.direction_rad, self.amplitude_m, self.phase_rad,
                          np.full(self.n_components, float(self.ramp_s))])

    @property
    def n_components(self) -> int:
        """Number of components K."""
        return int(self.omega_rad_s.size)

    @property
    def variance_m2(self) -> float:
        """Variance of eta, sum a_i^2 / 2 [m^2] (= m0 of the discretised spectrum)."""
        return float(0.5 * np.sum(self.amplitude_m**2))

    def phase_at(self, x_m: float = 0.0, y_m: float = 0.0) -> np.ndarray:
        """Phase eps_i - k_i (x cos mu_i + y sin mu_i) [rad] of each component at world (x, y) [m]."""
        kx = self.k_rad_m * np.cos(self.direction_rad)
        ky = self.k_rad_m * np.sin(self.direction_rad)
        return self.phase_rad - (kx * x_m + ky * y_m)

    def elevation(self, t_s: ArrayLike, x_m: float = 0.0, y_m: float = 0.0) -> np.ndarray:
        """Direct sum of seed eq. (1) at one point: eta(t) [m] for times t [s] (any shape)."""
        t = np.asarray(t_s, dtype=float)
        flat = t.reshape(-1)
        phi = self.phase_at(x_m, y_m)
        out = np.empty(flat.size)
        step = max(1, _DIRECT_CHUNK // max(1, self.n_components))
        for i in range(0, flat.size, step):
            arg = np.multiply.outer(flat[i:i + step], self.omega_rad_s)
            arg += phi
            out[i:i + step] = np.cos(arg, out=arg) @ self.amplitude_m  # seed eq. (1), corrected
        out *= ramp_factor(flat, self.ramp_s)[0]
        return out.reshape(t.shape)

    def elevation_fft(self, t0_s: float, dt_s: float, n_samples: int, x_m: float = 0.0,
                      y_m: float = 0.0) -> np.ndarray:
        """Elevation eta [m] at t_n = t0 + n dt, n = 0..n_samples-1, at one point, by FFT.

        Exact for arbitrary (off-grid) component frequencies. With an FFT length M >= 2 N,
        omega_i dt = 2 pi (m_i + f_i) / M, |f_i| <= 1/2, and nu = n - (N-1)/2,

            eta_n = Re sum_i d_i e^(2 pi i m_i n / M) e^(i z_i nu),  z_i = 2 pi f_i / M,
            d_i = a_i e^(i (phi_i + omega_i t0 + z_i (N-1)/2)),

        and the Taylor series e^(i z nu) = sum_p (i z nu)^p / p! (|z nu| <= pi/4) turns each
        order p into one inverse real FFT; the series is summed by Horner's rule until the
        truncation bound is below 1e-15 of sum |a_i|.
        """
        n = int(n_samples)
        if n <= 0:
            return np.zeros(0)
        m_len = sp_fft.next_fast_len(2 * n, real=True)
        half = m_len // 2
        q = self.omega_rad_s * dt_s * m_len / (2.0 * math.pi)
        m_bin = np.rint(q)
        frac = q - m_bin
        m_bin = np.mod(m_bin, m_len).astype(np.int64)
        nc = 0.5 * (n - 1)
        z = 2.0 * math.pi * frac / m_len
        d = self.amplitude_m * np.exp(1j * (self.phase_at(x_m, y_m) + self.omega_rad_s * t0_s + z * nc))
        # Fold bins above M/2 onto the half spectrum: Re(d e^{+i th}) = Re(conj(d) e^{-i th}).
        upper = m_bin > half
        m_bin[upper] = m_len - m_bin[upper]
        d[upper] = np.conj(d[upper])
        z[upper] = -z[upper]
        # irfft of Y gives (1/M) sum over the Hermitian extension: interior bins count twice.
        edge = (m_bin == 0) | ((m_len % 2 == 0) & (m_bin == half))
        weight = np.where(edge, 1.0, 0.5) * m_len
        r = float(np.max(np.abs(z))) * nc if self.n_components else 0.0
        n_terms, bound = 1, r  # bound = r^P / P!, the first omitted term relative to sum |a_i|
        while bound > 1e-16 and n_terms < 60:
            n_terms += 1
            bound *= r / n_terms
        nu = np.arange(n) - nc
        coef = [d * weight]
        iz = 1j * z
        for _ in range(1, n_terms):
            coef.append(coef[-1] * iz)
        acc = np.zeros(n)
        for p in range(n_terms - 1, -1, -1):
            spec = (np.bincount(m_bin, coef[p].real, half + 1)
                    + 1j * np.bincount(m_bin, coef[p].imag, half + 1))
            g_p = sp_fft.irfft(spec, m_len)[:n]
            acc *= nu
            acc /= p + 1
            acc += g_p  # Horner: sum_p nu^p / p! g_p
        t = t0_s + dt_s * np.arange(n)
        acc *= ramp_factor(t, self.ramp_s)[0]
        return acc

    def elevation_series(self, t0_s: float, dt_s: float, n_samples: int, x_m: float = 0.0,
                         y_m: float = 0.0, method: str = "auto") -> np.ndarray:
        """Elevation eta [m] at t_n = t0 + n dt at one point; method 'direct', 'fft' or 'auto'."""
        if method == "auto":
            method = "fft" if n_samples * self.n_components > 2_000_000 else "direct"
        if method == "fft":
            return self.elevation_fft(t0_s, dt_s, n_samples, x_m, y_m)
        if method == "direct":
            return self.elevation(t0_s + dt_s * np.arange(int(n_samples)), x_m, y_m)
        raise ValueError(f"method must be 'auto', 'direct' or 'fft', got {method!r}")

    def point_evaluator(self, x_m: ArrayLike, y_m: ArrayLike) -> PointEvaluator:
        """Hot-loop evaluator of (eta, eta_dot, slope_x, slope_y) at world points (x, y) [m]."""
        return PointEvaluator(self.omega_rad_s, self.k_rad_m, self.amplitude_m, self.direction_rad,
                              self.phase_rad, x_m, y_m, self.ramp_s)
