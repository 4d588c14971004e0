"""Smooth motion limiters: identity below a knee, a tanh saturation above it.

``soft_limit(x, L)`` equals ``x`` for ``|x| <= knee L`` and approaches ``+-L``, never
beyond; value and slope are continuous at the knee, so a limited reference
never asks the platform for a step in velocity. :class:`WorkspaceLimit` applies it to a whole
pose, in the legs' stroke.
"""

from __future__ import annotations

import numpy as np

from shipvib_platform.geometry import HexapodGeometry
from shipvib_platform.kinematics import inverse_kinematics


def soft_limit(x: np.ndarray, limit: np.ndarray, knee: float = 0.8) -> np.ndarray:
    """Limit ``x`` to ``[-limit, limit]`` (same unit as ``x``).

    Parameters
    ----------
    x : array_like
        Signal.
    limit : array_like
        Positive bound per element (broadcast with ``x``).
    knee : float
        Fraction of ``limit`` up to which ``x`` passes unchanged, in (0, 1).

    """
    x = np.asarray(x, dtype=float)
    limit = np.asarray(limit, dtype=float)
    start = knee * limit
    band = limit - start
    excess = np.abs(x) - start
    limited = np.sign(x) * (start + band * np.tanh(excess / band))
    return np.where(excess > 0.0, limited, x)


class WorkspaceLimit:
    """A soft limit in the platform's workspace: a pose offset scaled so its legs follow :func:`soft_limit`.

    The *usage* of a pose is its largest leg excursion from mid stroke over the half stroke left
    inside the margins, ``max_i |l_i - l_mid| / ((high - low) / 2)``: 0 at the neutral pose (every
    leg at mid stroke), 1 on the margins. A pose offset q (from neutral) whose usage u exceeds
    ``knee`` is scaled by the factor s with usage(s q) = soft_limit(u, 1, knee) < 1: the whole offset,
    every axis alike, so the motion keeps its direction and shape while it nears the margins
    smoothly (s is a continuous function of q). Usage is nearly proportional to s for the offsets
    of the workspace, so a fixed-point iteration s <- s target / usage(s q) finds s in a few steps.

    Parameters
    ----------
    geometry : HexapodGeometry
        The platform.
    low_m, high_m : m
        The leg lengths of the margins.
    knee : -
        Usage up to which an offset passes unchanged, in (0, 1).
    """

    ITERATIONS = 4

    def __init__(self, geometry: HexapodGeometry, low_m: float, high_m: float, knee: float) -> None:
        self.geometry = geometry
        self._mid, self._half = 0.5 * (low_m + high_m), 0.5 * (high_m - low_m)
        self._neutral = geometry.neutral_pose
        self.knee = knee

    def legs_m(self, offset: np.ndarray) -> np.ndarray:
        """The leg lengths [m] of the pose neutral + ``offset`` (6,) [m, rad] (seed eq. (16))."""
        pose = self._neutral + offset
        return inverse_kinematics(self.geometry, pose[:3], pose[3:])

    def usage(self, offset: np.ndarray, legs_m: np.ndarray | None = None) -> float:
        """The usage of the pose neutral + ``offset`` (6,) [m, rad] (``legs_m``: its legs, if known)."""
        legs = self.legs_m(offset) if legs_m is None else legs_m
        return float(np.abs(legs - self._mid).max() / self._half)

    def apply(self, offset: np.ndarray) -> tuple[np.ndarray, float, np.ndarray | None]:
        """The limited offset, its scale factor s in (0, 1] (1: passed unchanged) and, when passed, its legs [m]."""
        legs = self.legs_m(offset)
        usage = self.usage(offset, legs)
        if usage <= self.knee:
            return offset, 1.0, legs
        target = float(soft_limit(usage, 1.0, self.knee))
        scale = target / usage
        for _ in range(self.ITERATIONS):
            scale *= target / self.usage(scale * offset)
        return scale * offset, scale, None
