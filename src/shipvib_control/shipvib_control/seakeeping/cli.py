"""``shipvib-ship``: one ship model on its own, from the command line.

    shipvib-ship info  [--model M] [--vessel NAME] [--params FILE]... [--json]
    shipvib-ship decay --dof heave|roll|pitch [--offset X] [--duration S] [--model M] ... --csv FILE
    shipvib-ship rao   --heading DEG [--omega LO:HI:N] [--amplitude M] [--settle S] [--model M] ... --csv FILE
    shipvib-ship hydro MESH|VESSEL --out DB.nc [--mass-kg KG] [--cog X Y Z] [--gyration KXX KYY KZZ] ...
    shipvib-ship import WAMIT|CSV --out DB.nc [--phase lead|lag] [--normalisation amplitude|height] ...

The ship is ship_motion's: its parameters come from the ``--params`` files (ROS 2 parameter files; the
``ship_motion`` section), ``--vessel`` (``shipvib_ship.vessels``) and ``--model``. ``info`` prints every
derived quantity (``--json``: one JSON object); ``decay`` writes ``t,value`` of a free decay in still water;
``rao`` writes ``omega,surge,sway,heave,roll,pitch,yaw``: RAO amplitudes per metre of wave amplitude (angles
in rad/m) from regular-wave time-domain runs of the model; ``hydro`` computes a hydrodynamic database with
the BEM solver; ``import`` reads a vessel's WAMIT output or RAO table in the conventions it is written in
and writes the project's database (docs/hydrodynamics.md). Bad input: one line, exit status 2.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from shipvib_common.cli import InputError, OneLineParser, run_cli
from shipvib_common.errors import ConfigError
from shipvib_control.graph.configuration import check_param_files, config_of
from shipvib_control.seakeeping.properties import derived_quantities
from shipvib_control.seakeeping.regular_waves import SETTLE_S, free_decay, rao_from_time_domain
from shipvib_ship.config import ShipConfig
from shipvib_ship.hydro.database import DOFS
from shipvib_ship.models import load_ship_database
from shipvib_ship.vessels import VESSELS, vessel

PROG = "shipvib-ship"
MODELS = ("waterplane", "bem", "rao")


def _ship_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--model", choices=MODELS, help="the ship model (default: the parameters', else waterplane)")
    p.add_argument("--vessel", choices=tuple(VESSELS), help="the vessel (default: seed, the paper's box hull)")
    p.add_argument("--params", action="append", default=[], type=Path, metavar="FILE",
                   help="a ROS 2 parameter file with a ship_motion section (repeatable)")


def _parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog=PROG, description=__doc__.splitlines()[0].split(": ", 1)[1])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=OneLineParser)
    info = sub.add_parser("info", help="every derived quantity of the ship")
    _ship_arguments(info)
    info.add_argument("--json", action="store_true", help="one JSON object instead of a table")
    decay = sub.add_parser("decay", help="free decay in still water")
    _ship_arguments(decay)
    decay.add_argument("--dof", required=True, choices=("heave", "roll", "pitch"))
    decay.add_argument("--offset", type=float, help="initial offset [m or rad] (default: 0.1 m, 0.05 rad, 0.005 rad)")
    decay.add_argument("--duration", type=float, default=120.0, help="simulated time [s] (default 120)")
    decay.add_argument("--dt", type=float, default=0.05, help="output step [s] (default 0.05)")
    decay.add_argument("--csv", required=True, help="output file: columns t,value")
    rao = sub.add_parser("rao", help="RAOs from regular-wave time-domain runs")
    _ship_arguments(rao)
    rao.add_argument("--heading", type=float, required=True,
                     help="wave direction relative to the bow [deg]: 180 head seas, 90 beam seas, 0 following")
    rao.add_argument("--omega", default="0.2:2.0:19", help="frequencies LO:HI:N [rad/s] (default 0.2:2.0:19)")
    rao.add_argument("--amplitude", type=float, default=0.1, help="wave amplitude [m] (default 0.1)")
    rao.add_argument("--settle", type=float, default=SETTLE_S, help=f"settling time [s] (default {SETTLE_S:g})")
    rao.add_argument("--csv", required=True, help="output file: columns omega,surge,sway,heave,roll,pitch,yaw")
    hydro = sub.add_parser("hydro", help="a hydrodynamic database from the BEM solver")
    hydro.add_argument("mesh", help="a hull mesh file (any format the BEM solver reads) or a vessel name")
    hydro.add_argument("--out", required=True, help="the database to write (netCDF, .nc)")
    hydro.add_argument("--mass-kg", type=float, help="mass [kg] (default: rho x the displaced volume)")
    hydro.add_argument("--cog", type=float, nargs=3, metavar=("X", "Y", "Z"),
                       help="centre of gravity in the mesh frame [m] (z from the waterline; required for a mesh)")
    hydro.add_argument("--gyration", type=float, nargs=3, metavar=("KXX", "KYY", "KZZ"),
                       help="radii of gyration about the CG [m] (required for a mesh)")
    hydro.add_argument("--omega", default="", help="frequencies LO:HI:N [rad/s] (default: the standard grid)")
    hydro.add_argument("--headings", type=float, default=15.0,
                       help="heading step [deg] (default 15): 0..180 mirrored for a vessel, the whole turn for a mesh")
    hydro.add_argument("--resolution", type=int, help="a vessel: panels along the length (default: its database's)")
    imp = sub.add_parser("import", help="a vessel's WAMIT output or RAO table, in its conventions, to a database")
    _ship_arguments(imp)
    imp.add_argument("source", help="WAMIT stem or file (.1 .3 .hst .4), an RAO table (.csv) or a netCDF (.nc)")
    imp.add_argument("--out", required=True, help="the database to write (netCDF, .nc)")
    imp.add_argument("--phase", choices=("lead", "lag"), help="RAO table: phases lead or lag the wave crest")
    imp.add_argument("--normalisation", choices=("amplitude", "height"),
                     help="RAO table: per metre of wave amplitude or of wave height")
    imp.add_argument("--angles", choices=("rad", "deg"), help="RAO table: unit of rotations and phases")
    imp.add_argument("--reference-point", type=float, nargs=3, metavar=("X", "Y", "Z"),
                     help="RAO table: the point its motions are given at, from the CG (body FLU) [m]")
    imp.add_argument("--cg-height", type=float, help="the CG's height above the still waterline [m]")
    return parser


def ship_config(args: argparse.Namespace) -> ShipConfig:
    """ship_motion's configuration: ``--vessel``, then the ``--params`` files, then ``--model``, later ones winning.

    The launcher's order (``shipvib-run --vessel NAME --params FILE --model M``).
    """
    for path in args.params:
        if not path.is_file():
            raise InputError(f"--params: no such file: {path}")
    sources: list = []
    if args.vessel:
        sources.append((f"--vessel {args.vessel}", {"ship_motion": vessel(args.vessel).parameters()}))
    sources += args.params
    if args.model:
        sources.append(("--model", {"ship_motion": {"model": args.model}}))
    return config_of(check_param_files(sources), ShipConfig)


def frequencies(text: str) -> np.ndarray:
    """``LO:HI:N`` -> N frequencies [rad/s] from LO to HI, 0 < LO <= HI, 1 <= N <= 1000."""
    try:
        lo, hi, n = text.split(":")
        lo_f, hi_f, n_i = float(lo), float(hi), int(n)
    except ValueError:
        raise InputError(f"--omega must be LO:HI:N (rad/s, rad/s, count), got {text!r}") from None
    if not (0.0 < lo_f <= hi_f <= 50.0 and 1 <= n_i <= 1000):
        raise InputError(f"--omega must have 0 < LO <= HI <= 50 rad/s and N in [1, 1000], got {text!r}")
    return np.linspace(lo_f, hi_f, n_i)


def _write_csv(path: str, header: str, columns: np.ndarray) -> None:
    try:
        np.savetxt(path, columns, delimiter=",", header=header, comments="", fmt="%.10g")
    except OSError as err:
        raise InputError(f"--csv: cannot write {path!r}: {err.strerror or err}") from None


def _info(args: argparse.Namespace) -> None:
    config = ship_config(args)
    quantities = derived_quantities(config)
    if args.json:
        print(json.dumps(quantities, indent=2))
    else:
        for name, value in quantities.items():
            print(f"{name:36s} {value:.6g}" if isinstance(value, float) else f"{name:36s} {value}")


def _decay(args: argparse.Namespace) -> None:
    config = ship_config(args)
    if not (0.0 < args.duration <= 1e5 and 0.0 < args.dt <= 1.0):
        raise InputError(f"--duration must be in (0, 1e5] s and --dt in (0, 1] s, got {args.duration}, {args.dt}")
    t, value = free_decay(config, args.dof, args.offset, args.duration, args.dt)
    _write_csv(args.csv, "t,value", np.column_stack([t, value]))


def _rao(args: argparse.Namespace) -> None:
    config = ship_config(args)
    omegas = frequencies(args.omega)
    if not (-360.0 <= args.heading <= 360.0 and 0.0 < args.amplitude <= 10.0 and 0.0 <= args.settle <= 1e5):
        raise InputError("--heading must be in [-360, 360] deg, --amplitude in (0, 10] m and --settle in [0, 1e5] s")
    database = load_ship_database(config)
    rows = [np.abs(rao_from_time_domain(config, w, math.radians(args.heading), args.amplitude,
                                        settle_s=args.settle, database=database)) for w in omegas]
    _write_csv(args.csv, ",".join(("omega", *DOFS)), np.column_stack([omegas, np.array(rows)]))


def _hydro(args: argparse.Namespace) -> None:
    from shipvib_ship.hydro.bem import DEFAULT_OMEGA_RAD_S, compute_database, solve_time_s

    omega = frequencies(args.omega) if args.omega else DEFAULT_OMEGA_RAD_S
    if not 1.0 <= args.headings <= 180.0:
        raise InputError(f"--headings must be in [1, 180] deg, got {args.headings!r}")
    if args.mesh in VESSELS:
        v = vessel(args.mesh)
        c = v.ship_config()
        if args.resolution is not None and not 4 <= args.resolution <= 400:
            raise InputError(f"--resolution must be in [4, 400] panels, got {args.resolution}")
        mesh, lid = v.mesh(args.resolution)
        mass, cog, gyration = c.mass_kg, v.cog_m, v.radii_of_gyration_m
        symmetric = True  # the catalogue's hulls are symmetric about the centre plane: 0..180 deg, mirrored
    else:
        if args.cog is None or args.gyration is None:
            raise InputError("a mesh file needs --cog X Y Z and --gyration KXX KYY KZZ")
        import capytaine as cpt

        try:
            mesh = cpt.load_mesh(args.mesh)
        except (OSError, ValueError, NotImplementedError) as err:
            raise InputError(f"mesh: cannot read {args.mesh!r}: {err}") from None
        mesh, lid, cog, gyration = mesh.immersed_part(), None, args.cog, args.gyration
        symmetric = False  # a hull of the user's: the whole turn is solved
        mass = args.mass_kg if args.mass_kg is not None else ShipConfig().rho_kg_m3 * mesh.volume  # floating free
    top = 180.0 if symmetric else 360.0 - args.headings
    headings = np.radians(np.arange(0.0, top + 1e-9, args.headings))
    db = compute_database(mesh, lid_mesh=lid, name=Path(args.out).stem, mass_kg=mass, cog_m=cog,
                          inertia=gyration, omega_rad_s=omega, heading_rad=headings,
                          mirror_port_starboard=symmetric, source=f"shipvib-ship hydro {args.mesh}")
    path = _save(db, args.out)
    print(f"{path}: {db.omega_rad_s.size} frequencies x {db.heading_rad.size} headings, "
          f"solve {solve_time_s(db):.1f} s")


def _save(db, out: str) -> Path:
    from shipvib_ship.hydro.capytaine_io import save

    try:
        return save(db, out)
    except OSError as err:
        raise InputError(f"--out: cannot write {out!r}: {err.strerror or err}") from None


def _import(args: argparse.Namespace) -> None:
    from shipvib_ship.hydro.load import load_database

    conventions = {name: getattr(args, name) for name in ("phase", "normalisation", "angles") if getattr(args, name)}
    if args.reference_point is not None:
        conventions["reference_point_m"] = tuple(args.reference_point)
    if args.cg_height is not None:
        conventions["cg_height_m"] = args.cg_height
    db = load_database(args.source, model=args.model or "rao", config=ship_config(args), **conventions)
    path = _save(db, args.out)
    print(f"{path}: {db.name}, {db.omega_rad_s.size} frequencies x {db.heading_rad.size} headings "
          f"({'coefficients' if db.has_coefficients else 'RAOs'})")


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; return the exit status (0 ok, 2 bad input)."""

    def run() -> None:
        args = _parser().parse_args(argv)
        try:
            {"info": _info, "decay": _decay, "rao": _rao, "hydro": _hydro, "import": _import}[args.command](args)
        except ConfigError as err:  # a parameter or a database refused: one line, like the options
            raise InputError(str(err)) from None

    return run_cli(PROG, run)


if __name__ == "__main__":
    sys.exit(main())
