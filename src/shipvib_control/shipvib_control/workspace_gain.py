"""The ``auto`` conditioning's translation gain: the largest that fits the stroke, from the motion so far.

The platform's legs have a stroke budget b (half the stroke, less the margin) about their mid
length. Near the neutral pose a pose offset q = [x, y, z, roll, pitch, yaw] moves leg i by
J_i q (J the leg Jacobian at neutral, ``kinematics.jacobian``). With the translations scaled by
g and the angles passed 1:1, q = D(g) m with D(g) = diag(g, g, g, 1, 1, 1) and m the washed-out
ship motion, and the variance of leg i's excursion is

    s_i(g)^2 = J_i D(g) M D(g) J_i^T = g^2 A_i + 2 g B_i + C_i,

M = E[m m^T] the motion's second moments, A_i from its translation block, C_i from its angle
block, B_i from the cross terms (sway and roll of a ship in beam seas are correlated). Each s_i^2 is
convex in g, so leg i fits on one interval of g. The gain is the largest g in [0, ``max_gain``] with
k s_i(g) <= b for every leg, the top of the legs' common interval, k = ``peak_factor``: the
excursion's k-sigma peak fits the budget (the largest of N zero-crossing cycles of a Gaussian
narrow-band process is about sqrt(2 ln N) sigma: 2.4 for 20 cycles, 3.3 for 250; Longuet-Higgins
1952). Where no g in [0, ``max_gain``] fits every leg (the angles alone do not fit, and no translation
helps), g is 0: the translations stop and the angles' peaks are left to the soft limit and the envelope.

M is estimated from the motion so far twice, with exponential windows of ``attack_s`` and
``release_s`` (each divided by its weight so far, 1 - (1 - alpha)^k, so that before a window has
filled it is the mean of the samples seen rather than biased towards zero), and the gain is the
smaller of the two: it falls as fast as the sea grows and
recovers slowly when it calms, so it changes smoothly (no step in the reference) and a passing
lull does not let it overshoot. A sea that is still building (the sea's ramp, the first minute of a
record) is not known yet from its moments: so the gain is also at most the *peak-held* gain, the
largest that keeps the current sample's leg excursions within ``peak_share`` of the budget, held at
its lowest and recovering towards ``max_gain`` over ``attack_s``, from 0 at the start: the gain grows
as the motion becomes known (63 % of ``max_gain`` after ``attack_s``, if nothing else binds). In a
steady sea designed for k sigma it rarely binds (a 2.8 sigma excursion); while the motion grows it
lowers the gain at once. The gain
that fits can still jump (the legs' common interval opens
or closes as the estimates move), so the gain applied is that one through two first-order lags of
``SMOOTHING_S`` each: it has no corner, and the reference g m, whose acceleration has a term
g'' m, stays smooth when the ship moves metres. Peaks beyond k sigma and the nonlinearity of the
kinematics are left to the soft limits and the envelope.
"""

from __future__ import annotations

import math

import numpy as np

#: Time constant of each of the two lags that smooth the gain [s].
SMOOTHING_S = 1.0


def _top_of_common_interval(low: np.ndarray, high: np.ndarray, max_gain: float) -> np.ndarray:
    """The largest g in [0, max_gain] inside every leg's interval [low_i, high_i] (last axis), else 0."""
    top = np.minimum(high.min(axis=-1), max_gain)
    return np.where(top >= np.maximum(low.max(axis=-1), 0.0), top, 0.0)


class WorkspaceGain:
    """Per-sample translation gain (module docstring).

    Parameters
    ----------
    jacobian : (6, 6)
        Leg Jacobian at the neutral pose (rows legs, columns x, y, z, roll, pitch, yaw).
    budget_m : m
        Excursion each leg may use about its mid length.
    peak_factor : -
        k: peaks of k standard deviations must fit.
    attack_s, release_s : s
        Windows of the fast and the slow estimate of the motion's second moments.
    sample_rate_hz : Hz
        Rate of :meth:`step`.
    max_gain : -
        The largest gain (1: translations 1:1).
    peak_share : -
        The share of the budget a sample's own leg excursions may use at the peak-held gain (the
        conditioner passes its ``knee``, where its workspace soft limit starts).
    """

    def __init__(self, jacobian: np.ndarray, budget_m: float, peak_factor: float, attack_s: float,
                 release_s: float, sample_rate_hz: float, max_gain: float = 1.0, peak_share: float = 0.8) -> None:
        self._jacobian = np.asarray(jacobian, dtype=float)
        self._bound = (budget_m / peak_factor) ** 2
        dt = 1.0 / sample_rate_hz
        self._forget = np.array([1.0 - math.exp(-dt / attack_s), 1.0 - math.exp(-dt / release_s)])[:, None, None]
        self._moments = np.zeros((2, 6, 6))
        self._weight = np.zeros((2, 1, 1))  # the windows' weight so far, for the start-up correction
        self._smoothing = 1.0 - math.exp(-dt / SMOOTHING_S)
        self._lags = [0.0, 0.0]
        self._budget = budget_m
        self._held = 0.0  # the peak-held gain of the current samples: nothing is known of the motion at the start
        self._recover = float(self._forget[0, 0, 0])  # the held gain recovers over the attack window
        self.max_gain = max_gain
        self.peak_share = peak_share

    def fitting_gain(self, motion: np.ndarray) -> float:
        """Take one sample of the washed-out motion (6,) [m, rad]; the gain that fits it and the moments so far [-]."""
        return min(self.moment_gain(motion), self.peak_gain(motion))

    def peak_gain(self, motion: np.ndarray) -> float:
        """The peak-held gain that keeps this sample's legs within ``peak_share`` of the budget (module docstring)."""
        excursion = self.peak_share * self._budget
        moved = self._jacobian[:, :3] @ motion[:3]  # leg i's excursion is g moved_i + fixed_i
        fixed = self._jacobian[:, 3:] @ motion[3:]
        with np.errstate(divide="ignore", invalid="ignore"):
            ends = np.sort(np.stack([(-excursion - fixed) / moved, (excursion - fixed) / moved]), axis=0)
        free = moved == 0.0
        fits_anyway = np.abs(fixed) <= excursion
        low = np.where(free, np.where(fits_anyway, -np.inf, np.inf), ends[0])
        high = np.where(free, np.where(fits_anyway, np.inf, -np.inf), ends[1])
        now = float(_top_of_common_interval(low, high, self.max_gain))
        self._held = min(now, self._held + self._recover * (self.max_gain - self._held))
        return self._held

    def moment_gain(self, motion: np.ndarray) -> float:
        """The gain whose k-sigma leg excursions fit the budget, for the moments so far with this sample."""
        self._moments += self._forget * (np.outer(motion, motion) - self._moments)
        self._weight += self._forget * (1.0 - self._weight)
        translation, angle = self._jacobian[:, :3], self._jacobian[:, 3:]
        m = self._moments / self._weight
        a = np.einsum("ij,ejk,ik->ei", translation, m[:, :3, :3], translation)
        b = np.einsum("ij,ejk,ik->ei", translation, m[:, :3, 3:], angle)
        c = np.einsum("ij,ejk,ik->ei", angle, m[:, 3:, 3:], angle)
        # each leg fits on an interval of g (s_i^2 is convex in g): its roots, or every g when the
        # translations do not move it; the gain is the top of the legs' common interval within [0, max_gain]
        with np.errstate(divide="ignore", invalid="ignore"):
            discriminant = b * b - a * (c - self._bound)
            half_width = np.sqrt(discriminant)
            moved = a > 0.0
            low = np.where(moved, (-b - half_width) / a, np.where(c <= self._bound, -np.inf, np.inf))
            high = np.where(moved, (-b + half_width) / a, np.where(c <= self._bound, np.inf, -np.inf))
        fits = ~(moved & (discriminant < 0.0))
        low, high = np.where(fits, low, np.inf), np.where(fits, high, -np.inf)
        return float(_top_of_common_interval(low, high, self.max_gain).min())  # each window's, the smaller

    def step(self, motion: np.ndarray) -> float:
        """Take one sample of the washed-out motion (6,) [m, rad]; the gain for it, the fitting gain smoothed [-]."""
        self._lags[0] += self._smoothing * (self.fitting_gain(motion) - self._lags[0])
        self._lags[1] += self._smoothing * (self._lags[0] - self._lags[1])
        return self._lags[1]
