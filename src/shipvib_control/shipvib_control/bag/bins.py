"""Signals decimated into a fixed number of time bins as they stream in: what a figure draws, in constant memory.

Each bin keeps, per channel, the minimum, the maximum, the sum (for the mean) and the last value,
and the number and mean time of its samples. A plot draws the min..max band and the mean line at
the bins' mean times, so no peak is lost however long the run; a bin with no sample is not drawn.
"""

from __future__ import annotations

import numpy as np


class TimeBins:
    """``bins`` equal time bins over [start_s, end_s] of ``channels`` channels."""

    def __init__(self, start_s: float, end_s: float, channels: int, bins: int) -> None:
        if not end_s > start_s:
            raise ValueError(f"a time span needs end > start, got {start_s:g} .. {end_s:g} s")
        self.start_s, self.end_s, self.bins = float(start_s), float(end_s), int(bins)
        self.count = np.zeros(bins, dtype=np.int64)
        self._t_sum = np.zeros(bins)
        self.minimum = np.full((bins, channels), np.inf)
        self.maximum = np.full((bins, channels), -np.inf)
        self._sum = np.zeros((bins, channels))
        self.last = np.full((bins, channels), np.nan)

    def update(self, t_s: np.ndarray, values: np.ndarray) -> None:
        """Add samples in time order: times (n,) [s] and values (n, channels); those outside the span are skipped."""
        t_s = np.asarray(t_s, dtype=float)
        inside = (t_s >= self.start_s) & (t_s <= self.end_s)
        if not np.any(inside):
            return
        t_s, values = t_s[inside], np.asarray(values, dtype=float)[inside]
        index = np.minimum(((t_s - self.start_s) / (self.end_s - self.start_s) * self.bins).astype(np.int64),
                           self.bins - 1)
        starts = np.flatnonzero(np.r_[True, index[1:] != index[:-1]])  # runs of one bin (times are ordered)
        ends = np.r_[starts[1:], index.size]
        where = index[starts]
        self.count[where] += ends - starts
        self._t_sum[where] += np.add.reduceat(t_s, starts)
        self.minimum[where] = np.minimum(self.minimum[where], np.minimum.reduceat(values, starts, axis=0))
        self.maximum[where] = np.maximum(self.maximum[where], np.maximum.reduceat(values, starts, axis=0))
        self._sum[where] += np.add.reduceat(values, starts, axis=0)
        self.last[where] = values[ends - 1]

    @property
    def filled(self) -> np.ndarray:
        """Which bins hold a sample."""
        return self.count > 0

    @property
    def time_s(self) -> np.ndarray:
        """Mean time of the samples of each filled bin [s]."""
        return self._t_sum[self.filled] / self.count[self.filled]

    def mean(self) -> np.ndarray:
        """Mean of each channel in each filled bin, shape (filled bins, channels)."""
        return self._sum[self.filled] / self.count[self.filled, None]

    def band(self) -> tuple[np.ndarray, np.ndarray]:
        """Minimum and maximum of each channel in each filled bin."""
        return self.minimum[self.filled], self.maximum[self.filled]
