"""The report of a run: tracking error against the seed's bounds, fidelity against the ship; CLI ``shipvib-report``.

Position error: Euclidean distance between /platform/reference and /platform/pose of the
same sample. Orientation error: angle of the relative rotation (geodesic distance on
SO(3)), which bounds every Euler-angle error. Both after a settling time. Fidelity: the
platform's motion against the ship's, per axis (``fidelity``). Every statistic is computed by
one :class:`RunAccumulator`, fed chunk by chunk: from a bag as it streams (``stream.BagStream``,
constant memory) or from a record in memory (:func:`tracking_stats`). docs/report.md defines them.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import sys
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from shipvib_common.contract import AXES, CONDITIONING_FIELDS, LEG_STATE_FIELDS
from shipvib_common.rotation import rotation_angle, rotation_matrix, wrapped_angle
from shipvib_control.bag.fidelity import Fidelity, FidelityAccumulator, fidelity_lines
from shipvib_control.bag.moments import AngleUnwrap, CoMoments
from shipvib_control.bag.record import RunRecord
from shipvib_control.bag.run_info import RunInfo
from shipvib_platform.geometry import emotion_1500

if TYPE_CHECKING:
    from shipvib_control.bag.figures import FigureTraces

#: The plant's counts in /platform/leg_state, in the order of ``TrackingStats.limit_counts``.
LIMIT_COUNTS = ("force_limited_periods", "velocity_limited_periods", "acceleration_limited_periods",
                "end_stop_contacts")

#: Seed section 3.3 "Evaluation": position error < 5 cm, orientation error < 1 deg.
SEED_POSITION_BOUND_M = 0.05
SEED_ORIENTATION_BOUND_RAD = np.deg2rad(1.0)

#: A reference that moves less than both after settling (RMS about the mean: the norm over x, y, z; over roll,
#: pitch, yaw) gives no verdict: a platform at rest meets any bound.
MIN_REFERENCE_POSITION_RMS_M = 1e-3
MIN_REFERENCE_ORIENTATION_RMS_RAD = np.deg2rad(0.01)

#: The platform's neutral pose (top-frame origin in platform_base, level) [m, rad]: /platform/conditioning's zero.
NEUTRAL_POSE = emotion_1500().geometry.neutral_pose
#: Engagement at or above this is fully engaged (the weight is 1 within rounding).
ENGAGED = 1.0 - 1e-9

_LEG = {name: i for i, name in enumerate(LEG_STATE_FIELDS)}
_ACCOUNT = {name: i for i, name in enumerate(CONDITIONING_FIELDS)}


@dataclasses.dataclass(frozen=True)
class TrackingStats:
    """Error statistics over the samples after ``settle_s`` (lengths m, angles rad)."""

    settle_s: float
    samples: int
    duration_s: float
    position_max_m: float
    position_rms_m: float
    orientation_max_rad: float
    orientation_rms_rad: float
    axis_max_abs: tuple  # x, y, z [m], roll, pitch, yaw [rad] (yaw wrapped)
    ship_heave_range_m: float
    ship_roll_max_rad: float
    ship_pitch_max_rad: float
    legs_outside_stroke_samples: int  # samples whose simulated leg lengths leave [l_min, l_max]
    leg_overshoot_max_m: float  # largest distance of a simulated leg length outside the stroke
    leg_force_max_n: float = 0.0  # largest |drive force| of a leg at the samples after settling
    leg_velocity_max_m_s: float = 0.0  # largest |leg velocity| at the samples after settling
    #: over the whole run, all legs: control periods beyond the force, velocity and acceleration
    #: limits, and end-stop contacts (the plant's tallies, contract.LEG_STATE_FIELDS)
    limit_counts: tuple = (0, 0, 0, 0)
    sea: str = ""  # the sea of the run in one line, when the record knows it
    point_m: tuple = (0.0, 0.0, 0.0)  # the point on board whose motion was reproduced (body FLU from the CG) [m]
    run: str = ""  # the run's name (the bag directory), when known
    ramp_s: float = 0.0  # the sea's start-up ramp (0: none or unknown)
    #: RMS about the mean of the reference after settling: the norm over x, y, z [m]; over roll, pitch, yaw [rad]
    reference_position_rms_m: float = 0.0
    reference_orientation_rms_rad: float = 0.0
    assessed: bool = True  # False: the run cannot be held against the bounds (``not_assessed`` says why)
    not_assessed: str = ""
    fidelity: Fidelity | None = None  # the platform's motion against the ship's (``fidelity.Fidelity``)

    def within_seed_bounds(self) -> bool:
        """Whether the run is assessed and both maxima are under the seed's 5 cm and 1 deg."""
        return (self.assessed and self.position_max_m < SEED_POSITION_BOUND_M
                and self.orientation_max_rad < SEED_ORIENTATION_BOUND_RAD)


class RunAccumulator:
    """Every statistic of the report, from a run's samples fed in time order, chunk by chunk (constant memory).

    ``update`` takes records of any length (a bag's stream, slices of a record, single rows);
    ``result`` gives the :class:`TrackingStats` of what was fed.
    """

    def __init__(self, settle_s: float, info: RunInfo | None = None) -> None:
        self.settle_s = float(settle_s)
        self.info = info or RunInfo()
        geometry = emotion_1500().geometry
        self._stroke_m = (geometry.min_leg_length_m, geometry.max_leg_length_m)
        self._unwrap = {name: AngleUnwrap() for name in ("ship", "reference", "platform")}
        self._reference = CoMoments(len(AXES), 1)
        self._fidelity = FidelityAccumulator()
        self._ship_signal = "CG"
        self._t_last_s = math.nan
        self._samples = 0
        self._squares = np.zeros(2)  # sums of squared position and orientation errors
        self._max = dict.fromkeys(("position", "orientation", "overshoot", "force", "velocity", "roll", "pitch"),
                                  0.0)
        self._axis_max = np.zeros(len(AXES))
        self._heave = [math.inf, -math.inf]
        self._outside = 0
        self._counts = (0, 0, 0, 0)

    def update(self, chunk: RunRecord) -> None:
        """Add the samples of ``chunk`` (the next ones of the run)."""
        if len(chunk) == 0:
            return
        self._t_last_s = float(chunk.t_s[-1])
        ship_rpy = self._unwrap["ship"](chunk.ship_rpy_rad)
        reference_rpy = self._unwrap["reference"](chunk.reference_rpy_rad)
        platform_rpy = self._unwrap["platform"](chunk.platform_rpy_rad)
        legs = chunk.leg_state
        self._counts = tuple(int(legs[-1, _LEG[name], :].sum()) for name in LIMIT_COUNTS)
        keep = chunk.t_s >= self.settle_s
        if not np.any(keep):
            return
        self._track(chunk, keep)
        reference = np.hstack([chunk.reference_position_m, reference_rpy])
        self._reference.update(reference[keep, :, None])
        account = chunk.conditioning if len(chunk.conditioning) else None
        window = keep if account is None else keep & (account[:, _ACCOUNT["engagement"], 0] >= ENGAGED)
        at_point = any(self.info.point_m) and len(chunk.point_position_m) > 0
        self._ship_signal = "point" if at_point else "CG"
        ship = np.hstack([chunk.point_position_m if at_point else chunk.ship_position_m, ship_rpy])
        achieved = np.hstack([chunk.platform_position_m, platform_rpy]) - NEUTRAL_POSE
        if account is None:
            self._fidelity.update(achieved[window], ship[window])
        else:
            self._fidelity.update(achieved[window], ship[window], account[window, _ACCOUNT["unlimited"]],
                                  account[window, _ACCOUNT["limited"]], account[window, _ACCOUNT["envelope"], 0],
                                  account[window, _ACCOUNT["gain"]])

    def _track(self, chunk: RunRecord, keep: np.ndarray) -> None:
        """The tracking error, the ship's motion and the legs at the samples after settling."""
        position_error = chunk.platform_position_m[keep] - chunk.reference_position_m[keep]
        angle_error = wrapped_angle(chunk.platform_rpy_rad[keep] - chunk.reference_rpy_rad[keep])
        distance = np.linalg.norm(position_error, axis=1)
        angle = rotation_angle(rotation_matrix(*chunk.reference_rpy_rad[keep].T),
                               rotation_matrix(*chunk.platform_rpy_rad[keep].T))
        legs = chunk.leg_state[keep]
        lengths = legs[:, _LEG["length_m"], :]
        overshoot = np.maximum(self._stroke_m[0] - lengths, lengths - self._stroke_m[1]).max(axis=1)
        heave = chunk.ship_position_m[keep, 2]
        ship_angles = np.abs(chunk.ship_rpy_rad[keep, :2])
        self._samples += int(keep.sum())
        self._squares += [np.sum(distance**2), np.sum(angle**2)]
        self._axis_max = np.maximum(self._axis_max, np.abs(np.hstack([position_error, angle_error])).max(axis=0))
        self._heave = [min(self._heave[0], float(heave.min())), max(self._heave[1], float(heave.max()))]
        self._outside += int(np.count_nonzero(overshoot > 0.0))
        for name, values in (("position", distance), ("orientation", angle), ("overshoot", overshoot),
                             ("force", np.abs(legs[:, _LEG["force_n"], :])),
                             ("velocity", np.abs(legs[:, _LEG["velocity_m_s"], :])),
                             ("roll", ship_angles[:, 0]), ("pitch", ship_angles[:, 1])):
            self._max[name] = max(self._max[name], float(values.max()))

    def _verdict(self, position_rms_m: float, orientation_rms_rad: float) -> str:
        """Why the run cannot be assessed ("" if it can)."""
        reasons = []
        if self._t_last_s < self.info.ramp_s + self.settle_s:
            reasons.append(f"the sea never developed (the {self._t_last_s:g} s run is shorter than the sea's "
                           f"{self.info.ramp_s:g} s ramp plus {self.settle_s:g} s of settling)")
        if position_rms_m < MIN_REFERENCE_POSITION_RMS_M and orientation_rms_rad < MIN_REFERENCE_ORIENTATION_RMS_RAD:
            reasons.append(f"the reference barely moved after settling (RMS {position_rms_m * 1e3:.3f} mm and "
                           f"{np.rad2deg(orientation_rms_rad):.4f} deg, under {MIN_REFERENCE_POSITION_RMS_M * 1e3:g} "
                           f"mm and {np.rad2deg(MIN_REFERENCE_ORIENTATION_RMS_RAD):g} deg)")
        return "; ".join(reasons)

    def result(self) -> TrackingStats:
        """The statistics of every sample fed so far; ValueError if none is after the settling time."""
        if self._samples == 0:
            raise ValueError(f"settle_s must be below the run's duration {self._t_last_s:.2f} s, got {self.settle_s}")
        spread = self._reference.rms()[:, 0]
        position_rms, orientation_rms = float(np.linalg.norm(spread[:3])), float(np.linalg.norm(spread[3:]))
        reason = self._verdict(position_rms, orientation_rms)
        return TrackingStats(
            settle_s=self.settle_s,
            samples=self._samples,
            duration_s=self._t_last_s,
            position_max_m=self._max["position"],
            position_rms_m=float(np.sqrt(self._squares[0] / self._samples)),
            orientation_max_rad=self._max["orientation"],
            orientation_rms_rad=float(np.sqrt(self._squares[1] / self._samples)),
            axis_max_abs=tuple(float(v) for v in self._axis_max),
            ship_heave_range_m=self._heave[1] - self._heave[0],
            ship_roll_max_rad=self._max["roll"],
            ship_pitch_max_rad=self._max["pitch"],
            legs_outside_stroke_samples=self._outside,
            leg_overshoot_max_m=self._max["overshoot"],
            leg_force_max_n=self._max["force"],
            leg_velocity_max_m_s=self._max["velocity"],
            limit_counts=self._counts,
            sea=self.info.sea,
            point_m=tuple(self.info.point_m),
            run=self.info.name,
            ramp_s=self.info.ramp_s,
            reference_position_rms_m=position_rms,
            reference_orientation_rms_rad=orientation_rms,
            assessed=not reason,
            not_assessed=reason,
            fidelity=self._fidelity.result(self._ship_signal),
        )


def analyse(chunks: Iterable[RunRecord], accumulator: RunAccumulator,
            traces: FigureTraces | None = None) -> TrackingStats:
    """Feed every chunk to the accumulator (and to ``traces``, the figures' bins, if given); its statistics."""
    for chunk in chunks:
        accumulator.update(chunk)
        if traces is not None:
            traces.update(chunk)
    return accumulator.result()


def record_info(record: RunRecord) -> RunInfo:
    """What a record knows of its run: its stored parameters (a bag's), its sea and its point on board."""
    return dataclasses.replace(RunInfo.from_parameters(record.parameters, sea=record.sea),
                               point_m=tuple(float(v) for v in record.point_m))


def tracking_stats(record: RunRecord, settle_s: float = 30.0, info: RunInfo | None = None) -> TrackingStats:
    """Statistics of a record for samples with t >= settle_s (``info``: the run's, else what the record knows)."""
    from shipvib_control.bag.stream import record_chunks  # the bag modules load rosbags: only when needed

    return analyse(record_chunks(record), RunAccumulator(settle_s, info or record_info(record)))


def settling_with_warning(duration_s: float, settle_s: float, prog: str) -> float:
    """The settling time to use: ``settle_s``, or half a run shorter than twice it (with a warning on stderr)."""
    used = min(settle_s, 0.5 * duration_s)
    if used < settle_s:
        print(f"{prog}: warning: --settle {settle_s:g} s is more than half of the {duration_s:g} s run; "
              f"using {used:g} s", file=sys.stderr)
    return used


def seconds_arg(text: str) -> float:
    """Argparse type: a finite, non-negative time in seconds."""
    value = float(text)
    if not math.isfinite(value) or value < 0.0:
        raise argparse.ArgumentTypeError(f"must be a finite time >= 0 s, got {text}")
    return value


def writable_arg(suffixes: tuple[str, ...]) -> Callable[[str], Path]:
    """Argparse type: an output file with one of ``suffixes`` in an existing, writable directory."""

    def check(text: str) -> Path:
        path = Path(text)
        if path.suffix.lower() not in suffixes:
            raise argparse.ArgumentTypeError(f"must end in {' or '.join(suffixes)}, got {text}")
        parent = path.parent if str(path.parent) else Path(".")
        if not parent.is_dir() or not os.access(parent, os.W_OK):
            raise argparse.ArgumentTypeError(f"cannot write {text}: {parent} is not a writable directory")
        return path

    return check


def check_window(window: list[float] | None, duration_s: float) -> tuple[float, float] | None:
    """The figures' time window [s], checked against the run (ValueError naming --window); None: the whole run."""
    if window is None:
        return None
    start, end = window
    if not (math.isfinite(start) and math.isfinite(end) and 0.0 <= start < end <= duration_s):
        raise ValueError(f"--window START END must be finite with 0 <= START < END <= {duration_s:g} s (the run), "
                         f"got {start:g} {end:g}")
    return float(start), float(end)


def verdict_text(stats: TrackingStats) -> str:
    """The result in a few words: within or outside the seed's bounds, or not assessed."""
    if not stats.assessed:
        return "not assessed"
    return f"{'within' if stats.within_seed_bounds() else 'OUTSIDE'} the seed's bounds (5 cm, 1 deg)"


def format_summary(stats: TrackingStats) -> str:
    """A human-readable summary with the seed's bounds, the fidelity table and the result."""
    ax = stats.axis_max_abs
    result = f"not assessed: {stats.not_assessed}" if not stats.assessed else verdict_text(stats)
    return "\n".join(
        ([f"run: {stats.run}"] if stats.run else [])
        + ([f"sea: {stats.sea}"] if stats.sea else [])
        + ([f"point on board: x {stats.point_m[0]:g} y {stats.point_m[1]:g} z {stats.point_m[2]:g} m from the CG "
            "(body FLU): the platform reproduces its motion"] if any(stats.point_m) else [])
        + [
            f"samples after settling ({stats.settle_s:g} s of {stats.duration_s:g} s): {stats.samples}",
            f"ship CG: heave range {stats.ship_heave_range_m:.2f} m, max |roll| "
            f"{np.rad2deg(stats.ship_roll_max_rad):.2f} deg, "
            f"max |pitch| {np.rad2deg(stats.ship_pitch_max_rad):.2f} deg",
            f"reference after settling: RMS {stats.reference_position_rms_m * 1e3:.2f} mm (x, y, z), "
            f"{np.rad2deg(stats.reference_orientation_rms_rad):.3f} deg (roll, pitch, yaw)",
            f"position error    max {stats.position_max_m * 1e3:8.3f} mm   rms {stats.position_rms_m * 1e3:8.3f} mm"
            f"   (seed bound {SEED_POSITION_BOUND_M * 1e3:.0f} mm)",
            f"orientation error max {np.rad2deg(stats.orientation_max_rad):8.4f} deg  rms "
            f"{np.rad2deg(stats.orientation_rms_rad):8.4f} deg  (seed bound 1 deg)",
            f"per axis max |err|: x {ax[0] * 1e3:.3f} y {ax[1] * 1e3:.3f} z {ax[2] * 1e3:.3f} mm, roll "
            f"{np.rad2deg(ax[3]):.4f} pitch {np.rad2deg(ax[4]):.4f} yaw {np.rad2deg(ax[5]):.4f} deg",
            f"legs: peak |force| {stats.leg_force_max_n / 1e3:.2f} kN, peak |velocity| "
            f"{stats.leg_velocity_max_m_s:.3f} m/s; over the run: {stats.limit_counts[0]} control periods at the "
            f"force limit, {stats.limit_counts[1]} beyond the velocity limit, {stats.limit_counts[2]} beyond the "
            f"acceleration limit, {stats.limit_counts[3]} end-stop contacts",
            f"simulated legs outside the stroke: {stats.legs_outside_stroke_samples} samples"
            f" (max {stats.leg_overshoot_max_m * 1e3:.1f} mm beyond, into the end stops)",
        ]
        + (fidelity_lines(stats.fidelity, stats.settle_s) if stats.fidelity is not None else [])
        + [f"result: {result}"]
    )


FIGURE_HELP = ("write the report's figures (A4 portrait): page 1, pose and tracking error per axis, at F; a .pdf "
               "holds every page; a .png or .svg is page 1 and the further pages go beside it as STEM-leg-lengths, "
               "STEM-leg-drives and STEM-sea (no sea page for a run without waves), with F's suffix")


def main(argv: list[str] | None = None) -> int:
    """``shipvib-report BAG [--settle S] [--window START END] [--png F] [--svg F] [--pdf F] [--json F]``."""
    from rosbags.rosbag2 import ReaderError

    from shipvib_control.bag.figures import FigureTraces, report_pages, save_pages
    from shipvib_control.bag.stream import BagStream

    parser = argparse.ArgumentParser(prog="shipvib-report", description=__doc__.splitlines()[0])
    parser.add_argument("bag", type=Path, help="bag directory (rosbag2 MCAP)")
    parser.add_argument("--settle", type=seconds_arg, default=30.0,
                        help="settling time excluded from the statistics [s]; at most half the run")
    parser.add_argument("--png", metavar="F", type=writable_arg((".png", ".svg", ".pdf")),
                        help=FIGURE_HELP + " (.png, .svg or .pdf)")
    parser.add_argument("--svg", metavar="F", type=writable_arg((".svg",)), help="as --png, F a .svg")
    parser.add_argument("--pdf", metavar="F", type=writable_arg((".pdf",)), help="as --png, F a .pdf")
    parser.add_argument("--window", nargs=2, type=float, metavar=("START", "END"),
                        help="zoom every page of the figures on START <= t <= END [s], inside the run "
                             "(the statistics still cover the whole run)")
    parser.add_argument("--json", type=writable_arg((".json",)), help="write the statistics as JSON")
    args = parser.parse_args(argv)
    figures = [path for path in (args.png, args.svg, args.pdf) if path is not None]
    try:
        with BagStream(args.bag) as stream:
            window = check_window(args.window, stream.duration_s) or (0.0, stream.duration_s)
            settle_s = settling_with_warning(stream.duration_s, args.settle, parser.prog)
            traces = FigureTraces(*window, stream.info) if figures else None
            stats = analyse(stream.chunks(), RunAccumulator(settle_s, stream.info), traces)
    except (OSError, ValueError, ReaderError) as err:
        print(f"{parser.prog}: {err}", file=sys.stderr)
        return 2
    print(format_summary(stats))
    if args.json:
        args.json.write_text(json.dumps(dataclasses.asdict(stats), indent=2))
    if traces is not None:
        pages = report_pages(traces, stats)
        for target in figures:
            for path in save_pages(pages, target):
                print(f"figure: {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
