"""Linear (Airy) dispersion relation: wave number from angular frequency and depth."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from shipvib_common.constants import STANDARD_GRAVITY_M_S2 as GRAVITY_M_S2

_MAX_NEWTON_STEPS = 30


def wavenumber(omega_rad_s: ArrayLike, depth_m: float = math.inf, g_m_s2: float = GRAVITY_M_S2) -> np.ndarray:
    """Wave number k [rad/m] solving omega^2 = g k tanh(k h).

    Parameters
    ----------
    omega_rad_s : array_like
        Angular frequency [rad/s], >= 0.
    depth_m : float
        Water depth h [m], > 0; ``math.inf`` (default) gives deep water k = omega^2 / g.
    g_m_s2 : float
        Gravitational acceleration [m/s^2].

    Returns
    -------
    ndarray
        Wave number [rad/m], same shape as ``omega_rad_s``.
    """
    omega = np.asarray(omega_rad_s, dtype=float)
    if np.any(omega < 0.0) or not np.all(np.isfinite(omega)):
        raise ValueError("omega_rad_s must be finite and >= 0 rad/s")
    if not depth_m > 0.0:
        raise ValueError(f"depth_m must be in (0, inf] m, got {depth_m}")
    k_deep = omega**2 / g_m_s2  # deep-water limit of omega^2 = g k tanh(kh) (DNV-RP-C205 2010, sec. 3.2.2)
    if math.isinf(depth_m):
        return k_deep
    h = depth_m
    # Explicit start value (Fenton & McKee 1990, Coastal Eng. 14): kh ~ k0h coth((k0h)^(3/4))^(2/3)
    k0h = k_deep * h
    with np.errstate(divide="ignore", invalid="ignore"):
        kh = np.where(k0h > 0.0, k0h / np.tanh(k0h**0.75) ** (2.0 / 3.0), 0.0)
    # Newton on F(kh) = kh tanh(kh) - k0h = 0, i.e. omega^2 = g k tanh(kh) (DNV-RP-C205 2010, sec. 3.2.2)
    for _ in range(_MAX_NEWTON_STEPS):
        t = np.tanh(kh)
        f = kh * t - k0h
        df = t + kh * (1.0 - t * t)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.where(df > 0.0, f / df, 0.0)
        kh = kh - step
        if np.all(np.abs(step) <= 1e-15 * np.maximum(kh, 1e-300)):
            break
    return kh / h
