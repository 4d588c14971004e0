"""Engage and park: how a motion system enters its motion from neutral and returns to it.

A real motion system never starts in the middle of a motion, nor stops there: it *engages*
(from the neutral pose at rest, it blends into the commanded motion) and *parks* (it blends
back to neutral and comes to rest). Both use one blend, the quintic smoother step

    s(u) = 10 u^3 - 15 u^4 + 6 u^5,   u in [0, 1]

(Perlin 2002), whose first and second derivatives vanish at both ends: a pose
``neutral + s(u) (motion - neutral)`` starts and ends with zero velocity and zero
acceleration whatever the motion's own rate, and its velocity and acceleration never jump.

- :class:`EngagePark` weights a run's motion: up over ``engage_s`` after the first sample,
  down over ``park_s`` before the last; the weight is the product of the two ramps, so it is
  smooth even when a short run overlaps them.
- :class:`ParkTrajectory` parks from wherever the platform is, moving at whatever rate: the
  pose keeps its rate at the start (the rate decays with the time constant ``coast_s``, so
  the coast adds at most ``rate * coast_s``) while the same blend takes it down to neutral.
  The plant uses it when its set-points stop.
"""

from __future__ import annotations

import math

import numpy as np


def smoother_step(u: float) -> float:
    """The quintic blend s(u) (module docstring): 0 for u <= 0, 1 for u >= 1, C2 in between."""
    u = min(max(u, 0.0), 1.0)
    return u * u * u * (10.0 + u * (-15.0 + 6.0 * u))


class EngagePark:
    """The engage/park weight of a run whose samples lie in [t_first, t_first + span_s].

    Parameters
    ----------
    engage_s, park_s : s
        Length of the engage ramp after the first sample and of the park ramp before the last
        (0: none).
    span_s : s
        Time from the first sample to the last (the run's end).
    """

    def __init__(self, engage_s: float, park_s: float, span_s: float) -> None:
        self.engage_s, self.park_s, self.span_s = engage_s, park_s, span_s

    def weight(self, t_s: float) -> float:
        """The weight at ``t_s`` after the first sample, 0 (neutral) .. 1 (the motion)."""
        up = smoother_step(t_s / self.engage_s) if self.engage_s > 0.0 else 1.0
        down = smoother_step((self.span_s - t_s) / self.park_s) if self.park_s > 0.0 else 1.0
        return up * down


class ParkTrajectory:
    """From a pose moving at a rate to the neutral pose at rest, over ``park_s``.

    ``pose(t) = n + (1 - s(t / park_s)) (p0 + r0 coast_s (1 - exp(-t / coast_s)) - n)`` for ``t`` from
    the start: position and rate are continuous at the start, and the pose is ``n`` at rest from
    ``park_s`` on.

    Parameters
    ----------
    start_pose, start_rate : (6,)
        Pose [m, rad] and its rate [m/s, rad/s] at the start.
    neutral_pose : (6,)
        Where it ends [m, rad].
    park_s, coast_s : s
        Length of the park (> 0) and decay time of the start rate (> 0).
    """

    def __init__(self, start_pose: np.ndarray, start_rate: np.ndarray, neutral_pose: np.ndarray,
                 park_s: float, coast_s: float = 0.2) -> None:
        if not (park_s > 0.0 and coast_s > 0.0):
            raise ValueError(f"park_s and coast_s must be > 0 s, got {park_s!r}, {coast_s!r}")
        self._start = np.array(start_pose, dtype=float)
        self._rate = np.array(start_rate, dtype=float)
        self._neutral = np.array(neutral_pose, dtype=float)
        self.park_s, self.coast_s = park_s, coast_s

    def pose(self, t_s: float) -> np.ndarray:
        """The pose [m, rad] at ``t_s`` after the start (the neutral pose from ``park_s`` on)."""
        coast = self.coast_s * (1.0 - math.exp(-max(t_s, 0.0) / self.coast_s))
        return self._neutral + (1.0 - smoother_step(t_s / self.park_s)) * (
            self._start + coast * self._rate - self._neutral)
