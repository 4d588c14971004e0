"""The report's command line and figures, on the bag of a short offline run of seed Case 1 (head seas)."""

import dataclasses
import json
import re

import numpy as np
import pytest
from harness import PARAMS
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.text import Text
from run_bag import write_record_bag

from shipvib_common.param_files import param_file_text
from shipvib_control.bag import report
from shipvib_control.bag.figures import A4_PORTRAIT_IN, PAGES, FigureTraces, page_paths, report_pages
from shipvib_control.bag.run_info import RunInfo
from shipvib_control.bag.stream import record_chunks
from shipvib_control.graph.configuration import check_param_files, resolved_sections
from shipvib_control.graph.offline import GraphConfig, run_offline
from shipvib_platform.geometry import emotion_1500
from shipvib_ship.motion import ShipMotion

DURATION_S = 40.0  # past the sea's 20 s ramp plus SETTLE_S
SETTLE_S = 10.0


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """A 40 s offline run of Case 1, its description and its bag (as the recorder would store it)."""
    configs = check_param_files([PARAMS / "graph.yaml", PARAMS / "case1.yaml"])
    cfg = GraphConfig.from_node_configs(configs)
    cfg = cfg.with_duration(DURATION_S)  # the wave generator ends there, the conditioner parks there
    record = run_offline(cfg)
    x_m, y_m, _ = ShipMotion(cfg.ship).sample_points()
    hull = np.vstack([x_m, y_m])
    info = RunInfo.from_sections(resolved_sections(configs), name="case1-40s", sea=record.sea, hull_points_m=hull)
    bag = write_record_bag(tmp_path_factory.mktemp("case1") / "case1-40s", record, hull,
                           param_file_text(resolved_sections(configs)), record.sea)
    return record, info, bag


@pytest.fixture(scope="module")
def pages(run):
    record, info, _ = run
    traces = FigureTraces(0.0, float(record.t_s[-1]), info)
    for chunk in record_chunks(record):
        traces.update(chunk)
    return {page.get_label(): page for page in report_pages(traces, report.tracking_stats(record, SETTLE_S, info))}


def lines(ax, gid):
    return [line for line in ax.get_lines() if line.get_gid() == gid]


def levels(ax, gid):
    return sorted(float(line.get_ydata()[0]) for line in lines(ax, gid))


def test_the_report_of_a_bag_prints_the_fidelity_table_and_writes_every_page(run, tmp_path, capsys):
    _, _, bag = run
    pdf, png, summary = tmp_path / "run.pdf", tmp_path / "run.png", tmp_path / "run.json"
    assert report.main([str(bag), "--settle", str(SETTLE_S), "--pdf", str(pdf), "--png", str(png),
                        "--json", str(summary)]) == 0
    out = capsys.readouterr().out
    assert "fidelity of /platform/pose over" in out and "result: within the seed's bounds" in out
    assert re.search(r"^  y +0\.000 mm +n/a +n/a +n/a +n/a", out, re.M)  # head seas: no sway to reproduce
    written = re.findall(r"^figure: (.*)$", out, re.M)
    assert written == [str(png), *(str(tmp_path / f"run-{name}.png") for name in PAGES[1:]), str(pdf)]
    assert all((tmp_path / path).stat().st_size > 10_000 for path in written)
    assert len(re.findall(rb"/Type\s*/Page\b", pdf.read_bytes())) == len(PAGES)
    stats = json.loads(summary.read_text())
    assert stats["assessed"] and stats["fidelity"]["ship"]["ratio"][1] is None  # n/a is null
    assert 0.03 < stats["fidelity"]["ship"]["ratio"][2] < 0.05  # heave: z_scale 0.04, as conditioned
    assert stats["fidelity"]["unlimited"]["correlation"][4] > 0.999  # pitch passed 1:1


def test_the_pose_page_draws_the_seeds_bounds_the_settling_and_noise_flat(pages):
    page = pages["pose"]
    assert tuple(page.get_size_inches()) == pytest.approx(A4_PORTRAIT_IN)
    axes = {ax.get_ylabel(): ax for ax in page.axes}
    errors = [ax for ax in page.axes if ax.get_ylabel().startswith("error")]
    assert len(errors) == 6
    for ax in errors:
        bound = 50.0 if ax.get_ylabel() == "error [mm]" else 1.0  # seed sec. 3.3: 5 cm, 1 deg
        assert levels(ax, "bound") == [-bound, bound]
    assert all(len(lines(ax, "settled")) == 1 for ax in page.axes)
    for name in ("y [mm]", "roll [deg]", "yaw [deg]"):  # head seas: numerical noise only
        assert len(lines(axes[name], "noise")) == 1 and len(axes[name].get_lines()) == 2  # flat line, settled
        assert any("noise" in text.get_text() for text in axes[name].texts)
    assert not lines(axes["pitch [deg]"], "noise") and len(axes["pitch [deg]"].get_lines()) == 4


def test_the_leg_pages_draw_the_stroke_the_margins_and_the_drive_limits(pages, run):
    geometry = emotion_1500().geometry
    info = run[1]
    for ax in pages["leg-lengths"].axes:
        assert levels(ax, "stroke") == pytest.approx([geometry.min_leg_length_m, geometry.max_leg_length_m])
        assert levels(ax, "margin") == pytest.approx([geometry.min_leg_length_m + info.leg_margin_m,
                                                      geometry.max_leg_length_m - info.leg_margin_m])
    drives = pages["leg-drives"].axes
    assert len(drives) == 12
    for ax in drives:
        limit = info.max_velocity_m_s if ax.get_ylabel().endswith("[m/s]") else info.max_force_n * 1e-3
        assert levels(ax, "limit") == pytest.approx([-limit, limit])
    assert (info.max_velocity_m_s, info.max_force_n) == (0.6, 2.0e4)  # ActuatorLimits' defaults: not in the files


def test_every_page_is_a4_portrait_with_no_type_under_8_pt(pages):
    assert list(pages) == list(PAGES)
    for page in pages.values():
        FigureCanvasAgg(page).draw()
        assert tuple(page.get_size_inches()) == pytest.approx(A4_PORTRAIT_IN)
        sizes = [t.get_fontsize() for t in page.findobj(Text) if t.get_visible() and t.get_text()]
        assert sizes and min(sizes) >= 8


def test_a_run_without_waves_has_no_sea_page_and_a_png_names_the_others_beside_it(run, tmp_path):
    record, info, _ = run
    traces = FigureTraces(0.0, 10.0, dataclasses.replace(info, wave_point=None, heading_rad=None))
    for chunk in record_chunks(record):
        traces.update(chunk)
    figures = report_pages(traces, report.tracking_stats(record, SETTLE_S, info))
    assert [f.get_label() for f in figures] == list(PAGES[:3])
    assert "heading replay" in figures[0].get_suptitle()
    assert page_paths(figures, tmp_path / "a.svg") == [tmp_path / "a.svg", tmp_path / "a-leg-lengths.svg",
                                                       tmp_path / "a-leg-drives.svg"]
    assert all(ax.get_xlim() == (0.0, 10.0) for f in figures for ax in f.axes)  # binned over the window only
    assert traces.pose.count.sum() == 1001


@pytest.mark.parametrize(("window", "message"), [
    (["20", "10"], "--window START END must be finite with 0 <= START < END <= 40 s (the run), got 20 10"),
    (["0", "50"], "got 0 50"),
    (["nan", "10"], "got nan 10"),
    (["-1", "10"], "got -1 10"),
])
def test_a_window_outside_the_run_is_refused_in_one_line(run, tmp_path, capsys, window, message):
    assert report.main([str(run[2]), "--window", *window, "--png", str(tmp_path / "f.png")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("shipvib-report: --window") and message in err and err.count("\n") == 1
    assert not (tmp_path / "f.png").exists()


def test_a_window_that_is_not_two_numbers_is_refused_by_the_parser(run, capsys):
    with pytest.raises(SystemExit) as exit_:
        report.main([str(run[2]), "--window", "ten", "20"])
    assert exit_.value.code == 2 and "argument --window: invalid float value: 'ten'" in capsys.readouterr().err


def test_the_help_states_how_the_pages_are_named(capsys):
    with pytest.raises(SystemExit):
        report.main(["--help"])
    assert "STEM-leg-lengths" in " ".join(capsys.readouterr().out.split())


def test_time_bins_keep_each_bins_extremes_mean_and_last_value_in_any_chunking():
    from shipvib_control.bag.bins import TimeBins

    t = np.arange(1000) * 0.01  # 0 .. 9.99 s
    values = np.column_stack([np.sin(t), t**2])
    bins = TimeBins(2.0, 6.0, 2, 8)  # 0.5 s bins over 2 .. 6 s
    for start in (0, 3, 250, 251, 777):
        stop = {0: 3, 3: 250, 250: 251, 251: 777, 777: 1000}[start]
        bins.update(t[start:stop], values[start:stop])
    inside = (t >= 2.0) & (t <= 6.0)
    index = np.minimum(((t[inside] - 2.0) / 0.5).astype(int), 7)
    for b in range(8):
        members = values[inside][index == b]
        assert bins.count[b] == len(members)
        np.testing.assert_array_equal(bins.minimum[b], members.min(axis=0))
        np.testing.assert_array_equal(bins.maximum[b], members.max(axis=0))
        np.testing.assert_array_equal(bins.last[b], members[-1])
    np.testing.assert_allclose(bins.mean(), [values[inside][index == b].mean(axis=0) for b in range(8)], rtol=1e-12)
    assert bins.count.sum() == 401  # 2.00 .. 6.00 s, both ends
