"""Frequency-domain coefficients of a rigid hull by the boundary element method (Capytaine).

Linear potential flow about the hull at rest (no forward speed): for each wave frequency omega
Capytaine (Ancellin & Dias 2019, *J. Open Source Softw.* 4(36) 1341; Delhommeau's Green function of
the free-surface problem) solves six radiation problems, giving the added mass A(omega) and the
radiation damping B(omega), and one diffraction problem per heading, giving the exciting force
X = X_FK + X_D (Froude-Krylov: the incident wave's pressure on the hull at rest; diffraction: the
scattered wave's). It also solves the radiation problems at omega = inf (A_inf, the memory-free part
of Cummins' equation; Cummins 1962). The rigid-body DOFs rotate about the centre of gravity, so
every coefficient is at the CG, the project's reference point. A lid inside the hull (meshes.py)
removes the irregular frequencies.

The hydrostatic stiffness is Capytaine's (``compute_hydrostatic_stiffness``: rho g times the
waterplane integrals, plus rho g V z_B - m g z_G in roll and pitch, about the CG), and the mass matrix
M = diag(m, m, m, m kxx^2, m kyy^2, m kzz^2) (or the 6 x 6 given). The displaced volume is the
mesh's.

Conversion to the project's convention (database.py) is ``capytaine_io.from_dataset``: the
conjugate (Capytaine's e^{-i omega t}) and the phase referred to the wave crest at the CG's (x, y)
(Capytaine's incident wave is referred to the mesh origin; the meshes here put the CG at x = y = 0).

Grids (module constants): ``DEFAULT_OMEGA_RAD_S`` 0.05..2.8 rad/s every 0.05 rad/s (56 points) -- the
seed box's heave, roll and pitch resonances with added mass (1.26..1.44 rad/s) and the cargo ship's
(0.47..0.86 rad/s) are resolved, and B(omega) is sampled finely enough for the retardation kernel's
cosine transform up to t = pi / 0.05 = 63 s; ``DEFAULT_HEADING_RAD`` 0..pi every 15 degrees (13), the
other half of the turn by the port-starboard mirror (``HydroDatabase.mirrored_port_starboard``) for a
hull symmetric about its centre plane. The grid stops at 2.8 rad/s (waves 7.9 m long): above it the
committed meshes do not converge (docs/hydrodynamics.md "Mesh convergence": at 3 rad/s the seed's B33 still
moves by 27 % from resolution 60 to 80, and cargo120's heave and pitch damping is numerical noise above
2.9 rad/s), while a level-6 sea at its modal period holds 0.14 % of its variance above 2.8 rad/s, whose
components then excite nothing (``HydroDatabase.at_headings``).

Left out: forward speed, second-order (drift) forces, viscous damping, finite-depth effects unless
``depth`` is given.
"""

from __future__ import annotations

import math
import time

import numpy as np

from shipvib_common.constants import STANDARD_GRAVITY_M_S2
from shipvib_common.errors import ConfigError
from shipvib_ship.hydro.database import HydroDatabase

#: Wave frequencies [rad/s]: 0.05..2.8 every 0.05 (56 points).
DEFAULT_OMEGA_RAD_S = np.round(np.arange(1, 57) * 0.05, 10)
#: Wave headings [rad]: 0 (following) .. pi (head) every 15 degrees (13 points).
DEFAULT_HEADING_RAD = np.radians(np.arange(0.0, 181.0, 15.0))


def mass_matrix(mass_kg: float, inertia) -> np.ndarray:
    """The rigid-body mass matrix at the CG: from radii of gyration (kxx, kyy, kzz) [m], or a 6 x 6 given."""
    m = float(mass_kg)
    if not (math.isfinite(m) and m > 0):
        raise ConfigError(f"mass_kg must be finite and > 0, got {mass_kg!r}")
    arr = np.asarray(inertia, float)
    if arr.shape == (3,):
        if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
            raise ConfigError(f"inertia (radii of gyration kxx, kyy, kzz) must be finite and > 0 m, got {arr}")
        return np.diag([m, m, m, *(m * arr**2)])
    if arr.shape == (6, 6):
        if not np.all(np.isfinite(arr)) or not np.allclose(arr, arr.T, rtol=1e-9, atol=0.0):
            raise ConfigError("inertia (a 6 x 6 mass matrix) must be finite and symmetric")
        return arr.copy()
    raise ConfigError(f"inertia must be 3 radii of gyration [m] or a 6 x 6 mass matrix, got shape {arr.shape}")


def floating_body(mesh, *, lid_mesh=None, mass_kg: float, cog_m, inertia, rho: float, g: float, name: str):
    """A Capytaine FloatingBody with the six rigid-body DOFs about the CG, its stiffness and inertia."""
    import capytaine as cpt

    cog = np.asarray(cog_m, float).reshape(3)
    body = cpt.FloatingBody(mesh=mesh, lid_mesh=lid_mesh, dofs=cpt.rigid_body_dofs(rotation_center=cog),
                            center_of_mass=cog, mass=float(mass_kg), name=name)
    body.inertia_matrix = body.add_dofs_labels_to_matrix(mass_matrix(mass_kg, inertia))
    body.hydrostatic_stiffness = body.compute_hydrostatic_stiffness(rho=rho, g=g)
    return body


def compute_database(mesh, *, name: str, mass_kg: float, cog_m, inertia, lid_mesh=None,
                     omega_rad_s=DEFAULT_OMEGA_RAD_S, heading_rad=DEFAULT_HEADING_RAD, rho: float = 1025.0,
                     g: float = STANDARD_GRAVITY_M_S2, depth: float = math.inf, mirror_port_starboard: bool = False,
                     source: str = "") -> HydroDatabase:
    """Radiation and diffraction over the grid, A at infinite frequency, C, M and V of a hull mesh.

    Parameters
    ----------
    mesh, lid_mesh
        Capytaine meshes of the wetted hull and of its lid (meshes.py), waterline at z = 0.
    name : str
        The database's name.
    mass_kg, cog_m, inertia
        Mass, centre of gravity in the mesh frame (x = y = 0 on the meshes here), and the radii of
        gyration (kxx, kyy, kzz) [m] or a 6 x 6 mass matrix at the CG.
    omega_rad_s, heading_rad
        The grids (module docstring).
    rho, g, depth
        Water density, gravity, depth (inf: deep water).
    mirror_port_starboard : bool
        Add the headings -beta (the hull must be symmetric about its centre plane; headings in [0, pi]).
    source : str
        Prefix of the database's ``source`` (e.g. the mesh's description); the solver, panel counts,
        grids and solve time are appended.

    Returns
    -------
    HydroDatabase
        At the CG, the project's convention; ``source`` records the solve's wall time.
    """
    import capytaine as cpt
    import xarray as xr

    from shipvib_ship.hydro.capytaine_io import from_dataset

    omega = np.asarray(omega_rad_s, float).reshape(-1)
    headings = np.asarray(heading_rad, float).reshape(-1)
    if omega.size < 1 or not np.all(np.isfinite(omega)) or np.any(omega <= 0) or np.any(np.diff(omega) <= 0):
        raise ConfigError(f"omega_rad_s must be finite, > 0 and strictly increasing, got {omega}")
    if headings.size < 1 or np.any(np.diff(headings) <= 0) or np.any(headings < -math.pi) \
            or np.any(headings >= 2 * math.pi):
        raise ConfigError(f"heading_rad must be strictly increasing within [-pi, 2 pi), got {headings}")
    if not (depth > 0):
        raise ConfigError(f"depth must be > 0 m (inf: deep water), got {depth!r}")
    body = floating_body(mesh, lid_mesh=lid_mesh, mass_kg=mass_kg, cog_m=cog_m, inertia=inertia, rho=rho, g=g,
                         name=name)
    test_matrix = xr.Dataset(coords={"omega": omega, "wave_direction": headings,
                                     "radiating_dof": list(body.dofs), "water_depth": [depth], "rho": [rho],
                                     "g": [g]})
    solver = cpt.BEMSolver()
    start = time.perf_counter()
    ds = solver.fill_dataset(test_matrix, body, progress_bar=False, _check_wavelength=False)
    problems = [cpt.RadiationProblem(body=body, omega=np.inf, radiating_dof=dof, water_depth=depth, rho=rho, g=g)
                for dof in body.dofs]
    results = solver.solve_all(problems, progress_bar=False)
    elapsed = time.perf_counter() - start
    dofs = list(body.dofs)
    ds["added_mass_inf"] = (("influenced_dof", "radiating_dof"),
                            np.array([[results[j].added_mass[i] for j in range(6)] for i in dofs], float))
    n_lid = 0 if lid_mesh is None else lid_mesh.nb_faces
    grid = (f"omega {omega[0]:g}..{omega[-1]:g} rad/s ({omega.size}), headings "
            f"{math.degrees(headings[0]):g}..{math.degrees(headings[-1]):g} deg ({headings.size})")
    ds.attrs["name"] = name
    ds.attrs["source"] = (f"{source + '; ' if source else ''}Capytaine {cpt.__version__} BEM "
                          f"({mesh.nb_faces} hull panels, {n_lid} lid panels), {grid}"
                          f"{', mirrored port-starboard' if mirror_port_starboard else ''}; "
                          f"solve {elapsed:.1f} s wall")
    db = from_dataset(ds)
    return db.mirrored_port_starboard() if mirror_port_starboard else db


def solve_time_s(db: HydroDatabase) -> float:
    """The wall time of the solve recorded in a database's ``source`` (nan when absent)."""
    marker = "solve "
    text = db.source
    if marker not in text:
        return math.nan
    try:
        return float(text.rsplit(marker, 1)[1].split(" s", 1)[0])
    except ValueError:
        return math.nan
