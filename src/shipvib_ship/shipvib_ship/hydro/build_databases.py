"""Regenerate the packaged hydrodynamic databases (data/<vessel>.nc) with Capytaine.

``python -m shipvib_ship.hydro.build_databases [--vessel NAME] [--resolution N] [--out DIR]``

``python -m shipvib_ship.hydro.build_databases --convergence [--vessel NAME]`` instead prints the mesh
convergence table of docs/hydrodynamics.md: for each resolution of ``CONVERGENCE``, the relative change
of A33, B33, |X3|, A44, B44, |X4| (beam seas), A55, |X5| (head seas) from the finest mesh's, at three
frequencies around the vessel's natural frequencies.

Each vessel of the catalogue (vessels.py) is meshed at its committed resolution (meshes.py), solved over
the default grids of bem.py (headings 0..pi, mirrored port-starboard to a full turn) and written as a
Capytaine netCDF export (capytaine_io.save). The database's ``source`` records the mesh, the panel
counts, the grids and the solve's wall time; the same are printed.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from shipvib_ship.vessels import DATA_DIR, VESSELS, vessel


def build(name: str, *, resolution: int | None = None, out_dir: Path = DATA_DIR) -> Path:
    """Compute and save one vessel's database; returns the file written."""
    from shipvib_ship.hydro.bem import compute_database, solve_time_s
    from shipvib_ship.hydro.capytaine_io import save

    v = vessel(name)
    res = resolution or v.resolution
    mesh, lid = v.mesh(res)
    c = v.ship_config()
    hull = ", ".join(f"{k} {val:g}" for k, val in v.hull.items())
    description = (f"{v.name}: {v.builder} hull L {c.length_m:g} m, B {c.beam_m:g} m, T {v.draft_m:.4g} m"
                   f"{', ' + hull if hull else ''}, resolution {res}; mass {c.mass_kg:.6g} kg, KG {c.kg_m:g} m, "
                   f"radii of gyration {', '.join(f'{k:.4g}' for k in v.radii_of_gyration_m)} m")
    db = compute_database(mesh, lid_mesh=lid, name=v.name, mass_kg=c.mass_kg, cog_m=v.cog_m,
                          inertia=v.radii_of_gyration_m, rho=c.rho_kg_m3, g=c.gravity_m_s2,
                          mirror_port_starboard=True, source=description)
    out_dir.mkdir(parents=True, exist_ok=True)
    path = save(db, out_dir / v.database)
    print(f"{v.name}: {mesh.nb_faces} hull + {0 if lid is None else lid.nb_faces} lid panels, "
          f"{db.omega_rad_s.size} frequencies x {db.heading_rad.size} headings, solve {solve_time_s(db):.1f} s; "
          f"{path} ({path.stat().st_size / 1024:.0f} KiB)")
    return path


#: Resolutions (panels along the length) and frequencies [rad/s] of the convergence study.
CONVERGENCE = {
    "seed": ((24, 40, 60, 80), (1.0, 1.4, 2.0, 3.0)),
    "cargo120": ((24, 40, 60, 80), (0.45, 0.85, 1.2)),
}


def convergence(name: str) -> list[str]:
    """The mesh convergence table of one vessel (markdown rows), printed as it goes."""
    import math

    import numpy as np

    from shipvib_ship.hydro.bem import compute_database, solve_time_s

    v = vessel(name)
    c = v.ship_config()
    resolutions, omega = CONVERGENCE[name]
    headings = np.array([0.5 * math.pi, math.pi])
    values, panels, times = [], [], []
    for res in resolutions:
        mesh, lid = v.mesh(res)
        db = compute_database(mesh, lid_mesh=lid, name=v.name, mass_kg=c.mass_kg, cog_m=v.cog_m,
                              inertia=v.radii_of_gyration_m, omega_rad_s=np.asarray(omega), heading_rad=headings,
                              rho=c.rho_kg_m3, g=c.gravity_m_s2)
        a, b, x = db.added_mass, db.radiation_damping, np.abs(db.excitation)
        values.append(np.stack([a[:, 2, 2], b[:, 2, 2], x[:, 0, 2], a[:, 3, 3], b[:, 3, 3], x[:, 0, 3],
                                a[:, 4, 4], x[:, 1, 4]], axis=1))  # (W, 8)
        panels.append((mesh.nb_faces, lid.nb_faces))
        times.append(solve_time_s(db))
    ref = values[-1]
    rows = ["| vessel | resolution | hull + lid panels | omega [rad/s] | A33 | B33 | abs X3 | A44 | B44 | abs X4 | "
            "A55 | abs X5 | solve [s] |", "|" + "---|" * 13]
    for res, (nh, nl), val, t in zip(resolutions, panels, values, times, strict=True):
        for j, w in enumerate(omega):
            change = " | ".join(f"{100 * (val[j, q] / ref[j, q] - 1):+.1f} %" for q in range(8))
            rows.append(f"| {name} | {res} | {nh} + {nl} | {w:g} | {change} | {t:.1f} |")
    rows.append(f"| {name} | {resolutions[-1]} (values) | | | "
                + " / ".join(f"{q:.4g}" for q in ref[:, 0]) + " (A33, per omega) | | | | | | | | |")
    print("\n".join(rows), flush=True)
    return rows


def main(argv: list[str] | None = None) -> int:
    """Command line: build every vessel's database, or the one named."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vessel", choices=sorted(VESSELS), help="only this vessel (default: all)")
    parser.add_argument("--resolution", type=int, help="panels along the length (default: the vessel's)")
    parser.add_argument("--out", type=Path, default=DATA_DIR, help="output directory (default: the package data)")
    parser.add_argument("--convergence", action="store_true", help="print the mesh convergence table instead")
    args = parser.parse_args(argv)
    if args.convergence:
        for name in [args.vessel] if args.vessel else list(VESSELS):
            convergence(name)
        return 0
    for name in [args.vessel] if args.vessel else list(VESSELS):
        build(name, resolution=args.resolution, out_dir=args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
