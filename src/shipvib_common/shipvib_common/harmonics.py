"""The complex amplitude of a steady harmonic in a record: x(t) ~ Re(Z e^{i omega t}) + c, by least squares.

With e^{i omega t} = cos + i sin, Re(Z e^{i omega t}) = Re(Z) cos(omega t) - Im(Z) sin(omega t): a linear
least-squares fit on [cos, sin, 1] gives Z (the mean c is fitted and dropped). Over whole periods of
evenly spaced samples the basis is orthogonal and the fit is the discrete Fourier coefficient.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def harmonic_amplitude(t_s: ArrayLike, x: ArrayLike, omega_rad_s: float) -> np.ndarray:
    """Z of x(t) ~ Re(Z e^{i omega t}) + c for each column of ``x`` ((n,) or (n, m)): complex, () or (m,)."""
    t = np.asarray(t_s, dtype=float)
    values = np.asarray(x, dtype=float)
    basis = np.column_stack([np.cos(omega_rad_s * t), np.sin(omega_rad_s * t), np.ones_like(t)])
    coef, *_ = np.linalg.lstsq(basis, values, rcond=None)
    return coef[0] - 1j * coef[1]
