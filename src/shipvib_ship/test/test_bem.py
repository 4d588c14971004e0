"""The BEM path: Capytaine on coarse meshes, hydrostatics against closed forms, Hulme's hemisphere, file layout."""

import math

import numpy as np
import pytest

from shipvib_ship.config import ShipConfig
from shipvib_ship.hull import BoxHull
from shipvib_ship.hydro.bem import compute_database, mass_matrix
from shipvib_ship.hydro.capytaine_io import from_dataset, save
from shipvib_ship.hydro.meshes import box_hull_mesh, lid_depth
from shipvib_ship.vessels import VESSELS

cpt = pytest.importorskip("capytaine")
xr = pytest.importorskip("xarray")

OMEGA = np.array([0.8, 1.4])
HEADINGS = np.array([0.5 * math.pi, math.pi])


@pytest.fixture(scope="module")
def coarse_box():
    """The seed box on a coarse mesh (12 panels along), two frequencies, beam and head seas."""
    hull = BoxHull(ShipConfig())
    cfg = hull.config
    mesh, lid = box_hull_mesh(cfg.length_m, cfg.beam_m, hull.draft_m, resolution=12)
    cog = (0.0, 0.0, cfg.kg_m - hull.draft_m)
    radii = (hull.kxx_m, hull.kyy_m, hull.kzz_m)
    db = compute_database(mesh, lid_mesh=lid, name="coarse", mass_kg=cfg.mass_kg, cog_m=cog, inertia=radii,
                          omega_rad_s=OMEGA, heading_rad=HEADINGS, rho=cfg.rho_kg_m3, g=cfg.gravity_m_s2)
    return hull, mesh, lid, cog, radii, db


def test_box_hydrostatics_equal_the_closed_forms(coarse_box):
    """C33 = rho g L B, V = L B T exactly; C44, C55 = rho g (I + V (z_B - z_G)) with Capytaine's one-point-per-panel
    waterplane moment, I (1 - 1/N^2) for N panels across (midpoint rule on y^2), so within 1/N^2 of hull.py."""
    hull, mesh, _, _, _, db = coarse_box
    rho_g = hull.config.rho_kg_m3 * hull.config.gravity_m_s2
    c = db.hydrostatic_stiffness
    assert db.displacement_m3 == pytest.approx(hull.displacement_m3, rel=1e-9)
    assert c[2, 2] == pytest.approx(hull.c33_n_m, rel=1e-9)
    n_across = 12  # meshes.MIN_PANELS_ACROSS_BOX
    n_along = 12
    restoring = hull.displacement_m3 * ((hull.kb_m - hull.draft_m) - (hull.config.kg_m - hull.draft_m))
    assert c[3, 3] == pytest.approx(rho_g * (hull.inertia_t_m4 * (1 - n_across**-2) + restoring), rel=1e-9)
    assert c[4, 4] == pytest.approx(rho_g * (hull.inertia_l_m4 * (1 - n_along**-2) + restoring), rel=1e-9)
    # the quadrature deficit relative to C44 = rho g V GM_T is (1/N^2) I_T / (V GM_T)
    assert c[3, 3] == pytest.approx(hull.c44_n_m_rad,
                                    rel=1.01 * hull.inertia_t_m4 / (n_across**2 * hull.displacement_m3 * hull.gm_t_m))
    assert c[4, 4] == pytest.approx(hull.c55_n_m_rad,
                                    rel=1.01 * hull.inertia_l_m4 / (n_along**2 * hull.displacement_m3 * hull.gm_l_m))
    off = c - np.diag(np.diag(c))
    assert np.all(np.abs(off) <= 1e-9 * np.abs(c).max())
    np.testing.assert_allclose(np.diag(db.mass_matrix), hull.mass_matrix_diag)


def test_coarse_box_coefficients_are_physical(coarse_box):
    _, _, _, _, _, db = coarse_box
    for i in range(6):
        assert np.all(db.radiation_damping[:, i, i] >= 0)
    for i in (2, 3, 4):
        assert np.all(db.added_mass[:, i, i] > 0) and db.added_mass_inf[i, i] > 0
    # Froude-Krylov heave force in long waves tends to the hydrostatic rho g A_wp (per metre of amplitude)
    assert abs(db.froude_krylov[0, 0, 2]) < db.hydrostatic_stiffness[2, 2]


def test_capytaines_own_dataset_reads_as_compute_database_returned(coarse_box):
    """A plain Capytaine recipe (rigid-body DOFs about the CG, fill_dataset) read by from_dataset."""
    hull, mesh, lid, cog, radii, db = coarse_box
    body = cpt.FloatingBody(mesh=mesh, lid_mesh=lid, dofs=cpt.rigid_body_dofs(rotation_center=cog),
                            center_of_mass=cog, mass=hull.config.mass_kg)
    body.inertia_matrix = body.add_dofs_labels_to_matrix(mass_matrix(hull.config.mass_kg, radii))
    test_matrix = xr.Dataset(coords={"omega": OMEGA, "wave_direction": HEADINGS, "radiating_dof": list(body.dofs),
                                     "rho": hull.config.rho_kg_m3, "g": hull.config.gravity_m_s2})
    ds = cpt.BEMSolver().fill_dataset(test_matrix, body, progress_bar=False)
    theirs = from_dataset(ds)
    for field in ("added_mass", "radiation_damping", "excitation", "froude_krylov", "hydrostatic_stiffness",
                  "mass_matrix", "reference_point_m"):
        np.testing.assert_allclose(getattr(theirs, field), getattr(db, field), rtol=1e-9,
                                   atol=1e-12 * np.abs(getattr(db, field)).max(), err_msg=field)
    # the conversion is the conjugate (CG at x = y = 0): Capytaine's exp(-i omega t) force
    raw = ds["excitation_force"].transpose("omega", "wave_direction", "influenced_dof").values
    np.testing.assert_allclose(db.excitation[..., 2], np.conj(raw[..., 2]), rtol=1e-12)
    assert theirs.displacement_m3 == pytest.approx(db.displacement_m3, rel=1e-12)


def test_phase_is_referred_to_the_cg_when_it_is_off_the_origin(coarse_box):
    """Moving the body (mesh and CG) by dx changes the phase by exp(i k dx cos beta): from_dataset removes it."""
    hull, mesh, lid, cog, radii, db = coarse_box
    shift = np.array([7.0, 3.0, 0.0])
    moved = compute_database(mesh.translated(shift), lid_mesh=lid.translated(shift), name="moved",
                             mass_kg=hull.config.mass_kg, cog_m=np.asarray(cog) + shift, inertia=radii,
                             omega_rad_s=OMEGA[:1], heading_rad=HEADINGS, rho=hull.config.rho_kg_m3,
                             g=hull.config.gravity_m_s2)
    np.testing.assert_allclose(moved.excitation, db.excitation[:1], rtol=1e-6, atol=1e-6 * np.abs(db.excitation).max())


def test_heaving_hemisphere_matches_hulme_1982():
    """Hulme 1982, J. Fluid Mech. 121, 443-463, table 1 (heave): at K a = 0.5 and 1.0 (K = omega^2 / g),
    A33 / (rho 2/3 pi a^3) = 0.5861, 0.4284 and B33 / (rho 2/3 pi a^3 omega) = 0.3391, 0.2484. On 144 panels
    Capytaine gives +3.0 %, +3.6 % (A) and +0.9 %, +0.5 % (B); on 400 panels +2.1 %, +2.7 % and +0.7 %, 0.0 %."""
    rho, g, a = 1000.0, 9.81, 1.0
    mesh = cpt.mesh_sphere(radius=a, center=(0, 0, 0), resolution=(12, 24)).immersed_part()
    ka = np.array([0.5, 1.0])
    omega = np.sqrt(ka * g / a)
    volume = 2 / 3 * math.pi * a**3
    db = compute_database(mesh, name="hemisphere", mass_kg=rho * volume, cog_m=(0, 0, -0.3), inertia=(0.5, 0.5, 0.5),
                          omega_rad_s=omega, heading_rad=np.array([0.0]), rho=rho, g=g)
    np.testing.assert_allclose(db.added_mass[:, 2, 2] / (rho * volume), [0.5861, 0.4284], rtol=0.045)
    np.testing.assert_allclose(db.radiation_damping[:, 2, 2] / (rho * volume * omega), [0.3391, 0.2484], rtol=0.02)


def test_committed_files_are_capytaine_exports(seed, tmp_path):
    """xr.open_dataset + Capytaine's merge_complex_values read them; values are Capytaine's convention (conjugate)."""
    from capytaine.io.xarray import merge_complex_values

    db = seed
    with xr.open_dataset(save(db, tmp_path / "seed.nc")) as raw:
        ds = merge_complex_values(raw.load())
    np.testing.assert_array_equal(ds["added_mass"].sel(influenced_dof="Heave", radiating_dof="Pitch").values,
                                  db.added_mass[:, 2, 4])
    np.testing.assert_array_equal(ds["excitation_force"].sel(influenced_dof="Roll").values,
                                  np.conj(db.excitation[..., 3]))
    assert set(ds["radiating_dof"].values) == {"Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"}


@pytest.mark.parametrize("name", sorted(VESSELS))
def test_vessel_mass_is_rho_times_its_mesh_volume(name):
    v = VESSELS[name]
    mesh, lid = v.mesh()
    cfg = v.ship_config()
    assert cfg.rho_kg_m3 * mesh.volume == pytest.approx(cfg.mass_kg, rel=1e-5)
    block = mesh.volume / (cfg.length_m * cfg.beam_m * v.draft_m)
    assert block == pytest.approx(v.hull.get("block_coefficient", 1.0), rel=0.005)
    # the lid at meshes.lid_depth (vertices rounded to 1e-9 m), on a row of hull vertices
    depth = lid_depth(cfg.length_m, cfg.beam_m)
    assert lid.nb_faces > 0 and np.allclose(lid.faces_centers[:, 2], -depth, rtol=0, atol=1e-8)
    assert np.any(np.isclose(mesh.vertices[:, 2], -depth, rtol=0, atol=1e-8))
    assert np.all(mesh.faces_centers[:, 2] <= 0)
