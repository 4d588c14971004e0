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


def test_still_ship_gives_the_neutral_pose_and_equal_legs_at_mid_stroke():
    cond = Conditioner(ConditionerConfig(), GEOMETRY)
    for _ in range(10):
        pos, rpy, legs = cond.step(np.zeros(3), np.zeros(3))
    np.testing.assert_allclose(pos, [0, 0, GEOMETRY.neutral_height_m])
    np.testing.assert_array_equal(rpy, 0.0)
    np.testing.assert_allclose(legs, GEOMETRY.mid_leg_length_m, rtol=1e-12)


def test_heave_is_scaled_by_z_scale_times_the_washout_gain_and_roll_passes():
    cfg = ConditionerConfig()
    cond = Conditioner(cfg, GEOMETRY)
    f, amp, roll_amp = 0.1, 3.0, 0.05
    b, a = butter(2, cfg.z_cutoff_hz, btype="highpass", fs=RATE)
    _, h = freqz(b, a, worN=[f], fs=RATE)
    z, roll = [], []
    for k in range(40_000):
        t = k / RATE
        pos, rpy, legs = cond.step(np.array([0, 0, amp * np.sin(2 * np.pi * f * t)]),
                                   np.array([roll_amp * np.sin(2 * np.pi * f * t), 0, 0]))
        z.append(pos[2] - GEOMETRY.neutral_height_m)
        roll.append(rpy[0])
        ship_roll = roll_amp * np.sin(2 * np.pi * f * t)
    np.testing.assert_allclose(legs, inverse_kinematics(GEOMETRY, pos, rpy))  # set-points are the IK of the reference
    assert np.abs(z[20_000:]).max() == pytest.approx(cfg.z_scale * amp * abs(h[0]), rel=2e-3)
    assert roll[-1] == pytest.approx(ship_roll, abs=1e-15)  # roll: no washout, scale 1, below the knee
    assert cond.limited_samples == 0 and cond.clamped_samples == 0


def test_large_motion_is_limited_and_counted():
    cond = Conditioner(ConditionerConfig(), GEOMETRY)
    for k in range(2000):
        _, rpy, legs = cond.step(np.zeros(3), np.array([1.0 * np.sin(k / 50), 0, 0]))
        assert abs(rpy[0]) < ConditionerConfig().angle_limit_rad
        assert np.all(legs >= GEOMETRY.min_leg_length_m) and np.all(legs <= GEOMETRY.max_leg_length_m)
    assert cond.limited_samples > 0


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
    cond = Conditioner(ConditionerConfig(), GEOMETRY)
    for _ in range(500):
        pos, _, _ = cond.step(np.array([0.0, 0.0, 1.31]), np.zeros(3))  # CG 1.31 m above the water
        assert abs(pos[2] - GEOMETRY.neutral_height_m) < 1e-12


def test_a_point_on_board_is_conditioned_instead_of_the_cg():
    # Unit scales, no washout (cut-off 0 passes unchanged), limits wide enough that the pose stays below the
    # knee: the reference minus the neutral pose is the point's pose. A roll phi alone, R = Rx(phi) (seed eq. (4)):
    # R r = (x, y cos phi - z sin phi, y sin phi + z cos phi) for r = (x, y, z); the orientation is the ship's.
    cfg = ConditionerConfig(xy_scale=1.0, z_scale=1.0, xy_cutoff_hz=0.0, z_cutoff_hz=0.0, yaw_cutoff_hz=0.0,
                            xy_limit_m=1.0, z_limit_m=1.0, angle_limit_rad=0.6, point_m=[0.1, 0.2, -1.0])
    cond = Conditioner(cfg, GEOMETRY)
    position, roll = np.array([0.0, -0.1, 1.0]), 0.1
    expected = position + [0.1, 0.2 * np.cos(roll) + np.sin(roll), 0.2 * np.sin(roll) - np.cos(roll)]
    for _ in range(3):
        ref_position, ref_rpy, legs = cond.step(position, np.array([roll, 0.0, 0.0]))
        np.testing.assert_allclose(ref_position - [0.0, 0.0, GEOMETRY.neutral_height_m], expected, rtol=0, atol=1e-15)
        np.testing.assert_array_equal(ref_rpy, [roll, 0.0, 0.0])
    assert cond.limited_samples == 0 and cond.clamped_samples == 0
    np.testing.assert_allclose(legs, inverse_kinematics(GEOMETRY, ref_position, ref_rpy))


def test_the_point_at_the_cg_passes_the_cg_pose_bit_for_bit():
    at_cg = Conditioner(ConditionerConfig(), GEOMETRY)
    explicit = Conditioner(ConditionerConfig(point_m=[0, 0, 0]), GEOMETRY)
    rng = np.random.default_rng(5)
    for _ in range(200):
        position, rpy = rng.normal(0.0, 1.0, 3), rng.normal(0.0, 0.1, 3)
        for a, b in zip(at_cg.step(position, rpy), explicit.step(position, rpy), strict=True):
            np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("value", [[0.0, 1.0], [0.0, 0.0, 1e4], [0.0, float("nan"), 0.0]])
def test_a_bad_point_is_refused_by_name(value):
    with pytest.raises(ValueError, match=r"point_m must be 3 finite numbers \[m\]"):
        ConditionerConfig(point_m=value)
