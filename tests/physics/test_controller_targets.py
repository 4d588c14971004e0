"""The controllers' targets on the seed's cases, shortened to 60 s (statistics after the report's 30 s settling).

Three seas (seed Case 1, head seas; Case 2, beam seas; Case 2 at Bales' modal Tp 12.4 s for
level 6, where the ship rolls hard), each with payload 0 (the controller believes 0) and
1000 kg (the feed-forward's model believes 800 kg, 20 % off); the realistic plant (cylinder and
rod legs, 2 ms drive lag) whose leg inertia detail and lag the controller does not know; the
paper's conditioner; no sensor noise. Bounds: seed sec. 3.3, 5 cm and 1 deg; the feed-forward's
targets: 10x below the PID on every case and under 2 mm and 0.02 deg on Cases 1 and 2.
"""

import dataclasses

import numpy as np
import pytest
from harness import PARAMS

from shipvib_control.bag.report import SEED_ORIENTATION_BOUND_RAD, SEED_POSITION_BOUND_M, tracking_stats
from shipvib_control.graph.offline import GraphConfig, run_offline

SEAS = {"case1": (1, None), "case2": (2, None), "case2-tp12.4": (2, 12.4)}
LOADS = {"empty": (0.0, -1.0), "1000kg-believed-800": (1000.0, 800.0)}
CONTROLLERS = ("pid", "feedforward")


def _run(sea: str, load: str, controller: str):
    case, tp = SEAS[sea]
    payload, believed = LOADS[load]
    cfg = GraphConfig.from_param_files([PARAMS / "graph.yaml", PARAMS / f"case{case}.yaml"])
    cfg = dataclasses.replace(
        cfg.with_duration(60.0),
        sea=cfg.sea if tp is None else dataclasses.replace(cfg.sea, tp_s=tp),
        plant=dataclasses.replace(cfg.plant, payload_kg=payload),
        control=dataclasses.replace(cfg.control, controller=controller, controller_payload_kg=believed))
    assert cfg.drive.force_lag_s > 0 and cfg.plant.leg_model == "cylinder-rod"
    assert cfg.control.controller_leg_model == "lumped" and cfg.control.controller_force_lag_s == 0.0
    return tracking_stats(run_offline(cfg))


@pytest.fixture(scope="module")
def stats():
    return {(s, load, c): _run(s, load, c) for s in SEAS for load in LOADS for c in CONTROLLERS}


@pytest.mark.parametrize(("sea", "load"), [("case1", "empty"), ("case2", "empty"), ("case1", "1000kg-believed-800")])
def test_pid_meets_the_seed_bounds_on_the_seed_cases(stats, sea, load):
    # Case 2 with 1000 kg is within them over these 60 s but not over the full 300 s run (README).
    s = stats[(sea, load, "pid")]
    assert s.position_max_m < SEED_POSITION_BOUND_M and s.orientation_max_rad < SEED_ORIENTATION_BOUND_RAD


@pytest.mark.parametrize("load", LOADS)
def test_pid_fails_the_seed_orientation_bound_when_the_ship_rolls_hard(stats, load):
    # What the README states: at Tp 12.4 s the ship rolls ~19 deg; the PID's lag leaves more than 1 deg.
    assert stats[("case2-tp12.4", load, "pid")].orientation_max_rad > SEED_ORIENTATION_BOUND_RAD


@pytest.mark.parametrize("load", LOADS)
@pytest.mark.parametrize("sea", SEAS)
def test_feedforward_is_ten_times_better_than_pid(stats, sea, load):
    pid, ff = stats[(sea, load, "pid")], stats[(sea, load, "feedforward")]
    assert ff.position_max_m * 10 < pid.position_max_m
    assert ff.orientation_max_rad * 10 < pid.orientation_max_rad


@pytest.mark.parametrize("load", LOADS)
@pytest.mark.parametrize("sea", ["case1", "case2"])
def test_feedforward_is_under_2_mm_and_0_02_deg_with_a_wrong_model(stats, sea, load):
    s = stats[(sea, load, "feedforward")]
    assert s.position_max_m < 2e-3 and s.orientation_max_rad < np.deg2rad(0.02)


@pytest.mark.parametrize("load", LOADS)
@pytest.mark.parametrize("sea", SEAS)
@pytest.mark.parametrize("controller", CONTROLLERS)
def test_no_leg_reaches_a_limit_or_an_end_stop(stats, sea, load, controller):
    # Counted by the plant every control period over the whole run, settling included.
    s = stats[(sea, load, controller)]
    if controller == "feedforward" or sea != "case2-tp12.4":
        assert s.limit_counts == (0, 0, 0, 0), s.limit_counts
    assert s.legs_outside_stroke_samples == 0
    assert s.leg_force_max_n < 2e4 and s.leg_velocity_max_m_s < 0.6
