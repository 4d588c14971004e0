"""The auto mode's translation gain against an independent formulation of its definition.

The definition (workspace_gain module docstring): with q = D(g) m, D(g) = diag(g, g, g, 1, 1, 1),
the variance of leg i's excursion is s_i(g)^2 = [J D(g) M D(g) J^T]_ii, M = E[m m^T]; the gain is
the largest g in [0, max_gain] with k s_i(g) <= b for every leg, 0 where the angles alone do not
fit and no g helps. Here that is computed with plain matrix products and a root finder
(scipy.optimize.brentq), M either in closed form for a stationary set of sinusoids
(E[Re(a e^{iwt}) Re(b e^{iwt})] = Re(a conj(b)) / 2) or as the exponentially weighted mean of
the samples so far, weights exp(-(t_K - t_j) / T) normalised by their sum (the docstring's windows).

Numbers: the eMotion-1500 (seed sec. 3.3, ``geometry.emotion_1500``); the budget is half the stroke
(0.62 m) less a margin of 0.02 m, for which the examples below are built (the conditioner's default
``EnvelopeConfig`` margin is 0.05 m, a budget of 0.26 m); k = 3.5 is ``ConditionerConfig.auto_peak_factor``'s
default.
"""

import math

import numpy as np
import pytest
from scipy.optimize import brentq, minimize_scalar

from shipvib_control.workspace_gain import WorkspaceGain
from shipvib_platform.geometry import emotion_1500
from shipvib_platform.kinematics import jacobian

GEOMETRY = emotion_1500().geometry
J = jacobian(GEOMETRY, GEOMETRY.neutral_position_m, np.zeros(3))
BUDGET_M = 0.5 * GEOMETRY.stroke_m - 0.02  # 0.29 m: a 0.02 m margin (the default is 0.05), the examples' budget
K = 3.5  # ConditionerConfig.auto_peak_factor default
RATE_HZ = 100.0
DT = 1.0 / RATE_HZ


# --- the independent formulation ---------------------------------------------------------------------------------


def leg_variances(moments: np.ndarray, gain: float) -> np.ndarray:
    """s_i(g)^2, the diagonal of J D(g) M D(g) J^T (matrix products)."""
    d = np.diag([gain, gain, gain, 1.0, 1.0, 1.0])
    return np.diag(J @ d @ moments @ d @ J.T)


def excess(moments: np.ndarray, gain: float, extra=None) -> float:
    """max_i k s_i(g) - b: <= 0 where every leg's k-sigma excursion fits (``extra``: added to the variances)."""
    variances = leg_variances(moments, gain) + (0.0 if extra is None else extra(gain))
    return K * math.sqrt(max(variances.max(), 0.0)) - BUDGET_M


def reference_gain(moments: np.ndarray, max_gain: float = 1.0, extra=None) -> float:
    """The largest g in [0, max_gain] with every leg within the budget; 0 where there is none.

    s_i(g) = |M^(1/2) D(g) J_i^T| is the norm of an affine function of g, so convex; so is their
    maximum: the gains that fit form one interval, and its upper end is the root of excess(g) = 0
    above excess's minimum.
    """
    def f(g):
        return excess(moments, g, extra)

    if f(max_gain) <= 0.0:
        return max_gain
    if f(0.0) <= 0.0:
        return brentq(f, 0.0, max_gain, xtol=1e-15, rtol=4 * np.finfo(float).eps)
    lowest = minimize_scalar(f, bounds=(0.0, max_gain), method="bounded", options={"xatol": 1e-12})
    if lowest.fun > 0.0:
        return 0.0
    return brentq(f, lowest.x, max_gain, xtol=1e-15, rtol=4 * np.finfo(float).eps)


def window_moments(motion: np.ndarray, window_s: float) -> np.ndarray:
    """Exponentially weighted mean of m m^T over the samples so far, weights exp(-(t_K - t_j) / T) / sum."""
    age = (len(motion) - 1 - np.arange(len(motion))) * DT
    weights = np.exp(-age / window_s)
    return (motion.T * weights) @ motion / weights.sum()


def sinusoids(t: np.ndarray, phasors: dict) -> np.ndarray:
    """m(t) = sum over frequencies f of Re(c_f e^{i 2 pi f t}), c_f in C^6 ({f: c_f})."""
    return sum(np.real(np.outer(np.exp(2j * np.pi * f * t), c)) for f, c in phasors.items())


def stationary_moments(phasors: dict) -> np.ndarray:
    """E[m m^T] of distinct-frequency sinusoids: sum of Re(c_f c_f^H) / 2."""
    return sum(0.5 * np.real(np.outer(c, np.conj(c))) for c in phasors.values())


def ripple_bound(phasors: dict, window_s: float, samples: int) -> np.ndarray:
    """|window estimate - E[m m^T]| entry by entry, at most: the oscillating terms of m m^T through the window.

    m m^T = 1/2 sum_{f,g} Re(c_f c_g^H e^{i(w_f - w_g)t} + c_f c_g^T e^{i(w_f + w_g)t}); each term at
    frequency nu != 0 reaches the normalised window attenuated to |sum_n r^n e^{-i nu n dt}| / sum_n r^n,
    r = exp(-dt / T) (computed exactly over the samples so far).
    """
    n = np.arange(samples)
    weights = np.exp(-n * DT / window_s)

    def attenuation(nu):
        return abs(np.sum(weights * np.exp(-1j * 2 * np.pi * nu * n * DT))) / weights.sum()

    bound = np.zeros((6, 6))
    for f, cf in phasors.items():
        for g, cg in phasors.items():
            size = np.outer(np.abs(cf), np.abs(cg))
            bound += 0.5 * size * attenuation(f + g)
            if f != g:
                bound += 0.5 * size * attenuation(f - g)
    return bound


def run_gain(motion: np.ndarray, attack_s: float, release_s: float, max_gain: float = 1.0) -> np.ndarray:
    """The moments' gain (before the peak hold and the smoothing lags, tested on their own below) at every sample."""
    gain = WorkspaceGain(J, BUDGET_M, K, attack_s, release_s, RATE_HZ, max_gain)
    return np.array([gain.moment_gain(m) for m in motion])


# A beam sea: sway and roll at one frequency and correlated (the cross term B_i), heave with pitch at
# another, surge and yaw at their own. The frequencies are well apart so the window's ripple is small.
PHASORS = {
    0.6: np.array([0, 1.0 * np.exp(0.5j), 0, 0.05, 0, 0]),
    1.5: np.array([0, 0, 2.0, 0, 0.03 * np.exp(1.2j), 0]),
    2.3: np.array([0.8j, 0, 0, 0, 0, 0]),
    3.1: np.array([0, 0, 0, 0, 0, 0.04 * np.exp(-0.7j)]),
}


def test_the_gain_is_the_largest_that_fits_the_stationary_motion():
    attack_s, release_s, samples = 30.0, 120.0, 12_000
    t = np.arange(samples) * DT
    gains = run_gain(sinusoids(t, PHASORS), attack_s, release_s)
    moments = stationary_moments(PHASORS)
    expected = reference_gain(moments)
    assert 0.02 < expected < 0.5  # the translations are scaled down: the test is not at a clip
    # each window's estimate differs from E[m m^T] by its ripple at most; the gain then lies between the
    # gains of the variances plus and minus that ripple (the gain decreases as any variance grows)
    brackets = []
    for window in (attack_s, release_s):
        ripple = ripple_bound(PHASORS, window, samples) + 1e-15

        def spread(g, ripple=ripple):
            u = np.abs(J @ np.diag([g, g, g, 1.0, 1.0, 1.0]))
            return np.diag(u @ ripple @ u.T)

        brackets.append((reference_gain(moments, extra=spread),
                         reference_gain(moments, extra=lambda g, s=spread: -s(g))))
    low, high = min(b[0] for b in brackets), min(b[1] for b in brackets)
    assert low <= expected <= high and (high - low) < 0.02 * expected  # a sharp comparison
    assert low <= gains[-1] <= high, (gains[-1], low, expected, high)


@pytest.mark.parametrize("checkpoint", [1, 2, 10, 100, 1_000, 6_000])
def test_the_gain_is_the_windows_gain_at_every_stage_of_filling(checkpoint):
    # Before the windows have filled the estimate is the weighted mean of the samples seen (the start-up
    # correction); the gain is the smaller of the two windows' gains. Motion: the sinusoids plus noise.
    attack_s, release_s = 5.0, 50.0
    t = np.arange(checkpoint) * DT
    motion = sinusoids(t, PHASORS) + np.random.default_rng(7).normal(0.0, [0.3, 0.3, 0.3, 0.02, 0.02, 0.02],
                                                                    (checkpoint, 6))
    gain = run_gain(motion, attack_s, release_s)[-1]
    expected = min(reference_gain(window_moments(motion, attack_s)), reference_gain(window_moments(motion, release_s)))
    assert gain == pytest.approx(expected, rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("max_gain", [1.0, 0.7])
def test_no_motion_gives_the_largest_gain(max_gain):
    gains = run_gain(np.zeros((500, 6)), 5.0, 50.0, max_gain)
    np.testing.assert_array_equal(gains, max_gain)


def _roll_limit_rad() -> float:
    """Amplitude of a roll sinusoid whose worst leg's k-sigma excursion is the budget: k |J_roll| A / sqrt 2 = b."""
    return math.sqrt(2.0) * BUDGET_M / (K * np.abs(J[:, 3]).max())


@pytest.mark.parametrize("translation", [False, True])
def test_angles_alone_beyond_the_budget_give_zero(translation):
    # A roll sinusoid 5 % beyond the amplitude whose k-sigma leg excursion is the budget, alone or with
    # heave and surge at other frequencies (uncorrelated: B_i = 0, no gain can help). Windows of 20 s
    # against a 1 Hz roll: ripple of the estimate ~ 1 / (2 pi 2 Hz 20 s) < 0.5 %.
    t = np.arange(6_000) * DT
    phasors = {1.0: np.array([0, 0, 0, 1.05 * _roll_limit_rad(), 0, 0])}
    if translation:
        phasors[1.7] = np.array([0.5, 0, 1.0, 0, 0, 0])
    moments = stationary_moments(phasors)
    assert reference_gain(moments) == 0.0
    gains = run_gain(sinusoids(t, phasors), 20.0, 20.0)
    np.testing.assert_array_equal(gains[-2_000:], 0.0)
    # 5 % below that amplitude, the angles fit and the translations get the rest of the budget
    phasors[1.0] = phasors[1.0] * 0.95 / 1.05
    gains = run_gain(sinusoids(t, phasors), 20.0, 20.0)
    expected = reference_gain(stationary_moments(phasors))
    assert gains[-1] > 0.0 and expected > 0.0
    assert gains[-1] == pytest.approx(expected, rel=0.02)


# Rank-one motions m(t) = sqrt(2) m0 sin(2 pi t) (M = m0 m0^T) with translations correlated to the
# angles, so that leg i's excursion is g J_i,t . t0 + J_i,a . a0: each leg fits on an interval of g.
# m0 were searched for with these intervals and the properties claimed are asserted below.
RESCUED = [0.1159, -0.0224, -0.0444, -0.0472, 0.039, 0.0825]  # legs fit together for g in [0.226, 0.690]
CONFLICTING = [-0.05, 0.005, 0.015, -0.024, -0.087, -0.05]  # leg 3 needs g >= 0.77, leg 6 g <= 0.11
OUT_OF_RANGE = [0.0058, 0.0279, 0.0041, -0.0545, 0.0676, 0.0476]  # all fit only for g in [1.85, 2.90]


def _fit_interval(m0: np.ndarray, gains: np.ndarray) -> np.ndarray:
    """Which gains of a grid fit every leg of the rank-one motion m0 (M = m0 m0^T)."""
    return np.array([excess(np.outer(m0, m0), g) <= 0.0 for g in gains])


def _rank_one_run(m0: np.ndarray) -> np.ndarray:
    t = np.arange(6_000) * DT
    return run_gain(math.sqrt(2.0) * np.outer(np.sin(2 * np.pi * t), m0), 20.0, 20.0)


def test_correlated_translations_that_rescue_the_angles_get_the_largest_gain_that_fits():
    m0 = np.array(RESCUED)
    grid = np.linspace(0.0, 1.0, 10_001)
    fits = _fit_interval(m0, grid)
    assert not fits[0] and fits.any()  # the angles alone do not fit; some translation gain does
    expected = reference_gain(np.outer(m0, m0))
    assert expected == pytest.approx(grid[fits].max(), abs=1e-4)
    assert _rank_one_run(m0)[-1] == pytest.approx(expected, rel=0.01)  # window ripple < 0.5 %


@pytest.mark.parametrize("m0", [CONFLICTING, OUT_OF_RANGE], ids=["conflicting-legs", "beyond-max-gain"])
def test_no_gain_in_range_fits_gives_zero(m0):
    # "Where the angles alone do not fit (C_i > (b/k)^2 and no g helps), g is 0" (module docstring).
    # Here the angles alone do not fit and no g in [0, max_gain] makes every leg fit: either two legs
    # need disjoint ranges of g, or only gains above max_gain would do.
    m0 = np.array(m0)
    grid = np.linspace(0.0, 1.0, 10_001)
    assert not _fit_interval(m0, grid).any()
    assert reference_gain(np.outer(m0, m0)) == 0.0
    gain = _rank_one_run(m0)[-1]
    worst = excess(np.outer(m0, m0), gain) + BUDGET_M
    assert gain == 0.0, f"gain {gain:.6g}: worst leg's k-sigma excursion there {worst:.4g} m > budget {BUDGET_M:g} m"


def test_the_gain_falls_fast_when_the_sea_grows_and_recovers_slowly():
    # Heave of amplitude 1 m, then 3 m for 10 attack windows, then 1 m again. Translation only, so
    # s_i(g) = g |J_iz| sigma and the gain is b / (k |J_iz| sigma) with sigma^2 the larger of the two
    # windows' variances; each window's variance follows its exponential mean of sigma^2(t).
    # A 2.5 Hz heave keeps the ripple through the 3 s window to ~1 % (attenuation at 5 Hz).
    attack_s, release_s = 3.0, 30.0
    grow, calm, end = 6_000, 9_000, 24_000  # samples: 60 s, 90 s, 240 s
    t = np.arange(end) * DT
    amplitude = np.where((t >= grow * DT) & (t < calm * DT), 3.0, 1.0)
    motion = np.zeros((end, 6))
    motion[:, 2] = amplitude * np.sin(2 * np.pi * 2.5 * t)
    gains = run_gain(motion, attack_s, release_s)
    variance = amplitude**2 / 2
    j_z = np.abs(J[:, 2]).max()

    def predicted(k):
        return BUDGET_M / (K * j_z * math.sqrt(max(_mean(variance[:k + 1], attack_s),
                                                  _mean(variance[:k + 1], release_s))))

    g1, g3 = BUDGET_M / (K * j_z * math.sqrt(0.5)), BUDGET_M / (K * j_z * math.sqrt(4.5))
    assert g1 < 1.0  # not at the clip
    for k in (grow - 1, grow + 300, grow + 900, calm - 1, calm + 900, calm + 3_000, end - 1):
        assert gains[k] == pytest.approx(predicted(k), rel=0.02), k
    assert gains[grow - 1] == pytest.approx(g1, rel=0.02)
    # attack: within one attack window the gain has fallen more than half-way to the 3 m sea's gain
    # (1/sqrt(1 + 8 (1 - e^-1)) = 0.41 of g1), within five it is there
    assert gains[grow + round(attack_s * RATE_HZ)] < 0.45 * g1
    assert gains[grow + round(5 * attack_s * RATE_HZ)] == pytest.approx(g3, rel=0.03)
    # release: three attack windows after the calm the gain is still low (the slow window remembers the
    # big sea), and it comes back over several release windows
    assert gains[calm + round(3 * attack_s * RATE_HZ)] < 0.6 * g1
    assert gains[calm + round(release_s * RATE_HZ)] < 0.85 * g1
    assert gains[end - 1] == pytest.approx(g1, rel=0.03)
    # and, once the first attack window has passed (before, it is the mean of the few samples seen), it
    # changes smoothly: a window's variance moves by alpha (m^2 - var) per sample at most, alpha =
    # 1 - exp(-dt / T_a) = 3.3e-3, m^2 <= 9 m^2 and var >= 0.5 m^2: 5.7 % of the variance, 2.9 % of the
    # gain (~ var^-1/2) -- against the 67 % step of a gain that followed the sea at once
    assert np.abs(np.diff(gains[round(attack_s * RATE_HZ):])).max() < 0.03 * g1 * 1.01


def _mean(values: np.ndarray, window_s: float) -> float:
    age = (len(values) - 1 - np.arange(len(values))) * DT
    weights = np.exp(-age / window_s)
    return float(weights @ values / weights.sum())


def test_the_applied_gain_is_the_fitting_gain_through_two_lags_and_has_no_corner():
    # The same motion into two gains: one stepped, one asked for its fitting gain only. The applied gain is
    # the fitting gain through two first-order lags of SMOOTHING_S (exact discretisation, alpha = 1 - e^(-dt/T)),
    # filtered here independently by scipy.signal.lfilter. Heave that jumps from 0.2 m to 3 m makes the
    # fitting gain fall within a few samples; the applied one has bounded second differences (no corner).
    from scipy.signal import lfilter

    from shipvib_control.workspace_gain import SMOOTHING_S

    t = np.arange(6_000) * DT
    motion = np.zeros((t.size, 6))
    motion[:, 2] = np.where(t < 30.0, 0.2, 3.0) * np.sin(2 * np.pi * 2.5 * t)
    stepped = WorkspaceGain(J, BUDGET_M, K, 1.0, 30.0, RATE_HZ)
    fitting = WorkspaceGain(J, BUDGET_M, K, 1.0, 30.0, RATE_HZ)
    applied = np.array([stepped.step(m) for m in motion])
    target = np.array([fitting.fitting_gain(m) for m in motion])
    alpha = 1.0 - math.exp(-DT / SMOOTHING_S)
    once = lfilter([alpha], [1.0, alpha - 1.0], target)  # both lags start at 0
    twice = lfilter([alpha], [1.0, alpha - 1.0], once)
    np.testing.assert_allclose(applied, twice, rtol=0, atol=1e-12)
    # no corner: with y1 the first lag, D(D y2) = alpha (D y1 - D y2) and |D y1| = alpha |x - y1| <= alpha (gains
    # in [0, 1]), so |D^2 y2| <= 2 alpha^2 -- where the fitting gain itself jumps by more than 500 times that
    jump = np.abs(np.diff(target)).max()
    assert jump > 500 * 2 * alpha**2
    assert np.abs(np.diff(applied, 2)).max() <= 2 * alpha**2


def test_the_peak_held_gain_starts_at_zero_recovers_over_the_attack_window_and_caps_the_current_sample():
    # No motion: nothing binds, the held gain recovers from 0 as 1 - (1 - alpha)^k, alpha = 1 - e^(-dt/T_a).
    attack_s = 2.0
    gain = WorkspaceGain(J, BUDGET_M, K, attack_s, 30.0, RATE_HZ)
    held = np.array([gain.peak_gain(np.zeros(6)) for _ in range(1_000)])
    alpha = 1.0 - math.exp(-DT / attack_s)
    np.testing.assert_allclose(held, 1.0 - (1.0 - alpha) ** np.arange(1, 1_001), rtol=0, atol=1e-12)
    # A heave of 2 m: the held gain keeps the current sample's legs within peak_share (0.8) of the budget,
    # |J_iz| g z <= 0.8 b, and holds its lowest value (the peak) while it recovers only slowly.
    peak_share = gain.peak_share
    z = np.zeros(6)
    z[2] = 2.0
    capped = gain.peak_gain(z)
    assert peak_share == 0.8
    assert capped == pytest.approx(peak_share * BUDGET_M / (np.abs(J[:, 2]).max() * 2.0), rel=1e-12)
    after = gain.peak_gain(np.zeros(6))
    assert capped < after <= capped + alpha * (1.0 - capped) + 1e-15


def test_a_steady_sea_designed_for_k_sigma_leaves_the_moments_gain_in_charge():
    # A Gaussian heave (seeded), after the windows have filled: the peak hold binds on a few per cent of
    # the samples at most -- an excursion above 0.8 b = 2.8 sigma at the moments' gain is rare (a Gaussian
    # exceeds 2.8 sigma on 0.5 % of samples)
    rng = np.random.default_rng(3)
    n = 60_000
    heave = np.convolve(rng.standard_normal(n + 400), np.hanning(400), mode="valid")[:n]
    motion = np.zeros((n, 6))
    motion[:, 2] = heave / heave.std()
    gain = WorkspaceGain(J, BUDGET_M, K, 20.0, 200.0, RATE_HZ)
    both = np.array([(gain.moment_gain(m), gain.peak_gain(m)) for m in motion])[20_000:]
    assert np.mean(both[:, 1] < both[:, 0]) < 0.05
