"""``shipvib-ship``: info, decay, rao, hydro and import on the seed's ship, each against an independent figure."""

import json
import math

import numpy as np
import pytest

from shipvib_control.seakeeping import cli
from shipvib_ship.config import ShipConfig
from shipvib_ship.frequency_domain import interpolate_coefficients
from shipvib_ship.hull import BoxHull
from shipvib_ship.hydro.capytaine_io import load
from shipvib_ship.hydro.rao_table import write_rao_table
from shipvib_ship.vessels import database_path, vessel


def _columns(path):
    header = path.read_text().splitlines()[0].split(",")
    return header, np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


def test_info_gives_the_closed_forms_of_the_box_and_the_databases_natural_periods(capsys):
    assert cli.main(["info", "--json"]) == 0
    box = json.loads(capsys.readouterr().out)
    assert box["model"] == "waterplane"
    for name, value in BoxHull(ShipConfig()).derived().items():
        assert box[name] == pytest.approx(value, rel=1e-12), name
    assert cli.main(["info", "--json", "--model", "bem"]) == 0
    bem = json.loads(capsys.readouterr().out)
    db = load(database_path("seed"))
    for name, dof in (("heave", 2), ("roll", 3), ("pitch", 4)):
        w = bem[f"{name}_natural_frequency_rad_s"]
        a = interpolate_coefficients(db, [w])[0][0, dof, dof]
        # the undamped natural frequency solves w^2 (M + A(w)) = C, with A read from the database here
        assert w**2 * (db.mass_matrix[dof, dof] + a) == pytest.approx(db.hydrostatic_stiffness[dof, dof], rel=1e-9)
        assert bem[f"{name}_period_s"] == pytest.approx(2 * math.pi / w, rel=1e-12)
    # GM_T from the BEM's roll stiffness against the box's closed form (Tupper ch. 4): the panels' 1/N^2 error
    assert bem["gm_t_m"] == pytest.approx(box["gm_t_m"], rel=0.02)


def test_the_vessel_then_the_parameter_files_then_the_model_as_the_launcher_orders_them(capsys, tmp_path):
    params = tmp_path / "ship.yaml"
    params.write_text("ship_motion:\n  ros__parameters:\n    kg_m: 5.7\n")
    assert cli.main(["info", "--json", "--vessel", "cargo120", "--params", str(params), "--model", "bem"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["model"] == "bem" and info["draft_m"] == 7.0  # cargo120's database, its design draft
    assert cli.main(["info", "--json", "--vessel", "cargo120", "--params", str(params)]) == 0
    box = json.loads(capsys.readouterr().out)
    assert box["kg_m"] == 5.7  # the file wins over the vessel's 5.67
    assert box["draft_m"] == pytest.approx(vessel("cargo120").ship_config().mass_kg / (1025.0 * 120.0 * 20.0))


def test_decay_rings_at_the_damped_natural_period(tmp_path):
    out = tmp_path / "roll.csv"
    assert cli.main(["decay", "--dof", "roll", "--duration", "30", "--dt", "0.01", "--csv", str(out)]) == 0
    header, data = _columns(out)
    assert header == ["t", "value"] and data[0, 1] == pytest.approx(0.05)
    t, x = data[:, 0], data[:, 1]
    up = np.nonzero((x[:-1] < 0) & (x[1:] >= 0))[0]
    crossings = t[up] - x[up] * (t[up + 1] - t[up]) / (x[up + 1] - x[up])
    cfg = ShipConfig()
    # a linear oscillator with a fraction zeta of critical damping rings at T_n / sqrt(1 - zeta^2) (Rao, ch. 2)
    damped = BoxHull(cfg).natural_periods_s()["roll_period_s"] / math.sqrt(1 - cfg.roll_damping_ratio**2)
    assert np.diff(crossings).mean() == pytest.approx(damped, rel=0.01)


def test_rao_of_long_head_waves_is_heave_one_for_each_model(tmp_path):
    for model in ("waterplane", "bem", "rao"):
        out = tmp_path / f"{model}.csv"
        assert cli.main(["rao", "--heading", "180", "--omega", "0.15:0.15:1", "--settle", "250", "--model", model,
                         "--csv", str(out)]) == 0
        header, data = _columns(out)
        assert header == ["omega", "surge", "sway", "heave", "roll", "pitch", "yaw"]
        # a wave 2 pi g / omega^2 = 2.7 km long lifts the 137 m ship with it (Newman 1977, sec. 6.17)
        assert data[0, 3] == pytest.approx(1.0, abs=0.02), model
        assert data[0, [2, 4, 6]].max() < 1e-6, model  # head seas: no sway, roll, yaw


def test_hydro_runs_the_bem_solver_and_import_reads_a_table_back(tmp_path):
    db_path = tmp_path / "coarse.nc"
    assert cli.main(["hydro", "seed", "--resolution", "8", "--omega", "1.0:1.2:2", "--headings", "90",
                     "--out", str(db_path)]) == 0
    coarse = load(db_path)
    np.testing.assert_allclose(coarse.omega_rad_s, [1.0, 1.2])
    np.testing.assert_allclose(coarse.heading_rad, np.radians([0, 90, 180, 270]))  # 0..180, mirrored
    assert coarse.has_coefficients
    seed = load(database_path("seed"))
    table = tmp_path / "raos.csv"
    # any complex table will do: the quasi-static response X / C (C clipped where the ship has no restoring)
    write_rao_table(seed, table, rao=seed.excitation / seed.hydrostatic_stiffness.diagonal().clip(1.0))
    imported = tmp_path / "imported.nc"
    assert cli.main(["import", str(table), "--out", str(imported)]) == 0
    back = load(imported)
    np.testing.assert_allclose(back.rao, seed.excitation / seed.hydrostatic_stiffness.diagonal().clip(1.0),
                               rtol=1e-12, atol=0)


def test_bad_input_is_one_line_and_status_2(capsys, tmp_path):
    out = str(tmp_path / "x.csv")
    assert cli.main(["decay", "--dof", "roll", "--model", "rao", "--csv", out]) == 2
    assert "model rao has no free motion" in capsys.readouterr().err
    assert cli.main(["rao", "--heading", "180", "--omega", "2:1:3", "--csv", out]) == 2
    assert "--omega must have 0 < LO <= HI" in capsys.readouterr().err
    assert cli.main(["info", "--model", "bem", "--params", "/nonexistent.yaml"]) == 2
    assert "no such file" in capsys.readouterr().err
