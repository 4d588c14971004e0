"""How much of the ship reaches the platform: ``auto`` against ``paper`` on the seed's two cases.

Fidelity of an axis, against the raw ship motion at the CG: the amplitude ratio (RMS about the mean of
the platform's achieved motion over the ship's) and the correlation of the two, over the samples after
the settling time with the motion fully engaged (the engage and park ramps are left out). The
platform runs the feed-forward controller, which tracks its reference to 0.1 mm (docs/results.md),
so the figures measure the conditioning, not the controller. Computed here directly with numpy,
independently of the report's streaming statistics.
"""

import dataclasses

import numpy as np
import pytest
from harness import PARAMS

from shipvib_common.contract import AXES, CONDITIONING_FIELDS
from shipvib_control.graph.offline import GraphConfig, run_offline
from shipvib_platform.geometry import emotion_1500

DURATION_S = 150.0
SETTLE_S = 30.0
GEOMETRY = emotion_1500().geometry
#: An axis the ship moves on: RMS above 1 mm or 0.01 deg (the report's threshold).
MOVES = np.array([1e-3] * 3 + [np.deg2rad(0.01)] * 3)
ENGAGEMENT = CONDITIONING_FIELDS.index("engagement")


def _fidelity(case: int, conditioning: str) -> tuple[dict, object, float]:
    cfg = GraphConfig.from_param_files([PARAMS / "graph.yaml", PARAMS / f"case{case}.yaml"]).with_duration(DURATION_S)
    cfg = dataclasses.replace(cfg, conditioner=dataclasses.replace(cfg.conditioner, conditioning=conditioning),
                              control=dataclasses.replace(cfg.control, controller="feedforward"))
    record = run_offline(cfg)
    keep = (record.t_s >= SETTLE_S) & (record.conditioning[:, ENGAGEMENT, 0] == 1.0)
    ship = np.hstack([record.ship_position_m, record.ship_rpy_rad])[keep]
    achieved = np.hstack([record.platform_position_m, record.platform_rpy_rad])[keep]
    out = {}
    for i, axis in enumerate(AXES):
        if ship[:, i].std() > MOVES[i]:
            out[axis] = (achieved[:, i].std() / ship[:, i].std(), np.corrcoef(achieved[:, i], ship[:, i])[0, 1])
    return out, record, cfg.envelope.leg_margin_m


@pytest.fixture(scope="module")
def runs():
    return {(case, mode): _fidelity(case, mode) for case in (1, 2) for mode in ("paper", "auto")}


@pytest.mark.parametrize("case", [1, 2])
def test_auto_reproduces_at_least_as_much_of_the_ship_as_paper_on_every_axis(runs, case):
    paper, _, _ = runs[(case, "paper")]
    auto, _, _ = runs[(case, "auto")]
    assert set(auto) == set(paper) and len(paper) == 3  # head seas: x, z, pitch; beam seas: y, z, roll
    for axis, (ratio, correlation) in auto.items():
        paper_ratio, paper_correlation = paper[axis]
        if axis in ("roll", "pitch"):  # 1:1 in both modes, both to within round-off and the controller's 0.1 mm
            assert abs(ratio - 1.0) <= abs(paper_ratio - 1.0) + 1e-3, axis
            assert correlation >= paper_correlation - 1e-9 and correlation > 0.9999, axis
        else:  # scaled and washed out: auto scales less and washes out only the drift
            assert ratio > paper_ratio and correlation > paper_correlation, axis


@pytest.mark.parametrize("case", [1, 2])
def test_angles_that_fit_are_reproduced_one_to_one(runs, case):
    auto, _, _ = runs[(case, "auto")]
    angle = "pitch" if case == 1 else "roll"  # head seas pitch the ship, beam seas roll it
    ratio, correlation = auto[angle]
    assert 0.95 <= ratio <= 1.05 and correlation >= 0.99


@pytest.mark.parametrize("key", [(1, "paper"), (1, "auto"), (2, "paper"), (2, "auto")])
def test_every_run_engages_from_and_parks_at_the_neutral_pose_inside_the_envelope(runs, key):
    _, record, margin = runs[key]
    neutral = GEOMETRY.neutral_position_m
    for k in (0, -1):
        np.testing.assert_allclose(record.reference_position_m[k], neutral, atol=1e-12)
        np.testing.assert_allclose(record.reference_rpy_rad[k], 0.0, atol=1e-12)
    # at rest at the end: the smoother step leaves the motion as (t / park_s)^3, 1e-7 of it a period before
    np.testing.assert_allclose(record.reference_position_m[-2], neutral, atol=1e-8)
    legs = record.setpoints_m
    assert margin == 0.05  # the envelope's default
    assert legs.min() >= GEOMETRY.min_leg_length_m + margin - 1e-12
    assert legs.max() <= GEOMETRY.max_leg_length_m - margin + 1e-12
