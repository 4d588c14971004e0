"""The report streams a bag: the same samples as read_run, in constant memory."""

import gc
import tracemalloc

import numpy as np
import pytest
from pose_bag import write_pose_bag
from run_bag import hull_points, synthetic_record, write_record_bag

from shipvib_common.param_files import param_file_text
from shipvib_control.bag import stream as stream_module
from shipvib_control.bag.figures import FigureTraces
from shipvib_control.bag.reader import read_run
from shipvib_control.bag.report import RunAccumulator, analyse, tracking_stats
from shipvib_control.bag.stream import BagStream

SHORT, LONG = 500, 5_000  # samples: 5 s and 50 s at 100 Hz
CHUNK = 100  # samples per streamed record in the memory test: the short bag already spans five
PARAMETERS = param_file_text({"wave_generator": {"ramp_s": 2.0, "direction_rad": np.pi},
                              "signal_conditioner": {"leg_margin_m": 0.03, "point_m": [0.0, 0.0, 0.0]},
                              "hexapod_plant": {"controller": "feedforward", "max_force_n": 5e4}})


@pytest.fixture(scope="module")
def bags(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("bags")
    return {n: write_record_bag(tmp / f"run-{n}", synthetic_record(n), hull_points(), PARAMETERS, "synthetic sea")
            for n in (SHORT, LONG)}


def streamed(bag, chunk=stream_module.CHUNK_SAMPLES):
    with BagStream(bag, chunk) as source:
        return source.info, source.duration_s, list(source.chunks())


def test_the_stream_holds_the_samples_of_read_run_bit_for_bit(bags):
    info, duration_s, chunks = streamed(bags[SHORT], chunk=97)
    record = read_run(bags[SHORT])
    assert [len(c) for c in chunks] == [97] * 5 + [15]
    assert duration_s == pytest.approx(record.t_s[-1], abs=1e-12)
    for name, expected in record.signals().items():
        got = np.concatenate([getattr(c, name) for c in chunks]) if len(expected) else getattr(chunks[0], name)
        np.testing.assert_array_equal(got, expected, err_msg=name)
    assert (info.name, info.sea, info.ramp_s, info.controller, info.leg_margin_m, info.max_force_n) == (
        f"run-{SHORT}", "synthetic sea", 2.0, "feedforward", 0.03, 5e4)
    assert info.heading_text() == "180 deg" and info.wave_point == 1 and info.wave_point_m == (0.0, 0.0)


def test_streamed_statistics_equal_those_of_read_run(bags):
    with BagStream(bags[SHORT], chunk=113) as source:
        stats = analyse(source.chunks(), RunAccumulator(2.0, source.info))
        info = source.info
    direct = tracking_stats(read_run(bags[SHORT]), 2.0, info)
    assert stats.samples == direct.samples == 300 and stats.assessed and direct.assessed
    for name in ("position_max_m", "position_rms_m", "orientation_max_rad", "orientation_rms_rad",
                 "reference_position_rms_m", "leg_force_max_n"):
        assert getattr(stats, name) == pytest.approx(getattr(direct, name), rel=1e-12), name
    np.testing.assert_allclose([v or 0.0 for v in stats.fidelity.ship.ratio],
                               [v or 0.0 for v in direct.fidelity.ship.ratio], rtol=1e-12)


def peak_traced_bytes(run) -> int:
    gc.collect()
    tracemalloc.start()
    try:
        run()
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def report_of(bag):
    with BagStream(bag, CHUNK) as source:
        analyse(source.chunks(), RunAccumulator(1.0, source.info), FigureTraces(0.0, source.duration_s, source.info))


def test_the_reports_memory_does_not_grow_with_the_run_while_read_runs_does(bags):
    stream = {n: peak_traced_bytes(lambda n=n: report_of(bags[n])) for n in (SHORT, LONG)}
    whole = {n: peak_traced_bytes(lambda n=n: read_run(bags[n])) for n in (SHORT, LONG)}
    print(f"peak traced memory [MB]: report {stream[SHORT] / 1e6:.1f} -> {stream[LONG] / 1e6:.1f}, "
          f"read_run {whole[SHORT] / 1e6:.1f} -> {whole[LONG] / 1e6:.1f} for {SHORT} -> {LONG} samples")
    assert stream[LONG] < 1.5 * stream[SHORT]
    assert whole[LONG] > 5.0 * whole[SHORT]  # 7x here (9x for 1 000 -> 10 000): it holds every message


def test_a_bag_recorded_before_the_conditioners_account_streams_without_it(tmp_path):
    record = synthetic_record(300)
    record.conditioning = np.zeros((0, 5, 6))
    bag = write_record_bag(tmp_path / "old", record, hull_points(), PARAMETERS)
    _, _, chunks = streamed(bag)
    assert chunks[0].conditioning.shape == (0, 5, 6) and read_run(bag).conditioning.shape == (0, 5, 6)
    with BagStream(bag) as source:
        fidelity = analyse(source.chunks(), RunAccumulator(1.0, source.info)).fidelity
    assert fidelity.samples == 200 and not fidelity.conditioned and fidelity.ship.ratio[2] is not None


def test_a_bag_that_is_not_a_run_is_refused_as_read_run_refuses_it(tmp_path):
    bag = write_pose_bag(tmp_path / "poses", 10)
    with pytest.raises(ValueError, match=r"has no messages on \['/platform/reference'"):
        read_run(bag)
    with pytest.raises(ValueError, match=r"has no messages on \['/platform/reference'"), BagStream(bag):
        pass


def test_topics_that_do_not_interleave_are_refused_before_memory_grows(tmp_path, monkeypatch):
    bag = write_record_bag(tmp_path / "late", synthetic_record(300), pose_delay_ns=1_000_000_000)  # 100 samples
    monkeypatch.setattr(stream_module, "MAX_AHEAD", 50)
    with pytest.raises(ValueError, match="runs more than 50 messages ahead of another per-sample topic"):
        streamed(bag)
    monkeypatch.setattr(stream_module, "MAX_AHEAD", 1000)
    with pytest.raises(ValueError, match="pose stamps of ship, reference and platform do not line up"):
        streamed(bag)


def test_what_a_run_did_not_store_takes_the_stated_defaults():
    from shipvib_control.bag.run_info import RunInfo
    from shipvib_platform.actuator import ActuatorLimits
    from shipvib_platform.envelope import EnvelopeConfig

    replay = RunInfo.from_parameters(param_file_text({"hexapod_plant": {"kp_n_per_m": 5e4}}), name="replay")
    assert replay.heading_rad is None and replay.heading_text() == "replay" and replay.ramp_s == 0.0
    assert (replay.controller, replay.conditioning) == ("pid", "paper")
    assert replay.leg_margin_m == EnvelopeConfig().leg_margin_m == 0.05
    assert (replay.max_velocity_m_s, replay.max_force_n) == (ActuatorLimits().max_velocity_m_s,
                                                             ActuatorLimits().max_force_n)
    assert replay.wave_point is None and RunInfo.from_parameters("") == RunInfo()
