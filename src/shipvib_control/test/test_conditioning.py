import numpy as np
import pytest
from scipy.signal import butter, freqz

from shipvib_control.conditioning import Conditioner, ConditionerConfig
from shipvib_control.filters import HighPass
from shipvib_control.limits import soft_limit
from shipvib_platform.geometry import emotion_1500
from shipvib_platform.kinematics import inverse_kinematics

GEOMETRY = emotion_1500().geometry
RATE = 100.0


def steady_amplitude(filt: HighPass, f_hz: float, seconds: float = 400.0) -> float:
    t = np.arange(int(seconds * RATE)) / RATE
    y = np.array([filt.step(np.array([np.sin(2 * np.pi * f_hz * tk)]))[0] for tk in t])
    return np.abs(y[len(y) // 2 :]).max()


def test_highpass_has_the_butterworth_magnitude():
    # Second-order Butterworth: |H(fc)| = 1/sqrt(2) (Butterworth 1930); the discrete filter's
    # gain is the bilinear transform's, computed independently by scipy.signal.freqz.
    fc = 0.05
    b, a = butter(2, fc, btype="highpass", fs=RATE)
    for f in (0.02, 0.05, 0.2):
        _, h = freqz(b, a, worN=[f], fs=RATE)
        assert steady_amplitude(HighPass([fc], RATE), f) == pytest.approx(abs(h[0]), rel=2e-3)
    _, h = freqz(b, a, worN=[fc], fs=RATE)
    assert abs(h[0]) == pytest.approx(1 / np.sqrt(2), rel=1e-3)


def test_highpass_removes_a_constant_and_a_ramp_and_zero_cutoff_passes():
    filt = HighPass([0.05, 0.05, 0.0], RATE)
    out = [filt.step(np.array([3.0, 0.01 * k, 2.0])) for k in range(20_000)]
    assert abs(out[-1][0]) < 1e-9  # DC gain of a high-pass is 0
    assert abs(out[-1][1]) < 1e-6  # a second-order high-pass also removes a ramp (double zero at s=0)
    assert out[-1][2] == 2.0


def test_highpass_rejects_cutoff_above_nyquist():
    with pytest.raises(ValueError, match="cutoff_hz"):
        HighPass([60.0], RATE)


def test_soft_limit_is_identity_below_the_knee_and_bounded_and_smooth():
    x = np.linspace(-5, 5, 20001)
    y = soft_limit(x, 1.0, knee=0.8)
    inside = np.abs(x) <= 0.8
    np.testing.assert_array_equal(y[inside], x[inside])
    assert np.all(np.abs(y) <= 1.0)
    slope = np.gradient(y, x)
    assert np.all(slope >= -1e-9) and np.all(slope <= 1.0 + 1e-9)  # monotonic, never steeper than x
    # slope continuous at the knee: 1 on both sides
    i = np.searchsorted(x, 0.8)
    assert slope[i + 2] == pytest.approx(1.0, abs=1e-3)


#: No engage and no park: the conditioned motion at full weight from the first sample.
ENGAGED = {"engage_s": 0.0, "park_s": 0.0}


def _run(cond: Conditioner, positions: np.ndarray, rpys: np.ndarray) -> list:
    """Condition a ship motion sampled at RATE; the Conditioned samples."""
    return [cond.step(round(k * 1e9 / RATE), p, r) for k, (p, r) in enumerate(zip(positions, rpys, strict=True))]


def test_still_ship_gives_the_neutral_pose_and_equal_legs_at_mid_stroke():
    cond = Conditioner(ConditionerConfig(), GEOMETRY)
    for out in _run(cond, np.zeros((10, 3)), np.zeros((10, 3))):
        np.testing.assert_allclose(out.position_m, [0, 0, GEOMETRY.neutral_height_m])
        np.testing.assert_array_equal(out.rpy_rad, 0.0)
        np.testing.assert_allclose(out.legs_m, GEOMETRY.mid_leg_length_m, rtol=1e-12)


def test_heave_is_scaled_by_z_scale_times_the_washout_gain_and_roll_passes():
    cfg = ConditionerConfig(**ENGAGED)
    cond = Conditioner(cfg, GEOMETRY)
    f, amp, roll_amp = 0.1, 3.0, 0.05
    b, a = butter(2, cfg.z_cutoff_hz, btype="highpass", fs=RATE)
    _, h = freqz(b, a, worN=[f], fs=RATE)
    t = np.arange(40_000) / RATE
    wave = np.sin(2 * np.pi * f * t)
    out = _run(cond, np.outer(amp * wave, [0, 0, 1]), np.outer(roll_amp * wave, [1, 0, 0]))
    z = np.array([o.position_m[2] for o in out]) - GEOMETRY.neutral_height_m
    last = out[-1]
    np.testing.assert_allclose(last.legs_m, inverse_kinematics(GEOMETRY, last.position_m, last.rpy_rad))
    assert np.abs(z[20_000:]).max() == pytest.approx(cfg.z_scale * amp * abs(h[0]), rel=2e-3)
    assert last.rpy_rad[0] == pytest.approx(roll_amp * wave[-1], abs=1e-15)  # no washout, scale 1, below the knee
    assert cond.limited_samples == 0 and cond.envelope_samples == 0
    np.testing.assert_array_equal(last.account[1], [cfg.xy_scale] * 2 + [cfg.z_scale] + [cfg.angle_scale] * 3)


@pytest.mark.parametrize("period_samples", [50, 500])
def test_large_motion_is_limited_and_counted_and_stays_inside_the_envelope(period_samples):
    # a roll of 1 rad: the soft limit holds it below angle_limit_rad; at 2 rad/s (50) the legs would also be
    # too fast and the envelope holds the reference back (it may then overshoot the limited roll a little)
    cond = Conditioner(ConditionerConfig(park_s=0.0), GEOMETRY)  # engaged: the motion starts at rest
    k = np.arange(10 * period_samples)
    out = _run(cond, np.zeros((k.size, 3)), np.outer(np.sin(k / period_samples), [1, 0, 0]))
    legs = np.array([o.legs_m for o in out])
    assert legs.min() >= cond.envelope.low_m - 1e-12 and legs.max() <= cond.envelope.high_m + 1e-12
    assert cond.limited_samples == sum(o.account[2, 3] for o in out) > 0
    assert (cond.envelope_samples > 0) == (period_samples == 50)
    if cond.envelope_samples == 0:
        assert all(abs(o.rpy_rad[0]) < ConditionerConfig().angle_limit_rad for o in out)


@pytest.mark.parametrize(
    ("field", "value"), [("z_scale", -0.1), ("knee", 1.0), ("angle_limit_rad", 2.0), ("xy_cutoff_hz", 50.0)]
)
def test_bad_parameters_name_the_parameter(field, value):
    with pytest.raises(ValueError, match=field):
        ConditionerConfig(**{field: value})


def test_highpass_reset_starts_in_the_steady_state_of_the_first_input():
    filt = HighPass([0.05, 0.0], RATE)
    filt.reset(np.array([1.3, 2.0]))
    for _ in range(100):
        y = filt.step(np.array([1.3, 2.0]))
        assert abs(y[0]) < 1e-12 and y[1] == 2.0  # no step response to the initial value


def test_ship_rest_height_is_not_a_step_for_the_platform():
    cond = Conditioner(ConditionerConfig(**ENGAGED), GEOMETRY)
    for out in _run(cond, np.tile([0.0, 0.0, 1.31], (500, 1)), np.zeros((500, 3))):  # CG 1.31 m above the water
        assert abs(out.position_m[2] - GEOMETRY.neutral_height_m) < 1e-12


def test_a_point_on_board_is_conditioned_instead_of_the_cg():
    # Unit scales, no washout (cut-off 0 passes unchanged), limits wide enough that the pose stays below the
    # knee: the reference minus the neutral pose is the point's pose. A roll phi alone, R = Rx(phi) (seed eq. (4)):
    # R r = (x, y cos phi - z sin phi, y sin phi + z cos phi) for r = (x, y, z); the orientation is the ship's.
    cfg = ConditionerConfig(xy_scale=1.0, z_scale=1.0, xy_cutoff_hz=0.0, z_cutoff_hz=0.0, yaw_cutoff_hz=0.0,
                            xy_limit_m=1.0, z_limit_m=1.0, angle_limit_rad=0.6, point_m=[0.1, 0.2, -1.0])
    cond = Conditioner(cfg, GEOMETRY)
    position, roll = np.array([0.0, -0.1, 1.0]), 0.1
    expected = position + [0.1, 0.2 * np.cos(roll) + np.sin(roll), 0.2 * np.sin(roll) - np.cos(roll)]
    for out in _run(cond, np.tile(position, (3, 1)), np.tile([roll, 0.0, 0.0], (3, 1))):
        # the conditioned, unlimited motion is the point's pose (the envelope then eases the platform into it)
        np.testing.assert_allclose(out.account[0, :3], expected, rtol=0, atol=1e-15)
        np.testing.assert_array_equal(out.account[0, 3:], [roll, 0.0, 0.0])
    assert cond.limited_samples == 0


def test_the_point_at_the_cg_passes_the_cg_pose_bit_for_bit():
    at_cg = Conditioner(ConditionerConfig(), GEOMETRY)
    explicit = Conditioner(ConditionerConfig(point_m=[0, 0, 0]), GEOMETRY)
    rng = np.random.default_rng(5)
    positions, rpys = rng.normal(0.0, 1.0, (200, 3)), rng.normal(0.0, 0.1, (200, 3))
    for a, b in zip(_run(at_cg, positions, rpys), _run(explicit, positions, rpys), strict=True):
        for x, y in zip(a, b, strict=True):
            np.testing.assert_array_equal(x, y)


@pytest.mark.parametrize("value", [[0.0, 1.0], [0.0, 0.0, 1e4], [0.0, float("nan"), 0.0]])
def test_a_bad_point_is_refused_by_name(value):
    with pytest.raises(ValueError, match=r"point_m must be 3 finite numbers \[m\]"):
        ConditionerConfig(point_m=value)


@pytest.mark.parametrize("conditioning", ["paper", "auto"])
def test_a_ship_pose_that_is_not_finite_is_held_and_counted_and_the_run_still_parks(conditioning):
    n = 1000
    cond = Conditioner(ConditionerConfig(conditioning=conditioning, engage_s=1.0, park_s=1.0,
                                         duration_s=(n - 1) / RATE), GEOMETRY)
    t = np.arange(n) / RATE
    positions = np.outer(np.sin(t), [0.0, 0.0, 1.0])
    rpys = np.outer(0.1 * np.sin(t), [1.0, 0.0, 0.0])
    positions[400, 2], rpys[401, 0] = np.nan, np.inf
    out = _run(cond, positions, rpys)
    assert cond.invalid_samples == 2
    assert all(np.all(np.isfinite(o.account)) and np.all(np.isfinite(o.legs_m)) for o in out)
    np.testing.assert_allclose(out[-1].position_m, GEOMETRY.neutral_position_m, atol=1e-12)
    np.testing.assert_allclose(out[-1].rpy_rad, 0.0, atol=1e-12)


def test_the_workspace_limit_passes_poses_below_the_knee_and_brings_the_others_smoothly_under_the_margins():
    from shipvib_control.limits import WorkspaceLimit

    margin = 0.02
    limit = WorkspaceLimit(GEOMETRY, GEOMETRY.min_leg_length_m + margin, GEOMETRY.max_leg_length_m - margin, 0.8)
    direction = np.array([0.1, -0.05, 0.3, 0.2, -0.1, 0.05])  # beyond the workspace at full length
    scales = np.linspace(0.0, 3.0, 601)
    used, factors = [], []
    for scale in scales:
        offset, factor, legs = limit.apply(scale * direction)
        if legs is not None:  # passed unchanged: its legs come along, the IK of the pose
            np.testing.assert_array_equal(legs, limit.legs_m(offset))
        np.testing.assert_array_equal(offset, factor * (scale * direction))  # one factor, every axis
        used.append(limit.usage(offset))
        factors.append(factor)
        raw = limit.usage(scale * direction)
        if raw <= 0.8:
            assert factor == 1.0  # bit for bit below the knee
        else:  # the legs follow the soft limit of the usage (seed of the iteration: usage is nearly linear)
            assert used[-1] == pytest.approx(float(soft_limit(raw, 1.0, 0.8)), abs=1e-6)
    used = np.array(used)
    assert used.max() < 1.0 and np.any(np.array(factors) < 1.0)
    assert np.all(np.diff(used) >= -1e-9)  # monotone along the ray ...
    assert np.abs(np.diff(used)).max() < 2.0 * np.abs(np.diff(used[:50])).max()  # ... and never steeper than at 0


@pytest.mark.parametrize("name", ["engage_s", "park_s"])
def test_an_engage_or_park_shorter_than_a_second_is_refused_and_zero_means_none(name):
    with pytest.raises(ValueError, match=rf"{name} must be 0 \(none\) or at least 1 s, got 0.5"):
        ConditionerConfig(**{name: 0.5})
    assert getattr(ConditionerConfig(**{name: 0.0}), name) == 0.0
