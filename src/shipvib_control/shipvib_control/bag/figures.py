"""The report's figures: A4 portrait pages for a test report, drawn from time bins (constant memory).

:class:`FigureTraces` bins, as the samples stream in, what the pages draw (``bins.TimeBins``:
min..max band and mean per bin). :func:`report_pages` draws the pages, :func:`save_pages` writes
them. The pages, named as the files of a .png or .svg are (``PAGES``):

1. ``pose``: per axis, the ship motion scaled as conditioned (neutral pose + the ``unlimited``
   row of /platform/conditioning), the reference and the achieved pose; below each, the
   tracking error with the seed's bound (+-50 mm, +-1 deg). An axis that only holds numerical
   noise (range under 1e-9 m or rad) is drawn flat, its scale stated.
2. ``leg-lengths``: each leg's length and set-point, the stroke limits and the conditioner's margins.
3. ``leg-drives``: each leg's velocity and drive force with the plant's limits.
4. ``sea``: the wave elevation at the hull point nearest the CG, the ship's heave, roll and pitch
   (not drawn for a run without waves, e.g. a replay).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib import rc_context
from matplotlib.axes import Axes
from matplotlib.backends.backend_pdf import PdfPages
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from shipvib_common.contract import AXES, CONDITIONING_FIELDS, LEG_STATE_FIELDS, N_LEGS
from shipvib_common.rotation import wrapped_angle
from shipvib_control.bag.bins import TimeBins
from shipvib_control.bag.record import RunRecord
from shipvib_control.bag.report import (
    ENGAGED,
    NEUTRAL_POSE,
    SEED_ORIENTATION_BOUND_RAD,
    SEED_POSITION_BOUND_M,
    TrackingStats,
    verdict_text,
)
from shipvib_control.bag.run_info import RunInfo
from shipvib_platform.geometry import emotion_1500

#: Time bins per page: about one per pixel column of a panel at 150 dpi.
N_BINS = 1000
#: The pages, in order (a .png or .svg writes page 1 at F and page p at STEM-<name>.SUFFIX).
PAGES = ("pose", "leg-lengths", "leg-drives", "sea")
A4_PORTRAIT_IN = (8.27, 11.69)
#: Below this range [m or rad] a signal is numerical noise and is drawn flat.
NOISE_RANGE = 1e-9
PNG_DPI = 150
#: Type sizes [pt]: nothing under 8 pt on paper.
STYLE = {"font.size": 8, "axes.titlesize": 9, "axes.labelsize": 8, "xtick.labelsize": 8, "ytick.labelsize": 8,
         "legend.fontsize": 8, "figure.titlesize": 10, "lines.linewidth": 0.8}

#: Pose signals, per axis (channels: ``_pose_channel``).
POSE_SIGNALS = ("ship, scaled as conditioned", "reference", "achieved", "error")
#: The last pose channel: the engage/park weight (NaN without /platform/conditioning).
ENGAGEMENT_CHANNEL = len(POSE_SIGNALS) * len(AXES)
#: Colour, line style and width of the first three (the widest below, so that equal lines all show).
_POSE_STYLES = (("tab:green", "-", 2.4), ("tab:blue", "-", 1.2), ("tab:orange", "--", 0.9))
#: Leg channels: N_LEGS * one of these + leg.
LEG_SIGNALS = ("length", "set-point", "velocity", "force")
#: Sea channels.
SEA_SIGNALS = ("wave elevation", "ship heave", "ship roll", "ship pitch")

_LEG = {name: i for i, name in enumerate(LEG_STATE_FIELDS)}
_UNLIMITED = CONDITIONING_FIELDS.index("unlimited")
_ENGAGEMENT = CONDITIONING_FIELDS.index("engagement")
_DEG = np.rad2deg(1.0)


def _pose_channel(axis: int, signal: int) -> int:
    """Channel of signal ``signal`` (index in POSE_SIGNALS) of ``axis`` in the pose bins."""
    return len(POSE_SIGNALS) * axis + signal


def _axis_unit(axis: int) -> tuple[float, str]:
    """Scale from SI and unit of an axis in the figures: mm for x, y, z; deg for the angles."""
    return (1e3, "mm") if axis < 3 else (_DEG, "deg")


class FigureTraces:
    """The pages' signals over [start_s, end_s], binned as chunks of samples arrive (``update``)."""

    def __init__(self, start_s: float, end_s: float, info: RunInfo, bins: int = N_BINS) -> None:
        self.info = info
        self.pose = TimeBins(start_s, end_s, ENGAGEMENT_CHANNEL + 1, bins)
        self.legs = TimeBins(start_s, end_s, len(LEG_SIGNALS) * N_LEGS, bins)
        self.sea = TimeBins(start_s, end_s, len(SEA_SIGNALS), bins) if info.wave_point is not None else None
        self.conditioned = False  # whether the run recorded /platform/conditioning

    def update(self, chunk: RunRecord) -> None:
        """Bin the samples of ``chunk`` (the next ones of the run)."""
        n = len(chunk)
        if n == 0:
            return
        t_s = chunk.t_s
        reference = np.hstack([chunk.reference_position_m, chunk.reference_rpy_rad])
        achieved = np.hstack([chunk.platform_position_m, chunk.platform_rpy_rad])
        error = achieved - reference
        error[:, 3:] = wrapped_angle(error[:, 3:])
        self.conditioned = len(chunk.conditioning) > 0
        conditioned = (NEUTRAL_POSE + chunk.conditioning[:, _UNLIMITED] if self.conditioned
                       else np.full((n, len(AXES)), np.nan))
        engagement = chunk.conditioning[:, _ENGAGEMENT, 0] if self.conditioned else np.full(n, np.nan)
        self.pose.update(t_s, np.column_stack([np.stack([conditioned, reference, achieved, error], axis=-1)
                                               .reshape(n, -1), engagement]))
        legs = chunk.leg_state
        self.legs.update(t_s, np.hstack([legs[:, _LEG["length_m"]], chunk.setpoints_m, legs[:, _LEG["velocity_m_s"]],
                                         legs[:, _LEG["force_n"]]]))
        if self.sea is not None:
            self.sea.update(t_s, np.column_stack([chunk.waves[:, 0, self.info.wave_point], chunk.ship_position_m[:, 2],
                                                  chunk.ship_rpy_rad[:, :2]]))


def _band(ax: Axes, bins: TimeBins, channel: int, scale: float, colour: str, label: str,
          style: str = "-", width: float = 0.8) -> Line2D:
    """Draw one channel: its min..max band and its mean; the mean's line."""
    low, high = bins.band()
    ax.fill_between(bins.time_s, low[:, channel] * scale, high[:, channel] * scale, color=colour, alpha=0.25, lw=0)
    (line,) = ax.plot(bins.time_s, bins.mean()[:, channel] * scale, style, color=colour, label=label, lw=width)
    return line


def _extremes(bins: TimeBins, channel: int) -> tuple[float, float]:
    """The smallest and largest value of a channel over the bins (NaN, NaN if it holds no finite value)."""
    low, high = bins.band()
    values = np.concatenate([low[:, channel], high[:, channel]])
    values = values[np.isfinite(values)]
    return (float(values.min()), float(values.max())) if values.size else (np.nan, np.nan)


def _span(bins: TimeBins, channel: int) -> float:
    """The range (max - min) of a channel over the bins, NaN if it holds no finite value."""
    low, high = _extremes(bins, channel)
    return high - low


def _note(ax: Axes, text: str, height: float = 0.95) -> None:
    """A remark at the panel's left, its top at ``height`` (a fraction of the panel)."""
    ax.text(0.01, height, text, transform=ax.transAxes, va="top", bbox={"fc": "white", "ec": "none", "alpha": 0.8})


def _noise(ax: Axes, bins: TimeBins, level: float, si_unit: str) -> None:
    """A flat line at ``level`` and the panel's scale: what a signal under NOISE_RANGE gets instead of itself."""
    ax.plot(bins.time_s, np.full(bins.time_s.size, level), color="0.3", gid="noise")
    ax.set_ylim(level - 1.0, level + 1.0)
    _note(ax, f"range < {NOISE_RANGE:g} {si_unit}: noise, drawn flat")


def _mark_settling(ax: Axes, settle_s: float, bins: TimeBins) -> None:
    """Shade the settling time and mark its end (the statistics start there)."""
    if settle_s > bins.start_s:
        ax.axvspan(bins.start_s, min(settle_s, bins.end_s), color="0.85", alpha=0.5, lw=0)
    if bins.start_s <= settle_s <= bins.end_s:
        ax.axvline(settle_s, color="0.3", ls=":", gid="settled")


def _mark_engaging(ax: Axes, bins: TimeBins) -> None:
    """Shade the bins where the conditioner was not fully engaged (engage, park): outside the fidelity window."""
    low, _ = bins.band()
    engaging = low[:, ENGAGEMENT_CHANNEL] < ENGAGED  # NaN (not recorded): False
    if np.any(engaging):
        ax.fill_between(bins.time_s, 0.0, 1.0, where=engaging, transform=ax.get_xaxis_transform(),
                        color="tab:purple", alpha=0.12, lw=0, gid="engaging")


def _new_page(name: str, title: str) -> Figure:
    fig = Figure(figsize=A4_PORTRAIT_IN, layout="constrained")
    fig.set_label(name)
    fig.suptitle(title)
    return fig


def _title(info: RunInfo, stats: TrackingStats, what: str) -> str:
    return (f"{info.name or 'run'}: {what}\nsea: {info.sea or 'unknown'}\nheading {info.heading_text()}, "
            f"controller {info.controller}, conditioning {info.conditioning}; settled after {stats.settle_s:g} s; "
            f"{verdict_text(stats)}")


def _pose_page(traces: FigureTraces, stats: TrackingStats) -> Figure:
    fig = _new_page("pose", _title(traces.info, stats, "pose and tracking error per axis"))
    bins = traces.pose
    grid = fig.add_gridspec(6, 2, height_ratios=[2, 1] * 3)
    first = None
    handles = []
    for axis, name in enumerate(AXES):
        row, col = 2 * (axis % 3), axis // 3
        scale, unit = _axis_unit(axis)
        si_unit = "m" if axis < 3 else "rad"
        pose = fig.add_subplot(grid[row, col], sharex=first)
        first = first or pose
        error = fig.add_subplot(grid[row + 1, col], sharex=first)
        first_signal = 0 if traces.conditioned else 1  # without the conditioner's account: no scaled ship motion
        signals = range(first_signal, len(_POSE_STYLES))
        if all(_span(bins, _pose_channel(axis, k)) < NOISE_RANGE for k in signals):
            _noise(pose, bins, NEUTRAL_POSE[axis] * scale, si_unit)
        else:
            lines = []
            for k in signals:
                colour, style, width = _POSE_STYLES[k]
                lines.append(_band(pose, bins, _pose_channel(axis, k), scale, colour, POSE_SIGNALS[k], style, width))
            handles = handles or lines
        e = _pose_channel(axis, POSE_SIGNALS.index("error"))
        bound = (SEED_POSITION_BOUND_M if axis < 3 else SEED_ORIENTATION_BOUND_RAD) * scale
        for sign in (1.0, -1.0):
            error.axhline(sign * bound, color="firebrick", ls="--", lw=0.8, gid="bound")
        if _span(bins, e) < NOISE_RANGE:
            _noise(error, bins, 0.0, si_unit)
        else:
            _band(error, bins, e, scale, "tab:red", "error")
            peak = max(abs(v) for v in _extremes(bins, e)) * scale
            if peak < 0.2 * bound:  # the bound would flatten the error: zoom on it and say so
                error.set_ylim(-1.3 * peak, 1.3 * peak)
                _note(error, f"bound \u00b1{bound:g} {unit} off scale; peak {peak:.3g} {unit}")
            else:
                error.set_ylim(-1.15 * max(bound, peak), 1.15 * max(bound, peak))
        pose.set_ylabel(f"{name} [{unit}]")
        error.set_ylabel(f"error [{unit}]")
        for ax in (pose, error):
            _mark_settling(ax, stats.settle_s, bins)
            _mark_engaging(ax, bins)
            ax.grid(True, lw=0.3)
        pose.tick_params(labelbottom=False)
        if axis % 3 == 2:
            error.set_xlabel("t [s]")
        else:
            error.tick_params(labelbottom=False)
    first.set_xlim(bins.start_s, bins.end_s)
    keys = [_key("firebrick", "--"), _key("0.3", ":")]
    labels = [h.get_label() for h in handles] + ["seed bound", "settled (statistics after)"]
    if traces.conditioned:
        keys.append(Patch(color="tab:purple", alpha=0.12))
        labels.append("engaging or parking")
    fig.legend([*handles, *keys], labels, loc="outside lower center", ncols=3)
    return fig


def _key(colour: str, style: str, width: float = 0.8) -> Line2D:
    """A legend's stand-in for reference lines drawn in every panel."""
    return Line2D([], [], color=colour, ls=style, lw=width)


def _leg_lengths_page(traces: FigureTraces, stats: TrackingStats) -> Figure:
    geometry = emotion_1500().geometry
    low, high, margin = geometry.min_leg_length_m, geometry.max_leg_length_m, traces.info.leg_margin_m
    fig = _new_page("leg-lengths", _title(traces.info, stats, f"leg lengths; stroke {low:.3f} .. {high:.3f} m, "
                                                               f"margin {margin * 1e3:g} mm"))
    grid = fig.add_gridspec(3, 2)
    first = None
    for leg in range(N_LEGS):
        ax = fig.add_subplot(grid[leg // 2, leg % 2], sharex=first, sharey=first)
        first = first or ax
        handles = [_band(ax, traces.legs, leg, 1.0, "tab:blue", "length"),
                   _band(ax, traces.legs, N_LEGS + leg, 1.0, "tab:green", "set-point", "--")]
        for value in (low, high):
            ax.axhline(value, color="firebrick", lw=1.0, gid="stroke")
        for value in (low + margin, high - margin):
            ax.axhline(value, color="darkorange", ls="--", lw=0.8, gid="margin")
        shortest, longest = _extremes(traces.legs, leg)
        headroom = min(shortest - (low + margin), (high - margin) - longest)
        _note(ax, f"{shortest:.3f} .. {longest:.3f} m; " + (f"{headroom * 1e3:.0f} mm inside the margins"
                                                           if headroom >= 0 else
                                                           f"{-headroom * 1e3:.0f} mm past a margin"), 0.22)
        ax.set_title(f"leg {leg + 1}")
        ax.set_ylabel("length [m]")
        ax.grid(True, lw=0.3)
        _mark_settling(ax, stats.settle_s, traces.legs)
        if leg >= N_LEGS - 2:
            ax.set_xlabel("t [s]")
    first.set_xlim(traces.legs.start_s, traces.legs.end_s)
    keys = [_key("firebrick", "-", 1.0), _key("darkorange", "--")]
    fig.legend([*handles, *keys], ["length", "set-point", "stroke limits", "conditioner's margins"],
               loc="outside lower center", ncols=4)
    return fig


def _leg_drives_page(traces: FigureTraces, stats: TrackingStats) -> Figure:
    info = traces.info
    fig = _new_page("leg-drives", _title(info, stats, f"leg velocities (limit {info.max_velocity_m_s:g} m/s) and "
                                                      f"drive forces (limit {info.max_force_n / 1e3:g} kN)"))
    grid = fig.add_gridspec(N_LEGS, 2)
    first, columns = None, [None, None]
    for leg in range(N_LEGS):
        for col, (signal, scale, unit, limit) in enumerate(
                ((2, 1.0, "m/s", info.max_velocity_m_s), (3, 1e-3, "kN", info.max_force_n * 1e-3))):
            ax = fig.add_subplot(grid[leg, col], sharex=first, sharey=columns[col])
            first, columns[col] = first or ax, columns[col] or ax
            channel = signal * N_LEGS + leg
            _band(ax, traces.legs, channel, scale, "tab:blue", LEG_SIGNALS[signal])
            peak = max(abs(v) for v in _extremes(traces.legs, channel)) * scale
            _note(ax, f"peak |{LEG_SIGNALS[signal]}| {peak:.3g} {unit}, {100 * peak / limit:.0f} % of the limit")
            for sign in (1.0, -1.0):
                ax.axhline(sign * limit, color="firebrick", ls="--", lw=0.8, gid="limit")
            ax.set_ylabel(f"leg {leg + 1} [{unit}]")
            ax.grid(True, lw=0.3)
            _mark_settling(ax, stats.settle_s, traces.legs)
            if leg == 0:
                ax.set_title(f"{LEG_SIGNALS[signal]} [{unit}]")
            if leg == N_LEGS - 1:
                ax.set_xlabel("t [s]")
            else:
                ax.tick_params(labelbottom=False)
    first.set_xlim(traces.legs.start_s, traces.legs.end_s)
    return fig


def _sea_page(traces: FigureTraces, stats: TrackingStats) -> Figure:
    x_m, y_m = traces.info.wave_point_m
    fig = _new_page("sea", _title(traces.info, stats, f"the sea at the CG (hull point x {x_m:.2f} m, y {y_m:.2f} m) "
                                                      "and the ship's motion at the CG"))
    bins = traces.sea
    axes = fig.subplots(3, 1, sharex=True)
    _band(axes[0], bins, 0, 1.0, "tab:blue", "wave elevation")
    axes[0].set_ylabel("wave elevation [m]")
    _band(axes[1], bins, 1, 1.0, "tab:blue", "heave")
    axes[1].set_ylabel("ship heave (CG z) [m]")
    _band(axes[2], bins, 2, _DEG, "tab:blue", "roll")
    _band(axes[2], bins, 3, _DEG, "tab:orange", "pitch")
    axes[2].set_ylabel("ship roll, pitch [deg]")
    axes[2].legend(loc="upper right")
    axes[2].set_xlabel("t [s]")
    ramp_s = traces.info.ramp_s
    for ax in axes:
        ax.grid(True, lw=0.3)
        _mark_settling(ax, stats.settle_s, bins)
        if bins.start_s <= ramp_s <= bins.end_s and ramp_s > 0.0:
            ax.axvline(ramp_s, color="tab:purple", ls="-.", lw=0.8, gid="ramp")
    if ramp_s > 0.0:
        _note(axes[0], f"dash-dot: the end of the sea's {ramp_s:g} s start-up ramp")
    axes[0].set_xlim(bins.start_s, bins.end_s)
    return fig


def report_pages(traces: FigureTraces, stats: TrackingStats) -> list[Figure]:
    """The report's pages (``PAGES`` order; no sea page without waves), as matplotlib figures."""
    with rc_context(STYLE):
        pages = [_pose_page(traces, stats), _leg_lengths_page(traces, stats), _leg_drives_page(traces, stats)]
        if traces.sea is not None and traces.sea.filled.any():
            pages.append(_sea_page(traces, stats))
    return pages


def page_paths(pages: list[Figure], path: Path) -> list[Path]:
    """Where the pages go: all in ``path`` (.pdf), or page 1 at ``path`` and page p at STEM-<name>.SUFFIX."""
    path = Path(path)
    if path.suffix.lower() == ".pdf":
        return [path]
    return [path] + [path.with_name(f"{path.stem}-{page.get_label()}{path.suffix}") for page in pages[1:]]


def save_pages(pages: list[Figure], path: Path) -> list[Path]:
    """Write the pages to ``path`` (see :func:`page_paths`); the files written."""
    paths = page_paths(pages, path)
    with rc_context(STYLE):
        if len(paths) == 1 and paths[0].suffix.lower() == ".pdf":
            with PdfPages(paths[0]) as pdf:
                for page in pages:
                    pdf.savefig(page)
        else:
            for page, target in zip(pages, paths, strict=True):
                page.savefig(target, dpi=PNG_DPI)
    return paths
