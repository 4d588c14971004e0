"""The envelope filter: every set-point inside the stroke margins and the leg rate limits, for any input.

Reference numbers: the eMotion-1500 geometry (``geometry.emotion_1500``, seed sec. 3.3: stroke
0.62 m), the leg limits of ``ActuatorLimits`` (0.6 m/s, 10 m/s^2, actuator module docstring) and
a margin of 0.02 m chosen for the examples (the default is 0.05 m) and the default braking of
2 m/s^2 (``EnvelopeConfig``). The rates and
accelerations are recomputed here as the backward differences of the returned set-points at the
sample period, the plant's view (envelope module docstring), starting from rest at neutral.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

from shipvib_common.errors import ConfigError
from shipvib_platform.actuator import ActuatorLimits
from shipvib_platform.envelope import Envelope, EnvelopeConfig
from shipvib_platform.geometry import HexapodGeometry, emotion_1500
from shipvib_platform.kinematics import inverse_kinematics

GEOMETRY = emotion_1500().geometry
LIMITS = ActuatorLimits()
CONFIG = EnvelopeConfig(leg_margin_m=0.02)  # the examples below are built for a 0.02 m margin (default 0.05 m)
RATE_HZ = 100.0
DT = 1.0 / RATE_HZ  # the module's sample period, computed the same way (1 / rate)
NEUTRAL = np.concatenate([GEOMETRY.neutral_position_m, np.zeros(3)])
NEUTRAL_LEGS = inverse_kinematics(GEOMETRY, NEUTRAL[:3], NEUTRAL[3:])

# Round-off slack only. The brake pose is the forward kinematics of the brake legs solved to 1e-12 m
# (envelope docstring), so its set-points differ from the brake legs by at most that: 1e-12 m / dt =
# 1e-10 m/s in a rate, 1e-8 m/s^2 in an acceleration.
POSITION_SLACK_M = 1e-9
RELATIVE_SLACK = 1e-9
IK_TOLERANCE_M = 1e-9


def _envelope(config: EnvelopeConfig = CONFIG) -> Envelope:
    return Envelope(GEOMETRY, LIMITS, config, RATE_HZ)


def _run(env: Envelope, desired: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Step the envelope through desired poses (n, 6); the poses, set-points and held_back returned."""
    out = [env.step(d) for d in desired]
    return (np.array([o[0] for o in out]), np.array([o[1] for o in out]), np.array([o[2] for o in out]))


def _differences(legs: np.ndarray, before: np.ndarray = NEUTRAL_LEGS,
                 before_rate: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Backward-difference leg rates and accelerations of set-points following a state (legs, rate)."""
    rate = np.zeros(6) if before_rate is None else before_rate
    history = np.vstack([before - rate * DT, before, legs])
    rates = np.diff(history, axis=0) / DT
    return rates[1:], np.diff(rates, axis=0) / DT


def _assert_inside(env: Envelope, poses: np.ndarray, legs: np.ndarray, before: np.ndarray = NEUTRAL_LEGS,
                   before_rate: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Every set-point inside the envelope, every rate and acceleration within the limits, IK consistent."""
    assert np.all(np.isfinite(poses)) and np.all(np.isfinite(legs))
    assert legs.min() >= env.low_m - POSITION_SLACK_M, legs.min() - env.low_m
    assert legs.max() <= env.high_m + POSITION_SLACK_M, legs.max() - env.high_m
    rates, accelerations = _differences(legs, before, before_rate)
    assert np.abs(rates).max() <= LIMITS.max_velocity_m_s * (1 + RELATIVE_SLACK), np.abs(rates).max()
    assert np.abs(accelerations).max() <= LIMITS.max_acceleration_m_s2 * (1 + RELATIVE_SLACK), \
        np.abs(accelerations).max()
    np.testing.assert_allclose(inverse_kinematics(GEOMETRY, poses[:, :3], poses[:, 3:]), legs, rtol=0,
                               atol=IK_TOLERANCE_M)
    return rates, accelerations


def test_limits_and_envelope_are_the_documented_ones():
    assert EnvelopeConfig().leg_margin_m == 0.05
    env = _envelope(EnvelopeConfig())
    assert env.low_m == pytest.approx(GEOMETRY.min_leg_length_m + 0.05, abs=1e-15)
    assert env.high_m == pytest.approx(GEOMETRY.min_leg_length_m + 0.62 - 0.05, abs=1e-12)
    assert (env.max_velocity_m_s, env.max_acceleration_m_s2, env.braking_m_s2) == (0.6, 10.0, 2.0)
    np.testing.assert_array_equal(env.pose, NEUTRAL)
    np.testing.assert_allclose(env.legs_m, GEOMETRY.mid_leg_length_m, rtol=1e-14)


def test_a_path_inside_the_envelope_passes_bit_for_bit():
    # Six axes at different frequencies, starting at rest (1 - cos): legs within +-0.1 m of mid stroke,
    # leg rates below 0.2 m/s and accelerations below 1 m/s^2, far inside every check.
    t = np.arange(3000) * DT
    amplitude = np.array([0.04, -0.03, 0.05, 0.03, -0.025, 0.04])
    omega = 2 * np.pi * np.array([0.11, 0.17, 0.23, 0.13, 0.19, 0.07])
    desired = NEUTRAL + amplitude * (1 - np.cos(np.outer(t, omega)))
    env = _envelope()
    poses, legs, held_back = _run(env, desired)
    np.testing.assert_array_equal(poses, desired)
    np.testing.assert_array_equal(held_back, 0.0)
    np.testing.assert_array_equal(legs, inverse_kinematics(GEOMETRY, desired[:, :3], desired[:, 3:]))
    _assert_inside(env, poses, legs)


def _level_height_at(leg_m: float) -> float:
    """Height of the level, centred pose whose six legs have length ``leg_m`` (solved on the IK, seed eq. (16))."""
    return brentq(lambda z: inverse_kinematics(GEOMETRY, [0.0, 0.0, z], np.zeros(3))[0] - leg_m,
                  GEOMETRY.neutral_height_m, GEOMETRY.neutral_height_m + 1.0, xtol=1e-15)


def test_a_far_step_stops_at_the_margin_then_converges_without_oscillation():
    # +1 m heave: every leg would have to grow by about 1 m, beyond l_max. The reference must accelerate
    # and brake within the limits, come to rest at l_max - margin, and when the target comes back to
    # +0.1 m (inside), move there and settle without swinging about it.
    hold, settle = 300, 500
    target_far, target_near = 1.0, 0.1
    desired = np.tile(NEUTRAL, (hold + settle, 1))
    desired[:hold, 2] += target_far
    desired[hold:, 2] += target_near
    env = _envelope()
    poses, legs, held_back = _run(env, desired)
    rates, _ = _assert_inside(env, poses, legs)
    assert np.all(held_back[:hold] > 0.0)  # the far target is never reachable
    # the motion is along the straight line of the step: a level, centred pose (the FK of the brake to 1e-12)
    assert np.abs(poses[:, [0, 1, 3, 4, 5]]).max() < 1e-9
    # at rest at the margin (to the grid's resolution: 1e-6 of the ~1 m distance, refined 16-fold)
    rest = slice(hold - 100, hold)
    assert np.all(env.high_m - legs[rest] <= 1e-6)
    assert np.abs(rates[rest]).max() <= 1e-6
    assert poses[hold - 1, 2] == pytest.approx(_level_height_at(env.high_m), abs=1e-6)
    # the step back: the error in heave falls below 1e-6 m within 3 s and stays there
    error = poses[hold:, 2] - (NEUTRAL[2] + target_near)
    settled = np.flatnonzero(np.abs(error) >= 1e-6)
    first_settled = 0 if settled.size == 0 else settled[-1] + 1
    assert first_settled * DT <= 3.0, first_settled
    # no sustained oscillation: the approach changes sign at most once (one overshoot at most), and
    # any overshoot is small
    signs = np.sign(error[np.abs(error) >= 1e-9])
    assert np.count_nonzero(np.diff(signs)) <= 1
    assert error.min() >= -1e-3
    # once settled, the output is the desired pose itself, bit for bit
    np.testing.assert_array_equal(held_back[hold + first_settled + 5:], 0.0)
    np.testing.assert_array_equal(poses[-50:], desired[-50:])


def _moving_envelope() -> tuple[Envelope, np.ndarray, np.ndarray]:
    """An envelope tracking a brisk heave-and-roll motion; also its last set-points and leg rates."""
    t = np.arange(150) * DT
    desired = np.tile(NEUTRAL, (t.size, 1))
    desired[:, 2] += 0.15 * (1 - np.cos(2 * np.pi * 0.5 * t))
    desired[:, 3] += 0.1 * (1 - np.cos(2 * np.pi * 0.4 * t))
    env = _envelope()
    poses, legs, _ = _run(env, desired)
    rates, _ = _assert_inside(env, poses, legs)
    assert np.abs(rates[-1]).max() > 0.3  # moving fast when the input fails
    return env, legs[-1], rates[-1]


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_a_non_finite_desired_pose_brakes_to_rest(bad):
    env, before, before_rate = _moving_envelope()
    desired = np.tile(NEUTRAL, (60, 1))
    desired[:, 2] = bad
    desired[:, 4] = bad
    poses, legs, held_back = _run(env, desired)
    rates, _ = _assert_inside(env, poses, legs, before, before_rate)
    assert np.all(np.isfinite(held_back))
    # The brake (envelope docstring, step 2): every leg rate scaled by one factor (1 - gamma), the fastest
    # losing braking_m_s2 * dt per sample, until all stop together.
    speed = np.abs(np.vstack([before_rate, rates])).max(axis=1)
    a_b_dt = CONFIG.braking_m_s2 * DT
    np.testing.assert_allclose(speed[1:], np.maximum(speed[:-1] - a_b_dt, 0.0), rtol=0, atol=1e-8)
    moving = speed[:-1] > a_b_dt
    for previous, rate, v, v_next in zip(np.vstack([before_rate, rates])[:-1][moving], rates[moving],
                                         speed[:-1][moving], speed[1:][moving], strict=True):
        np.testing.assert_allclose(rate, previous * v_next / v, rtol=0, atol=1e-8)  # proportions kept
    stop = int(np.ceil(speed[0] / a_b_dt))
    assert np.abs(rates[stop:]).max() <= 1e-8
    # and it stays where it stopped
    np.testing.assert_allclose(poses[stop + 1:], np.tile(poses[stop], (len(poses) - stop - 1, 1)), rtol=0,
                               atol=1e-10)


def test_after_a_non_finite_burst_it_moves_on_towards_a_finite_desired_pose():
    env, before, before_rate = _moving_envelope()
    desired = np.tile(NEUTRAL, (500, 1))
    desired[:20] = np.nan
    poses, legs, held_back = _run(env, desired)
    _assert_inside(env, poses, legs, before, before_rate)
    np.testing.assert_array_equal(poses[-10:], desired[-10:])  # back at neutral, exactly the desired pose
    np.testing.assert_array_equal(held_back[-10:], 0.0)


def test_bad_configurations_name_the_parameter():
    with pytest.raises(ConfigError, match="braking_m_s2 must be at most max_acceleration_m_s2 = 10"):
        _envelope(EnvelopeConfig(braking_m_s2=10.5))
    _envelope(EnvelopeConfig(braking_m_s2=10.0))  # at the limit: accepted
    # a margin of half the stroke leaves no room: refused by the envelope for a short-stroke platform ...
    short = HexapodGeometry(stroke_m=0.1)
    with pytest.raises(ConfigError, match="leg_margin_m must be below half the stroke, 0.05 m"):
        Envelope(short, LIMITS, EnvelopeConfig(leg_margin_m=0.05), RATE_HZ)
    Envelope(short, LIMITS, EnvelopeConfig(leg_margin_m=0.049), RATE_HZ)
    # ... and for the eMotion-1500 (half the stroke 0.31 m) already by the parameter's range
    with pytest.raises(ConfigError, match="leg_margin_m"):
        EnvelopeConfig(leg_margin_m=0.31)
    with pytest.raises(ConfigError, match="braking_m_s2"):
        EnvelopeConfig(braking_m_s2=0.0)


def test_a_start_pose_outside_the_envelope_is_refused():
    env = _envelope()
    with pytest.raises(ValueError, match="outside the envelope"):
        env.reset(NEUTRAL + [0.0, 0.0, 0.5, 0.0, 0.0, 0.0])


# --- the proof, as a property -----------------------------------------------------------------------------------

FAR = st.floats(min_value=-1e3, max_value=1e3, allow_nan=False)


@st.composite
def feasible_motions(draw) -> np.ndarray:
    """A desired motion to build a state from: sinusoids of up to 0.4 m / 0.4 rad at up to 2 Hz from rest.

    The envelope shapes it (anything it returns is a feasible state): the states reached move at up
    to the limits and lie anywhere in the stroke, up to the margins.
    """
    n = draw(st.integers(min_value=0, max_value=150))
    amplitude = np.array(draw(st.lists(st.floats(-0.4, 0.4), min_size=6, max_size=6)))
    frequency = np.array(draw(st.lists(st.floats(0.05, 2.0), min_size=6, max_size=6)))
    t = np.arange(n) * DT
    return NEUTRAL + amplitude * (1 - np.cos(2 * np.pi * np.outer(t, frequency)))


@st.composite
def adversarial_motions(draw) -> np.ndarray:
    """Desired poses the envelope cannot follow: huge steps, fast oscillations, poses far out, jumps, NaNs."""
    n = draw(st.integers(min_value=20, max_value=200))
    kind = draw(st.sampled_from(["step", "oscillation", "far", "jumps", "nan-burst", "chirp"]))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    if kind == "step":  # one far pose held: metres to a kilometre, radians to tens of radians
        offset = np.array(draw(st.lists(FAR, min_size=6, max_size=6)))
        return np.tile(NEUTRAL + offset, (n, 1))
    if kind == "oscillation":  # +-A alternating every `period` samples (period 1: the Nyquist frequency)
        amplitude = np.array(draw(st.lists(st.floats(-2.0, 2.0), min_size=6, max_size=6)))
        period = draw(st.integers(1, 10))
        sign = np.where((np.arange(n) // period) % 2 == 0, 1.0, -1.0)
        return NEUTRAL + np.outer(sign, amplitude)
    if kind == "far":  # every sample somewhere else, far outside the stroke
        scale = draw(st.sampled_from([0.5, 5.0, 100.0]))
        return NEUTRAL + rng.uniform(-scale, scale, (n, 6))
    if kind == "jumps":  # piecewise constant, a new pose (inside or outside) every few samples
        poses = NEUTRAL + rng.normal(0.0, draw(st.sampled_from([0.1, 0.3, 1.0])), (n, 6))
        hold = draw(st.integers(1, 30))
        return poses[(np.arange(n) // hold) * hold]
    if kind == "nan-burst":  # a feasible-looking pose with gaps of NaN and inf
        poses = np.tile(NEUTRAL + rng.uniform(-0.3, 0.3, 6), (n, 1))
        poses[rng.random(n) < 0.4, rng.integers(0, 6)] = rng.choice([np.nan, np.inf, -np.inf])
        return poses
    # a chirp to 50 Hz of up to 0.3 m / 0.3 rad: the fast end is beyond every rate limit
    t = np.arange(n) * DT
    amplitude = np.array(draw(st.lists(st.floats(-0.3, 0.3), min_size=6, max_size=6)))
    return NEUTRAL + np.outer(np.sin(2 * np.pi * 25.0 * t * t / t[-1]), amplitude)


@settings(max_examples=25)
@given(warm_up=feasible_motions(), attacks=st.lists(adversarial_motions(), min_size=1, max_size=3))
def test_every_output_satisfies_every_bound_from_any_reachable_state(warm_up, attacks):
    # The docstring's proof: the state at rest at neutral passes the checks, and from a state that
    # passes them the brake passes too, so each step has a feasible output whatever the desired pose.
    # Every output is checked here on its own set-points (backward differences), including the
    # proof's invariant, viability: each leg's room towards the margin it moves to is at least
    # |v_i| V / (2 a_b), the distance the brake needs to stop it.
    env = _envelope()
    desired = np.vstack([warm_up.reshape(-1, 6), *attacks])
    poses, legs, held_back = _run(env, desired)
    rates, _ = _assert_inside(env, poses, legs)
    assert np.all((held_back >= 0.0) & (held_back <= 1.0))
    fastest = np.abs(rates).max(axis=1, keepdims=True)
    room = np.where(rates > 0.0, env.high_m - legs, legs - env.low_m)
    assert np.all(room >= np.abs(rates) * fastest / (2 * CONFIG.braking_m_s2) - POSITION_SLACK_M)
    # where the desired pose was taken as it is, it is the output bit for bit
    taken = held_back == 0.0
    finite = np.all(np.isfinite(desired), axis=1)
    np.testing.assert_array_equal(poses[taken & finite], desired[taken & finite])


@settings(max_examples=15)
@given(warm_up=feasible_motions(), attacks=st.lists(adversarial_motions(), min_size=1, max_size=2),
       target=st.lists(st.floats(-0.05, 0.05), min_size=6, max_size=6))
def test_from_any_reachable_state_a_still_target_inside_is_reached_exactly(warm_up, attacks, target):
    # After any abuse, a still desired pose inside the envelope (within 5 cm / 0.05 rad of neutral) is
    # reached and then passed bit for bit: no limit cycle about it. The slowest approach: a leg at the
    # far margin, 0.29 m away, moving away at 0.6 m/s; stopping (0.6 / 2 m/s^2 = 0.3 s) and closing at
    # no more than sqrt(2 a_b e) (the approach check) take about a second; 3 s are allowed.
    env = _envelope()
    goal = NEUTRAL + np.array(target)
    settle = 300
    desired = np.vstack([warm_up.reshape(-1, 6), *attacks, np.tile(goal, (settle + 100, 1))])
    poses, legs, held_back = _run(env, desired)
    _assert_inside(env, poses, legs)
    np.testing.assert_array_equal(poses[-100:], np.tile(goal, (100, 1)))
    np.testing.assert_array_equal(held_back[-100:], 0.0)
