"""Bring a vessel's hydrodynamics in: one entry point by file type, the model's requirements, the ship's check.

:func:`load_database` reads ``config.hydro_database`` (or any path) by its extension:

- ``.nc``: a Capytaine netCDF export (``capytaine_io.load``), ours or Capytaine's own;
- ``.1``, ``.2``, ``.3``, ``.4``, ``.hst`` (any file of a WAMIT set) or a stem ``dir/name`` whose WAMIT files
  exist: :func:`wamit.read_wamit`;
- ``.csv``: an RAO table, :func:`rao_table.read_rao_table`;
- empty: the seed box's packaged database (``vessels.database_path("seed")``).

The keyword ``conventions`` go to the reader (WAMIT: ``ulen_m``, ``origin_m``, ``cg_height_m``,
``first_column``, ``rho_kg_m3``, ``gravity_m_s2``, ``depth_m``; RAO table: ``phase``, ``normalisation``,
``angles``, ``reference_point_m``, ``cg_height_m``, ``gravity_m_s2``, ``depth_m``); water density and
gravity default to the ship's (``config``), the CG height above the waterline to the ship's box,
KG - T with T = m / (rho L B).

Then, by model:

- ``bem`` (Cummins' equation) needs A, B, X, C and M (``HydroDatabase.has_coefficients``). A WAMIT set
  has no mass matrix: M is built from the ship (mass_kg; radii of gyration roll_gyration_ratio * beam_m,
  pitch and yaw_gyration_ratio * length_m; about the CG, principal axes -- Fossen 2011 ch. 3, r_g = 0) and
  the database's ``source`` says so (and a log warning). Anything else missing is a ConfigError naming the
  file and the arrays, and suggesting model rao.
- ``rao`` needs RAOs or the coefficients to compute them.

A heading grid within [0, pi] (a computation on one side of a hull symmetric about its centre plane,
``symmetric=True``) is mirrored onto the full turn (``HydroDatabase.mirrored_port_starboard``).
Finally :func:`check_against_config` compares the database's mass and CG height with the ship's.
"""

from __future__ import annotations

import filecmp
import logging
import math
from dataclasses import replace
from pathlib import Path

import numpy as np

from shipvib_common.errors import ConfigError
from shipvib_ship.config import ShipConfig
from shipvib_ship.hull import BoxHull
from shipvib_ship.hydro.bem import mass_matrix  # imports Capytaine only inside its solver functions
from shipvib_ship.hydro.database import HydroDatabase
from shipvib_ship.hydro.wamit import WAMIT_EXTENSIONS, read_wamit, wamit_files

_LOG = logging.getLogger(__name__)
#: Relative tolerance of check_against_config (mass, KG).
CHECK_TOLERANCE = 0.01
MODELS = ("bem", "rao")
_WAMIT_KEYS = ("ulen_m", "origin_m", "cg_height_m", "first_column", "rho_kg_m3", "gravity_m_s2", "depth_m", "name")
_TABLE_KEYS = ("phase", "normalisation", "angles", "reference_point_m", "cg_height_m", "gravity_m_s2", "depth_m",
               "rho_kg_m3", "name")


def box_draft_m(config: ShipConfig) -> float:
    """Draft of the ship's box, T = m / (rho L B) [m]: ``hull.BoxHull``'s, the waterplane model's hull."""
    return BoxHull(config).draft_m


def config_mass_matrix(config: ShipConfig) -> np.ndarray:
    """M (6, 6) about the CG from the ship's parameters: diag(m, m, m, m kxx^2, m kyy^2, m kzz^2) (``bem``)."""
    radii = (config.roll_gyration_ratio * config.beam_m, config.pitch_gyration_ratio * config.length_m,
             config.yaw_gyration_ratio * config.length_m)
    return mass_matrix(config.mass_kg, radii)


def _kind(path: Path) -> str:
    """The kind of source, netcdf | table | wamit, by the path's extension (or the WAMIT files of a stem)."""
    suffix = path.suffix.lower()
    if suffix == ".nc":
        return "netcdf"
    if suffix == ".csv":
        return "table"
    if suffix in WAMIT_EXTENSIONS or wamit_files(path):
        return "wamit"
    if not path.exists():
        raise ConfigError(f"hydro_database: {str(path)!r} does not exist")
    raise ConfigError(f"hydro_database: {str(path)!r} is not a Capytaine netCDF (.nc), a WAMIT set (.1, .3, .hst "
                      f"or their stem) nor an RAO table (.csv)")


def packaged_draft_m(path: Path) -> float | None:
    """The design draft of the catalogue vessel whose packaged database ``path`` is, else None.

    Known by its bytes: the packaged file itself, or a copy of it (the source tree's file read by a node of a
    colcon install, which has its own copy), not a file of the user's that only has its name.
    """
    from shipvib_ship.vessels import DATA_DIR, VESSELS

    for vessel in VESSELS.values():
        packaged = DATA_DIR / vessel.database
        if path.name == vessel.database and packaged.is_file() and filecmp.cmp(path, packaged, shallow=False):
            return vessel.draft_m
    return None


def load_database(path: str | Path, *, model: str, config: ShipConfig, symmetric: bool = True,
                  draft_m: float | None = None, **conventions) -> HydroDatabase:
    """The database at ``path`` (module docstring), complete for ``model`` and checked against ``config``.

    Parameters
    ----------
    path : str or Path
        The ``hydro_database`` parameter: .nc, a WAMIT file or stem, .csv; empty for the seed's packaged one.
    model : "bem" | "rao"
        The ship model that will use it.
    config : ShipConfig
        The ship's parameters (mass matrix when the source has none; the check).
    symmetric : bool
        Whether the hull is symmetric about its centre plane (a [0, pi] heading grid is then mirrored).
    draft_m : float, optional
        The hull's draft, for the CG height check (default: a catalogue vessel's own, else the box's).
    **conventions
        The reader's conventions (module docstring).
    """
    if model not in MODELS:
        raise ConfigError(f"model must be one of {', '.join(MODELS)} to use a hydrodynamic database, got {model!r}")
    if str(path) == "":
        from shipvib_ship.vessels import database_path

        path = database_path("seed")
    path = Path(path)
    kind = _kind(path)
    default_height = config.kg_m - box_draft_m(config)
    if kind == "netcdf":
        if conventions:
            raise ConfigError(f"hydro_database: a netCDF database carries its conventions; unexpected "
                              f"{sorted(conventions)}")
        if not path.is_file():
            raise ConfigError(f"hydro_database: no such file {str(path)!r}")
        from shipvib_ship.hydro.capytaine_io import load

        db = load(path)
    else:
        allowed = _WAMIT_KEYS if kind == "wamit" else _TABLE_KEYS
        unknown = sorted(set(conventions) - set(allowed))
        if unknown:
            raise ConfigError(f"hydro_database: unknown conventions {unknown} for a "
                              f"{'WAMIT set' if kind == 'wamit' else 'RAO table'}; allowed: {', '.join(allowed)}")
        args = dict(rho_kg_m3=config.rho_kg_m3, gravity_m_s2=config.gravity_m_s2, cg_height_m=default_height)
        args.update(conventions)
        if kind == "wamit":
            if not wamit_files(path):
                raise ConfigError(f"hydro_database: no WAMIT file {path.with_suffix('')}.1, .3 or .hst exists "
                                  f"(from {str(path)!r})")
            db = read_wamit(path, **args)
        else:
            from shipvib_ship.hydro.rao_table import read_rao_table

            db = read_rao_table(path, **args)

    if draft_m is None and kind == "netcdf":
        draft_m = packaged_draft_m(path)
    check_against_config(db, config, draft_m=draft_m)
    if db.mass_matrix is None and db.added_mass is not None:
        db = replace(db, mass_matrix=config_mass_matrix(config),
                     source=f"{db.source}; mass matrix from the ship parameters (mass_kg {config.mass_kg:g} kg, "
                            f"radii of gyration {config.roll_gyration_ratio:g} B, {config.pitch_gyration_ratio:g} L, "
                            f"{config.yaw_gyration_ratio:g} L)")
        _LOG.warning("%s has no mass matrix: built from the ship parameters (mass_kg, radii of gyration)", path)
    coefficients = ("added_mass", "radiation_damping", "excitation", "hydrostatic_stiffness")
    if model == "bem" and not db.has_coefficients:
        missing = [n for n in coefficients if getattr(db, n) is None]
        raise ConfigError(f"hydro_database: {str(path)!r} lacks {', '.join(missing)}, which model bem (Cummins' "
                          f"equation) needs; use model rao for RAOs alone")
    if model == "rao" and db.rao is None and not db.has_coefficients:
        missing = [n for n in coefficients if getattr(db, n) is None]
        raise ConfigError(f"hydro_database: {str(path)!r} has no RAOs and lacks {', '.join(missing)} to compute "
                          f"them (model rao)")
    h = np.asarray(db.heading_rad, float)
    if symmetric and h[0] >= 0.0 and h[-1] <= math.pi + 1e-12 and not db.covers_all_headings():
        db = db.mirrored_port_starboard()
    return db


def check_against_config(db: HydroDatabase, config: ShipConfig, *, draft_m: float | None = None) -> None:
    """A ConfigError unless the database's mass and CG height match the ship's mass_kg and kg_m within 1 %.

    The database's mass is its mass matrix's M11 (else rho times its displaced volume; neither: not
    checked). Its KG is the CG's height above the waterline, ``reference_point_m[2]``, plus the draft
    ``draft_m``; without a draft (a database that is not a catalogue vessel's, ``draft_m`` not given) KG is
    not checked: the models take the CG's height from the database, kg_m only places the drawn hull.
    """
    if db.mass_matrix is not None:
        mass, what = float(db.mass_matrix[0, 0]), "mass matrix M11"
    elif math.isfinite(db.displacement_m3):
        mass, what = db.rho_kg_m3 * db.displacement_m3, "rho x displaced volume"
    else:
        mass = what = None
    if mass is not None and abs(mass - config.mass_kg) > CHECK_TOLERANCE * config.mass_kg:
        raise ConfigError(f"mass_kg = {config.mass_kg:.6g} kg differs from the database's mass ({what}) "
                          f"{mass:.6g} kg by more than {CHECK_TOLERANCE:.0%} ({db.name})")
    if draft_m is None:
        return
    draft = float(draft_m)
    kg = float(db.reference_point_m[2]) + draft
    if abs(kg - config.kg_m) > CHECK_TOLERANCE * config.kg_m:
        raise ConfigError(f"kg_m = {config.kg_m:.6g} m differs from the database's CG height above the keel "
                          f"{kg:.6g} m (CG {float(db.reference_point_m[2]):.6g} m above the waterline, draft "
                          f"{draft:.6g} m) by more than {CHECK_TOLERANCE:.0%} ({db.name})")
