"""The wave direction convention end to end (waves -> ship): head seas pitch, beam seas roll."""

import dataclasses

import numpy as np
import pytest
from harness import PARAMS

from shipvib_control.graph.offline import GraphConfig, run_offline
from shipvib_waves.synthesis import build_wave_field


def ship_motion(case: int, duration_s: float = 30.0):
    cfg = GraphConfig.from_param_files([PARAMS / "graph.yaml", PARAMS / f"case{case}.yaml"])
    cfg = dataclasses.replace(cfg, run=dataclasses.replace(cfg.run, duration_s=duration_s))
    rec = run_offline(cfg)
    return np.abs(rec.ship_rpy_rad).max(axis=0), np.abs(rec.ship_position_m[:, :2]).max(axis=0)


def test_head_seas_make_the_ship_pitch_and_surge_but_not_roll_or_sway():
    # direction pi: waves travel aft along the hull's symmetry plane (mirror symmetry y -> -y)
    (roll, pitch, yaw), (surge, sway) = ship_motion(1)
    assert pitch > np.deg2rad(0.5) and surge > 0.01
    assert roll < 1e-9 and yaw < 1e-9 and sway < 1e-9


def test_beam_seas_make_the_ship_roll_and_sway_but_not_pitch_or_surge():
    # direction pi/2: crests parallel to the hull's x axis (fore-aft symmetry x -> -x)
    (roll, pitch, yaw), (surge, sway) = ship_motion(2)
    assert roll > np.deg2rad(1.0) and sway > 0.01
    assert pitch < 1e-9 and yaw < 1e-9 and surge < 1e-9


@pytest.mark.parametrize("case", [1, 2])
def test_the_graph_sea_has_the_level_6_height(case):
    cfg = GraphConfig.from_param_files([PARAMS / "graph.yaml", PARAMS / f"case{case}.yaml"])
    # Bales (1983): level 6 -> Hs 5.0 m; Hs = 4 sqrt(m0) (DNV-RP-C205 2010 sec. 3.5.3) of the components that
    # the wave generator sums (the automatic band holds 99.9 % of m0)
    variance = build_wave_field(cfg.sea).variance_m2
    assert 4.0 * np.sqrt(variance) == pytest.approx(5.0 * np.sqrt(cfg.sea.energy_fraction), rel=2e-3)
