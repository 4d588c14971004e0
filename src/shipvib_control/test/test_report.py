import numpy as np
import pytest

from shipvib_control.bag.record import RunRecord
from shipvib_control.bag.report import format_summary, tracking_stats
from shipvib_platform.geometry import emotion_1500

GEOMETRY = emotion_1500().geometry


def record(n=200, offset=(0.003, 0.004, 0.0), roll_offset=0.01):
    t_ns = np.arange(n, dtype=np.int64) * 10_000_000
    ref_pos = np.tile([0.0, 0.0, GEOMETRY.neutral_height_m], (n, 1))
    ref_rpy = np.zeros((n, 3))
    ref_rpy[:, 1] = 0.05 * np.sin(t_ns * 1e-9)
    legs = np.zeros((n, 10, 6))                    # rows: contract.LEG_STATE_FIELDS
    legs[:, 0] = GEOMETRY.mid_leg_length_m
    legs[-3:, 0, 2] = GEOMETRY.max_leg_length_m + 0.002  # three samples 2 mm beyond the stroke
    legs[:, 3, 1] = 5000.0 * np.sin(t_ns * 1e-9)   # leg 2's drive force [N]
    legs[-1, 6:10] = [[0, 1, 0, 0, 0, 0], [2, 0, 0, 0, 0, 1], [0, 0, 0, 0, 0, 0], [0, 0, 1, 0, 0, 0]]  # counts
    return RunRecord(
        t_ns=t_ns, waves=np.zeros((n, 4, 1)), ship_position_m=np.zeros((n, 3)), ship_rpy_rad=np.zeros((n, 3)),
        reference_position_m=ref_pos, reference_rpy_rad=ref_rpy, setpoints_m=legs[:, 0, :],
        platform_position_m=ref_pos + np.array(offset), platform_rpy_rad=ref_rpy + [roll_offset, 0.0, 0.0],
        leg_state=legs,
    )


def test_errors_are_distance_and_relative_rotation_angle():
    stats = tracking_stats(record(), settle_s=0.5)
    assert stats.samples == 150
    assert stats.limit_counts == (1, 3, 0, 1)  # the run's counts, summed over the legs
    assert stats.leg_force_max_n == pytest.approx(5000.0 * np.abs(np.sin(np.arange(50, 200) * 0.01)).max())
    assert stats.position_max_m == pytest.approx(0.005, rel=1e-12)  # 3-4-5 triangle
    assert stats.position_rms_m == pytest.approx(0.005, rel=1e-12)
    # roll error 0.01 rad on top of a pitch: the relative rotation's angle is still 0.01 rad
    assert stats.orientation_max_rad == pytest.approx(0.01, rel=1e-6)
    assert stats.axis_max_abs[:2] == pytest.approx((0.003, 0.004))
    assert stats.legs_outside_stroke_samples == 3
    assert stats.leg_overshoot_max_m == pytest.approx(0.002)
    assert stats.within_seed_bounds()


def test_settling_time_beyond_the_run_is_refused():
    with pytest.raises(ValueError, match="settle_s must be below"):
        tracking_stats(record(), settle_s=10.0)


def test_statistics_fed_row_by_row_equal_those_of_the_whole_record():
    from shipvib_control.bag.report import RunAccumulator
    from shipvib_control.bag.stream import record_chunks

    rec = record()
    whole = tracking_stats(rec, settle_s=0.5)
    accumulator = RunAccumulator(0.5)
    for row in record_chunks(rec, 1):
        accumulator.update(row)
    by_row = accumulator.result()
    for name in ("samples", "limit_counts", "legs_outside_stroke_samples", "assessed"):
        assert getattr(by_row, name) == getattr(whole, name)
    for name in ("position_max_m", "position_rms_m", "orientation_max_rad", "orientation_rms_rad",
                 "leg_force_max_n", "leg_overshoot_max_m", "reference_orientation_rms_rad"):
        assert getattr(by_row, name) == pytest.approx(getattr(whole, name), rel=1e-12), name


def test_a_reference_that_barely_moves_is_not_assessed():
    rec = record()
    rec.reference_rpy_rad[:] = 0.0
    rec.platform_rpy_rad[:] = 0.0
    stats = tracking_stats(rec, settle_s=0.5)
    assert not stats.assessed and not stats.within_seed_bounds()
    assert stats.not_assessed.startswith("the reference barely moved after settling (RMS 0.000 mm and 0.0000 deg")
    assert "result: not assessed: the reference barely moved" in format_summary(stats)
    assert "within the seed's bounds" not in format_summary(stats)


def test_a_run_shorter_than_the_seas_ramp_plus_the_settling_is_not_assessed():
    from shipvib_control.bag.run_info import RunInfo

    stats = tracking_stats(record(), settle_s=0.5, info=RunInfo(ramp_s=20.0))
    assert not stats.assessed and not stats.within_seed_bounds() and stats.ramp_s == 20.0
    assert stats.not_assessed == ("the sea never developed (the 1.99 s run is shorter than the sea's 20 s ramp "
                                  "plus 0.5 s of settling)")


def test_a_two_second_offline_run_of_case1_is_not_assessed(capsys):
    # Before this, a 2 s run printed "heave range 0.00 m ... result: within the seed's bounds".
    from harness import PARAMS

    from shipvib_control.bag.run_info import RunInfo
    from shipvib_control.graph import offline

    files = [PARAMS / "graph.yaml", PARAMS / "case1.yaml"]
    cfg = offline.GraphConfig.from_param_files(files)
    cfg = cfg.with_duration(2.0)
    stats = tracking_stats(offline.run_offline(cfg), settle_s=1.0, info=RunInfo(ramp_s=cfg.sea.ramp_s))
    assert cfg.sea.ramp_s == 20.0  # case1.yaml
    assert not stats.assessed and not stats.within_seed_bounds()
    assert "the sea never developed" in stats.not_assessed and "barely moved" in stats.not_assessed
    assert offline.main([*(str(f) for f in files), "--duration", "2"]) == 0
    out = capsys.readouterr().out
    assert "result: not assessed: the sea never developed (the 2 s run is shorter than the sea's 20 s ramp" in out
    assert "within the seed's bounds" not in out
