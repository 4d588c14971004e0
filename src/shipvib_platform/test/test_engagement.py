"""Engage and park: the quintic blend, the engage/park weight and the park trajectory.

The blend is Perlin's quintic "smoother step" (K. Perlin, "Improving noise", ACM Trans. Graphics
21(3), SIGGRAPH 2002): s(u) = 10 u^3 - 15 u^4 + 6 u^5, chosen there because its first and second
derivatives vanish at u = 0 and u = 1. Differentiating by hand:

    s'(u)  = 30 u^2 (1 - u)^2                  >= 0, largest at u = 1/2: 30/16 = 1.875
    s''(u) = 60 u (1 - u) (1 - 2 u),           largest |s''| at u = (3 -+ sqrt 3)/6: 10/sqrt(3)

These closed forms are the independent reference of the finite differences below.
"""

import math

import numpy as np
import pytest

from shipvib_platform.engagement import EngagePark, ParkTrajectory, smoother_step

S1_MAX = 30.0 / 16.0  # max s'(u), at u = 1/2 (module docstring above)
S2_MAX = 10.0 / math.sqrt(3.0)  # max |s''(u)|, at u = (3 -+ sqrt 3) / 6


def _s1(u):
    return 30.0 * u * u * (1.0 - u) ** 2


def _s2(u):
    return 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u)


# --- smoother_step ----------------------------------------------------------------------------------------------


def test_smoother_step_is_0_and_1_at_and_beyond_the_ends():
    assert smoother_step(0.0) == 0.0 and smoother_step(1.0) == 1.0
    for u in (-1e9, -3.0, -1e-12):
        assert smoother_step(u) == 0.0
    for u in (1.0 + 1e-12, 2.0, 1e9):
        assert smoother_step(u) == 1.0
    assert smoother_step(0.5) == pytest.approx(0.5, abs=1e-15)  # odd symmetry about (1/2, 1/2)


def test_smoother_step_is_the_quintic_and_symmetric():
    u = np.linspace(0.0, 1.0, 1001)
    s = np.array([smoother_step(x) for x in u])
    # the expanded form sums terms up to 15 in size: round-off up to ~ 31 * 2^-52 = 7e-15
    np.testing.assert_allclose(s, 10 * u**3 - 15 * u**4 + 6 * u**5, rtol=0, atol=1e-14)
    np.testing.assert_allclose(s + s[::-1], 1.0, rtol=0, atol=1e-14)  # s(1 - u) = 1 - s(u)


def test_smoother_step_is_monotone():
    u = np.linspace(-0.5, 1.5, 200_001)
    s = np.array([smoother_step(x) for x in u])
    assert np.all(np.diff(s) >= 0.0)
    assert s.min() == 0.0 and s.max() == 1.0


def test_smoother_step_is_c2_with_zero_first_and_second_derivative_at_both_ends():
    # Central differences across each end (the clamped function on both sides): at u = 0 the
    # first difference is s(h) / 2h = 5 h^2 + O(h^3) and the second s(h) / h^2 = 10 h + O(h^2),
    # so both vanish linearly or faster with h; the same at u = 1 by symmetry.
    for h in (1e-2, 1e-3, 1e-4):
        for end in (0.0, 1.0):
            d1 = (smoother_step(end + h) - smoother_step(end - h)) / (2 * h)
            d2 = (smoother_step(end + h) - 2 * smoother_step(end) + smoother_step(end - h)) / h**2
            assert abs(d1) <= 6 * h * h
            assert abs(d2) <= 11 * h
    # In between, the finite differences are the closed-form derivatives: no jump anywhere in s, s', s''.
    h = 1e-4
    u = np.linspace(-0.2, 1.2, 1401)
    s = np.array([[smoother_step(x - h), smoother_step(x), smoother_step(x + h)] for x in u])
    d1 = (s[:, 2] - s[:, 0]) / (2 * h)
    d2 = (s[:, 2] - 2 * s[:, 1] + s[:, 0]) / h**2
    inside = np.clip(u, 0.0, 1.0)
    np.testing.assert_allclose(d1, _s1(inside), rtol=0, atol=1e-6)  # error h^2 s'''/6, |s'''| <= 60
    np.testing.assert_allclose(d2, _s2(inside), rtol=0, atol=2e-3)  # error h^2 s''''/12 + round-off / h^2
    assert np.abs(d1).max() == pytest.approx(S1_MAX, rel=1e-6)
    assert np.abs(d2).max() == pytest.approx(S2_MAX, rel=1e-3)


# --- EngagePark -------------------------------------------------------------------------------------------------


def _weights(ep: EngagePark, dt: float) -> tuple[np.ndarray, np.ndarray]:
    t = np.arange(round(ep.span_s / dt) + 1) * dt
    return t, np.array([ep.weight(x) for x in t])


def test_weight_is_0_at_the_first_and_last_sample_and_1_in_between():
    ep = EngagePark(engage_s=5.0, park_s=3.0, span_s=20.0)
    t, w = _weights(ep, 0.01)
    assert w[0] == 0.0 and ep.weight(20.0) == 0.0 and w[-1] == pytest.approx(0.0, abs=1e-12)
    full = (t >= 5.0) & (t <= 17.0 - 1e-9)
    assert np.all(w[full] == 1.0)
    assert np.all((w >= 0.0) & (w <= 1.0))
    assert np.all(np.diff(w[t <= 5.0]) >= 0.0) and np.all(np.diff(w[t >= 17.0]) <= 0.0)
    # at the middle of each ramp the weight is s(1/2) = 1/2
    assert ep.weight(2.5) == pytest.approx(0.5, abs=1e-15) and ep.weight(18.5) == pytest.approx(0.5, abs=1e-15)


def test_no_ramp_gives_weight_1():
    assert EngagePark(0.0, 0.0, 10.0).weight(0.0) == 1.0
    assert EngagePark(0.0, 0.0, 10.0).weight(10.0) == 1.0
    assert EngagePark(0.0, 2.0, 10.0).weight(0.0) == 1.0 and EngagePark(0.0, 2.0, 10.0).weight(10.0) == 0.0
    assert EngagePark(2.0, 0.0, 10.0).weight(0.0) == 0.0 and EngagePark(2.0, 0.0, 10.0).weight(10.0) == 1.0


@pytest.mark.parametrize(("engage_s", "park_s", "span_s"), [(5.0, 5.0, 20.0), (5.0, 5.0, 6.0), (5.0, 3.0, 2.0),
                                                             (1.0, 4.0, 3.0), (0.5, 0.5, 0.7)])
def test_weight_is_smooth_even_when_the_ramps_overlap(engage_s, park_s, span_s):
    # w = up * down with up = s(t / E), down = s((T - t) / P). Product rule with the bounds of s', s'':
    #   |w'|  <= S1_MAX / E + S1_MAX / P
    #   |w''| <= S2_MAX / E^2 + 2 S1_MAX^2 / (E P) + S2_MAX / P^2
    # so with step dt, no first difference exceeds |w'|max dt and no second difference |w''|max dt^2:
    # no jump in the value nor in its rate, whatever the overlap.
    dt = 1e-3
    ep = EngagePark(engage_s, park_s, span_s)
    _, w = _weights(ep, dt)
    w1_max = S1_MAX / engage_s + S1_MAX / park_s
    w2_max = S2_MAX / engage_s**2 + 2 * S1_MAX**2 / (engage_s * park_s) + S2_MAX / park_s**2
    assert w[0] == 0.0 and ep.weight(span_s) == 0.0 and w[-1] == pytest.approx(0.0, abs=1e-12)
    assert np.all((w >= 0.0) & (w <= 1.0))
    assert np.abs(np.diff(w)).max() <= w1_max * dt * (1 + 1e-9)
    assert np.abs(np.diff(w, 2)).max() <= w2_max * dt**2 * (1 + 1e-6) + 1e-15
    # and the first differences vanish at both ends like the weight's rate: O(dt^3) steps
    assert abs(w[1] - w[0]) <= 10 * (dt / engage_s) ** 3 * 1.01
    assert abs(w[-1] - w[-2]) <= 10 * (dt / park_s) ** 3 * 1.01


# --- ParkTrajectory ---------------------------------------------------------------------------------------------

START = np.array([0.12, -0.07, 1.8, 0.2, -0.15, 0.3])
RATE = np.array([0.4, -0.3, 0.5, 0.6, -0.2, 0.25])
NEUTRAL = np.array([0.0, 0.0, 1.65, 0.0, 0.0, 0.0])


def test_park_starts_at_the_start_pose_with_the_start_rate():
    park = ParkTrajectory(START, RATE, NEUTRAL, park_s=3.0, coast_s=0.2)
    np.testing.assert_array_equal(park.pose(0.0), START)
    # pose(t) = n + (1 - s(t/P)) (p0 + r0 c (1 - e^{-t/c}) - n); s(0) = s'(0) = s''(0) = 0, so
    # pose'(0) = r0 and pose''(0) = -r0 / c: the forward difference is r0 - r0 dt / (2 c) + O(dt^2).
    errors = []
    for dt in (1e-2, 5e-3, 2.5e-3, 1.25e-3):
        fd = (park.pose(dt) - park.pose(0.0)) / dt
        error = fd - RATE
        np.testing.assert_allclose(error, -RATE * dt / (2 * 0.2), rtol=0.05, atol=1e-9)
        errors.append(np.abs(error).max())
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    np.testing.assert_allclose(ratios, 2.0, rtol=0.05)  # first order in dt: the rate is continuous


def test_park_ends_at_the_neutral_pose_at_rest():
    park_s = 2.5
    park = ParkTrajectory(START, RATE, NEUTRAL, park_s=park_s, coast_s=0.2)
    for t in (park_s, park_s + 1e-9, park_s + 0.01, 10.0, 1e6):
        np.testing.assert_array_equal(park.pose(t), NEUTRAL)
    # The rate just before the end is O(dt^2) (s'(1) = 0 and the remaining offset is O(dt^3)):
    for dt in (1e-2, 1e-3):
        rate = (park.pose(park_s) - park.pose(park_s - dt)) / dt
        assert np.abs(rate).max() <= 10 * (dt / park_s) ** 3 / dt * np.abs(START + 0.2 * RATE - NEUTRAL).max()
    # The pose moves smoothly from the start to the end: no jump of the pose at any step.
    dt = 1e-3
    poses = np.array([park.pose(k * dt) for k in range(round(park_s / dt) + 200)])
    bound = np.abs(RATE).max() + S1_MAX / park_s * np.abs(START + 0.2 * RATE - NEUTRAL).max()
    assert np.abs(np.diff(poses, axis=0)).max() <= bound * dt
    # The coast adds at most rate * coast_s to the offset from neutral (module docstring).
    assert np.all(np.abs(poses - NEUTRAL) <= np.abs(START - NEUTRAL) + 0.2 * np.abs(RATE) + 1e-12)


def test_park_from_rest_is_the_blend_alone():
    park = ParkTrajectory(START, np.zeros(6), NEUTRAL, park_s=4.0)
    for t in (0.0, 0.5, 1.0, 2.0, 3.3, 4.0):
        np.testing.assert_allclose(park.pose(t), NEUTRAL + (1 - smoother_step(t / 4.0)) * (START - NEUTRAL),
                                   rtol=0, atol=1e-15)


@pytest.mark.parametrize(("park_s", "coast_s"), [(0.0, 0.2), (-1.0, 0.2), (math.nan, 0.2), (1.0, 0.0),
                                                 (1.0, -0.5), (1.0, math.nan)])
def test_park_refuses_bad_arguments(park_s, coast_s):
    with pytest.raises(ValueError, match="park_s and coast_s must be > 0 s"):
        ParkTrajectory(START, RATE, NEUTRAL, park_s=park_s, coast_s=coast_s)
