"""A HydroDatabase to and from Capytaine's xarray dataset, and its netCDF file.

The layout is Capytaine's own (``BEMSolver.fill_dataset`` and ``capytaine.io.xarray.export_dataset``):
coordinates ``omega`` [rad/s], ``wave_direction`` [rad], ``radiating_dof`` and ``influenced_dof``
(``Surge`` .. ``Yaw``), scalar ``rho``, ``g``, ``water_depth``; variables ``added_mass`` and
``radiation_damping`` (omega, influenced_dof, radiating_dof), ``excitation_force``,
``Froude_Krylov_force`` and ``diffraction_force`` (omega, wave_direction, influenced_dof),
``hydrostatic_stiffness`` and ``inertia_matrix`` (influenced_dof, radiating_dof), and the coordinate
``rotation_center`` (space_coordinate). In the file, complex variables carry a leading ``complex``
dimension (``re``, ``im``) as Capytaine's ``separate_complex_values`` writes them, so the file is a
Capytaine export: ``capytaine.io.xarray.merge_complex_values(xr.open_dataset(path))`` reads it.

Our additions, which Capytaine ignores: the variable ``added_mass_inf`` (influenced_dof, radiating_dof),
``RAO`` (an RAO table's motions, in Capytaine's convention), and the attributes ``name``, ``source``,
``reference_point_m`` and ``displacement_m3``.

Conventions. Capytaine's complex amplitudes are e^{-i omega t}, with the incident wave's phase at the
mesh origin: eta = Re(a exp(i (k (x cos beta + y sin beta) - omega t))). The project's are e^{+i omega t}
relative to the wave crest at the reference point (database.py). Reading, therefore,
X = conj(X_cpt exp(-i k (x_G cos beta + y_G sin beta))) (the crest moved from the mesh origin to the CG,
``reference_point.crest_phase_to_cg``); writing is the inverse. With the CG at
x = y = 0 (the meshes of meshes.py) the phase factor is one and only the conjugate remains. k solves
omega^2 = g k tanh(k h) (deep water: k = omega^2 / g). Capytaine's radiation coefficients are real and
its matrices' rows the influenced DOF (force i), columns the radiating one (motion j): as A[i, j] here.

xarray is imported inside the functions (the ship node does not load it unless it reads a database).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from shipvib_common.dispersion import wavenumber
from shipvib_common.errors import ConfigError
from shipvib_ship.hydro.database import DOFS, HydroDatabase
from shipvib_ship.hydro.reference_point import crest_phase_to_cg

#: Capytaine's names of the rigid-body DOFs, in the project's order.
CAPYTAINE_DOFS = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")


#: Largest distance [m] between a dataset's rotation_center and center_of_mass read as one point (the CG).
SAME_POINT_M = 1e-3


def _phase_to_reference(db_omega: np.ndarray, headings: np.ndarray, point: np.ndarray, depth: float,
                        g: float) -> np.ndarray:
    """The factor f (W, H, 1) with X = conj(X_cpt) f: the crest at the mesh origin (-point from the CG) to the CG's.

    ``reference_point.crest_phase_to_cg`` of the mesh origin, exp(i k (x cos beta + y sin beta)) at the
    reference point's (x, y); writing is X_cpt = conj(X / f) = conj(X) f (|f| = 1).
    """
    origin = -np.asarray(point, float)
    return crest_phase_to_cg(db_omega, headings, origin, gravity_m_s2=g, depth_m=depth)[:, :, None]


def _point(ds, name: str) -> np.ndarray | None:
    """A (3,) point of the dataset (coordinate or variable ``name``), None if it has none."""
    if name not in ds.coords and name not in ds.data_vars:
        return None
    return np.asarray(ds[name].values, float).reshape(3)


def _dof_index(names) -> list[int]:
    """Positions of Capytaine's DOF names in the project's order; a ConfigError unless all six are there."""
    lower = [str(n).lower() for n in names]
    missing = [d for d in DOFS if d not in lower]
    if missing:
        raise ConfigError(f"a Capytaine dataset needs the six rigid-body DOFs {CAPYTAINE_DOFS}, missing {missing}")
    return [lower.index(d) for d in DOFS]


def _merge_complex(ds):
    """Capytaine's ``merge_complex_values`` without importing Capytaine."""
    if "complex" not in ds.dims:
        return ds
    ds = ds.copy()
    for name in list(ds.data_vars):
        da = ds[name]
        if "complex" in da.dims:
            merged = da.sel(complex="re").values + 1j * da.sel(complex="im").values
            ds[name] = ([d for d in da.dims if d != "complex"], merged)
    return ds.drop_vars("complex")


def _separate_complex(ds):
    """Capytaine's ``separate_complex_values``: complex (...) arrays as real (2, ...) with coordinate complex."""
    import xarray as xr

    ds = ds.copy()
    for name in list(ds.data_vars):
        da = ds[name]
        if np.iscomplexobj(da.values):
            ds[name] = xr.DataArray(np.stack([da.values.real, da.values.imag]), dims=("complex",) + da.dims,
                                    attrs=da.attrs)
            ds.coords["complex"] = ["re", "im"]
    return ds


def _squeeze(ds):
    """Drop Capytaine's optional size-one dimensions (rho, g, water_depth, forward_speed, body)."""
    for dim in ("rho", "g", "water_depth", "forward_speed", "body"):
        if dim in ds.dims:
            if ds.sizes[dim] != 1:
                raise ConfigError(f"a database holds one {dim}, the dataset has {ds.sizes[dim]}")
            ds = ds.isel({dim: 0})
    return ds


def _scalar(ds, name: str, default: float) -> float:
    if name in ds.coords or name in ds.data_vars:
        return float(np.asarray(ds[name].values).reshape(-1)[0])
    return default


def _matrix(da, order_i: list[int], order_j: list[int]) -> np.ndarray:
    """A (..., influenced_dof, radiating_dof) DataArray as a project-ordered array [..., i, j]."""
    dims = [d for d in da.dims if d not in ("influenced_dof", "radiating_dof")]
    values = da.transpose(*dims, "influenced_dof", "radiating_dof").values
    return values[..., order_i, :][..., order_j]


def from_dataset(ds) -> HydroDatabase:
    """A HydroDatabase of a Capytaine dataset (``fill_dataset``'s, a file's, or ``to_dataset``'s).

    Complex values conjugated and referred to the reference point (module docstring); frequencies
    sorted; omega = inf (when present) read as the infinite-frequency added mass and omega = 0 dropped. A
    scalar ``wave_direction`` (one heading, e.g. after ``ds.sel(wave_direction=b)``) reads as a grid of one.
    A ConfigError if the dataset's ``rotation_center`` and ``center_of_mass`` differ by more than 1 mm (the
    coefficients would not be about the CG, the database's reference point).
    """
    ds = _squeeze(_merge_complex(ds))
    if "omega" not in ds.coords:
        raise ConfigError("a Capytaine dataset needs the coordinate omega (rad/s)")
    freq_dim = next((d for d in ("omega", "period", "freq", "wavenumber", "wavelength") if d in ds.dims), None)
    if freq_dim is None:
        raise ConfigError("a Capytaine dataset needs a frequency dimension (omega, period, freq, ...)")
    if freq_dim != "omega":
        ds = ds.swap_dims({freq_dim: "omega"})
    ds = ds.sortby("omega")
    omega_all = np.asarray(ds["omega"].values, float)
    finite = np.isfinite(omega_all) & (omega_all > 0)
    rho = _scalar(ds, "rho", 1025.0)
    g = _scalar(ds, "g", 9.81)
    depth = _scalar(ds, "water_depth", math.inf)

    rotation_center, center_of_mass = _point(ds, "rotation_center"), _point(ds, "center_of_mass")
    if rotation_center is not None and center_of_mass is not None:
        gap = float(np.linalg.norm(rotation_center - center_of_mass))
        if gap > SAME_POINT_M:
            raise ConfigError(f"a Capytaine dataset's rotation_center {rotation_center.tolist()} m and center_of_mass "
                              f"{center_of_mass.tolist()} m differ by {gap:.6g} m (more than {SAME_POINT_M:g} m): "
                              f"a database is about the CG; solve with rigid_body_dofs(rotation_center=center_of_mass)")
    if "reference_point_m" in ds.attrs:
        point = np.asarray(ds.attrs["reference_point_m"], float).reshape(3)
    elif rotation_center is not None:
        point = rotation_center
    elif center_of_mass is not None:
        point = center_of_mass
    else:
        point = np.zeros(3)

    added = damping = added_inf = None
    if "added_mass" in ds:
        ri, rj = _dof_index(ds["influenced_dof"].values), _dof_index(ds["radiating_dof"].values)
        a = _matrix(ds["added_mass"], ri, rj)
        b = _matrix(ds["radiation_damping"], ri, rj)
        added, damping = np.real(a[finite]), np.real(b[finite])
        inf = np.isinf(omega_all)
        if np.any(inf):
            added_inf = np.real(a[inf][0])
    if "added_mass_inf" in ds:
        ri, rj = _dof_index(ds["influenced_dof"].values), _dof_index(ds["radiating_dof"].values)
        added_inf = np.real(_matrix(ds["added_mass_inf"], ri, rj))

    headings = np.zeros(1)
    excitation = froude_krylov = rao = None
    if "wave_direction" in ds.dims:
        ds = ds.sortby("wave_direction")
    if "wave_direction" in ds.coords:  # a dimension, or a scalar coordinate: one heading
        headings = np.atleast_1d(np.asarray(ds["wave_direction"].values, float))
        phase = _phase_to_reference(omega_all[finite], headings, point, depth, g)
        order = _dof_index(ds["influenced_dof"].values)

        def force(name: str) -> np.ndarray | None:
            if name not in ds:
                return None
            da = ds[name]
            if "wave_direction" not in da.dims:
                da = da.expand_dims("wave_direction")  # the scalar coordinate as a dimension of one
            values = da.transpose("omega", "wave_direction", "influenced_dof").values[finite][..., order]
            return np.conj(values) * phase

        excitation = force("excitation_force")
        froude_krylov = force("Froude_Krylov_force")
        if excitation is None and froude_krylov is not None and "diffraction_force" in ds:
            excitation = froude_krylov + force("diffraction_force")
        rao = force("RAO")

    stiffness = mass = None
    if "hydrostatic_stiffness" in ds:
        ri, rj = _dof_index(ds["influenced_dof"].values), _dof_index(ds["radiating_dof"].values)
        stiffness = np.real(_matrix(ds["hydrostatic_stiffness"], ri, rj))
    if "inertia_matrix" in ds:
        ri, rj = _dof_index(ds["influenced_dof"].values), _dof_index(ds["radiating_dof"].values)
        mass = np.real(_matrix(ds["inertia_matrix"], ri, rj))

    if "displacement_m3" in ds.attrs:
        volume = float(ds.attrs["displacement_m3"])
    elif "disp_mass" in ds:
        volume = float(np.asarray(ds["disp_mass"].values).reshape(-1)[0]) / rho
    else:
        volume = math.nan
    name = str(ds.attrs.get("name", "")) or (str(ds["body"].values) if "body" in ds.coords else "capytaine")
    source = str(ds.attrs.get("source", "")) or f"Capytaine {ds.attrs.get('capytaine_version', '?')} dataset"
    return HydroDatabase(name=name, omega_rad_s=omega_all[finite], heading_rad=headings, added_mass=added,
                         radiation_damping=damping, added_mass_inf=added_inf, excitation=excitation,
                         froude_krylov=froude_krylov, rao=rao, hydrostatic_stiffness=stiffness, mass_matrix=mass,
                         reference_point_m=point, displacement_m3=volume, rho_kg_m3=rho, gravity_m_s2=g,
                         depth_m=depth, source=source)


def to_dataset(db: HydroDatabase):
    """The database as an xarray Dataset in Capytaine's layout and convention (module docstring)."""
    import xarray as xr

    w = np.asarray(db.omega_rad_s, float)
    h = np.asarray(db.heading_rad, float)
    k = wavenumber(w, db.depth_m, db.gravity_m_s2)
    coords = {
        "omega": ("omega", w),
        "period": ("omega", 2 * math.pi / w),
        "freq": ("omega", w / (2 * math.pi)),
        "wavenumber": ("omega", k),
        "wavelength": ("omega", 2 * math.pi / k),
        "wave_direction": ("wave_direction", h),
        "radiating_dof": ("radiating_dof", list(CAPYTAINE_DOFS)),
        "influenced_dof": ("influenced_dof", list(CAPYTAINE_DOFS)),
        "rho": db.rho_kg_m3,
        "g": db.gravity_m_s2,
        "water_depth": db.depth_m,
        "space_coordinate": ("space_coordinate", ["x", "y", "z"]),
        "rotation_center": ("space_coordinate", np.asarray(db.reference_point_m, float)),
    }
    ds = xr.Dataset(coords=coords)
    matrix_dims = ("influenced_dof", "radiating_dof")
    if db.added_mass is not None:
        ds["added_mass"] = (("omega",) + matrix_dims, np.asarray(db.added_mass, float))
        ds["radiation_damping"] = (("omega",) + matrix_dims, np.asarray(db.radiation_damping, float))
    if db.added_mass_inf is not None:
        ds["added_mass_inf"] = (matrix_dims, np.asarray(db.added_mass_inf, float))
    phase = _phase_to_reference(w, h, np.asarray(db.reference_point_m, float), db.depth_m, db.gravity_m_s2)
    force_dims = ("omega", "wave_direction", "influenced_dof")
    if db.excitation is not None:
        ds["excitation_force"] = (force_dims, np.conj(db.excitation) * phase)
    if db.froude_krylov is not None:
        ds["Froude_Krylov_force"] = (force_dims, np.conj(db.froude_krylov) * phase)
        if db.excitation is not None:
            ds["diffraction_force"] = (force_dims, np.conj(db.excitation - db.froude_krylov) * phase)
    if db.rao is not None:
        ds["RAO"] = (force_dims, np.conj(db.rao) * phase)
    if db.hydrostatic_stiffness is not None:
        ds["hydrostatic_stiffness"] = (matrix_dims, np.asarray(db.hydrostatic_stiffness, float))
    if db.mass_matrix is not None:
        ds["inertia_matrix"] = (matrix_dims, np.asarray(db.mass_matrix, float))
    if math.isfinite(db.displacement_m3):
        ds["disp_mass"] = db.displacement_m3 * db.rho_kg_m3
    ds.attrs.update(name=db.name, source=db.source, reference_point_m=np.asarray(db.reference_point_m, float),
                    displacement_m3=float(db.displacement_m3),
                    convention="Capytaine: exp(-i omega t), incident-wave phase at the mesh origin")
    return ds


def save(db: HydroDatabase, path: str | Path) -> Path:
    """Write the database as a Capytaine netCDF export (complex values separated; compressed)."""
    path = Path(path)
    ds = _separate_complex(to_dataset(db))
    encoding = {name: {"zlib": True, "complevel": 4} for name in ds.data_vars}
    encoding.update({"radiating_dof": {"dtype": "U"}, "influenced_dof": {"dtype": "U"}})
    ds.to_netcdf(path, engine="netcdf4", encoding=encoding)
    return path


def load(path: str | Path) -> HydroDatabase:
    """Read a Capytaine netCDF export (ours or Capytaine's own) as a HydroDatabase."""
    import xarray as xr

    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"hydro_database: no such file {str(path)!r}")
    with xr.open_dataset(path, engine="netcdf4") as ds:
        return from_dataset(ds.load())
