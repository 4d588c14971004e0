"""Read a WAMIT output set (.1, .3 or .2, .3fk, .4, .hst) into a :class:`HydroDatabase`.

Files (WAMIT User Manual v7, ch. 3 "Definition of quantities evaluated by WAMIT", sec. 3.1-3.4 and 3.9
"Zero and infinite wave periods" -- ch. 4 "Definitions of output quantities" in the v6 manual -- and the
numeric output files of its "Output files" chapter);
every line is whitespace separated, without a header:

- ``.1`` radiation: ``PER I J Abar_ij Bbar_ij``. Two special rows carry only ``Abar``: PER = 0 (zero
  period, infinite frequency: ``added_mass_inf``) and PER = -1 (infinite period, zero frequency: not
  kept). Capytaine's exporter writes them so too (``capytaine/io/wamit.py``: a period of 0 is PER = 0,
  an infinite one PER = -1), as BEMRosetta reads them (``freq < 0``: A(0), ``freq == 0``: A(inf), whatever
  the first column is); this reader keeps those codes with ``first_column="omega"`` as well.
- ``.3`` diffraction (Froude-Krylov + scattering) exciting force, ``.2`` the same from the Haskind
  relations (read when there is no ``.3``), ``.3fk`` its Froude-Krylov part:
  ``PER BETA I |Xbar_i| phase_deg Re Im``.
- ``.4`` motion RAOs, same columns: ``PER BETA I |xibar_i| phase_deg Re Im``.
- ``.hst`` hydrostatic and gravitational restoring: ``I J Cbar_ij``.

Only the entries WAMIT prints are set; the others are zero. Modes beyond 6 (several bodies, generalised
modes) are refused: this reads one rigid body.

Nondimensionalisation (manual sec. 3.1-3.4), with the length scale ``ULEN`` = L, n_i = 0 for a
translation (i = 1, 2, 3) and 1 for a rotation (i = 4, 5, 6):

- A_ij = Abar_ij rho L^k,          k = 3 + n_i + n_j      (3, 4, 5)
- B_ij = Bbar_ij rho omega L^k,    k = 3 + n_i + n_j
- C_ij = Cbar_ij rho g L^k,        k = 2 + n_i + n_j      (C33: 2; C34, C35: 3; C44, C45, C55: 4)
- X_i  = Xbar_i rho g A L^m,       m = 2 + n_i            (per wave amplitude A = 1 m here)
- xi_i = xibar_i A / L^n_i

Conventions (manual sec. 3.3): a complex amplitude Z means Re(Z e^{i omega t}) -- the same e^{+i omega t}
as :mod:`database` (no conjugation, unlike Capytaine's own e^{-i omega t} values) -- with the phase
(degrees in the file; the reader takes Re and Im) relative to the incident wave elevation at the origin of
the body coordinates. BETA [deg] is the angle of the direction in which the waves travel, from the x axis,
counter-clockwise seen from above: with the body's x axis along the global one (XBODY(4) = 0, assumed)
that is the database's ``heading_rad`` (0 following seas, 180 head seas) after conversion to radians.
The first column is the period in seconds (WAMIT's default IPEROUT = 1) or, with ``first_column="omega"``,
the radian frequency (IPEROUT = 2). A BETA of 360 deg or more is read as BETA - 360 (so 360 merges with 0).

Reference point: WAMIT refers forces, moments and phases to the origin of the body coordinates. When it is
not the centre of gravity, give ``origin_m`` (that origin relative to the CG, body FLU axes): the
coefficients are moved to the CG with the rigid-body transfer T (``reference_point.rigid_transfer_matrix``):
A_G = T^T A_O T, likewise B and C, X_G = T^T X_O, and the phases re-referred to the wave crest at the CG
(``reference_point.crest_phase_to_cg``); motions xi_G = T^-1 xi_O. For C this is exact to first order because
the body floats in equilibrium (the restoring potential's gradient vanishes, so its Hessian transforms as
T^T C T).

Left out: the mass matrix (WAMIT's .frc and .mmx are not read -- ``load.load_database`` builds M from the
ship parameters), forward speed, several bodies, drift forces (.8, .9), pressures. Capytaine's exporter
(3.0.0) writes the .1 matrix with I the radiating and J the influenced mode -- the transpose of WAMIT's
force-i-due-to-motion-j order read here (harmless for the symmetric radiation matrices of zero speed) --
and scales .hst with the exponents of A (3, 4, 5) instead of C's: right only for its ULEN = 1.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from shipvib_common.constants import STANDARD_GRAVITY_M_S2
from shipvib_common.errors import ConfigError
from shipvib_ship.hydro.database import HydroDatabase
from shipvib_ship.hydro.reference_point import crest_phase_to_cg, rigid_transfer_matrix

#: Extensions of a WAMIT set this reader knows (a path ending in one of them names the set's stem).
WAMIT_EXTENSIONS = (".1", ".2", ".3", ".3fk", ".3sc", ".4", ".hst", ".out", ".frc", ".pot", ".gdf", ".mmx",
                    ".8", ".9", ".cfg")
#: 1 for the rotational modes (roll, pitch, yaw), 0 for translations: the n_i of the scaling.
_ROTATION = np.array([0, 0, 0, 1, 1, 1])


def wamit_stem(path: str | Path) -> Path:
    """The stem of a WAMIT set named by its stem (``dir/name``) or by any of its files (``dir/name.1``)."""
    p = Path(path)
    return p.with_suffix("") if p.suffix.lower() in WAMIT_EXTENSIONS else p


def wamit_files(path: str | Path) -> dict[str, Path]:
    """The set's output files that exist, by extension (``{".1": Path, ".hst": Path, ...}``)."""
    stem = wamit_stem(path)
    found = {}
    for ext in (".1", ".2", ".3", ".3fk", ".4", ".hst"):
        for candidate in (stem.with_name(stem.name + ext), stem.with_name(stem.name + ext.upper())):
            if candidate.is_file():
                found[ext] = candidate
                break
    return found


def _numeric_lines(path: Path) -> list[tuple[int, list[float]]]:
    """(line number, numbers) of each non-blank line of a WAMIT file (Fortran D exponents accepted)."""
    out = []
    for number, line in enumerate(path.read_text().splitlines(), start=1):
        fields = line.replace("D", "E").replace("d", "e").split()
        if not fields:
            continue
        try:
            values = [float(f) for f in fields]
        except ValueError:
            raise ConfigError(f"{path}: line {number}: not a WAMIT numeric row: {line.strip()!r}") from None
        if not all(math.isfinite(v) for v in values):
            raise ConfigError(f"{path}: line {number}: a value is not finite: {line.strip()!r}")
        out.append((number, values))
    if not out:
        raise ConfigError(f"{path}: no data rows")
    return out


def _rows(path: Path, columns: int, lines: list[tuple[int, list[float]]] | None = None) -> np.ndarray:
    """The first ``columns`` numbers of each row (each must have that many): (N, columns) float."""
    rows = []
    for number, values in _numeric_lines(path) if lines is None else lines:
        if len(values) < columns:
            raise ConfigError(f"{path}: line {number}: expected at least {columns} numbers, got {len(values)}")
        rows.append(values[:columns])
    return np.array(rows)


def _modes(path: Path, values: np.ndarray) -> np.ndarray:
    """Zero-based mode indices from a column of WAMIT's 1..6; others refused."""
    modes = values.astype(int)
    if np.any(modes != values) or np.any(modes < 1) or np.any(modes > 6):
        raise ConfigError(f"{path}: mode indices must be 1..6 (one rigid body), got {sorted(set(values.tolist()))}")
    return modes - 1


def _frequencies(first: np.ndarray, first_column: str) -> np.ndarray:
    """Radian frequencies of the first column (period [s] or omega [rad/s])."""
    return 2.0 * math.pi / first if first_column == "period" else first.copy()


def _grid(path: Path, values: np.ndarray, what: str) -> tuple[np.ndarray, np.ndarray]:
    """Sorted unique values and each value's index in them."""
    grid, index = np.unique(values, return_inverse=True)
    if grid.size == 0:
        raise ConfigError(f"{path}: no {what}")
    return grid, index


def _read_radiation(path: Path, rho: float, ulen: float, first_column: str):
    """A (W, 6, 6), B (W, 6, 6), omega (W,) and A_inf (6, 6) or None from a .1 file."""
    lines = _numeric_lines(path)
    first = np.array([values[0] for _, values in lines])
    special_inf = first == 0.0  # PER = 0: zero period, infinite frequency (the same codes with IPEROUT = 2)
    zero_frequency = first < 0.0  # PER = -1: infinite period, zero frequency
    regular = ~(special_inf | zero_frequency)
    k = 3 + _ROTATION[:, None] + _ROTATION[None, :]
    scale_a = rho * ulen ** k
    a_inf = None
    if np.any(special_inf):
        rows = _rows(path, 4, [line for line, keep in zip(lines, special_inf, strict=True) if keep])
        a_inf = np.zeros((6, 6))
        a_inf[_modes(path, rows[:, 1]), _modes(path, rows[:, 2])] = rows[:, 3]
        a_inf *= scale_a
    if not np.any(regular):
        raise ConfigError(f"{path}: no rows at a finite, non-zero period")
    rows = _rows(path, 5, [line for line, keep in zip(lines, regular, strict=True) if keep])
    omega_rows = _frequencies(rows[:, 0], first_column)
    omega, w_index = _grid(path, omega_rows, "frequencies")
    i, j = _modes(path, rows[:, 1]), _modes(path, rows[:, 2])
    a = np.zeros((omega.size, 6, 6))
    b = np.zeros((omega.size, 6, 6))
    a[w_index, i, j] = rows[:, 3]
    b[w_index, i, j] = rows[:, 4]
    a *= scale_a
    b *= scale_a * omega[:, None, None]
    return omega, a, b, a_inf


def _read_complex(path: Path, scale_exponent_base: int, rho_g_or_one: float, ulen: float, first_column: str,
                  rotation_power: int):
    """The frequencies (W,), headings (H,) [rad] and values (W, H, 6) complex of a .2 / .3 / .3fk / .4 file.

    Each value is ``Re + i Im`` (columns 6 and 7) times ``rho_g_or_one * L^(base + rotation_power * n_i)``.
    """
    rows = _rows(path, 7)
    rows = rows[rows[:, 0] > 0.0]  # the PER = 0 / -1 limits, should a file carry them, have no waves
    omega, w_index = _grid(path, _frequencies(rows[:, 0], first_column), "frequencies")
    beta_deg = rows[:, 1]
    beta_deg = np.where(beta_deg >= 360.0, beta_deg - 360.0, beta_deg)  # into the database's [-180, 360) deg
    beta_deg = np.where(beta_deg < -180.0, beta_deg + 360.0, beta_deg)
    heading_deg, h_index = _grid(path, beta_deg, "headings")
    heading = np.radians(heading_deg)
    modes = _modes(path, rows[:, 2])
    values = np.zeros((omega.size, heading.size, 6), complex)
    values[w_index, h_index, modes] = rows[:, 5] + 1j * rows[:, 6]
    values *= rho_g_or_one * ulen ** (scale_exponent_base + rotation_power * _ROTATION)
    return omega, heading, values


def _read_hst(path: Path, rho: float, g: float, ulen: float) -> np.ndarray:
    rows = _rows(path, 3)
    i, j = _modes(path, rows[:, 0]), _modes(path, rows[:, 1])
    c = np.zeros((6, 6))
    c[i, j] = rows[:, 2]
    return c * rho * g * ulen ** (2 + _ROTATION[:, None] + _ROTATION[None, :])


def _check_grid(path: Path, name: str, grid: np.ndarray, reference: np.ndarray | None, what: str) -> None:
    if reference is not None and (grid.shape != reference.shape or not np.allclose(grid, reference, rtol=1e-6,
                                                                                     atol=1e-9)):
        raise ConfigError(f"{path}: its {what} {grid} differ from those of the set's other files {reference} "
                          f"({name})")


def read_wamit(path: str | Path, *, ulen_m: float = 1.0, rho_kg_m3: float = 1025.0,
               gravity_m_s2: float = STANDARD_GRAVITY_M_S2, origin_m=(0.0, 0.0, 0.0), cg_height_m: float = 0.0,
               depth_m: float = math.inf,
               first_column: str = "period", name: str | None = None) -> HydroDatabase:
    """Read a WAMIT set (its stem or any of its files) into a database at the CG, per metre of wave amplitude.

    Parameters
    ----------
    path : str or Path
        ``dir/name`` or ``dir/name.1`` (``.3``, ``.hst`` ...): reads whichever of name.1, name.3 (else
        name.2), name.3fk, name.4 and name.hst exist; the database lacks what is missing.
    ulen_m, rho_kg_m3, gravity_m_s2 : float
        WAMIT's length scale ULEN [m], and the water density and gravity of the run (they scale its
        nondimensional output; the defaults are ULEN = 1 and the project's sea water).
    origin_m : (3,) m
        The origin of WAMIT's body coordinates relative to the CG, body axes (x forward, y port, z up);
        zero when WAMIT's origin is the CG.
    cg_height_m : float
        Height of the CG above the still waterline [m] (the database's ``reference_point_m[2]``).
    depth_m : float
        Water depth of the run (inf: deep), for the wave number of the phase move when ``origin_m`` has a
        horizontal part.
    first_column : "period" | "omega"
        What the files' first column is (WAMIT's IPEROUT = 1 or 2).
    name : str, optional
        The database's name (default: the set's stem name).
    """
    stem = wamit_stem(path)
    if first_column not in ("period", "omega"):
        raise ConfigError(f"first_column must be 'period' or 'omega' (WAMIT IPEROUT 1 or 2), got {first_column!r}")
    for label, value in (("ulen_m", ulen_m), ("rho_kg_m3", rho_kg_m3), ("gravity_m_s2", gravity_m_s2)):
        if not (math.isfinite(value) and value > 0):
            raise ConfigError(f"{label} must be finite and > 0, got {value!r}")
    origin = np.asarray(origin_m, float).reshape(-1)
    if origin.shape != (3,) or not np.all(np.isfinite(origin)):
        raise ConfigError(f"origin_m must be 3 finite numbers [m] (WAMIT's origin relative to the CG), "
                          f"got {origin_m!r}")
    files = wamit_files(stem)
    if not files:
        raise ConfigError(f"hydro_database: no WAMIT file {stem}.1, .2, .3, .4 or .hst exists")
    rho, g, ulen = float(rho_kg_m3), float(gravity_m_s2), float(ulen_m)

    omega = heading = None
    added_mass = damping = a_inf = excitation = froude_krylov = rao = stiffness = None
    if ".1" in files:
        omega, added_mass, damping, a_inf = _read_radiation(files[".1"], rho, ulen, first_column)
    for ext, target in ((".3", "excitation"), (".2", "excitation"), (".3fk", "froude_krylov"), (".4", "rao")):
        if ext not in files or (ext == ".2" and excitation is not None):
            continue
        if target == "rao":
            w, h, values = _read_complex(files[ext], 0, 1.0, ulen, first_column, rotation_power=-1)
        else:
            w, h, values = _read_complex(files[ext], 2, rho * g, ulen, first_column, rotation_power=1)
        _check_grid(files[ext], ext, w, omega, "frequencies")
        _check_grid(files[ext], ext, h, heading, "headings")
        omega, heading = (w if omega is None else omega), (h if heading is None else heading)
        if target == "excitation":
            excitation = values
        elif target == "froude_krylov":
            froude_krylov = values
        else:
            rao = values
    if ".hst" in files:
        stiffness = _read_hst(files[".hst"], rho, g, ulen)
    if excitation is None and rao is None:
        raise ConfigError(f"hydro_database: the WAMIT set {stem} has no exciting force (.3 or .2) nor motion RAO "
                          f"(.4); found only {', '.join(sorted(files))}")

    if np.any(origin != 0.0):
        t = rigid_transfer_matrix(origin)
        if added_mass is not None:
            added_mass = t.T @ added_mass @ t
            damping = t.T @ damping @ t
        if a_inf is not None:
            a_inf = t.T @ a_inf @ t
        if stiffness is not None:
            stiffness = t.T @ stiffness @ t
        shift = crest_phase_to_cg(omega, heading, origin, gravity_m_s2=g, depth_m=depth_m)[:, :, None]
        if excitation is not None:
            excitation = np.einsum("ji,whj->whi", t, excitation) * shift
        if froude_krylov is not None:
            froude_krylov = np.einsum("ji,whj->whi", t, froude_krylov) * shift
        if rao is not None:
            rao = np.einsum("ij,whj->whi", np.linalg.inv(t), rao) * shift

    used = ", ".join(str(files[e].name) for e in sorted(files))
    return HydroDatabase(
        name=name or stem.name, omega_rad_s=omega, heading_rad=heading, added_mass=added_mass,
        radiation_damping=damping, added_mass_inf=a_inf, excitation=excitation, froude_krylov=froude_krylov,
        rao=rao, hydrostatic_stiffness=stiffness, mass_matrix=None,
        reference_point_m=np.array([-origin[0], -origin[1], float(cg_height_m)]),
        rho_kg_m3=rho, gravity_m_s2=g, depth_m=float(depth_m),
        source=f"WAMIT files {used} in {stem.parent} (ULEN {ulen:g} m, rho {rho:g} kg/m^3, g {g:g} m/s^2)")
