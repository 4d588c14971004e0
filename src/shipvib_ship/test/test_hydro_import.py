"""Import of a user's vessel: WAMIT output, RAO tables, load_database's dispatch, requirements and checks.

References: WAMIT User Manual v7, ch. 3 (nondimensionalisation, e^{+i omega t}, PER = 0 / -1); Capytaine
3.0.0 ``capytaine/io/wamit.py`` (its exporter, used as an independent writer); linear rigid-body
kinematics x_P = x_G + theta x (r_P - r_G) and the parallel-axis theorem (Fossen 2011, ch. 3).
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from shipvib_common.errors import ConfigError
from shipvib_ship.config import ShipConfig
from shipvib_ship.hydro.database import HydroDatabase
from shipvib_ship.hydro.load import box_draft_m, check_against_config, config_mass_matrix, load_database
from shipvib_ship.hydro.rao_table import HEADER, read_rao_table, write_rao_table
from shipvib_ship.hydro.wamit import read_wamit, wamit_stem
from shipvib_ship.vessels import database_path

DOF_NAMES = ["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"]


def _subset(db: HydroDatabase, w_step: int, h_step: int) -> HydroDatabase:
    """Every w_step-th frequency and h_step-th heading (keeps Capytaine's per-line exporter fast)."""
    w = slice(None, None, w_step)
    h = slice(None, None, h_step)
    return replace(db, omega_rad_s=db.omega_rad_s[w], heading_rad=db.heading_rad[h], added_mass=db.added_mass[w],
                   radiation_damping=db.radiation_damping[w], excitation=db.excitation[w][:, h],
                   froude_krylov=db.froude_krylov[w][:, h], rao=None)


def _capytaine_dataset(db: HydroDatabase):
    """The database in Capytaine's own layout and convention, with A_inf as its omega = inf row.

    Capytaine's values are e^{-i omega t} with the wave phase at the mesh origin: with the CG at x = y = 0
    they are the conjugates of ours.
    """
    import xarray as xr

    assert np.allclose(db.reference_point_m[:2], 0.0)
    w = np.concatenate([db.omega_rad_s, [np.inf]])
    zeros = np.zeros((1, db.heading_rad.size, 6), complex)
    return xr.Dataset(
        {"added_mass": (("omega", "influenced_dof", "radiating_dof"),
                        np.concatenate([db.added_mass, db.added_mass_inf[None]])),
         "radiation_damping": (("omega", "influenced_dof", "radiating_dof"),
                               np.concatenate([db.radiation_damping, np.zeros((1, 6, 6))])),
         "excitation_force": (("omega", "wave_direction", "influenced_dof"),
                              np.concatenate([np.conj(db.excitation), zeros])),
         "Froude_Krylov_force": (("omega", "wave_direction", "influenced_dof"),
                                 np.concatenate([np.conj(db.froude_krylov), zeros])),
         "hydrostatic_stiffness": (("influenced_dof", "radiating_dof"), db.hydrostatic_stiffness)},
        coords={"omega": w, "period": ("omega", 2 * np.pi / w), "wave_direction": db.heading_rad,
                "influenced_dof": DOF_NAMES, "radiating_dof": DOF_NAMES, "rho": db.rho_kg_m3,
                "g": db.gravity_m_s2, "forward_speed": 0.0, "water_depth": db.depth_m})


def _close(actual: np.ndarray, expected: np.ndarray, rel: float = 1e-6) -> None:
    """Equal within the files' printed precision (7 significant digits) relative to the array's largest entry."""
    np.testing.assert_allclose(actual, expected, rtol=0, atol=rel * np.max(np.abs(expected)))


# --- Capytaine datasets ------------------------------------------------------------------------------------------


def test_capytaine_dataset_of_one_scalar_heading_reads_as_a_one_heading_database(seed):
    """``ds.sel(wave_direction=b)`` leaves wave_direction a scalar coordinate: still one heading, with its forces."""
    pytest.importorskip("xarray")
    from shipvib_ship.hydro.capytaine_io import from_dataset, to_dataset

    db = _subset(seed, 8, 1)
    j = int(np.argmin(np.abs(db.heading_rad - math.pi / 2)))
    one = _capytaine_dataset(db).isel(wave_direction=j)
    assert "wave_direction" not in one.dims and one["wave_direction"].ndim == 0
    got = from_dataset(one)
    assert got.heading_rad.tolist() == [db.heading_rad[j]]
    np.testing.assert_array_equal(got.excitation, db.excitation[:, j:j + 1])
    np.testing.assert_array_equal(got.froude_krylov, db.froude_krylov[:, j:j + 1])
    np.testing.assert_array_equal(got.added_mass, db.added_mass)
    # off the mesh origin the phase moves to the crest at the CG, a heading of one as for the whole grid
    moved = replace(db, reference_point_m=np.array([4.0, -3.0, db.reference_point_m[2]]))
    back = from_dataset(to_dataset(moved).isel(wave_direction=j))
    np.testing.assert_allclose(back.excitation, db.excitation[:, j:j + 1], rtol=1e-12,
                               atol=1e-12 * np.abs(db.excitation).max())


def test_capytaine_dataset_with_its_rotation_centre_off_the_centre_of_mass_is_refused(seed):
    """The database's coefficients are about the CG: a rotation centre elsewhere (> 1 mm) is a ConfigError."""
    pytest.importorskip("xarray")
    from shipvib_ship.hydro.capytaine_io import from_dataset

    ds = _capytaine_dataset(_subset(seed, 8, 4))
    cog = np.asarray(seed.reference_point_m, float)
    ds = ds.assign_coords(rotation_center=("space_coordinate", cog + [0.0, 0.0, 0.3]),
                          center_of_mass=("space_coordinate", cog), space_coordinate=["x", "y", "z"])
    with pytest.raises(ConfigError, match=r"rotation_center \[0\.0, 0\.0, 1\.61.*\] m and center_of_mass "
                                          r"\[0\.0, 0\.0, 1\.31.*\] m differ by 0\.3 m"):
        from_dataset(ds)
    within = ds.assign_coords(rotation_center=("space_coordinate", cog + [0.0005, 0.0, 0.0]))
    np.testing.assert_allclose(from_dataset(within).reference_point_m, cog + [0.0005, 0.0, 0.0])


# --- WAMIT -------------------------------------------------------------------------------------------------------


def test_capytaine_wamit_export_of_the_seed_database_reads_back_equal(seed, tmp_path):
    from capytaine.io.wamit import export_to_wamit

    db = _subset(seed, 8, 2)
    export_to_wamit(_capytaine_dataset(db), str(tmp_path / "seed"), exports=("1", "3", "3fk", "hst"))
    back = read_wamit(tmp_path / "seed.3", rho_kg_m3=db.rho_kg_m3, gravity_m_s2=db.gravity_m_s2,
                      cg_height_m=db.reference_point_m[2])
    np.testing.assert_allclose(back.omega_rad_s, db.omega_rad_s, rtol=1e-6)  # from PER printed to 7 digits
    np.testing.assert_allclose(back.heading_rad, db.heading_rad, atol=1e-8)  # BETA printed to 1e-6 deg
    # Capytaine's .1 puts the radiating mode in column I: the transpose of WAMIT's force-i-of-motion-j order.
    _close(back.added_mass, db.added_mass.transpose(0, 2, 1))
    _close(back.radiation_damping, db.radiation_damping.transpose(0, 2, 1))
    _close(back.added_mass_inf, db.added_mass_inf.T)
    _close(back.excitation, db.excitation)  # WAMIT is e^{+i omega t} like us: no conjugate on reading
    _close(back.froude_krylov, db.froude_krylov)
    _close(back.hydrostatic_stiffness, db.hydrostatic_stiffness)
    assert back.mass_matrix is None and back.rao is None
    np.testing.assert_allclose(back.reference_point_m, db.reference_point_m)


def _write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


# Nondimensional values of a hand-made set, chosen asymmetric so the I/J order shows.
ULEN, RHO, G = 2.0, 1000.0, 9.8
PERIOD = 2 * math.pi / 0.5  # omega = 0.5 rad/s


def _hand_set(tmp_path: Path, with_hst: bool = True) -> Path:
    stem = tmp_path / "hand"
    _write(stem.with_suffix(".1"),
           "  -1.000000E+00     3     3   9.000000E+00\n"           # zero frequency: not kept
           "   0.000000E+00     3     3   2.000000E+00\n"           # infinite frequency
           "   0.000000E+00     1     5   3.000000E-01\n"
           f"  {PERIOD:.6E}     3     3   2.500000E+00   1.500000E+00\n"
           f"  {PERIOD:.6E}     1     5   4.000000E-01   1.000000E-01\n"
           f"  {PERIOD:.6E}     5     1   7.000000E-01   2.000000E-01\n"
           f"  {PERIOD:.6E}     5     5   6.000000E+00   3.000000E+00\n")
    # heave force 3 e^{i 30 deg}, pitch moment 2 e^{-i 90 deg} at BETA 180 deg; Re and Im as WAMIT prints them
    re3, im3 = 3 * math.cos(math.radians(30)), 3 * math.sin(math.radians(30))
    _write(stem.with_suffix(".3"),
           f"  {PERIOD:.6E}  180.000000   3  3.000000E+00   30.000  {re3:.6E}  {im3:.6E}\n"
           f"  {PERIOD:.6E}  180.000000   5  2.000000E+00  -90.000  0.000000E+00 -2.000000E+00\n")
    _write(stem.with_suffix(".4"),
           f"  {PERIOD:.6E}  180.000000   3  1.000000E+00    0.000  1.000000E+00  0.000000E+00\n"
           f"  {PERIOD:.6E}  180.000000   5  4.000000E-01   90.000  0.000000E+00  4.000000E-01\n")
    if with_hst:
        _write(stem.with_suffix(".hst"),
               "     3     3   5.000000E+00\n     3     5   1.000000E-01\n     5     5   8.000000E+01\n"
               "     4     4   2.000000E+00\n")
    return stem


def test_wamit_nondimensionalisation_on_known_numbers(tmp_path):
    stem = _hand_set(tmp_path)
    db = read_wamit(stem, ulen_m=ULEN, rho_kg_m3=RHO, gravity_m_s2=G)
    w, L = 0.5, ULEN
    np.testing.assert_allclose(db.omega_rad_s, [w], rtol=1e-6)
    np.testing.assert_allclose(db.heading_rad, [math.pi])  # BETA 180 deg: head seas, as our heading
    # A = Abar rho L^k, B = Bbar rho omega L^k, k = 3 (trans-trans), 4 (mixed), 5 (rot-rot); row = force mode I
    a, b = db.added_mass[0], db.radiation_damping[0]
    assert a[2, 2] == pytest.approx(2.5 * RHO * L**3) and b[2, 2] == pytest.approx(1.5 * RHO * w * L**3, rel=1e-6)
    assert a[0, 4] == pytest.approx(0.4 * RHO * L**4) and a[4, 0] == pytest.approx(0.7 * RHO * L**4)
    assert b[0, 4] == pytest.approx(0.1 * RHO * w * L**4, rel=1e-6)
    assert a[4, 4] == pytest.approx(6.0 * RHO * L**5) and b[4, 4] == pytest.approx(3.0 * RHO * w * L**5, rel=1e-6)
    assert a[1, 1] == 0.0
    # PER = 0 is zero period = infinite frequency: A_inf; PER = -1 (zero frequency) is not kept
    assert db.added_mass_inf[2, 2] == pytest.approx(2.0 * RHO * L**3)
    assert db.added_mass_inf[0, 4] == pytest.approx(0.3 * RHO * L**4) and db.added_mass_inf[4, 0] == 0.0
    # X = Xbar rho g L^m, m = 2 forces, 3 moments; phase kept (e^{+i omega t}, degrees in the file)
    x = db.excitation[0, 0]
    assert x[2] == pytest.approx(3 * RHO * G * L**2 * np.exp(1j * math.radians(30)), rel=1e-6)
    assert np.degrees(np.angle(x[2])) == pytest.approx(30.0, abs=1e-4)
    assert x[4] == pytest.approx(-2j * RHO * G * L**3)
    # C = Cbar rho g L^k, k = 2 (33), 3 (35), 4 (44, 55)
    c = db.hydrostatic_stiffness
    assert c[2, 2] == pytest.approx(5 * RHO * G * L**2) and c[2, 4] == pytest.approx(0.1 * RHO * G * L**3)
    assert c[3, 3] == pytest.approx(2 * RHO * G * L**4) and c[4, 4] == pytest.approx(80 * RHO * G * L**4)
    # motions: xi = xibar A / L^n (n = 0 translations, 1 rotations)
    assert db.rao[0, 0, 2] == pytest.approx(1.0) and db.rao[0, 0, 4] == pytest.approx(0.4j / L)


def test_wamit_set_named_by_stem_or_any_file(tmp_path):
    stem = _hand_set(tmp_path)
    for name in (stem, stem.with_suffix(".1"), stem.with_suffix(".3"), stem.with_suffix(".hst")):
        assert wamit_stem(name) == stem
        np.testing.assert_array_equal(read_wamit(name).added_mass, read_wamit(stem).added_mass)


def test_wamit_origin_moved_to_the_cg(tmp_path):
    # A point-like "hydrodynamic mass" m at WAMIT's origin O and a pure heave force there: at the CG the
    # rotational added mass is the parallel-axis m (|o|^2 I - o o^T) and the moment is o x F.
    stem = tmp_path / "offset"
    lines_1 = "".join(f"  {PERIOD:.6E}  {i}  {i}  1.000000E+00  0.000000E+00\n" for i in (1, 2, 3))
    _write(stem.with_suffix(".1"), lines_1)
    _write(stem.with_suffix(".3"), f"  {PERIOD:.6E}  0.0  3  1.0  0.0  1.000000E+00  0.000000E+00\n")
    o = np.array([10.0, 0.0, -2.0])  # O 10 m forward of and 2 m below the CG
    db = read_wamit(stem, rho_kg_m3=1.0, gravity_m_s2=G, origin_m=o)
    m = 1.0
    np.testing.assert_allclose(db.added_mass[0, 3:, 3:], m * (o @ o * np.eye(3) - np.outer(o, o)), atol=1e-12)
    k = 0.5**2 / G  # deep water; heading 0: waves travel forward, the crest meets the CG first, O k o_x later
    force = np.array([0.0, 0.0, G]) * np.exp(-1j * k * o[0])
    np.testing.assert_allclose(db.excitation[0, 0, :3], force, atol=1e-12)
    np.testing.assert_allclose(db.excitation[0, 0, 3:], np.cross(o, force), atol=1e-12)
    np.testing.assert_allclose(db.reference_point_m[:2], -o[:2])


def test_wamit_errors_name_the_file_and_line(tmp_path):
    with pytest.raises(ConfigError, match="hydro_database.*no WAMIT file"):
        read_wamit(tmp_path / "nothing")
    stem = tmp_path / "bad"
    _write(stem.with_suffix(".1"), f"  {PERIOD:.6E}  3  3  1.0  x\n")
    with pytest.raises(ConfigError, match=r"bad\.1: line 1: not a WAMIT numeric row"):
        read_wamit(stem)
    _write(stem.with_suffix(".1"), f"  {PERIOD:.6E}  3  9  1.0  1.0\n")
    _write(stem.with_suffix(".3"), f"  {PERIOD:.6E}  0.0  3  1.0  0.0  1.0  0.0\n")
    with pytest.raises(ConfigError, match="mode indices must be 1..6"):
        read_wamit(stem)
    _write(stem.with_suffix(".1"), f"  {PERIOD:.6E}  3  3  1.0\n")
    with pytest.raises(ConfigError, match=r"bad\.1: line 1: expected at least 5 numbers"):
        read_wamit(stem)
    _write(stem.with_suffix(".1"), f"  {PERIOD:.6E}  3  3  1.0  1.0\n")
    stem.with_suffix(".3").unlink()
    with pytest.raises(ConfigError, match="no exciting force"):
        read_wamit(stem)


# --- RAO table ---------------------------------------------------------------------------------------------------


def _row(omega: float, heading: float, amps, phases) -> str:
    cells = [omega, heading]
    for a, p in zip(amps, phases, strict=True):
        cells += [a, p]
    return ",".join(repr(float(c)) for c in cells)


def _table(path: Path, rows: list[str], header: str = ",".join(HEADER), comments: str = "# a table\n") -> Path:
    return _write(path, comments + header + "\n" + "\n".join(rows) + "\n")


AMPS = [0.1, 0.2, 0.9, 0.05, 0.02, 0.01]
PHASES = [0.3, -0.4, 0.5, 1.0, -1.2, 2.0]


def test_rao_table_round_trip_is_exact(tmp_path):
    rng = np.random.default_rng(7)
    w, h = np.linspace(0.2, 2.0, 7), np.radians(np.arange(0.0, 360.0, 30.0))
    rao = rng.normal(size=(7, 12, 6)) + 1j * rng.normal(size=(7, 12, 6))
    db = HydroDatabase(name="random", omega_rad_s=w, heading_rad=h, rao=rao, reference_point_m=np.array([0, 0, 1.5]))
    back = read_rao_table(write_rao_table(db, tmp_path / "t.csv"), cg_height_m=1.5)
    np.testing.assert_array_equal(back.omega_rad_s, w)
    np.testing.assert_array_equal(back.heading_rad, h)
    np.testing.assert_allclose(back.rao, rao, rtol=1e-15, atol=1e-15)
    np.testing.assert_array_equal(back.reference_point_m, db.reference_point_m)


def test_rao_table_conventions_lag_height_degrees(tmp_path):
    rows = [_row(0.5, math.pi, AMPS, PHASES), _row(1.0, math.pi, AMPS, PHASES)]
    lead = read_rao_table(_table(tmp_path / "lead.csv", rows)).rao
    expected = np.array(AMPS) * np.exp(1j * np.array(PHASES))
    np.testing.assert_allclose(lead[0, 0], expected, rtol=1e-15)
    # lag: R cos(omega t - p) = Re(R e^{-ip} e^{i omega t}): the conjugate
    np.testing.assert_allclose(read_rao_table(tmp_path / "lead.csv", phase="lag").rao, np.conj(lead), rtol=1e-15)
    # per metre of wave height H = 2a: the same numbers mean twice the response per metre of amplitude
    np.testing.assert_allclose(read_rao_table(tmp_path / "lead.csv", normalisation="height").rao, 2 * lead,
                               rtol=1e-15)
    # degrees: rotation amplitudes in deg/m and all phases in deg; translation amplitudes unchanged
    amps_deg = AMPS[:3] + list(np.degrees(AMPS[3:]))
    deg_rows = [_row(0.5, math.pi, amps_deg, np.degrees(PHASES)), _row(1.0, math.pi, amps_deg, np.degrees(PHASES))]
    deg = read_rao_table(_table(tmp_path / "deg.csv", deg_rows), angles="deg").rao
    np.testing.assert_allclose(deg, lead, rtol=1e-14)


def test_rao_table_period_and_heading_degree_columns(tmp_path):
    header = ",".join(["period_s", "heading_deg"] + list(HEADER[2:]))
    rows = [_row(2 * math.pi / 0.5, 180.0, AMPS, PHASES), _row(2 * math.pi / 1.0, 180.0, AMPS, PHASES)]
    db = read_rao_table(_table(tmp_path / "p.csv", rows, header=header))
    np.testing.assert_allclose(db.omega_rad_s, [0.5, 1.0], rtol=1e-15)
    np.testing.assert_allclose(db.heading_rad, [math.pi], rtol=1e-15)


def test_rao_table_reference_point_moved_to_the_cg(tmp_path):
    # A motion at the CG: heave z, roll phi, pitch theta. At P = r from the CG: x_P = x_G + theta x r.
    # Hand calculation for r = (10, 2, 5): surge_P = 5 theta - 2 * 0 (yaw 0) ..., written out per component.
    z, phi, theta = 0.8 * np.exp(0.3j), 0.01 * np.exp(-0.2j), 0.02 * np.exp(1.1j)
    rx, ry, rz = 10.0, 2.0, 5.0
    at_p = np.array([theta * rz,                  # surge: (theta_y r_z - theta_z r_y)
                     -phi * rz,                   # sway: (theta_z r_x - theta_x r_z)
                     z + phi * ry - theta * rx,   # heave: (theta_x r_y - theta_y r_x)
                     phi, theta, 0.0])
    beam = math.pi / 2  # beam seas travelling to port: the crest at P is 2 m further along: phase -k ry
    k = 0.6**2 / 9.80665
    at_p_crest_p = at_p * np.exp(1j * k * ry)  # the same motion, phases referred to the crest at P
    rows = [_row(0.6, beam, np.abs(at_p_crest_p), np.angle(at_p_crest_p))]
    db = read_rao_table(_table(tmp_path / "p.csv", rows), reference_point_m=(rx, ry, rz))
    np.testing.assert_allclose(db.rao[0, 0], [0, 0, z, phi, theta, 0], atol=1e-15)


def test_rao_table_errors_name_file_line_and_problem(tmp_path):
    with pytest.raises(ConfigError, match="hydro_database.*does not exist"):
        read_rao_table(tmp_path / "missing.csv")
    bad = ",".join(h for h in HEADER if h != "yaw_phase")
    with pytest.raises(ConfigError, match=r"h\.csv: line 2: bad header: missing \['yaw_phase'\]"):
        read_rao_table(_table(tmp_path / "h.csv", [_row(0.5, 0.0, AMPS, PHASES)], header=bad))
    row = _row(0.5, 0.0, AMPS, PHASES).split(",")
    row[4] = "abc"
    with pytest.raises(ConfigError, match=r"n\.csv: line 4: column sway_amp: not a number: 'abc'"):
        read_rao_table(_table(tmp_path / "n.csv", [_row(1.0, 0.0, AMPS, PHASES), ",".join(row)]))
    with pytest.raises(ConfigError, match="not a full grid"):
        read_rao_table(_table(tmp_path / "g.csv", [_row(0.5, 0.0, AMPS, PHASES), _row(1.0, 1.0, AMPS, PHASES)]))
    with pytest.raises(ConfigError, match="line 4: .* pair repeats line 3"):
        read_rao_table(_table(tmp_path / "d.csv", [_row(0.5, 0.0, AMPS, PHASES)] * 2))
    with pytest.raises(ConfigError, match="phase must be one of lead, lag"):
        read_rao_table(tmp_path / "d.csv", phase="ahead")


# --- load_database -----------------------------------------------------------------------------------------------


def test_load_database_netcdf_and_default(seed):
    config = ShipConfig()
    db = load_database(database_path("seed"), model="bem", config=config)
    assert db.has_coefficients and db.covers_all_headings()
    np.testing.assert_array_equal(db.added_mass, seed.added_mass)
    assert load_database("", model="rao", config=config).name == seed.name


def test_load_database_wamit_builds_the_mass_matrix(tmp_path):
    config = ShipConfig()
    _hand_set(tmp_path)
    db = load_database(tmp_path / "hand.1", model="bem", config=config, ulen_m=ULEN)
    assert db.has_coefficients
    np.testing.assert_array_equal(db.mass_matrix, config_mass_matrix(config))
    m = config.mass_kg
    assert db.mass_matrix[3, 3] == pytest.approx(m * (0.35 * 15.0) ** 2)
    assert db.mass_matrix[4, 4] == pytest.approx(m * (0.25 * 137.0) ** 2)
    assert "mass matrix from the ship parameters" in db.source
    assert db.heading_rad.tolist() == [math.pi]  # a single heading: nothing to mirror
    assert db.rho_kg_m3 == config.rho_kg_m3  # the ship's water scales WAMIT's output unless told otherwise


def test_load_database_requirements_by_model(tmp_path):
    config = ShipConfig()
    stem = _hand_set(tmp_path, with_hst=False)
    with pytest.raises(ConfigError, match=r"hand.*lacks hydrostatic_stiffness.*model bem.*use model rao"):
        load_database(stem, model="bem", config=config)
    assert load_database(stem, model="rao", config=config).rao is not None
    table = _table(tmp_path / "t.csv", [_row(0.5, h, AMPS, PHASES) for h in (0.0, math.pi / 2, math.pi)])
    with pytest.raises(ConfigError, match=r"t\.csv.*lacks added_mass, radiation_damping, excitation"):
        load_database(table, model="bem", config=config)
    with pytest.raises(ConfigError, match="model must be one of bem, rao"):
        load_database(table, model="waterplane", config=config)
    with pytest.raises(ConfigError, match="unknown conventions"):
        load_database(table, model="rao", config=config, ulen_m=2.0)
    with pytest.raises(ConfigError, match="hydro_database.*does not exist"):
        load_database(tmp_path / "nowhere", model="rao", config=config)
    with pytest.raises(ConfigError, match="hydro_database.*no such file"):
        load_database(tmp_path / "nowhere.nc", model="rao", config=config)


def test_load_database_mirrors_a_half_heading_grid(tmp_path):
    table = _table(tmp_path / "t.csv", [_row(0.5, h, AMPS, PHASES) for h in (0.0, math.pi / 2, math.pi)])
    db = load_database(table, model="rao", config=ShipConfig())
    np.testing.assert_allclose(db.heading_rad, [0, math.pi / 2, math.pi, 3 * math.pi / 2])
    sign = np.array([1, -1, 1, -1, 1, -1])  # sway, roll, yaw change sign under y -> -y
    np.testing.assert_allclose(db.rao[0, 3], sign * db.rao[0, 1])
    one_sided = load_database(table, model="rao", config=ShipConfig(), symmetric=False)
    assert one_sided.heading_rad.size == 3


def test_check_against_config(seed):
    draft = box_draft_m(ShipConfig())  # the seed's box: its draft m / (rho L B) is exact
    check_against_config(seed, ShipConfig(), draft_m=draft)  # the seed's database is the seed's ship
    with pytest.raises(ConfigError, match=r"mass_kg = 3e\+06 kg differs from the database's mass .* 2\.5e\+06 kg"):
        check_against_config(seed, ShipConfig(mass_kg=3.0e6))
    with pytest.raises(ConfigError, match=r"kg_m = 3 m differs from .* 2\.5 m"):
        check_against_config(seed, ShipConfig(kg_m=3.0), draft_m=draft)
    within = ShipConfig(kg_m=2.5 * 1.005)  # 0.5 %: accepted
    check_against_config(seed, within, draft_m=draft)
    check_against_config(seed, ShipConfig(kg_m=3.0))  # no draft known: KG is not checked (only the hull drawn)


def test_packaged_vessel_is_checked_with_its_own_draft(tmp_path):
    from shipvib_ship.vessels import vessel

    cargo = vessel("cargo120")
    config = cargo.ship_config()
    db = load_database(database_path("cargo120"), model="bem", config=config)  # KG from T = 7 m: accepted
    assert db.reference_point_m[2] + cargo.draft_m == pytest.approx(config.kg_m, rel=0.01)
    # the box of the same mass has a shallower draft (C_B T): with it, the CG would sit too low above its keel
    with pytest.raises(ConfigError, match=r"kg_m = .* differs from the database's CG height above the keel"):
        check_against_config(db, config, draft_m=box_draft_m(config))
    # the same file copied into a colcon install's data folder is still known as the vessel's
    copy = tmp_path / "data" / cargo.database
    copy.parent.mkdir()
    copy.write_bytes(database_path("cargo120").read_bytes())
    load_database(copy, model="bem", config=config)
    with pytest.raises(ConfigError, match=r"kg_m = .* differs"):
        load_database(copy, model="bem", config=cargo.ship_config(kg_m=6.5))
