"""Fidelity of the platform against the ship: known answers, streaming against numpy, numerical stability."""

import numpy as np
import pytest

from shipvib_common.contract import AXES, CONDITIONING_FIELDS, LEG_STATE_FIELDS
from shipvib_control.bag.fidelity import MIN_RMS, FidelityAccumulator
from shipvib_control.bag.moments import AngleUnwrap, CoMoments
from shipvib_control.bag.record import RunRecord
from shipvib_control.bag.report import NEUTRAL_POSE, RunAccumulator, tracking_stats
from shipvib_control.bag.run_info import RunInfo
from shipvib_control.bag.stream import record_chunks
from shipvib_platform.geometry import emotion_1500

GEOMETRY = emotion_1500().geometry
RATE_HZ = 100.0
PERIOD_S = 10.0
ENGAGED_FROM_S = 10.0  # fully engaged from here: the window holds 9 whole periods of the 100 s run
ROW = {name: i for i, name in enumerate(CONDITIONING_FIELDS)}


def record_of(ship, achieved, unlimited=None, engaged_from_s=ENGAGED_FROM_S, point=None):
    """A record whose ship, achieved and unlimited motions are given (n, 6) [m, rad]; reference = achieved."""
    n = len(ship)
    t_ns = np.arange(n, dtype=np.int64) * round(1e9 / RATE_HZ)
    pose = NEUTRAL_POSE + achieved
    legs = np.zeros((n, len(LEG_STATE_FIELDS), 6))
    legs[:, 0] = GEOMETRY.mid_leg_length_m
    conditioning = np.zeros((0, len(CONDITIONING_FIELDS), len(AXES)))
    if unlimited is not None:
        conditioning = np.zeros((n, len(CONDITIONING_FIELDS), len(AXES)))
        conditioning[:, ROW["unlimited"]] = unlimited
        conditioning[:, ROW["gain"]] = 1.0
        conditioning[:, ROW["engagement"]] = np.clip(t_ns[:, None] * 1e-9 / engaged_from_s, 0.0, 1.0)
    return RunRecord(
        t_ns=t_ns, waves=np.zeros((n, 4, 0)), ship_position_m=ship[:, :3], ship_rpy_rad=ship[:, 3:],
        reference_position_m=pose[:, :3], reference_rpy_rad=pose[:, 3:], setpoints_m=legs[:, 0],
        platform_position_m=pose[:, :3], platform_rpy_rad=pose[:, 3:], leg_state=legs, conditioning=conditioning,
        **({} if point is None else {"point_position_m": point}),
    )


def known_motions(n=10_000):
    """Ship, achieved and unlimited motions with known ratios and correlations over the engaged window."""
    t = np.arange(n) / RATE_HZ
    phase = 2 * np.pi * t / PERIOD_S
    ship = np.zeros((n, 6))
    ship[:, 2] = 1.0 * np.sin(phase)  # heave: reproduced at half amplitude
    ship[:, 1] = 1e-4 * np.sin(3.1 * phase)  # sway: 0.07 mm RMS, under 1 mm: no figure
    ship[:, 4] = 0.1 * np.sin(phase)  # pitch: reproduced at half amplitude, a quarter period late
    ship[:, 5] = np.angle(np.exp(1j * (np.pi - 0.01 + 0.02 * np.sin(phase))))  # yaw about +-pi: wraps
    achieved = np.zeros((n, 6))
    achieved[:, 2] = 0.5 * ship[:, 2]
    achieved[:, 1] = 0.01 * np.sin(phase)
    achieved[:, 4] = 0.05 * np.sin(phase - np.pi / 2)
    achieved[:, 5] = 0.5 * 0.02 * np.sin(phase)
    unlimited = achieved.copy()
    unlimited[:, 2] = 0.25 * ship[:, 2]  # the platform moves twice what the conditioner asked: ratio 2
    engaging = t < ENGAGED_FROM_S
    achieved[engaging] = 0.3  # what the platform does while engaging is outside the window
    return ship, achieved, unlimited


def test_half_amplitude_gives_ratio_one_half_a_quarter_period_no_correlation_and_noise_no_figure():
    ship, achieved, unlimited = known_motions()
    fidelity = tracking_stats(record_of(ship, achieved, unlimited), settle_s=0.0).fidelity
    assert fidelity.samples == 9_000 and fidelity.ship_signal == "CG"
    z, pitch, yaw, y = 2, 4, 5, 1
    assert fidelity.ship.ratio[z] == pytest.approx(0.5, rel=1e-12)
    assert fidelity.ship.correlation[z] == pytest.approx(1.0, rel=1e-12)
    assert fidelity.ship.ratio[pitch] == pytest.approx(0.5, rel=1e-12)
    assert abs(fidelity.ship.correlation[pitch]) < 1e-9  # sin against cos over 9 whole periods
    assert fidelity.ship.ratio[yaw] == pytest.approx(0.5, rel=1e-9)  # only once the yaw is unwrapped
    assert fidelity.ship.correlation[yaw] == pytest.approx(1.0, rel=1e-9)
    assert fidelity.ship.ratio[y] is None and fidelity.ship.correlation[y] is None  # 0.07 mm: under 1 mm
    assert fidelity.ship.ratio[0] is None and fidelity.ship.ratio[3] is None  # x and roll do not move at all
    assert fidelity.unlimited.ratio[z] == pytest.approx(2.0, rel=1e-12)
    assert fidelity.unlimited.correlation[z] == pytest.approx(1.0, rel=1e-12)
    assert fidelity.unlimited.ratio[y] == pytest.approx(1.0, rel=1e-12)  # 7 mm: the unlimited sway moves
    assert fidelity.limited_share == (0.0,) * 6 and fidelity.envelope_share == 0.0


def test_without_the_conditioners_account_the_window_is_the_settled_samples_and_unlimited_has_no_figure():
    ship, achieved, _ = known_motions()
    fidelity = tracking_stats(record_of(ship, achieved), settle_s=ENGAGED_FROM_S).fidelity
    assert fidelity.samples == 9_000 and not fidelity.conditioned
    assert fidelity.ship.ratio[2] == pytest.approx(0.5, rel=1e-12)
    assert fidelity.unlimited.ratio == (None,) * 6 and fidelity.unlimited.rms == (None,) * 6
    assert fidelity.limited_share is None and fidelity.envelope_share is None


def test_the_point_on_board_is_the_ship_signal_when_the_run_reproduced_it():
    ship, achieved, unlimited = known_motions()
    point = ship[:, :3].copy()
    point[:, 2] *= 2.0  # the point heaves twice as much as the CG
    record = record_of(ship, achieved, unlimited, point=point)
    at_cg = tracking_stats(record, settle_s=0.0).fidelity
    at_point = tracking_stats(record, settle_s=0.0, info=RunInfo(point_m=(40.0, 0.0, 5.0))).fidelity
    assert at_cg.ship_signal == "CG" and at_cg.ship.ratio[2] == pytest.approx(0.5, rel=1e-12)
    assert at_point.ship_signal == "point" and at_point.ship.ratio[2] == pytest.approx(0.25, rel=1e-12)


def test_limiter_and_envelope_shares_and_the_mean_scale_count_the_window_samples():
    ship, achieved, unlimited = known_motions()
    record = record_of(ship, achieved, unlimited)
    engaged = np.flatnonzero(record.t_s >= ENGAGED_FROM_S)
    record.conditioning[engaged[::4], ROW["limited"], 2] = 1.0  # a quarter of the window: heave limited
    record.conditioning[engaged[::10], ROW["envelope"]] = 0.3  # a tenth: the envelope brakes
    record.conditioning[: engaged[0], ROW["limited"]] = 1.0  # while engaging: not counted
    record.conditioning[:, ROW["gain"]] = 0.05
    record.conditioning[engaged[::2], ROW["gain"], :3] = 0.07  # auto's gain: half the window at 0.07
    record.conditioning[: engaged[0], ROW["gain"]] = 9.0  # while engaging: not counted
    fidelity = tracking_stats(record, settle_s=0.0).fidelity
    assert fidelity.limited_share == pytest.approx((0.0, 0.0, 0.25, 0.0, 0.0, 0.0), abs=1e-12)
    assert fidelity.envelope_share == pytest.approx(0.1, abs=1e-12)
    half = np.ceil(engaged.size / 2) / engaged.size  # the share of the window at 0.07
    assert fidelity.scale_mean == pytest.approx((0.05 + 0.02 * half,) * 3 + (0.05,) * 3, abs=1e-12)


def direct(ship, achieved, unlimited, window):
    """The fidelity figures straight from numpy on the windowed arrays (ratio, correlation per axis)."""
    out = {}
    for name, other in (("ship", ship), ("unlimited", unlimited)):
        a, b = achieved[window], other[window]
        ratio = a.std(axis=0) / b.std(axis=0)
        corr = np.array([np.corrcoef(a[:, i], b[:, i])[0, 1] for i in range(6)])
        out[name] = ratio, corr
    return out


def irregular_motions(n=3_000, seed=5):
    rng = np.random.default_rng(seed)
    t = np.arange(n) / RATE_HZ
    ship = np.column_stack([np.sin(0.3 * t + k) * (k + 1) + 0.2 * rng.standard_normal(n) for k in range(6)])
    ship[:, 3:] *= 0.05
    achieved = 0.3 * ship + 0.01 * rng.standard_normal((n, 6))
    unlimited = 0.31 * ship + 0.01 * rng.standard_normal((n, 6))
    return ship, achieved, unlimited


@pytest.mark.parametrize("chunk", [1, 7, 1000, 3000])
def test_streaming_equals_numpy_on_the_whole_window(chunk):
    ship, achieved, unlimited = irregular_motions()
    record = record_of(ship, achieved, unlimited, engaged_from_s=4.0)
    accumulator = RunAccumulator(settle_s=2.0)
    for part in record_chunks(record, chunk):
        accumulator.update(part)
    fidelity = accumulator.result().fidelity
    expected = direct(ship, achieved, unlimited, record.t_s >= 4.0)
    for name in ("ship", "unlimited"):
        ratio, corr = expected[name]
        np.testing.assert_allclose(getattr(fidelity, name).ratio, ratio, rtol=1e-11)
        np.testing.assert_allclose(getattr(fidelity, name).correlation, corr, rtol=1e-11)


def test_co_moments_survive_a_mean_far_larger_than_the_spread():
    # 1 mm oscillations 1e8 m from the origin: the naive sum of squares (mean of x^2 - mean^2) loses them.
    n = 20_000
    t = np.arange(n) / RATE_HZ
    a = 1e8 + 1e-3 * np.sin(t)
    b = 1e8 + 2e-3 * np.sin(t + 0.1)
    moments = CoMoments(1, 2)
    for start in range(0, n, 999):
        moments.update(np.column_stack([a, b])[start:start + 999, None, :])
    rms = moments.rms()[0]
    np.testing.assert_allclose(rms, [(a - 1e8).std(), (b - 1e8).std()], rtol=1e-12)  # 1e8 - 1e8 is exact
    assert moments.correlation(0, 1)[0] == pytest.approx(np.corrcoef(a - 1e8, b - 1e8)[0, 1], rel=1e-12)
    naive = np.sqrt(abs(np.mean(a * a) - np.mean(a) ** 2))
    assert abs(naive - rms[0]) > 0.1 * rms[0]  # what the streaming form avoids


def test_co_moments_equal_numpy_covariance_in_any_chunking():
    rng = np.random.default_rng(2)
    values = rng.standard_normal((500, 3, 4)) * [1.0, 10.0, 0.1, 5.0] + 3.0
    moments = CoMoments(3, 4)
    for start in (0, 1, 2, 60, 61, 300):
        stop = {0: 1, 1: 2, 2: 60, 60: 61, 61: 300, 300: 500}[start]
        moments.update(values[start:stop])
    for g in range(3):
        np.testing.assert_allclose(moments.comoment[g] / 500, np.cov(values[:, g].T, bias=True), rtol=1e-12,
                                   atol=1e-12)
    np.testing.assert_allclose(moments.mean, values.mean(axis=0), rtol=1e-13)


def test_angle_unwrap_across_chunks_equals_numpy_unwrap_of_the_whole():
    t = np.linspace(0.0, 20.0, 2001)
    angles = np.angle(np.exp(1j * (3.0 + 0.5 * t)))[:, None]  # turns through +-pi several times
    unwrap = AngleUnwrap()
    pieces = [unwrap(angles[s:s + 37]) for s in range(0, t.size, 37)]
    np.testing.assert_allclose(np.concatenate(pieces), np.unwrap(angles, axis=0), atol=1e-12)


def test_an_empty_window_gives_no_figures():
    accumulator = FidelityAccumulator()
    accumulator.update(np.zeros((0, 6)), np.zeros((0, 6)), np.zeros((0, 6)), np.zeros((0, 6)), np.zeros(0))
    fidelity = accumulator.result("CG")
    assert fidelity.samples == 0 and fidelity.conditioned and fidelity.ship.ratio == (None,) * 6
    assert fidelity.limited_share is None and MIN_RMS.shape == (6,)
