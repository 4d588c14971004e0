"""Start-up ramp: a smooth factor r(t) rising from 0 at t = 0 to 1 at t = ramp_s."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike


def ramp_factor(t_s: ArrayLike, ramp_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Ramp r(t) = 0.5 (1 - cos(pi t / ramp_s)) on [0, ramp_s], 0 before, 1 after; and dr/dt.

    Parameters
    ----------
    t_s : array_like
        Time [s].
    ramp_s : float
        Ramp duration [s]; 0 means no ramp (r = 1 everywhere).

    Returns
    -------
    r : ndarray
        Ramp factor [-].
    r_dot : ndarray
        Its time derivative [1/s]: 0.5 pi/ramp_s sin(pi t/ramp_s) inside the ramp, 0 outside.
    """
    t = np.asarray(t_s, dtype=float)
    if ramp_s <= 0.0:
        return np.ones_like(t), np.zeros_like(t)
    x = np.clip(t / ramp_s, 0.0, 1.0)
    r = 0.5 * (1.0 - np.cos(math.pi * x))  # raised-cosine ramp, C1-continuous at both ends
    inside = (t > 0.0) & (t < ramp_s)
    r_dot = np.where(inside, 0.5 * math.pi / ramp_s * np.sin(math.pi * x), 0.0)
    return r, r_dot
