"""A plain RAO table (CSV) read into, and written from, a :class:`HydroDatabase`; moving RAOs to the CG.

**Format.** Optional comment lines starting with ``#``, then one header line naming 14 columns (any order)::

    omega_rad_s,heading_rad,surge_amp,surge_phase,sway_amp,sway_phase,heave_amp,heave_phase,
    roll_amp,roll_phase,pitch_amp,pitch_phase,yaw_amp,yaw_phase

(one line in the file), then one row per (frequency, heading) pair of a full grid, in any order.
``period_s`` [s] may replace ``omega_rad_s`` (omega = 2 pi / T) and ``heading_deg`` replace
``heading_rad``. The heading is the database's: the direction the waves travel relative to the bow,
counter-clockwise seen from above (0 following seas, 90 deg beam seas travelling to port, 180 head seas).
Amplitudes are >= 0: translations in m per metre of wave, rotations in rad (or deg) per metre.

**Conventions of the table** (arguments of :func:`read_rao_table`, each converted to the database's):

- ``phase`` "lead" | "lag": with the wave crest passing the reference point as eta = a cos(omega t), a
  response of amplitude R and phase p is R a cos(omega t + p) ("lead", the database's) or
  R a cos(omega t - p) ("lag"): a lag table's complex RAOs are the conjugates of a lead table's.
- ``normalisation`` "amplitude" | "height": per metre of wave amplitude (the database's) or of wave
  height H = 2 a: a height table's amplitudes are half an amplitude table's, so they are doubled.
- ``angles`` "rad" | "deg": units of the rotation amplitudes (per metre) and of every phase.
- ``reference_point_m``: the point P the RAOs are given at (their translations, and the wave crest the
  phases refer to), relative to the CG in body axes (x forward, y port, z up). Moved to the CG with
  linear rigid-body kinematics x_CG = x_P + theta x (r_CG - r_P) (rotations are the same at every point),
  and the phases re-referred from the crest at P to the crest at the CG: the wave reaches P a phase
  k (r_x cos beta + r_y sin beta) after the CG (k from omega^2 = g k tanh(k h); DNV-RP-C205 sec. 3.2).

:func:`write_rao_table` writes the database's own conventions (omega_rad_s, heading_rad, lead, per
amplitude, rad, at the CG) with every value printed to round-trip exactly (17 significant digits).

The move to the CG is every reader's: ``reference_point.rigid_transfer_matrix`` (xi_P = T xi_G, so
xi_G = T^-1 xi_P) and ``reference_point.crest_phase_to_cg`` (the phase law), derived in that module.

Left out: forward speed (encounter frequency), tables on partial grids (a full grid is required), heading
conventions other than the database's (convert a "coming from" heading beforehand), and the table's
CG height, which :func:`read_rao_table` takes as ``cg_height_m``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from shipvib_common.constants import STANDARD_GRAVITY_M_S2
from shipvib_common.errors import ConfigError
from shipvib_ship.hydro.database import DOFS, HydroDatabase
from shipvib_ship.hydro.reference_point import crest_phase_to_cg, rigid_transfer_matrix

#: The response columns, in the database's DOF order: surge_amp, surge_phase, ..., yaw_phase.
RESPONSE_COLUMNS = tuple(f"{dof}_{part}" for dof in DOFS for part in ("amp", "phase"))
#: The columns :func:`write_rao_table` writes (the database's conventions).
HEADER = ("omega_rad_s", "heading_rad") + RESPONSE_COLUMNS
_PHASES = ("lead", "lag")
_NORMALISATIONS = ("amplitude", "height")
_ANGLES = ("rad", "deg")


def _choice(name: str, value: str, allowed: tuple[str, ...]) -> str:
    if value not in allowed:
        raise ConfigError(f"{name} must be one of {', '.join(allowed)}, got {value!r}")
    return value


def read_rao_table(path: str | Path, *, phase: str = "lead", normalisation: str = "amplitude", angles: str = "rad",
                   reference_point_m=(0.0, 0.0, 0.0), cg_height_m: float = 0.0,
                   gravity_m_s2: float = STANDARD_GRAVITY_M_S2, depth_m: float = math.inf, rho_kg_m3: float = 1025.0,
                   name: str | None = None) -> HydroDatabase:
    """Read an RAO table (module docstring) into a database of RAOs at the CG in the database's conventions.

    Parameters
    ----------
    path : str or Path
        The CSV file.
    phase, normalisation, angles : str
        The table's conventions ("lead" | "lag", "amplitude" | "height", "rad" | "deg").
    reference_point_m : (3,) m
        The point the RAOs are given at, relative to the CG in body axes.
    cg_height_m : float
        The CG's height above the still waterline [m] (the database's ``reference_point_m[2]``).
    gravity_m_s2, depth_m : float
        For the wave number of the phase move (only used when ``reference_point_m`` has a horizontal part).
    rho_kg_m3 : float
        Water density recorded in the database.
    name : str, optional
        The database's name (default: the file's stem).
    """
    path = Path(path)
    _choice("phase", phase, _PHASES)
    _choice("normalisation", normalisation, _NORMALISATIONS)
    _choice("angles", angles, _ANGLES)
    point = np.asarray(reference_point_m, float).reshape(-1)
    if point.shape != (3,) or not np.all(np.isfinite(point)):
        raise ConfigError(f"reference_point_m must be 3 finite numbers [m] relative to the CG, "
                          f"got {reference_point_m!r}")
    if not path.is_file():
        raise ConfigError(f"hydro_database: RAO table {path} does not exist")
    lines = path.read_text().splitlines()
    header_at = next((i for i, line in enumerate(lines) if line.strip() and not line.lstrip().startswith("#")), None)
    if header_at is None:
        raise ConfigError(f"{path}: no header line (expected {','.join(HEADER)})")
    columns = [c.strip() for c in lines[header_at].split(",")]
    frequency = "omega_rad_s" if "omega_rad_s" in columns else "period_s"
    direction = "heading_rad" if "heading_rad" in columns else "heading_deg"
    expected = {frequency, direction, *RESPONSE_COLUMNS}
    if len(columns) != len(set(columns)) or set(columns) != expected:
        missing = sorted(expected - set(columns))
        extra = sorted(set(columns) - expected)
        raise ConfigError(f"{path}: line {header_at + 1}: bad header: missing {missing}, unexpected {extra} "
                          f"(expected omega_rad_s or period_s, heading_rad or heading_deg, then "
                          f"{', '.join(RESPONSE_COLUMNS)})")
    index = {c: i for i, c in enumerate(columns)}
    rows, numbers = [], []
    for number, line in enumerate(lines[header_at + 1:], start=header_at + 2):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        cells = [c.strip() for c in line.split(",")]
        if len(cells) != len(columns):
            raise ConfigError(f"{path}: line {number}: {len(cells)} cells, expected {len(columns)}")
        values = []
        for column, cell in zip(columns, cells, strict=True):
            try:
                value = float(cell)
            except ValueError:
                raise ConfigError(f"{path}: line {number}: column {column}: not a number: {cell!r}") from None
            if not math.isfinite(value):
                raise ConfigError(f"{path}: line {number}: column {column}: not finite: {cell!r}")
            if column.endswith("_amp") and value < 0:
                raise ConfigError(f"{path}: line {number}: column {column}: an amplitude must be >= 0, got {value}")
            values.append(value)
        rows.append(values)
        numbers.append(number)
    if not rows:
        raise ConfigError(f"{path}: no data rows after the header")
    table = np.array(rows)
    first = table[:, index[frequency]]
    if np.any(first <= 0):
        bad = numbers[int(np.argmax(first <= 0))]
        raise ConfigError(f"{path}: line {bad}: {frequency} must be > 0")
    omega_rows = first if frequency == "omega_rad_s" else 2 * math.pi / first
    heading_rows = table[:, index[direction]]
    if direction == "heading_deg":
        heading_rows = np.radians(heading_rows)
    omega, w_index = np.unique(omega_rows, return_inverse=True)
    heading, h_index = np.unique(heading_rows, return_inverse=True)
    seen = np.full((omega.size, heading.size), -1)
    for row, (wi, hi) in enumerate(zip(w_index, h_index, strict=True)):
        if seen[wi, hi] >= 0:
            raise ConfigError(f"{path}: line {numbers[row]}: ({frequency}, {direction}) pair repeats line "
                              f"{numbers[seen[wi, hi]]}")
        seen[wi, hi] = row
    if np.any(seen < 0):
        wi, hi = np.argwhere(seen < 0)[0]
        raise ConfigError(f"{path}: not a full grid: no row at omega {omega[wi]:.6g} rad/s, heading "
                          f"{math.degrees(heading[hi]):.6g} deg ({omega.size} frequencies x {heading.size} headings "
                          f"need {omega.size * heading.size} rows, got {len(rows)})")
    amp = np.stack([table[:, index[f"{dof}_amp"]] for dof in DOFS], axis=1)
    ph = np.stack([table[:, index[f"{dof}_phase"]] for dof in DOFS], axis=1)
    if angles == "deg":
        amp[:, 3:] = np.radians(amp[:, 3:])
        ph = np.radians(ph)
    if phase == "lag":
        ph = -ph
    if normalisation == "height":
        amp = 2.0 * amp  # per metre of height H = 2 a: twice as much per metre of amplitude
    rao = np.zeros((omega.size, heading.size, 6), complex)
    rao[w_index, h_index] = amp * np.exp(1j * ph)
    if np.any(point != 0.0):
        back = np.linalg.inv(rigid_transfer_matrix(point))  # xi_G = T^-1 xi_P
        rao = np.einsum("ij,whj->whi", back, rao) * crest_phase_to_cg(
            omega, heading, point, gravity_m_s2=gravity_m_s2, depth_m=depth_m)[:, :, None]
    conventions = (f"phase {phase}, per wave {normalisation}, angles in {angles}, given at {point.tolist()} m "
                   f"from the CG")
    return HydroDatabase(name=name or path.stem, omega_rad_s=omega, heading_rad=heading, rao=rao,
                         reference_point_m=np.array([0.0, 0.0, float(cg_height_m)]), rho_kg_m3=float(rho_kg_m3),
                         gravity_m_s2=float(gravity_m_s2), depth_m=float(depth_m),
                         source=f"RAO table {path} ({conventions})")


def write_rao_table(db: HydroDatabase, path: str | Path, *, rao: np.ndarray | None = None) -> Path:
    """Write the database's RAOs (or ``rao``, (W, H, 6) complex) as a table in the database's conventions.

    omega_rad_s, heading_rad, amplitudes per metre of wave amplitude (rotations in rad/m) and phases in rad,
    leading the wave crest at the CG; 17 significant digits, so :func:`read_rao_table` returns them exactly
    (to the round-off of |Z| e^{i arg Z}).
    """
    values = db.rao if rao is None else np.asarray(rao)
    shape = (np.size(db.omega_rad_s), np.size(db.heading_rad), 6)
    if values is None:
        raise ConfigError(f"{db.name}: has no RAOs to write (give rao=, e.g. a frequency-domain response)")
    if values.shape != shape or not np.all(np.isfinite(values)):
        raise ConfigError(f"rao must be {shape} finite complex values, got shape {values.shape}")
    path = Path(path)
    out = [f"# RAO table of {db.name}: {db.source}".replace("\n", " "),
           "# conventions: phase lead over the wave crest at the CG, per metre of wave amplitude, rotations in "
           "rad/m, phases in rad, heading = direction of travel relative to the bow, CCW (0 following, pi head)",
           ",".join(HEADER)]
    for i, w in enumerate(np.asarray(db.omega_rad_s, float)):
        for j, h in enumerate(np.asarray(db.heading_rad, float)):
            z = values[i, j]
            cells = [repr(float(w)), repr(float(h))]
            for amp, ph in zip(np.abs(z), np.angle(z), strict=True):
                cells += [repr(float(amp)), repr(float(ph))]
            out.append(",".join(cells))
    path.write_text("\n".join(out) + "\n")
    return path
