"""Properties of the whole conditioning, both modes, for any ship motion: the reference stays in the envelope.

Whatever the ship does (a level-9 sea, steps, absurd amplitudes, fast oscillations, random
walks), every leg set-point lies within the envelope's stroke margins, the leg rates and
accelerations (backward differences at the sample period, from rest at neutral) within the plant's
limits, the reference pose moves continuously, its inverse kinematics (seed eq. (16)) is the
set-points, nothing is NaN, and the run starts at the neutral pose and, when the envelope has
caught up, ends there at rest (conditioning and envelope module docstrings).

Reference numbers: a level-9 sea ("phenomenal", significant wave height over 14 m: WMO sea-state
code 3700, docs/models.md, sea-state table) is taken as a ship's CG heave of up to +-10 m and roll
of up to +-0.5 rad (the project's specification of this test); the leg
limits are ``ActuatorLimits``' (0.6 m/s, 10 m/s^2, actuator module docstring); the platform is
the eMotion-1500 (seed sec. 3.3, ``geometry.emotion_1500``).
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from shipvib_common.contract import CONDITIONING_FIELDS
from shipvib_control.conditioning import Conditioner, ConditionerConfig, axis_reach_m
from shipvib_platform.actuator import ActuatorLimits
from shipvib_platform.engagement import EngagePark, smoother_step
from shipvib_platform.geometry import emotion_1500
from shipvib_platform.kinematics import inverse_kinematics

GEOMETRY = emotion_1500().geometry
LIMITS = ActuatorLimits()
RATE_HZ = 100.0  # ConditionerConfig.sample_rate_hz default
DT = 1.0 / RATE_HZ  # the envelope's sample period, computed as it computes it
NEUTRAL = np.concatenate([GEOMETRY.neutral_position_m, np.zeros(3)])
NEUTRAL_LEGS = inverse_kinematics(GEOMETRY, NEUTRAL[:3], NEUTRAL[3:])
# Round-off only: the envelope's brake pose is a forward kinematics solved to 1e-12 m (envelope docstring).
POSITION_SLACK_M = 1e-9
RELATIVE_SLACK = 1e-9
IK_TOLERANCE_M = 1e-9


def _run(cond: Conditioner, positions: np.ndarray, rpys: np.ndarray) -> list:
    """Condition a ship motion sampled at RATE_HZ (the pattern of test_conditioning._run)."""
    return [cond.step(round(k * 1e9 / RATE_HZ), p, r) for k, (p, r) in enumerate(zip(positions, rpys, strict=True))]


def _pose_jacobian(poses: np.ndarray, h: float = 1e-6) -> np.ndarray:
    """d legs / d pose [m per m, m per rad] at each pose (n, 6, 6), by central differences of the IK."""
    steps = h * np.eye(6)
    plus = poses[:, None, :] + steps
    minus = poses[:, None, :] - steps
    legs_plus = inverse_kinematics(GEOMETRY, plus[..., :3], plus[..., 3:])
    legs_minus = inverse_kinematics(GEOMETRY, minus[..., :3], minus[..., 3:])
    return np.swapaxes((legs_plus - legs_minus) / (2 * h), 1, 2)  # [sample, leg, pose coordinate]


def _limits(cond: Conditioner) -> np.ndarray:
    """The soft limits per axis, as the conditioning docstring states them (paper: the config's; auto: reach)."""
    c = cond.config
    if c.conditioning == "auto":
        return np.array([*axis_reach_m(GEOMETRY, cond.envelope.low_m, cond.envelope.high_m), *[c.angle_limit_rad] * 3])
    return np.array([c.xy_limit_m, c.xy_limit_m, c.z_limit_m, *[c.angle_limit_rad] * 3])


def check_run(cond: Conditioner, out: list) -> None:
    """Every property of the module docstring above, on the outputs of one run."""
    poses = np.array([np.concatenate([o.position_m, o.rpy_rad]) for o in out])
    legs = np.array([o.legs_m for o in out])
    accounts = np.array([o.account for o in out])
    assert accounts.shape == (len(out), len(CONDITIONING_FIELDS), 6)
    # never NaN (nor inf)
    assert np.all(np.isfinite(poses)) and np.all(np.isfinite(legs)) and np.all(np.isfinite(accounts))
    # inside the stroke margins
    env = cond.envelope
    assert legs.min() >= env.low_m - POSITION_SLACK_M, legs.min() - env.low_m
    assert legs.max() <= env.high_m + POSITION_SLACK_M, legs.max() - env.high_m
    # leg rates and accelerations, backward differences from rest at neutral
    history = np.vstack([NEUTRAL_LEGS, NEUTRAL_LEGS, legs])
    rates = np.diff(history, axis=0) / DT
    accelerations = np.diff(rates, axis=0) / DT
    rates = rates[1:]
    assert np.abs(rates).max() <= LIMITS.max_velocity_m_s * (1 + RELATIVE_SLACK), np.abs(rates).max()
    assert np.abs(accelerations).max() <= LIMITS.max_acceleration_m_s2 * (1 + RELATIVE_SLACK), \
        np.abs(accelerations).max()
    # the set-points are the inverse kinematics of the reference
    np.testing.assert_allclose(inverse_kinematics(GEOMETRY, poses[:, :3], poses[:, 3:]), legs, rtol=0,
                               atol=IK_TOLERANCE_M)
    # the reference is continuous: its change per sample is what the legs' change allows, dq = J^-1 dl
    # to first order (the legs move <= 6 mm per sample; 1.5 covers the second-order term many times)
    inverse_norm = np.abs(np.linalg.inv(_pose_jacobian(poses))).sum(axis=2).max(axis=1)
    leg_steps = np.abs(np.diff(np.vstack([NEUTRAL_LEGS, legs]), axis=0)).max(axis=1)
    pose_steps = np.abs(np.diff(np.vstack([NEUTRAL, poses]), axis=0)).max(axis=1)
    assert np.all(pose_steps <= 1.5 * inverse_norm * leg_steps + 1e-12), (pose_steps / (inverse_norm * leg_steps
                                                                                         + 1e-300)).max()
    # the account: engage/park weight as EngagePark gives it, held back in [0, 1], one value per sample
    c = cond.config
    engagement = EngagePark(c.engage_s, c.park_s, c.span_s)
    t_s = np.array([round(k * 1e9 / RATE_HZ) * 1e-9 for k in range(len(out))])
    weight = accounts[:, CONDITIONING_FIELDS.index("engagement")]
    np.testing.assert_array_equal(weight, np.array([engagement.weight(t) for t in t_s])[:, None] * np.ones(6))
    held_back = accounts[:, CONDITIONING_FIELDS.index("envelope")]
    assert np.all((held_back >= 0.0) & (held_back <= 1.0)) and np.all(held_back == held_back[:, :1])
    assert cond.envelope_samples == int(np.count_nonzero(held_back[:, 0]))
    # the first output is the neutral pose when there is an engage ramp (the weight is 0 there)
    if c.engage_s > 0.0:
        np.testing.assert_array_equal(poses[0], NEUTRAL)
    # the last is the neutral pose at rest when the envelope has caught up with the park (the last two
    # outputs are the desired poses themselves). The last leg rate is then the previous sample's offset
    # over dt: weight <= s(dt / park_s) times the soft-limited motion, <= the limits, through the legs.
    if c.park_s > 0.0 and held_back[-1, 0] == 0.0 and held_back[-2, 0] == 0.0:
        np.testing.assert_allclose(poses[-1], NEUTRAL, rtol=0, atol=1e-12)
        offset = smoother_step(DT / c.park_s) * _limits(cond)
        rest_bound = 1.5 * (np.abs(_pose_jacobian(NEUTRAL[None])[0]) @ offset).max() / DT
        assert np.abs(rates[-1]).max() <= rest_bound + 1e-9, (np.abs(rates[-1]).max(), rest_bound)


# --- ship motions ------------------------------------------------------------------------------------------------

KINDS = ["level-9 sea", "steps", "huge", "fast", "random walk", "sea and steps"]


def _sinusoids(rng, t: np.ndarray, amplitude: np.ndarray, periods_s: tuple[float, float]) -> np.ndarray:
    """Two sinusoids per axis with random periods and phases, the axis amplitude shared between them."""
    out = np.zeros((t.size, 6))
    for _ in range(2):
        omega = 2 * np.pi / rng.uniform(*periods_s, 6)
        out += 0.5 * amplitude * np.sin(np.outer(t, omega) + rng.uniform(0, 2 * np.pi, 6))
    return out


def _steps(rng, n: int, amplitude: np.ndarray, count: int) -> np.ndarray:
    """Piecewise-constant jumps of up to +-amplitude at `count` random samples."""
    out = np.zeros((n, 6))
    for k in rng.integers(0, n, count):
        out[k:] += rng.uniform(-1, 1, 6) * amplitude
    return out


@st.composite
def ship_motions(draw) -> tuple[np.ndarray, np.ndarray]:
    """A ship's CG pose in the world frame, (n, 3) positions [m] and (n, 3) roll, pitch, yaw [rad]."""
    n = draw(st.integers(min_value=150, max_value=320))
    kind = draw(st.sampled_from(KINDS))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    t = np.arange(n) * DT
    # where the ship is and where it heads: anywhere, under way at up to 15 m/s (washed out as a ramp)
    base = np.zeros((n, 6))
    base[:, :3] = rng.uniform(-5e3, 5e3, 3) + np.outer(t, rng.uniform(-15, 15, 3) * [1, 1, 0])
    base[:, 5] = rng.uniform(-np.pi, np.pi)
    sea9 = np.array([3.0, 3.0, 10.0, 0.5, 0.3, 0.2])  # level 9: +-10 m heave, +-0.5 rad roll (module docstring)
    if kind == "level-9 sea":
        motion = _sinusoids(rng, t, sea9 * draw(st.floats(0.0, 1.0)), (4.0, 20.0))
    elif kind == "steps":
        motion = _steps(rng, n, np.array([100.0, 100.0, 100.0, 3.0, 3.0, 3.0]) * draw(st.floats(0.01, 1.0)),
                        draw(st.integers(1, 6)))
    elif kind == "huge":
        motion = _sinusoids(rng, t, np.array([100.0, 100.0, 100.0, 3.0, 3.0, 3.0]), (1.0, 20.0))
    elif kind == "fast":  # +-A every `period` samples, period 2 being the Nyquist frequency
        period = draw(st.integers(2, 12))
        amplitude = sea9 * draw(st.sampled_from([0.1, 1.0, 10.0]))
        motion = np.outer(np.sign(np.sin(2 * np.pi * (np.arange(n) + 0.5) / period)), amplitude)
    elif kind == "random walk":
        scale = np.array([1.0, 1.0, 1.0, 0.1, 0.1, 0.1]) * draw(st.sampled_from([0.01, 0.1, 1.0]))
        motion = np.cumsum(rng.normal(0.0, 1.0, (n, 6)) * scale, axis=0)
    else:
        motion = _sinusoids(rng, t, sea9, (4.0, 20.0)) + _steps(rng, n, 5 * sea9, 2)
    pose = base + motion
    return pose[:, :3], pose[:, 3:]


def _config(mode: str, n: int, engage_s: float, park_s: float) -> ConditionerConfig:
    # duration_s of the run: its last sample, (n - 1) / rate, is the run's end where the park ends
    config = ConditionerConfig(conditioning=mode, engage_s=engage_s, park_s=park_s, duration_s=(n - 1) / RATE_HZ)
    assert config.span_s == pytest.approx((n - 1) * DT, abs=1e-12)
    return config


@pytest.mark.parametrize("mode", ["paper", "auto"])
@settings(max_examples=20)
@given(motion=ship_motions(), engage_s=st.sampled_from([0.0, 1.0, 1.5, 5.0]),
       park_s=st.sampled_from([1.0, 1.5, 2.0, 5.0]))
def test_any_ship_motion_gives_a_reference_inside_the_envelope(mode, motion, engage_s, park_s):
    positions, rpys = motion
    cond = Conditioner(_config(mode, len(positions), engage_s, park_s), GEOMETRY)
    check_run(cond, _run(cond, positions, rpys))


@pytest.mark.parametrize("mode", ["paper", "auto"])
def test_a_level_9_sea_run_starts_and_ends_at_neutral_at_rest(mode):
    # 40 s of a level-9 sea with the default 5 s engage and park: the envelope has caught up by the end.
    n = 4001
    rng = np.random.default_rng(9)
    t = np.arange(n) * DT
    pose = _sinusoids(rng, t, np.array([3.0, 3.0, 10.0, 0.5, 0.3, 0.2]), (5.0, 15.0))
    cond = Conditioner(_config(mode, n, 5.0, 5.0), GEOMETRY)
    out = _run(cond, pose[:, :3], pose[:, 3:])
    check_run(cond, out)
    held_back = np.array([o.account[CONDITIONING_FIELDS.index("envelope"), 0] for o in out])
    assert held_back[-100:].max() == 0.0  # the condition of the end-at-rest check holds
    np.testing.assert_allclose(np.concatenate([out[-1].position_m, out[-1].rpy_rad]), NEUTRAL, rtol=0, atol=1e-12)
    last_rate = np.abs(out[-1].legs_m - out[-2].legs_m).max() / DT
    assert last_rate <= 1e-4  # s(dt / 5 s) = 8e-8 of a motion below a metre, over dt: < 1e-5 m/s
    # the engage: the first second moves by much less than the sea would (weight s(1/5) = 0.058)
    first = np.array([np.concatenate([o.position_m, o.rpy_rad]) for o in out[:100]]) - NEUTRAL
    assert np.abs(first).max() <= smoother_step(1.0 / 5.0) * _limits(cond).max()


def test_a_run_of_one_huge_step_in_both_modes_never_leaves_the_envelope():
    # The worst single event: the ship "jumps" 100 m and 3 rad at once, mid-run, with no engage ramp.
    n = 300
    positions = np.zeros((n, 3))
    rpys = np.zeros((n, 3))
    positions[100:] = [100.0, -100.0, 100.0]
    rpys[100:] = [3.0, -3.0, 3.0]
    for mode in ("paper", "auto"):
        cond = Conditioner(_config(mode, n, 0.0, 1.0), GEOMETRY)
        out = _run(cond, positions, rpys)
        check_run(cond, out)
        assert cond.envelope_samples > 0 and cond.limited_samples > 0
        assert math.isfinite(out[-1].legs_m.sum())
