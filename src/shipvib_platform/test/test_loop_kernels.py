"""The plant's compiled stages against the numpy kinematics and dynamics they stand for."""

import numpy as np

from shipvib_common.rotation import rotation_matrix
from shipvib_platform.dynamics import top_rigid_body
from shipvib_platform.geometry import emotion_1500
from shipvib_platform.kinematics import jacobian_from_rotation, leg_vectors_from_rotation
from shipvib_platform.leg_jacobian import leg_errors, leg_kinematics, leg_wrench
from shipvib_platform.rigid_body_step import STATE_SIZE, orthonormalise, rigid_body_step, top_motion

HX = emotion_1500(400.0)
GEO = HX.geometry
BODY = top_rigid_body(HX)
INV_I = np.linalg.inv(BODY.inertia_kg_m2)
COM = np.array(BODY.com_m)
JOINTS = np.hstack([GEO.base_joints_m, GEO.top_joints_m])


def _state(p, rpy, v_o, omega):
    """State array (c, v, R, L) of a top with origin p, attitude rpy and twist [v_o; omega]."""
    r = rotation_matrix(*rpy)
    rc = r @ COM
    x = np.empty(STATE_SIZE)
    x[0:3] = p + rc
    x[3:6] = v_o + np.cross(omega, rc)
    x[6:15] = r.ravel()
    x[15:18] = r @ BODY.inertia_kg_m2 @ r.T @ omega
    return x


P, RPY = np.array([0.03, -0.05, 1.66]), np.array([0.1, -0.07, 0.2])
V, W = np.array([0.1, -0.2, 0.05]), np.array([0.3, -0.1, 0.4])


def test_legs_and_wrench_match_the_numpy_kinematics():
    x = _state(P, RPY, V, W)
    motion = np.empty(18)
    top_motion(x, COM, INV_I, motion)
    np.testing.assert_allclose(motion[0:3], P, rtol=1e-14)
    np.testing.assert_allclose(motion[12:18], np.concatenate([V, W]), rtol=1e-13, atol=1e-15)
    lengths, rates, jac = np.empty(6), np.empty(6), np.empty((6, 6))
    leg_kinematics(motion, JOINTS, lengths, rates, jac)
    r = rotation_matrix(*RPY)
    legs, _ = leg_vectors_from_rotation(GEO, P, r)
    jac_np = jacobian_from_rotation(GEO, P, r)
    np.testing.assert_allclose(lengths, np.linalg.norm(legs, axis=1), rtol=1e-15)
    np.testing.assert_allclose(jac, jac_np, rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(rates, jac_np @ np.concatenate([V, W]), rtol=1e-12)
    forces, wrench = np.linspace(-2e3, 5e3, 6), np.empty(6)
    leg_wrench(forces, jac, wrench)
    np.testing.assert_allclose(wrench, jac_np.T @ forces, rtol=1e-12)
    error, error_rate = np.empty(6), np.empty(6)
    leg_errors(lengths + 0.01, rates - 0.02, lengths, rates, error, error_rate)
    np.testing.assert_allclose(error, 0.01, rtol=1e-12)
    np.testing.assert_allclose(error_rate, -0.02, rtol=1e-12)


def test_a_torque_free_step_keeps_the_momenta_and_stays_a_rotation():
    x = _state(P, RPY, V, W)
    before = x.copy()
    dt = 1e-3
    rigid_body_step(x, np.zeros(6), COM, INV_I, BODY.mass_kg, 0.0, dt)
    np.testing.assert_array_equal(x[3:6], before[3:6])     # no force: v kept
    np.testing.assert_array_equal(x[15:18], before[15:18])  # no moment: L kept exactly
    np.testing.assert_allclose(x[0:3], before[0:3] + before[3:6] * dt, rtol=1e-15)
    r = x[6:15].reshape(3, 3)
    np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-15)
    # rotated by about omega dt (to second order the free-rotation angular velocity)
    d_r = r @ before[6:15].reshape(3, 3).T
    rotvec = 0.5 * np.array([d_r[2, 1] - d_r[1, 2], d_r[0, 2] - d_r[2, 0], d_r[1, 0] - d_r[0, 1]])
    np.testing.assert_allclose(rotvec, W * dt, rtol=1e-3)


def test_gravity_and_a_pure_force_move_the_centre_of_mass_only():
    x = _state(P, RPY, np.zeros(3), np.zeros(3))
    before = x.copy()
    dt, g, m = 1e-3, 9.81, BODY.mass_kg
    r = rotation_matrix(*RPY)
    f = np.array([10.0, -20.0, m * g])                         # balances gravity in z
    wrench = np.concatenate([f, np.cross(r @ COM, f)])          # through the CoM: no moment about it
    rigid_body_step(x, wrench, COM, INV_I, m, g, dt)
    np.testing.assert_allclose(x[3:6], f * dt / m - [0.0, 0.0, g * dt], atol=1e-15)
    np.testing.assert_allclose(x[15:18], 0.0, atol=1e-15)
    np.testing.assert_allclose(x[6:15], before[6:15], atol=1e-15)


def test_orthonormalise_restores_a_rotation():
    x = _state(P, RPY, V, W)
    x[6:15] += 1e-6 * np.arange(9)
    orthonormalise(x)
    r = x[6:15].reshape(3, 3)
    np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-15)
    assert np.linalg.det(r) > 0.0
    np.testing.assert_allclose(r, rotation_matrix(*RPY), atol=1e-5)
