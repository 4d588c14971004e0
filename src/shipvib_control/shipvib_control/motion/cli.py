r"""Command line ``shipvib-motion``: a measured motion record (MRU CSV) -> a bag the platform can be driven from.

    shipvib-motion import CSV --out BAG [--convention ned-frd|enu-flu] [--angles deg|rad]
                   [--columns t,roll,pitch,yaw,surge,sway,heave] [--sample-rate HZ] [--max-gap S]
                   [--point X Y Z]

Reads the record (``shipvib_control.motion.record``: columns, conventions, mean heading, resampling, lever
arm) and writes a rosbag2 MCAP bag (``BagSink``, version 9) with /clock and /ship/pose, one message each per
sample, plus the import settings in the metadata (``shipvib.import.*``, ``shipvib.sea``). Bad input prints
one line naming the option, or the file's line and column, and exits with status 2. Format, sign table and
bag contents: docs/motion_records.md.
"""

from __future__ import annotations

import argparse
import math
import shutil
import sys
from collections.abc import Sequence
from pathlib import Path

from rosbags.rosbag2 import WriterError

from shipvib_common import contract
from shipvib_common.cli import InputError, OneLineParser, run_cli
from shipvib_common.constants import NS_PER_S
from shipvib_common.errors import ConfigError
from shipvib_common.rotation import quaternion_from_euler
from shipvib_common.schema import specs
from shipvib_common.validation import check_range
from shipvib_control.bag.cdr import clock_message, pose_message
from shipvib_control.bag.sink import BagSink, bag_qos
from shipvib_control.motion.record import (
    ANGLE_UNITS,
    COLUMNS,
    CONVENTIONS,
    DEFAULT_ANGLES,
    DEFAULT_CONVENTION,
    DEFAULT_MAX_GAP_S,
    DEFAULT_SAMPLE_RATE_HZ,
    INTERPOLATION,
    ImportedMotion,
    RecordError,
    import_record,
    parse_columns,
)
from shipvib_waves.timing import RunConfig

PROG = "shipvib-motion"

#: History depth of the data QoS profile. Equal to ``shipvib_common.qos.DATA_DEPTH`` (``DATA_QOS``, as
#: ``shipvib_control.bag.recorder.recorded_qos`` writes it); not imported from there because that module
#: imports rclpy, and this one is a core (tests/contract/test_imports.py). A test checks the two are equal.
DATA_QOS_DEPTH = 100

#: The offered QoS of /clock and /ship/pose in the bag's metadata: the data profile, as in a run's bag.
BAG_QOS = {topic: bag_qos(DATA_QOS_DEPTH, reliable=True, transient_local=True)
           for topic in (contract.CLOCK, contract.SHIP_POSE)}

#: Largest |coordinate| of ``--point`` [m].
POINT_LIMIT_M = 1000.0

def _parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog=PROG, description=__doc__.split("\n", 1)[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=OneLineParser)
    im = sub.add_parser("import", help="import a motion record (CSV) into a bag with /clock and /ship/pose")
    im.add_argument("csv", metavar="CSV", help="the record: time [s] and the six motions, comma-separated")
    im.add_argument("--out", required=True, metavar="BAG", help="bag directory to create (must not exist)")
    im.add_argument("--convention", default=DEFAULT_CONVENTION, choices=CONVENTIONS,
                    help="the record's frames: ned-frd (x forward, y starboard, z down; the usual marine one) or "
                         "enu-flu (x forward, y port, z up; REP 103)")
    im.add_argument("--angles", default=DEFAULT_ANGLES, choices=ANGLE_UNITS, help="unit of roll, pitch and yaw")
    im.add_argument("--columns", metavar="NAMES",
                    help=f"the CSV's columns in order, comma-separated, from {','.join(COLUMNS)}, - to skip one "
                         "(default: the header row)")
    im.add_argument("--sample-rate", type=float, default=DEFAULT_SAMPLE_RATE_HZ, metavar="HZ",
                    help="output sample rate [Hz], the graph's (dividing 1 s into whole ns)")
    im.add_argument("--max-gap", type=float, default=DEFAULT_MAX_GAP_S, metavar="S",
                    help="longest allowed time between two rows [s]")
    im.add_argument("--point", type=float, nargs=3, default=(0.0, 0.0, 0.0), metavar=("X", "Y", "Z"),
                    help="where the MRU sits relative to the CG, ship body frame FLU [m]")
    return parser


def _checked(fn, *args, **kwargs):
    try:
        return fn(*args, **kwargs)
    except ConfigError as err:
        raise InputError(str(err)) from None


def _check_options(args: argparse.Namespace) -> None:
    rate = specs(RunConfig)["sample_rate_hz"]
    _checked(check_range, "--sample-rate", args.sample_rate, rate.low, rate.high, "Hz")
    period = NS_PER_S / args.sample_rate
    if abs(period - round(period)) > 1e-6:
        raise InputError(f"--sample-rate must divide 1 s into whole nanoseconds, got {args.sample_rate:g}")
    _checked(check_range, "--max-gap", args.max_gap, 0.0, math.inf, "s", low_open=True)
    for axis, value in zip("XYZ", args.point, strict=True):
        _checked(check_range, f"--point {axis}", value, -POINT_LIMIT_M, POINT_LIMIT_M, "m")


def _read_text(path: Path) -> str:
    try:
        return path.read_bytes().decode("utf-8-sig")
    except OSError as err:
        raise InputError(f"cannot read {str(path)!r}: {err.strerror or err}") from None
    except UnicodeDecodeError as err:
        raise InputError(f"cannot read {str(path)!r}: not UTF-8 text (byte {err.start})") from None


def import_settings(motion: ImportedMotion, source: str, angles: str, max_gap_s: float) -> dict[str, str]:
    """The bag's ``custom_data``: the import settings (``shipvib.import.*``) and the sea in one line."""
    record = motion.record
    return {
        "shipvib.sea": f"measured motion record {source}",
        "shipvib.import.source": source,
        "shipvib.import.convention": motion.convention,
        "shipvib.import.angles": angles,
        "shipvib.import.columns": ",".join(record.columns),
        "shipvib.import.columns_from": record.names_from,
        "shipvib.import.zero_columns": ",".join(record.missing),
        "shipvib.import.sample_rate_hz": repr(float(motion.sample_rate_hz)),
        "shipvib.import.max_gap_s": repr(float(max_gap_s)),
        "shipvib.import.point_m": " ".join(repr(float(v)) for v in motion.point_m),
        "shipvib.import.record_start_s": record.start_text,
        "shipvib.import.mean_heading_removed_deg": repr(math.degrees(motion.mean_heading_rad)),
        "shipvib.import.rows": str(record.rows),
        "shipvib.import.samples": str(motion.samples),
        "shipvib.import.interpolation": INTERPOLATION,
    }


def serialized_samples(motion: ImportedMotion):
    """CDR bytes of (/clock, /ship/pose) for every sample, in order (rosbags' typestore, no rclpy)."""
    rpy = motion.rpy_rad
    quats = quaternion_from_euler(rpy[:, 0], rpy[:, 1], rpy[:, 2]).tolist()
    for t_ns, position, quat in zip(motion.t_ns.tolist(), motion.position_m.tolist(), quats, strict=True):
        yield clock_message(t_ns), pose_message(t_ns, contract.WORLD_FRAME, position, quat)


def write_bag(path: Path, motion: ImportedMotion, custom_data: dict[str, str]) -> None:
    """Write /clock and /ship/pose of every sample and ``custom_data`` to a new bag at ``path``.

    A bag left half-written by an error (disk full, Ctrl-C) is removed. Raises InputError if the bag cannot
    be created or written.
    """
    try:
        sink = BagSink(path, BAG_QOS)
    except (WriterError, OSError) as err:
        raise InputError(f"--out: cannot create the bag {str(path)!r}: {err}") from None
    try:
        for clock, pose in serialized_samples(motion):
            sink.write(contract.CLOCK, clock)
            sink.write(contract.SHIP_POSE, pose)
        for key, value in custom_data.items():
            sink.set_custom_data(key, value)
        sink.close()
    except BaseException as err:
        shutil.rmtree(path, ignore_errors=True)
        if isinstance(err, (OSError, WriterError)):
            raise InputError(f"--out: cannot write the bag {str(path)!r}: {err}") from None
        raise


def run_import(args: argparse.Namespace) -> ImportedMotion:
    """``shipvib-motion import``: check the options, read and convert the record, write the bag."""
    _check_options(args)
    out = Path(args.out)
    if out.exists() or out.is_symlink():
        raise InputError(f"--out: {str(out)!r} exists; the importer never overwrites, choose a new bag directory")
    try:
        columns = parse_columns(args.columns) if args.columns is not None else None
    except RecordError as err:
        raise InputError(str(err)) from None
    source = Path(args.csv)
    text = _read_text(source)
    try:
        motion = import_record(text, convention=args.convention, angles=args.angles, columns=columns,
                               sample_rate_hz=args.sample_rate, max_gap_s=args.max_gap, point_m=args.point)
    except RecordError as err:
        raise InputError(f"{source}: {err}") from None
    for note in motion.warnings():
        print(f"{PROG}: warning: {source}: {note}", file=sys.stderr)
    write_bag(out, motion, import_settings(motion, source.name, args.angles, args.max_gap))
    print(f"{out}: {motion.samples} samples at {args.sample_rate:g} Hz over {motion.t_ns[-1] / NS_PER_S:g} s "
          f"from {motion.record.rows} rows of {source.name} ({args.convention}, {args.angles}); mean heading "
          f"{math.degrees(motion.mean_heading_rad):.2f} deg removed")
    return motion


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; return the exit status (0 ok, 2 bad input)."""
    return run_cli(PROG, lambda: run_import(_parser().parse_args(argv)))


if __name__ == "__main__":
    raise SystemExit(main())
