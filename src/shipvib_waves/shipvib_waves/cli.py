r"""Command line ``shipvib-waves``: write a spectrum or a synthesised elevation record to CSV.

    shipvib-waves spectrum --spectrum jonswap --hs 5 --tp 12.4 [--gamma 3.3] --csv S.csv
    shipvib-waves series --level 6 --duration 10800 --dt 0.1 --seed 1 \\
        [--spreading cos2s --s 10 --direction 180] --csv eta.csv

``spectrum`` writes columns ``omega,S`` [rad/s, m^2 s/rad] over the band holding
``--energy-fraction`` of m0; ``series`` writes ``t,eta`` [s, m] at the world origin.
``--level L`` (WMO code 0-9) stands for ``--hs``/``--tp``. Bad input prints one line naming
the parameter and its range and exits with status 2.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence

import numpy as np

from shipvib_common.cli import InputError, OneLineParser, run_cli
from shipvib_common.schema import specs
from shipvib_common.validation import check_range
from shipvib_waves.config import SeaConfig
from shipvib_waves.spectra import SPECTRUM_NAMES
from shipvib_waves.spreading import SPREADING_NAMES
from shipvib_waves.synthesis import build_wave_field, frequency_band

PROG = "shipvib-waves"

#: SeaConfig field -> command-line flag (to name the flag in error messages).
_FLAG_OF = {
    "spectrum": "--spectrum", "hs_m": "--hs", "tp_s": "--tp", "gamma": "--gamma", "level": "--level",
    "t1_s": "--t1", "tz_s": "--tz",
    "spreading": "--spreading", "spreading_s": "--s", "direction_rad": "--direction",
    "depth_m": "--depth", "seed": "--seed", "n_components": "--n-components",
    "n_directions": "--n-directions", "ramp_s": "--ramp", "frequency_sampling": "--sampling",
    "energy_fraction": "--energy-fraction",
    "omega_min_rad_s": "--omega-min", "omega_max_rad_s": "--omega-max",
}


def _sea_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--spectrum", default="bretschneider", help=f"one of {', '.join(SPECTRUM_NAMES)}")
    p.add_argument("--hs", type=float, default=0.0, help="significant wave height Hs [m]")
    p.add_argument("--tp", type=float, default=0.0, help="peak (modal) period Tp [s]")
    p.add_argument("--t1", type=float, default=0.0, help="ittc only, instead of --tp: mean period T1 [s]")
    p.add_argument("--tz", type=float, default=0.0, help="ittc only, instead of --tp: zero-crossing period Tz [s]")
    p.add_argument("--level", type=int, default=-1, help="WMO sea-state code 0-9 (fills --hs/--tp)")
    p.add_argument("--gamma", type=float, default=0.0, help="JONSWAP gamma [-] (0: DNV default)")
    p.add_argument("--csv", required=True, help="output CSV file")


def _parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog=PROG, description=__doc__.split("\n", 1)[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=OneLineParser)
    sp = sub.add_parser("spectrum", help="write omega,S of a spectrum")
    _sea_arguments(sp)
    sp.add_argument("--n-points", type=int, default=1000, help="number of frequencies (2..1e6)")
    sp.add_argument("--energy-fraction", type=float, default=0.9999,
                    help="fraction of m0 the written band holds [-]")
    se = sub.add_parser("series", help="write t,eta of a synthesised record at the origin")
    _sea_arguments(se)
    se.add_argument("--duration", type=float, required=True, help="record length [s]")
    se.add_argument("--dt", type=float, required=True, help="time step [s]")
    se.add_argument("--seed", type=int, default=0, help="random seed (>= 0)")
    se.add_argument("--spreading", default="long-crested", help=f"one of {', '.join(SPREADING_NAMES)}")
    se.add_argument("--s", type=float, default=10.0, help="cos-2s spreading exponent [-]")
    se.add_argument("--direction", type=float, default=180.0,
                    help="mean propagation direction relative to the bow [deg], 180 = head seas")
    se.add_argument("--depth", type=float, default=math.inf, help="water depth [m] (default: deep)")
    se.add_argument("--n-components", type=int, default=200, help="frequency components per direction")
    se.add_argument("--n-directions", type=int, default=16, help="directions of a short-crested sea")
    se.add_argument("--sampling", default="random-in-bin", help="random-in-bin or equal-energy")
    se.add_argument("--ramp", type=float, default=0.0, help="start-up ramp [s]")
    se.add_argument("--method", default="auto", choices=("auto", "direct", "fft"), help="summation path")
    return parser


def _config(args: argparse.Namespace, **extra) -> SeaConfig:
    try:
        cfg = SeaConfig(spectrum=args.spectrum, hs_m=args.hs, tp_s=args.tp, t1_s=args.t1, tz_s=args.tz,
                         level=args.level, gamma=args.gamma, **extra)
    except ValueError as err:
        name = str(err).split(" ", 1)[0]
        raise InputError(f"{_FLAG_OF.get(name, name)}: {err}") from None
    for note in cfg.warnings():
        print(f"{PROG}: warning: {note}", file=sys.stderr)
    return cfg


def _check(flag: str, value: float, lo: float, hi: float, unit: str, lo_open: bool = True) -> None:
    try:
        check_range(flag, value, lo, hi, unit, low_open=lo_open)
    except ValueError as err:
        raise InputError(str(err)) from None


def _write(path: str, header: str, columns: tuple[np.ndarray, ...]) -> None:
    try:
        np.savetxt(path, np.column_stack(columns), delimiter=",", header=header, comments="", fmt="%.12g")
    except OSError as err:
        raise InputError(f"--csv: cannot write {path!r}: {err.strerror or err}") from None


def _run_spectrum(args: argparse.Namespace) -> None:
    _check("--n-points", args.n_points, 2, 1_000_000, "", lo_open=False)
    ef = specs(SeaConfig)["energy_fraction"]
    _check("--energy-fraction", args.energy_fraction, ef.low, ef.high, "", lo_open=False)
    cfg = _config(args, energy_fraction=args.energy_fraction)
    sea = cfg.resolve()
    lo, hi = frequency_band(cfg, sea)
    omega = np.linspace(lo, hi, args.n_points)
    _write(args.csv, "omega,S", (omega, sea.density(omega)))


def _run_series(args: argparse.Namespace) -> None:
    _check("--duration", args.duration, 0.0, 1e6, "s")
    _check("--dt", args.dt, 0.0, 10.0, "s")
    _check("--direction", args.direction, -360.0, 360.0, "deg", lo_open=False)
    samples = args.duration / args.dt
    if not 1 <= samples <= 100_000_000:
        raise InputError(f"--duration/--dt must give 1 to 1e8 samples, got {samples:.3g}")
    n = int(round(samples))
    cfg = _config(args, seed=args.seed, spreading=args.spreading, spreading_s=args.s,
                  direction_rad=math.radians(args.direction), depth_m=args.depth,
                  n_components=args.n_components, n_directions=args.n_directions,
                  frequency_sampling=args.sampling, ramp_s=args.ramp)
    comps = build_wave_field(cfg)
    eta = comps.elevation_series(0.0, args.dt, n, 0.0, 0.0, method=args.method)
    _write(args.csv, "t,eta", (args.dt * np.arange(n), eta))


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; return the exit status (0 ok, 2 bad input)."""

    def run() -> None:
        args = _parser().parse_args(argv)
        if args.command == "spectrum":
            _run_spectrum(args)
        else:
            _run_series(args)

    return run_cli(PROG, run)


if __name__ == "__main__":
    raise SystemExit(main())
