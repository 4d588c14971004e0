r"""Measured motion records (MRU CSV) -> the ship's CG pose in the contract's frames, on the graph's sample grid.

The pure core of ``shipvib-motion import`` (numpy and scipy only; it parses the CSV text it is given
and does no other I/O). Steps, each a function here:

1. :func:`read_record`: CSV text -> :class:`Record`: time [s] and the six motions as written, angles in
   rad, each data row's 1-based line number kept for the error messages (:class:`RecordError`).
2. :func:`relative_yaw`: the yaw relative to the record's mean heading (circular mean), unwrapped.
3. :func:`source_rotation` and :func:`to_contract`: the record's convention -> the contract's. The record's
   ZYX angles give ``R_src = Rz(yaw) Ry(pitch) Rx(roll)`` (the same sequence in both conventions: REP 103
   for ``enu-flu``; SNAME 1950 / Fossen 2011, eq. (2.18), for ``ned-frd``), then
   ``R = T R_src T`` and ``p = T p_src`` with the axis change ``T`` (:data:`FRAME_CHANGE`).
4. :func:`resample`: onto ``t_k = k * period_ns`` [ns]: attitude by spherical linear interpolation
   (Shoemake 1985; ``scipy.spatial.transform.Slerp``), translations linearly (``numpy.interp``).
5. the lever arm (:func:`import_record`): ``p_CG = p_MRU - R r`` with ``shipvib_common.lever_arm.lever``.

Frames: the record's world frame has its x axis along the ship's mean heading (as the simulated ship's
``world``); ``ned-frd``: x forward, y starboard, z down (world and body); ``enu-flu``: x forward, y port,
z up (world and body, REP 103). Sign table and format: docs/motion_records.md.

References: REP 103 (ROS standard units and coordinate conventions); T. I. Fossen, *Handbook of Marine
Craft Hydrodynamics and Motion Control*, Wiley 2011, sec. 2.2; K. Shoemake, "Animating rotation with
quaternion curves", SIGGRAPH 1985; K. V. Mardia, P. E. Jupp, *Directional Statistics*, Wiley 2000,
sec. 2.2.1 (circular mean).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from decimal import ROUND_HALF_EVEN, Decimal

import numpy as np
from numpy.typing import ArrayLike
from scipy.spatial.transform import Rotation, Slerp

from shipvib_common.constants import NS_PER_S
from shipvib_common.lever_arm import lever
from shipvib_common.rotation import euler_from_matrix, rotation_matrix

#: Column names a record may have, in the default order; ``-`` skips a column.
COLUMNS = ("t", "roll", "pitch", "yaw", "surge", "sway", "heave")
ANGLE_COLUMNS = ("roll", "pitch", "yaw")
TRANSLATION_COLUMNS = ("surge", "sway", "heave")
REQUIRED_COLUMNS = ("t", *ANGLE_COLUMNS)
SKIP = "-"

CONVENTIONS = ("ned-frd", "enu-flu")
ANGLE_UNITS = ("deg", "rad")
DEFAULT_CONVENTION = "ned-frd"
DEFAULT_ANGLES = "deg"
DEFAULT_MAX_GAP_S = 1.0
DEFAULT_SAMPLE_RATE_HZ = 100.0

#: Axis change T from the record's frames to the contract's (world ENU, body FLU); the record's world x
#: is the ship's mean heading in both. NED -> ENU and FRD -> FLU keep x and reverse y and z. T is
#: symmetric and its own inverse, so ``R = T R_src T`` and ``p = T p_src``, and the same T converts back.
FRAME_CHANGE = {
    "enu-flu": np.eye(3),
    "ned-frd": np.diag([1.0, -1.0, -1.0]),
}

#: How :func:`resample` interpolates (also written to the bag's metadata).
INTERPOLATION = "attitude: slerp (scipy.spatial.transform.Slerp); translations: linear (numpy.interp)"

#: A heading that strays further than this from its mean is reported (a turn in the record?) [rad].
HEADING_SPREAD_WARNING_RAD = math.pi / 2


class RecordError(ValueError):
    """A record that cannot be imported: the message names the line (1-based, in the file) and the column."""

    def __init__(self, message: str, line: int | None = None, column: str | None = None) -> None:
        self.message, self.line, self.column = message, line, column
        where = [f"line {line}"] if line is not None else []
        where += [f"column {column!r}"] if column is not None else []
        super().__init__(f"{', '.join(where)}: {message}" if where else message)


@dataclasses.dataclass(frozen=True)
class Record:
    """A motion record as written in its file, angles in rad; one entry per data row.

    Attributes
    ----------
    t_ns : ndarray of int64, shape (n,)
        Time since the first row [ns] (the first is 0), exact: the decimal text's difference to the first row's
        time, rounded to whole ns (a float would lose 0.24 us on a Unix-epoch time of 1.7e9 s).
    start_text : str
        The first row's time exactly as written (the record's own start time [s]).
    rpy_rad : ndarray, shape (n, 3)
        Roll, pitch, yaw [rad] in the record's convention, yaw as written (not relative to the mean).
    translation_m : ndarray, shape (n, 3)
        Surge, sway, heave [m] in the record's convention (zero for a missing column).
    lines : ndarray, shape (n,)
        1-based line number of each data row in the file.
    columns : tuple of str
        The name of every column in file order (``-`` for a skipped one).
    names_from : str
        Where the names came from: ``"--columns"`` or ``"header (line N)"``.
    missing : tuple of str
        Translation columns the record lacks (taken as zero).
    ignored : tuple of str
        Header columns that are not motions (skipped).

    """

    t_ns: np.ndarray
    start_text: str
    rpy_rad: np.ndarray
    translation_m: np.ndarray
    lines: np.ndarray
    columns: tuple[str, ...]
    names_from: str
    missing: tuple[str, ...]
    ignored: tuple[str, ...]

    @property
    def rows(self) -> int:
        """Number of data rows."""
        return len(self.t_ns)

    @property
    def t_s(self) -> np.ndarray:
        """Time since the first row [s]."""
        return self.t_ns / NS_PER_S

    @property
    def start_s(self) -> float:
        """The record's own start time [s] (the first row's time)."""
        return float(self.start_text)

    def warnings(self) -> list[str]:
        """What the import assumed: translations taken as zero, columns skipped."""
        notes = []
        if self.missing:
            notes.append(f"no {', '.join(self.missing)} column: taken as zero [m]")
        if self.ignored:
            notes.append(f"ignoring the header's columns {', '.join(self.ignored)} (not t, roll, pitch, yaw, "
                         "surge, sway or heave)")
        return notes


@dataclasses.dataclass(frozen=True)
class ImportedMotion:
    """The ship's CG pose on the sample grid, in the contract's frames (world ENU, body FLU, ZYX angles).

    Attributes
    ----------
    t_ns : ndarray of int64, shape (m,)
        Sample times ``k * period_ns`` [ns], from 0 to the last at or before the record's last time.
    position_m : ndarray, shape (m, 3)
        CG position in the world frame [m] (the record's translations, converted, minus the lever arm).
    rotation : ndarray, shape (m, 3, 3)
        Body (FLU) -> world (ENU) rotation matrices.
    rpy_rad : ndarray, shape (m, 3)
        ZYX roll, pitch, yaw [rad] of ``rotation`` (``shipvib_common.rotation.euler_from_matrix``).
    record : Record
        The record as read.
    convention : str
        The record's convention (one of :data:`CONVENTIONS`).
    sample_rate_hz : float
        Samples per second [Hz].
    point_m : ndarray, shape (3,)
        The MRU's position relative to the CG, body frame FLU [m].
    mean_heading_rad : float
        The record's mean heading [rad], in its own convention, in [0, 2 pi): removed from its yaw.
    heading_spread_rad : float
        The largest distance of the heading from its mean [rad].

    """

    t_ns: np.ndarray
    position_m: np.ndarray
    rotation: np.ndarray
    rpy_rad: np.ndarray
    record: Record
    convention: str
    sample_rate_hz: float
    point_m: np.ndarray
    mean_heading_rad: float
    heading_spread_rad: float

    @property
    def samples(self) -> int:
        """Number of output samples."""
        return len(self.t_ns)

    def warnings(self) -> list[str]:
        """The record's warnings, and a heading that strays far from its mean."""
        notes = self.record.warnings()
        if self.heading_spread_rad > HEADING_SPREAD_WARNING_RAD:
            notes.append(f"the heading strays up to {math.degrees(self.heading_spread_rad):.1f} deg from its mean "
                         f"({math.degrees(self.mean_heading_rad):.1f} deg): a turn? The world x axis is the mean")
        return notes


def parse_columns(text: str) -> tuple[str, ...]:
    """Column names from ``--columns`` text (comma-separated, in file order, ``-`` to skip a column).

    Raises RecordError for an unknown or repeated name.
    """
    names = tuple(n.strip().lower() for n in text.split(","))
    for name in names:
        if name != SKIP and name not in COLUMNS:
            raise RecordError(f"--columns: unknown column {name!r}; the names are {', '.join(COLUMNS)}, "
                              f"or {SKIP} to skip a column")
    _check_repeated(names, "--columns")
    return names


def _check_repeated(names: Sequence[str], where: str, line: int | None = None) -> None:
    seen = set()
    for name in names:
        if name in seen and name != SKIP:
            raise RecordError(f"{where} names column {name!r} twice", line=line)
        seen.add(name)


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _column_values(fields: list[list[str]], index: int, name: str, lines: np.ndarray) -> tuple[np.ndarray, list[str]]:
    """Column ``index`` of every row as floats, and its cells' text; RecordError at a bad cell."""
    cells = [row[index] for row in fields]
    try:
        values = np.asarray(cells).astype(float)
    except ValueError:
        for j, cell in enumerate(cells):
            if not _is_number(cell):
                what = "empty" if not cell.strip() else f"not a number: {cell.strip()!r}"
                raise RecordError(what, int(lines[j]), name) from None
        raise
    bad = np.flatnonzero(~np.isfinite(values))
    if bad.size:
        j = bad[0]
        raise RecordError("NaN" if np.isnan(values[j]) else f"not finite: {cells[j].strip()!r}", int(lines[j]), name)
    return values, cells


def _relative_ns(cells: list[str], lines: np.ndarray) -> np.ndarray:
    """Exact time since the first cell [ns] of decimal texts (already checked to be finite numbers)."""
    first = Decimal(cells[0])
    ns = [int(((Decimal(c) - first) * NS_PER_S).to_integral_value(ROUND_HALF_EVEN)) for c in cells]
    far = next((j for j, v in enumerate(ns) if abs(v) >= 2**62), None)
    if far is not None:
        raise RecordError(f"time {cells[far].strip()} s is more than 146 years from the first row's", int(lines[far]),
                          "t")
    return np.array(ns, dtype=np.int64)


def read_record(text: str, columns: Sequence[str] | None = None, angles: str = DEFAULT_ANGLES,
                max_gap_s: float = DEFAULT_MAX_GAP_S) -> Record:
    """Parse the CSV text of a motion record.

    Parameters
    ----------
    text : str
        The file's text: comma-separated, ``#`` starts a comment line, blank lines are skipped.
    columns : sequence of str, optional
        The columns' names in order (:func:`parse_columns`). Without them the first non-comment line is a
        header naming them (case-insensitive; names other than :data:`COLUMNS` are skipped). With them, a first
        line none of whose fields is a number is a header and is skipped.
    angles : {"deg", "rad"}
        Unit of roll, pitch and yaw in the file.
    max_gap_s : float
        Longest allowed time between two rows [s].

    Raises
    ------
    RecordError
        A missing time or angle column, a row with the wrong number of fields, a cell that is not a finite
        number, a time not after the previous one, a gap beyond ``max_gap_s``, a roll or pitch beyond +-90 deg
        (in rad: likely degrees; also a yaw beyond +-2 pi rad), fewer than 2 rows. The error names the line
        and the column.

    """
    if angles not in ANGLE_UNITS:
        raise RecordError(f"angles must be one of {', '.join(ANGLE_UNITS)}, got {angles!r}")
    content = [(i, s) for i, s in enumerate((ln.strip() for ln in text.split("\n")), 1)
               if s and not s.startswith("#")]
    header_line = None
    if columns is None:
        if not content:
            raise RecordError("no header row and no data rows (give --columns to name the columns)")
        header_line, header = content.pop(0)
        found = [n.strip().lower() for n in header.split(",")]
        if all(_is_number(n) for n in found):
            raise RecordError("no header row naming the columns (give --columns t,roll,pitch,yaw,surge,sway,heave)",
                              line=header_line)
        _check_repeated(found, "the header", header_line)
        ignored = tuple(n for n in found if n not in COLUMNS)
        names = tuple(n if n in COLUMNS else SKIP for n in found)
        names_from = f"header (line {header_line})"
    else:
        names = tuple(columns)
        ignored = ()
        names_from = "--columns"
        if content and not any(_is_number(f) for f in content[0][1].split(",")):
            header_line = content.pop(0)[0]
    for name in REQUIRED_COLUMNS:
        if name not in names:
            given = ", ".join(n for n in names if n != SKIP) or "none"
            hint = "" if columns is not None else " (give --columns to name the columns)"
            raise RecordError(f"missing column {name!r}: the {names_from} names {given}{hint}", line=header_line)
    if len(content) < 2:
        where = f" (line {content[0][0]})" if content else ""
        raise RecordError(f"{len(content)} data row{'' if len(content) == 1 else 's'}{where}: at least 2 are needed")

    lines = np.fromiter((i for i, _ in content), dtype=np.int64, count=len(content))
    fields = [s.split(",") for _, s in content]
    counts = np.fromiter(map(len, fields), dtype=np.int64, count=len(fields))
    wrong = np.flatnonzero(counts != len(names))
    if wrong.size:
        j = wrong[0]
        raise RecordError(f"{counts[j]} fields, expected {len(names)} ({','.join(names)}, from the {names_from})",
                          line=int(lines[j]))

    index = {name: names.index(name) for name in COLUMNS if name in names}
    t_cells = _column_values(fields, index["t"], "t", lines)[1]
    t_ns = _relative_ns(t_cells, lines)
    scale = math.pi / 180.0 if angles == "deg" else 1.0
    rpy = np.column_stack([_column_values(fields, index[n], n, lines)[0] for n in ANGLE_COLUMNS]) * scale
    missing = tuple(n for n in TRANSLATION_COLUMNS if n not in index)
    translation = np.column_stack([
        _column_values(fields, index[n], n, lines)[0] if n in index else np.zeros(len(fields))
        for n in TRANSLATION_COLUMNS
    ])

    dt_ns = np.diff(t_ns)
    back = np.flatnonzero(dt_ns <= 0)
    if back.size:
        j = back[0]
        raise RecordError(f"time {t_cells[j + 1].strip()} s is not after the previous row's {t_cells[j].strip()} s "
                          f"(line {lines[j]}): the time must increase", int(lines[j + 1]), "t")
    gaps = np.flatnonzero(dt_ns > max_gap_s * NS_PER_S)
    if gaps.size:
        j = gaps[0]
        raise RecordError(f"a gap of {dt_ns[j] / NS_PER_S:.6g} s after line {lines[j]} is longer than the maximum "
                          f"gap, {max_gap_s:g} s (--max-gap)", int(lines[j + 1]), "t")
    _check_angles(rpy, angles, lines)
    return Record(t_ns=t_ns, start_text=t_cells[0].strip(), rpy_rad=rpy, translation_m=translation, lines=lines,
                  columns=names, names_from=names_from, missing=missing, ignored=ignored)


def _check_angles(rpy: np.ndarray, angles: str, lines: np.ndarray) -> None:
    """Roll and pitch within +-pi/2; in a record declared rad, a value beyond it (or a yaw beyond 2 pi) is degrees."""
    limits = {"roll": math.pi / 2, "pitch": math.pi / 2, "yaw": 2 * math.pi if angles == "rad" else math.inf}
    for c, (name, limit) in enumerate(limits.items()):
        beyond = np.flatnonzero(np.abs(rpy[:, c]) > limit)
        if not beyond.size:
            continue
        j = beyond[0]
        if angles == "rad":
            bound = "+-pi/2" if name != "yaw" else "+-2 pi"
            why = f"{rpy[j, c]:.6g} is beyond {bound} rad in a record declared in rad: degrees? (--angles deg)"
        else:
            why = f"{math.degrees(rpy[j, c]):.6g} deg is beyond +-90 deg: not a ship's {name}"
        raise RecordError(why, int(lines[j]), name)


def relative_yaw(yaw_rad: ArrayLike) -> tuple[np.ndarray, float, float]:
    """The yaw relative to the record's mean heading, without 2 pi jumps.

    The mean heading is the circular mean ``atan2(mean sin, mean cos)`` (Mardia & Jupp 2000, sec. 2.2.1)
    over the rows (a compass heading of 350-10 deg has the mean 0, not 180). The yaw is unwrapped
    (``numpy.unwrap``: steps of less than pi between rows, which the maximum gap assures for any ship), then
    the mean is taken off; the first row's relative yaw is in (-pi, pi].

    Returns
    -------
    relative : ndarray, rad
    mean : float
        The mean heading [rad] in [0, 2 pi), in the record's own convention.
    spread : float
        The largest ``|relative|`` [rad].

    """
    yaw = np.asarray(yaw_rad, dtype=float)
    mean = math.atan2(float(np.mean(np.sin(yaw))), float(np.mean(np.cos(yaw)))) % (2 * math.pi)
    unwrapped = np.unwrap(yaw)
    first = (unwrapped[0] - mean + math.pi) % (2 * math.pi) - math.pi
    relative = first + (unwrapped - unwrapped[0])
    return relative, mean, float(np.max(np.abs(relative)))


def source_rotation(rpy_rad: ArrayLike) -> np.ndarray:
    """``R_src = Rz(yaw) Ry(pitch) Rx(roll)``, body -> world in the record's own frames, shape (n, 3, 3)."""
    rpy = np.asarray(rpy_rad, dtype=float)
    return rotation_matrix(rpy[..., 0], rpy[..., 1], rpy[..., 2])


def to_contract(rotation: ArrayLike, translation_m: ArrayLike, convention: str) -> tuple[np.ndarray, np.ndarray]:
    """Rotation and translation in the record's convention -> the contract's (world ENU, body FLU).

    ``R = T R_src T`` (world axes changed on the left, body axes on the right: ``T^-1 = T^T = T``) and
    ``p = T p_src`` with ``T`` = :data:`FRAME_CHANGE` ``[convention]``. As T is its own inverse, calling this
    again converts back.
    """
    if convention not in FRAME_CHANGE:
        raise RecordError(f"convention must be one of {', '.join(CONVENTIONS)}, got {convention!r}")
    change = FRAME_CHANGE[convention]
    rot = change @ np.asarray(rotation, dtype=float) @ change
    return rot, np.asarray(translation_m, dtype=float) @ change.T


def sample_period_ns(sample_rate_hz: float) -> int:
    """The sample period [ns] of a rate that divides 1 s into whole nanoseconds (as ``RunConfig``)."""
    period = NS_PER_S / sample_rate_hz
    if not (math.isfinite(period) and period >= 1.0 and abs(period - round(period)) <= 1e-6):
        raise RecordError(f"the sample rate must divide 1 s into whole nanoseconds, got {sample_rate_hz!r} Hz")
    return round(period)


def resample(t_ns: ArrayLike, rotation: ArrayLike, translation_m: ArrayLike,
             period_ns: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rotations and translations at irregular times -> samples ``t_k = k * period_ns``, k = 0 .. m - 1.

    Parameters
    ----------
    t_ns : ndarray of int, shape (n,)
        Strictly increasing times [ns], the first 0.
    rotation : ndarray, shape (n, 3, 3)
        Rotation matrices at those times.
    translation_m : ndarray, shape (n, 3)
        Translations [m] at those times.
    period_ns : int
        Sample period [ns].

    Returns
    -------
    t_ns : ndarray of int64, shape (m,)
        ``k * period_ns``; the last is at or before the last time ``t_ns[-1]``.
    rotation : ndarray, shape (m, 3, 3)
        Spherical linear interpolation between the two neighbouring rotations (the geodesic on SO(3), so no
        Euler-angle wrap ever shows: a yaw through +-180 deg is as smooth as through 0).
    translation_m : ndarray, shape (m, 3)
        Linear interpolation (first order like the slerp; it neither overshoots nor rings at a gap).

    """
    times = np.asarray(t_ns, dtype=np.int64)
    t = times / NS_PER_S
    out_ns = np.arange(int(times[-1]) // period_ns + 1, dtype=np.int64) * period_ns
    at = out_ns / NS_PER_S  # <= t[-1]: out_ns <= times[-1] and the division is monotonic
    rot = Slerp(t, Rotation.from_matrix(np.asarray(rotation, dtype=float)))(at).as_matrix()
    p = np.asarray(translation_m, dtype=float)
    pos = np.column_stack([np.interp(at, t, p[:, i]) for i in range(3)])
    return out_ns, rot, pos


def import_record(text: str, *, convention: str = DEFAULT_CONVENTION, angles: str = DEFAULT_ANGLES,
                  columns: Sequence[str] | None = None, sample_rate_hz: float = DEFAULT_SAMPLE_RATE_HZ,
                  max_gap_s: float = DEFAULT_MAX_GAP_S, point_m: ArrayLike = (0.0, 0.0, 0.0)) -> ImportedMotion:
    """A record's CSV text -> the CG pose on the sample grid, in the contract's frames.

    Parameters
    ----------
    text, columns, angles, max_gap_s
        As :func:`read_record`.
    convention : {"ned-frd", "enu-flu"}
        The record's frames (:data:`FRAME_CHANGE`).
    sample_rate_hz : float
        Output sample rate [Hz]; it must divide 1 s into whole ns.
    point_m : (3,) float
        Where the MRU sits relative to the CG, body frame FLU [m]: ``p_CG = p_MRU - R r``.

    Raises
    ------
    RecordError
        Bad input (see :func:`read_record`), or a record shorter than one sample period.

    """
    if convention not in FRAME_CHANGE:
        raise RecordError(f"convention must be one of {', '.join(CONVENTIONS)}, got {convention!r}")
    period_ns = sample_period_ns(sample_rate_hz)
    point = np.asarray(point_m, dtype=float).reshape(3)
    record = read_record(text, columns=columns, angles=angles, max_gap_s=max_gap_s)
    yaw, mean, spread = relative_yaw(record.rpy_rad[:, 2])
    rpy_src = np.column_stack([record.rpy_rad[:, :2], yaw])
    rot_src = source_rotation(rpy_src)
    rot, mru = to_contract(rot_src, record.translation_m, convention)
    t_ns, rot_k, mru_k = resample(record.t_ns, rot, mru, period_ns)
    if len(t_ns) < 2:
        raise RecordError(f"the record spans {record.t_ns[-1] / NS_PER_S:.6g} s (lines {record.lines[0]} to "
                          f"{record.lines[-1]}), less than one sample period at {sample_rate_hz:g} Hz: "
                          "fewer than 2 samples")
    cg = mru_k - lever(rot_k, point)
    return ImportedMotion(t_ns=t_ns, position_m=cg, rotation=rot_k, rpy_rad=euler_from_matrix(rot_k), record=record,
                          convention=convention, sample_rate_hz=float(sample_rate_hz), point_m=point,
                          mean_heading_rad=mean, heading_spread_rad=spread)
