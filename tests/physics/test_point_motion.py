"""The motion of a point on board, from a real ship run: kinematics, small-angle heave, the conditioner.

The ship is driven by the graph's own sea (graph.yaml, case*.yaml) through the per-sample driver
that the node and the offline runner use (``SampledShip``), with the point on board at ``point_m``.
"""

import dataclasses

import numpy as np
import pytest
from harness import PARAMS

from shipvib_common.rotation import rotation_matrix, wire_rpy
from shipvib_control.conditioning import Conditioner
from shipvib_control.graph.offline import GraphConfig
from shipvib_platform.geometry import emotion_1500
from shipvib_ship.motion import ShipMotion
from shipvib_ship.sampling import SampledShip
from shipvib_waves.synthesis import build_wave_field

OBLIQUE_RAD = 3.0 * np.pi / 4.0  # waves from 45 deg off the starboard bow: surge, sway, heave, roll, pitch, yaw
POINT_M = (-50.0, 6.0, 14.0)  # a bridge wing: aft, to port, above the CG (body FLU)
H_NS = 1_000_000  # the finite-difference step, 1 ms (see test_point_kinematics_...)


def graph_config(case: int = 1, direction_rad: float | None = None) -> GraphConfig:
    cfg = GraphConfig.from_param_files([PARAMS / "graph.yaml", PARAMS / f"case{case}.yaml"])
    return cfg if direction_rad is None else dataclasses.replace(
        cfg, sea=dataclasses.replace(cfg.sea, direction_rad=direction_rad))


def ship_run(cfg: GraphConfig, point_m, times_ns) -> dict[str, np.ndarray]:
    """Sample the ship at ``times_ns`` under the graph's sea: CG pose and rates, the point's motion, per sample."""
    ship = SampledShip(ShipMotion(dataclasses.replace(cfg.ship, point_m=point_m)))
    x_m, y_m, _ = ship.motion.sample_points()
    waves = build_wave_field(cfg.sea).point_evaluator(x_m, y_m)
    rows = []
    for t_ns in times_ns:
        wave = waves.evaluate(t_ns * 1e-9).copy()
        position, rpy = ship.sample(int(t_ns), wave)
        rows.append((position, rpy, *ship.motion.world_rates(wave), *ship.point_motion()))
    names = ("position", "rpy", "velocity", "omega", "acceleration", "alpha",
             "p_position", "p_velocity", "p_omega", "p_acceleration", "p_alpha")
    return {name: np.array(column) for name, column in zip(names, zip(*rows, strict=True), strict=True)}


def relative_error(estimate: np.ndarray, exact: np.ndarray) -> float:
    """Largest error over the largest value (vector norms): no division by a signal crossing zero."""
    return np.linalg.norm(estimate - exact, axis=1).max() / np.linalg.norm(exact, axis=1).max()


def test_point_kinematics_equal_central_differences_of_the_rigid_body_transform():
    # A 40 s oblique-sea run at 50 Hz, with sample pairs t -/+ h around 38 times in 20..40 s (after the sea's
    # 20 s ramp). Central differences of the published positions and velocities (the rigid-body transform
    # p + R r of the sampled poses) against the published velocities and accelerations (the lever-arm transform
    # of the state's own derivative). Truncation error h^2/6 |x'''|: relative (omega h)^2 / 6 with omega up to
    # 2 pi / 1.89 s (pitch, docs/models.md) is 2e-6 at most, and measured 6.6e-8 (velocity) and 7.5e-7
    # (acceleration) with h = 1 ms; round-off eps |p| / h is 1e-11. The tolerances 1e-6 and 1e-4 stand above
    # both and well below each lever-arm term (asserted below: dropping any one would fail). The wave of the
    # previous sample (1 ms earlier) instead of the sample's own would put the acceleration off by 1.5e-2.
    centres_ns = np.arange(20_000_000_000, 40_000_000_000, 530_000_000)
    times_ns = np.unique(np.concatenate([np.arange(0, 40_000_000_001, 20_000_000),
                                         centres_ns - H_NS, centres_ns, centres_ns + H_NS]))
    run = ship_run(graph_config(1, OBLIQUE_RAD), POINT_M, times_ns)
    k = np.searchsorted(times_ns, centres_ns)
    assert np.array_equal(times_ns[k - 1], centres_ns - H_NS) and np.array_equal(times_ns[k + 1], centres_ns + H_NS)
    h = H_NS * 1e-9

    def central(name: str) -> np.ndarray:
        return (run[name][k + 1] - run[name][k - 1]) / (2.0 * h)

    assert relative_error(central("p_position"), run["p_velocity"][k]) < 1e-6
    assert relative_error(central("p_velocity"), run["p_acceleration"][k]) < 1e-4
    # the ship's own rates: dR/dt R^T = S(omega) (Fossen 2011, ch. 2), d(omega)/dt = alpha
    rot = rotation_matrix(*run["rpy"].T)
    s_omega = (rot[k + 1] - rot[k - 1]) / (2.0 * h) @ np.swapaxes(rot[k], -1, -2)
    assert relative_error(np.stack([s_omega[:, 2, 1], s_omega[:, 0, 2], s_omega[:, 1, 0]], axis=1),
                          run["omega"][k]) < 1e-6
    assert relative_error(central("omega"), run["alpha"][k]) < 1e-4
    np.testing.assert_array_equal(run["p_omega"], run["omega"])  # a rigid body: one angular velocity
    np.testing.assert_array_equal(run["p_alpha"], run["alpha"])
    # each term of a_P = a + alpha x rho + omega x (omega x rho), and the transport term omega x v of
    # a = R (nu1_dot + nu2 x nu1), is far above the tolerance: the check sees a missing or wrong term
    rho = run["p_position"] - run["position"]
    scale = np.linalg.norm(run["p_acceleration"], axis=1).max()
    omega, alpha = run["omega"], run["alpha"]
    for term in (np.cross(alpha, rho), np.cross(omega, np.cross(omega, rho)), np.cross(omega, run["velocity"])):
        assert np.linalg.norm(term, axis=1).max() > 100 * 1e-4 * scale


def test_a_point_on_the_roll_axis_moves_like_the_cg_in_a_beam_sea():
    # Beam seas (Case 2) excite no pitch or yaw (fore-aft symmetry; tests/physics/test_wave_direction.py): a point
    # on the body x axis, r = (x_r, 0, 0), lies on the roll axis, and R r = x_r (cos psi cos theta, sin psi
    # cos theta, -sin theta) (seed eq. (4)) does not depend on roll. Its sway and heave, their rates, and its
    # whole velocity and acceleration are the CG's within round-off (pitch and yaw stay below 1e-17 rad).
    x_r = 60.0
    run = ship_run(graph_config(2), (x_r, 0.0, 0.0), np.arange(0, 30_000_000_001, 10_000_000))
    assert np.abs(run["rpy"][:, 0]).max() > np.deg2rad(1.0)  # it does roll
    assert np.abs(run["rpy"][:, 1:]).max() < 1e-15
    offset = run["p_position"] - run["position"]
    np.testing.assert_allclose(offset, np.tile([x_r, 0.0, 0.0], (len(offset), 1)), rtol=0, atol=1e-12)
    for point, cg in (("p_velocity", "velocity"), ("p_acceleration", "acceleration")):
        np.testing.assert_allclose(run[point], run[cg], rtol=0, atol=1e-12, err_msg=point)
    assert np.abs(run["velocity"][:, 1:]).max() > 0.5 and np.abs(run["acceleration"][:, 1:]).max() > 0.1


def test_offset_point_heave_is_cg_heave_plus_the_small_angle_lever_arm_terms():
    # Seed eq. (4): the third row of R is (-sin theta, cos theta sin phi, cos theta cos phi), so
    # z_P = z - x_r sin theta + y_r cos theta sin phi + z_r cos theta cos phi. To first order in the angles
    # z_P = z + z_r - x_r theta + y_r phi (positive pitch lowers the bow, positive roll lowers starboard:
    # docs/topics.md); the remainder is bounded by x_r |theta|^3/6 + y_r (|phi|^3/6 + theta^2 |phi|/2)
    # + z_r (theta^2 + phi^2)/2 (Taylor, |sin x - x| <= |x|^3/6, |1 - cos x| <= x^2/2).
    x_r, y_r, z_r = POINT_M
    run = ship_run(graph_config(1, OBLIQUE_RAD), POINT_M, np.arange(0, 40_000_000_001, 10_000_000))
    z, z_p = run["position"][:, 2], run["p_position"][:, 2]
    roll, pitch = run["rpy"][:, 0], run["rpy"][:, 1]
    first_order = -x_r * pitch + y_r * roll
    remainder = z_p - (z + z_r + first_order)
    bound = (abs(x_r) * np.abs(pitch) ** 3 / 6 + abs(y_r) * (np.abs(roll) ** 3 / 6 + pitch**2 * np.abs(roll) / 2)
             + abs(z_r) * (pitch**2 + roll**2) / 2)
    assert np.all(np.abs(remainder) <= bound + 1e-12)
    assert np.abs(first_order).max() > 0.5  # the lever arm moves the point by more than half a metre ...
    assert np.abs(first_order).max() > 20 * bound.max()  # ... and the first-order terms dominate


def test_the_conditioner_at_a_point_reproduces_the_conditioner_fed_with_that_points_motion():
    # signal_conditioner with point_m = r, fed the CG poses of /ship/pose, against one at the CG (point_m = 0)
    # fed the point's poses of /ship/point/pose (same orientation): the same references and leg set-points,
    # through washout, scaling, limiting and IK (the graph's settings), within round-off (the conditioner
    # rotates r with the roll-pitch-yaw decoded from the quaternion, the ship with its own).
    cfg = graph_config(1, OBLIQUE_RAD)
    run = ship_run(cfg, POINT_M, np.arange(0, 40_000_000_001, 10_000_000))
    rpy = np.array([wire_rpy(a) for a in run["rpy"]])  # what the conditioner decodes
    geometry = emotion_1500().geometry
    at_point = Conditioner(dataclasses.replace(cfg.conditioner, point_m=POINT_M), geometry)
    at_cg = Conditioner(cfg.conditioner, geometry)
    at_cg_fed_cg = Conditioner(cfg.conditioner, geometry)
    moved = 0.0
    for k in range(len(rpy)):
        t_ns = k * 10_000_000
        ref_p, ref_rpy, legs, _ = at_point.step(t_ns, run["position"][k], rpy[k])
        exp_p, exp_rpy, exp_legs, _ = at_cg.step(t_ns, run["p_position"][k], rpy[k])
        cg_p, _, _, _ = at_cg_fed_cg.step(t_ns, run["position"][k], rpy[k])
        np.testing.assert_allclose(ref_p, exp_p, rtol=0, atol=1e-12)
        np.testing.assert_allclose(legs, exp_legs, rtol=0, atol=1e-12)
        np.testing.assert_array_equal(ref_rpy, exp_rpy)
        moved = max(moved, np.abs(ref_p - cg_p).max())
    assert at_point.limited_samples == at_cg.limited_samples
    assert moved > 0.01  # the point's reference is not the CG's


@pytest.mark.parametrize("case", [1, 2])
def test_the_point_at_the_cg_is_the_cg(case):
    run = ship_run(graph_config(case), (0.0, 0.0, 0.0), np.arange(0, 5_000_000_001, 10_000_000))
    for point, cg in (("p_position", "position"), ("p_velocity", "velocity"), ("p_acceleration", "acceleration")):
        np.testing.assert_array_equal(run[point], run[cg], err_msg=point)
