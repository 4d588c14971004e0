"""Hot-loop wave evaluator: elevation, its rate and slopes at a fixed set of world points.

For components a_i, omega_i, k_i, mu_i, eps_i (see ``synthesis.WaveComponents``) the field is
(seed eq. (1) with amplitude sqrt(2 S dw)):

    eta(x, y, t) = sum_i a_i cos(omega_i t - k_i (x cos mu_i + y sin mu_i) + eps_i).

With B_in = eps_i - k_i (x_n cos mu_i + y_n sin mu_i), C = a cos B, S = a sin B and
cos(A + B) = cos A cos B - sin A sin B, per step (A = omega t):

    eta     =  C c - S s                        c = cos(omega t), s = sin(omega t)
    eta_dot = -(omega S) c - (omega C) s
    eta_x   =  (k cos mu S) c + (k cos mu C) s
    eta_y   =  (k sin mu S) c + (k sin mu C) s

All four are one product of a precomputed (4 N, 2 K) matrix with [c; s].
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from shipvib_common.contract import WAVE_FIELDS
from shipvib_common.ramp import ramp_factor

#: Row order of ``PointEvaluator.evaluate``: eta [m], d(eta)/dt [m/s], d(eta)/dx [-], d(eta)/dy [-].
FIELDS = WAVE_FIELDS


class PointEvaluator:
    """Evaluate the wave field at N fixed world points (x, y) [m], ENU frame, many times.

    Parameters
    ----------
    omega_rad_s, k_rad_m, amplitude_m, direction_rad, phase_rad : array_like
        Component angular frequency [rad/s], wave number [rad/m], amplitude [m], propagation
        direction in the world frame [rad, CCW from +x] and random phase [rad], each shape (K,).
    x_m, y_m : array_like
        World coordinates of the points [m], each shape (N,).
    ramp_s : float
        Start-up ramp duration [s] (0 = none), see ``ramp.ramp_factor``.
    """

    def __init__(self, omega_rad_s: ArrayLike, k_rad_m: ArrayLike, amplitude_m: ArrayLike, direction_rad: ArrayLike,
                 phase_rad: ArrayLike, x_m: ArrayLike, y_m: ArrayLike, ramp_s: float = 0.0) -> None:
        w = np.ascontiguousarray(omega_rad_s, dtype=float)
        k = np.asarray(k_rad_m, dtype=float)
        a = np.asarray(amplitude_m, dtype=float)
        mu = np.asarray(direction_rad, dtype=float)
        eps = np.asarray(phase_rad, dtype=float)
        x = np.atleast_1d(np.asarray(x_m, dtype=float))
        y = np.atleast_1d(np.asarray(y_m, dtype=float))
        if x.shape != y.shape or x.ndim != 1:
            raise ValueError("x_m and y_m must be 1-D arrays of the same length")
        n, n_comp = x.size, w.size
        kx, ky = k * np.cos(mu), k * np.sin(mu)
        b = eps[None, :] - (x[:, None] * kx[None, :] + y[:, None] * ky[None, :])  # (N, K)
        c_mat = a * np.cos(b)
        s_mat = a * np.sin(b)
        m = np.empty((4, n, 2 * n_comp))
        m[0, :, :n_comp], m[0, :, n_comp:] = c_mat, -s_mat
        m[1, :, :n_comp], m[1, :, n_comp:] = -w * s_mat, -w * c_mat
        m[2, :, :n_comp], m[2, :, n_comp:] = kx * s_mat, kx * c_mat
        m[3, :, :n_comp], m[3, :, n_comp:] = ky * s_mat, ky * c_mat
        self._matrix = m.reshape(4 * n, 2 * n_comp)
        self._omega = w
        self._phase = np.empty(n_comp)
        self._trig = np.empty(2 * n_comp)
        self._out = np.empty((len(FIELDS), n))
        self.ramp_s = float(ramp_s)
        self.n_points = n
        self.n_components = n_comp

    def evaluate(self, t_s: float, out: np.ndarray | None = None) -> np.ndarray:
        """Field at time t [s]: array (4, N), rows in ``FIELDS`` order (eta, eta_dot, slopes).

        Without ``out`` the result is an internal buffer that the next call overwrites (copy it
        to keep it). ``out``, if given, must be a C-contiguous float64 array of shape (4, N).
        """
        if out is None:
            out = self._out
        elif out.shape != self._out.shape or out.dtype != np.float64 or not out.flags.c_contiguous:
            raise ValueError(f"out must be a C-contiguous float64 array of shape {self._out.shape}")
        n_comp = self.n_components
        np.multiply(self._omega, t_s, out=self._phase)
        np.cos(self._phase, out=self._trig[:n_comp])
        np.sin(self._phase, out=self._trig[n_comp:])
        np.matmul(self._matrix, self._trig, out=out.reshape(-1))
        if self.ramp_s > 0.0 and t_s < self.ramp_s:
            r, r_dot = (float(v) for v in ramp_factor(t_s, self.ramp_s))
            out[1] *= r  # product rule: d(r eta)/dt = r eta_dot + r_dot eta
            out[1] += r_dot * out[0]
            out[0] *= r
            out[2:] *= r
        return out
