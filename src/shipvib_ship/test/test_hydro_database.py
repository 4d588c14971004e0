"""The committed hydrodynamic databases and database.py's interpolation and mirror (no BEM solve here)."""

import math

import numpy as np
import pytest

from shipvib_common.errors import ConfigError
from shipvib_ship.hydro.capytaine_io import load, save
from shipvib_ship.hydro.database import ANTISYMMETRIC_DOFS, HydroDatabase
from shipvib_ship.vessels import VESSELS, database_path, vessel

#: Haskind-Newman check band [rad/s] per vessel: wavelengths from about L / 2 upwards, where the committed
#: meshes (docs/hydrodynamics.md "Mesh convergence") and the 15-degree heading grid resolve the waves.
HASKIND_BAND = {"seed": (0.2, 0.95), "cargo120": (0.2, 0.8)}
#: Tolerance of the Haskind-Newman check per vessel and DOF (heave, roll, pitch): the largest measured deviation of
#: the Haskind damping from the radiation solve's B_ii in the band, plus 1.5 %. Measured:
#:   seed      heave +1.91..+2.87 %, roll +5.07..+6.04 %, pitch +2.76..+3.56 %
#:   cargo120  heave -3.23..-0.53 %, roll -2.36..-1.97 %, pitch -3.14..-0.18 %
#: The seed's is systematic and positive, largest in roll, and already there in long waves (+1.9, +5.1, +2.7 % at
#: 0.05-0.2 rad/s, where the integral over 12 headings equals that over 24 to 0.01 %): the mesh, not the heading
#: quadrature. Plausibly its two panels down the 1.19 m draft (one each side of the lid's row at 0.55 m, panels
#: 2.3 m x 0.6 m), which resolve the flow round the sharp bilge corners, where the roll moment is made, coarsely.
#: cargo120's (round bilge, 7 m draft) are smaller and of the other sign.
HASKIND_RTOL = {"seed": {2: 0.044, 3: 0.076, 4: 0.051}, "cargo120": {2: 0.048, 3: 0.039, 4: 0.047}}


@pytest.fixture(params=sorted(VESSELS))
def committed(request):
    """(name, database) of each committed database: conftest.py's session fixtures ``seed`` and ``cargo``."""
    return request.param, request.getfixturevalue({"seed": "seed", "cargo120": "cargo"}[request.param])


def test_committed_database_is_complete_and_at_the_cg(committed):
    name, db = committed
    v = vessel(name)
    assert db.has_coefficients and db.covers_all_headings() and db.added_mass_inf is not None
    assert db.froude_krylov is not None
    np.testing.assert_allclose(db.reference_point_m, v.cog_m, atol=1e-12)
    c = v.ship_config()
    kxx, kyy, kzz = v.radii_of_gyration_m
    np.testing.assert_allclose(np.diag(db.mass_matrix), c.mass_kg * np.array([1, 1, 1, kxx**2, kyy**2, kzz**2]))
    # floats at its draft: rho V = m (the vessel's mass is taken from its mesh)
    assert db.rho_kg_m3 * db.displacement_m3 == pytest.approx(c.mass_kg, rel=1e-5)
    assert db.heading_rad.size == 24 and db.omega_rad_s[0] == pytest.approx(0.05)
    assert database_path(name).stat().st_size < 1_000_000


def test_head_seas_excite_no_sway_roll_yaw_and_beam_seas_no_surge_pitch(committed):
    _, db = committed
    x = np.abs(db.excitation)
    scale = x.max(axis=(0, 1))  # per DOF
    head = int(np.argmin(np.abs(db.heading_rad - math.pi)))
    beam = int(np.argmin(np.abs(db.heading_rad - math.pi / 2)))
    following = int(np.argmin(np.abs(db.heading_rad)))
    # numerical zero: the seed box's are 1e-15 of the DOF's largest, cargo120's 5e-5
    for h in (head, following):
        assert np.all(x[:, h, [1, 3, 5]] <= 1e-4 * scale[[1, 3, 5]])
    # both hulls are symmetric fore and aft too: no surge force, pitch or yaw moment in beam seas
    assert np.all(x[:, beam, [0, 4, 5]] <= 1e-4 * scale[[0, 4, 5]])
    # and the radiation matrices couple only the symmetric and the antisymmetric DOFs among themselves
    sym, anti = [0, 2, 4], [1, 3, 5]
    a = db.added_mass
    assert np.all(np.abs(a[:, sym][:, :, anti]) <= 1e-6 * np.abs(a).max())
    # reciprocity A_ij = A_ji, B_ij = B_ji (Newman 1977 sec. 6.16), to the mesh's accuracy: measured at most
    # 0.056 (A) and 0.100 (B, surge-pitch of the shallow box at 0.65 rad/s, a small coupling) of sqrt(M_ii M_jj)
    for m in (db.added_mass, db.radiation_damping):
        diag = np.abs(np.einsum("wii->wi", m))
        scale = np.sqrt(diag[:, :, None] * diag[:, None, :]) + 1e-3 * diag.max()
        assert np.all(np.abs(m - m.transpose(0, 2, 1)) <= 0.12 * scale)


def test_haskind_newman_relation_links_damping_to_exciting_force(committed):
    """B_ii = k / (8 pi rho g c_g) int_0^2pi |X_i(beta)|^2 d beta; deep water c_g = g / (2 omega), so
    B_ii = omega k / (4 pi rho g^2) int |X_i|^2 d beta (Newman 1962, J. Ship Res. 6(3) 10-17; Newman 1977,
    Marine Hydrodynamics, sec. 6.18, eq. 6.170, energy radiated = energy absorbed)."""
    name, db = committed
    lo, hi = HASKIND_BAND[name]
    sel = (db.omega_rad_s >= lo) & (db.omega_rad_s <= hi)
    w = db.omega_rad_s[sel]
    g, rho = db.gravity_m_s2, db.rho_kg_m3
    k = w**2 / g
    # uniform periodic heading grid: the trapezoidal rule is the mean times 2 pi
    integral = 2 * math.pi * np.mean(np.abs(db.excitation[sel]) ** 2, axis=1)  # (W, 6)
    haskind = (w * k / (4 * math.pi * rho * g**2))[:, None] * integral
    for i, rtol in HASKIND_RTOL[name].items():
        b = db.radiation_damping[sel, i, i]
        np.testing.assert_allclose(haskind[:, i], b, rtol=rtol, err_msg=f"{name} DOF {i}")


def test_save_then_load_is_exact(committed, tmp_path):
    _, db = committed
    again = load(save(db, tmp_path / "copy.nc"))
    for field in ("omega_rad_s", "heading_rad", "added_mass", "radiation_damping", "added_mass_inf", "excitation",
                  "froude_krylov", "hydrostatic_stiffness", "mass_matrix", "reference_point_m"):
        assert np.array_equal(getattr(again, field), getattr(db, field)), field
    assert (again.name, again.source, again.rho_kg_m3, again.gravity_m_s2, again.depth_m, again.displacement_m3) == \
        (db.name, db.source, db.rho_kg_m3, db.gravity_m_s2, db.depth_m, db.displacement_m3)


def test_cargo_ship_stability_and_roll_period_are_those_of_a_loaded_cargo_ship(cargo):
    db = cargo
    c = db.hydrostatic_stiffness
    gm_t = c[3, 3] / (db.rho_kg_m3 * db.gravity_m_s2 * db.displacement_m3)
    assert 1.2 <= gm_t <= 1.6
    # roll natural frequency with added inertia: the fixed point of omega = sqrt(C44 / (I44 + A44(omega)))
    w = db.omega_rad_s
    wn = np.sqrt(c[3, 3] / (db.mass_matrix[3, 3] + db.added_mass[:, 3, 3]))
    j = int(np.argmax(np.diff(np.sign(wn - w)) != 0))
    period = 2 * math.pi / wn[j]
    assert 8.0 <= period <= 15.0


# ---- database.py: interpolation and mirror, on a synthetic table -------------------------------------------------

def _synthetic(headings: np.ndarray) -> HydroDatabase:
    rng = np.random.default_rng(7)
    w = np.array([0.5, 1.0, 1.5])
    x = rng.normal(size=(w.size, headings.size, 6)) + 1j * rng.normal(size=(w.size, headings.size, 6))
    return HydroDatabase(name="synthetic", omega_rad_s=w, heading_rad=headings, excitation=x)


def test_interpolation_is_exact_at_grid_points_linear_between_and_periodic():
    h = np.radians(np.arange(0.0, 360.0, 30.0))
    db = _synthetic(h)
    ww, hh = np.meshgrid(db.omega_rad_s, h, indexing="ij")
    got = db.at_headings(db.excitation, ww.ravel(), hh.ravel())
    np.testing.assert_allclose(got, db.excitation.reshape(-1, 6), rtol=0, atol=1e-12)
    # halfway between two headings and two frequencies: the mean of the four corners (bilinear)
    mid = db.at_headings(db.excitation, np.array([0.75]), np.array([np.radians(45.0)]))
    corners = db.excitation[0:2, 1:3].reshape(-1, 6).mean(axis=0)
    np.testing.assert_allclose(mid[0], corners, atol=1e-12)
    # periodic: beta, beta + 2 pi, beta - 2 pi; across the wrap (345 deg: between 330 and 0)
    beta = np.array([0.3, 0.3 + 2 * math.pi, 0.3 - 2 * math.pi])
    vals = db.at_headings(db.excitation, np.full(3, 1.2), beta)
    np.testing.assert_allclose(vals[1], vals[0], atol=1e-12)
    np.testing.assert_allclose(vals[2], vals[0], atol=1e-12)
    wrap = db.at_headings(db.excitation, np.array([1.0]), np.array([np.radians(345.0)]))
    np.testing.assert_allclose(wrap[0], 0.5 * (db.excitation[1, -1] + db.excitation[1, 0]), atol=1e-12)
    # above the grid: zero; below it: the lowest row
    assert np.all(db.at_headings(db.excitation, np.array([2.0]), np.array([0.0])) == 0)
    np.testing.assert_allclose(db.at_headings(db.excitation, np.array([0.1]), np.array([0.0]))[0],
                               db.excitation[0, 0], atol=1e-12)


def test_a_grid_short_of_a_full_turn_takes_its_nearest_end_within_half_a_step_and_refuses_further():
    one = _synthetic(np.array([math.pi]))  # head seas only
    assert not one.covers_all_headings()
    near = one.at_headings(one.excitation, np.full(2, 1.0), np.array([math.pi - 0.1, -math.pi + 0.1]))
    np.testing.assert_allclose(near, np.broadcast_to(one.excitation[1, 0], (2, 6)), atol=1e-12)
    with pytest.raises(ConfigError, match=r"travels at 90 deg from the bow, more than 7.5 deg outside .* 180\.\.180"):
        one.at_headings(one.excitation, np.array([1.0]), np.array([math.pi / 2]))
    # beam and head seas, mirrored: 90, 180, 270 deg (not a full turn: the gap 270 -> 90 is twice the step)
    part = _synthetic(np.radians([90.0, 180.0])).mirrored_port_starboard()
    np.testing.assert_allclose(part.heading_rad, np.radians([90.0, 180.0, 270.0]))
    assert not part.covers_all_headings()
    # -90 deg is 270 deg: the mirrored beam sea, sway, roll and yaw reversed (not the grid's first end, 90)
    starboard = part.at_headings(part.excitation, np.array([1.0]), np.array([-math.pi / 2]))
    np.testing.assert_allclose(starboard[0], part.excitation[1, 2], atol=1e-12)
    with pytest.raises(ConfigError, match="travels at 0 deg"):  # following seas: 90 deg from both ends
        part.at_headings(part.excitation, np.array([1.0]), np.array([0.0]))


def test_mirror_adds_the_negative_headings_with_the_antisymmetric_dofs_reversed():
    h = np.radians(np.arange(0.0, 181.0, 45.0))
    db = _synthetic(h)
    full = db.mirrored_port_starboard()
    np.testing.assert_allclose(full.heading_rad, np.radians(np.arange(0.0, 360.0, 45.0)))
    assert full.covers_all_headings()
    sign = np.ones(6)
    sign[list(ANTISYMMETRIC_DOFS)] = -1
    np.testing.assert_array_equal(sign, [1, -1, 1, -1, 1, -1])
    for i, beta in enumerate(h[1:-1], start=1):
        j = int(np.argmin(np.abs(full.heading_rad - (2 * math.pi - beta))))
        np.testing.assert_array_equal(full.excitation[:, j], db.excitation[:, i] * sign)
    np.testing.assert_array_equal(full.excitation[:, : h.size], db.excitation)
    with pytest.raises(ConfigError, match="headings within"):
        full.mirrored_port_starboard()


def test_vessel_catalogue_refuses_unknown_names():
    with pytest.raises(ConfigError, match="cargo120.*seed|seed.*cargo120"):
        vessel("titanic")
    for name in VESSELS:
        assert database_path(name).is_file()
        vessel(name).ship_config()  # a valid ShipConfig
    with pytest.raises(ConfigError, match="no such file"):
        load(database_path("seed").with_name("missing.nc"))
