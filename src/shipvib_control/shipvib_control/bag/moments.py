"""Statistics of signals that arrive in chunks, in constant memory: co-moments and continuous angles.

:class:`CoMoments` keeps, for groups of paired series, the count, the means and the co-moment
matrix (sums of products of deviations from the mean). Each chunk's own moments are merged into
the running ones with the pairwise update of Chan, Golub and LeVeque ("Algorithms for computing
the sample variance: analysis and recommendations", The American Statistician 37(3), 1983,
pp. 242-247), the chunk form of Welford's update: no sum of squares of raw values is ever formed,
so a large mean does not cancel the variance out. The values are first shifted by the first
sample (the paper's "shifted data"), which is exact for values near it: a 1 mm oscillation
about 1e8 m keeps its digits, where the naive sum-of-squares form loses all of them.

:class:`AngleUnwrap` removes the 2 pi jumps of a streamed angle across chunk boundaries.
"""

from __future__ import annotations

import numpy as np


class CoMoments:
    """Count, means and co-moments of ``series`` paired series in each of ``groups`` groups.

    ``update`` takes values of shape (n, groups, series): sample i of series k of group g is
    ``values[i, g, k]``. Series of one group are paired sample by sample (e.g. per axis: the
    platform's motion, the ship's, the conditioned one). A series that holds NaN spoils only the
    moments that involve it.
    """

    def __init__(self, groups: int, series: int) -> None:
        self.n = 0
        self._shift = np.zeros((groups, series))
        self._mean = np.zeros((groups, series))  # of the shifted values
        self.comoment = np.zeros((groups, series, series))

    @property
    def mean(self) -> np.ndarray:
        """Mean of each series, shape (groups, series)."""
        return self._shift + self._mean

    def update(self, values: np.ndarray) -> None:
        """Merge the moments of a chunk of samples, shape (n, groups, series)."""
        values = np.asarray(values, dtype=float)
        n_b = values.shape[0]
        if n_b == 0:
            return
        if self.n == 0:
            self._shift = np.where(np.isfinite(values[0]), values[0], 0.0)
        values = values - self._shift
        mean_b = values.mean(axis=0)
        dev = values - mean_b
        n = self.n + n_b
        delta = mean_b - self._mean
        self.comoment += np.einsum("ngi,ngj->gij", dev, dev) + np.einsum("gi,gj->gij", delta, delta) * (
            self.n * n_b / n
        )
        self._mean += delta * (n_b / n)
        self.n = n

    def rms(self) -> np.ndarray:
        """RMS about the mean (population standard deviation) of each series, shape (groups, series)."""
        if self.n == 0:
            return np.full(self.mean.shape, np.nan)
        return np.sqrt(np.maximum(np.diagonal(self.comoment, axis1=1, axis2=2), 0.0) / self.n)

    def correlation(self, i: int, j: int) -> np.ndarray:
        """Pearson correlation of series ``i`` and ``j`` in each group (NaN where either is constant)."""
        c = self.comoment
        denominator = np.sqrt(c[:, i, i] * c[:, j, j])
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(denominator > 0.0, c[:, i, j] / np.where(denominator > 0.0, denominator, 1.0), np.nan)


class AngleUnwrap:
    """``np.unwrap`` of an angle stream, continued across chunks (each chunk of shape (n, k))."""

    def __init__(self) -> None:
        self._last: np.ndarray | None = None

    def __call__(self, angles_rad: np.ndarray) -> np.ndarray:
        """The chunk's angles made continuous with the previous chunk's last (unwrapped) value."""
        angles = np.asarray(angles_rad, dtype=float)
        if angles.shape[0] == 0:
            return angles
        if self._last is None:
            out = np.unwrap(angles, axis=0)
        else:
            out = np.unwrap(np.concatenate([self._last[None], angles]), axis=0)[1:]
        self._last = out[-1].copy()
        return out
