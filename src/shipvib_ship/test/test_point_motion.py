"""World rates of the ship's state and the motion of the point on board; the point_m parameter.

ShipMotion.world_rates is the derivative of the state itself (seed eq. (3), (9)); here it is checked
against central differences in time of the state the integrator produces, from random states far from
rest (every DOF moving, large angles) under a constant wave.
"""

import math

import numpy as np
import pytest

from shipvib_common.errors import ConfigError
from shipvib_common.rotation import rotation_matrix
from shipvib_ship.config import ShipConfig
from shipvib_ship.motion import ShipMotion
from shipvib_ship.sampling import SampledShip

H_S = 1e-5  # the finite-difference step [s]


def random_states(n, seed=3):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        yield (rng.uniform(-2.0, 2.0, 3), rng.uniform(-0.4, 0.4, 3) * [1.0, 1.0, 8.0],
               np.concatenate([rng.uniform(-2.0, 2.0, 3), rng.uniform(-0.3, 0.3, 3)]))


def random_wave(ship, seed=4):
    rng = np.random.default_rng(seed)
    return rng.normal(0.0, [[1.0], [1.0], [0.05], [0.05]], (4, ship.n_points))


def world_omega(ship):
    return rotation_matrix(*ship.rpy_rad) @ ship.nu[3:]


def test_world_rates_are_the_time_derivatives_of_the_integrated_state():
    # Two RK4 steps of h from s0 give s1 and s2; (f(s2) - f(s0)) / (2 h) = df/dt at s1 + h^2 f''' / 6: about
    # (omega_n h)^2 / 6 = 2e-10 relative (omega_n = 2 pi / 1.89 s, pitch, docs/models.md), measured at most
    # 1.0e-9 (states far from rest, large restoring accelerations); round-off eps |f| / h is 1e-10. Tolerance 1e-7.
    ship = ShipMotion()
    wave = random_wave(ship)
    for position, rpy, nu in random_states(20):
        ship.reset(position, rpy, nu)
        samples = []
        for _ in range(3):
            samples.append((ship.position_m, rotation_matrix(*ship.rpy_rad), ship.velocity_m_s, world_omega(ship),
                            ship.world_rates(wave)))
            ship.step(wave, wave, H_S)
        (p0, r0, v0, w0, _), (_, r1, v1, w1, rates), (p2, r2, v2, w2, _) = samples
        np.testing.assert_allclose(rates.velocity_m_s, v1, rtol=1e-15, atol=1e-15)  # v = R nu1, seed eq. (3)
        np.testing.assert_allclose(rates.omega_rad_s, w1, rtol=1e-15, atol=1e-15)  # omega = R nu2 (to round-off)
        np.testing.assert_allclose((p2 - p0) / (2 * H_S), v1, rtol=0, atol=1e-7 * np.abs(v1).max())
        s_omega = (r2 - r0) / (2 * H_S) @ r1.T  # dR/dt R^T = S(omega) (Fossen 2011, ch. 2)
        np.testing.assert_allclose([s_omega[2, 1], s_omega[0, 2], s_omega[1, 0]], w1, rtol=0,
                                   atol=1e-7 * np.abs(w1).max())
        a, alpha = rates.acceleration_m_s2, rates.alpha_rad_s2
        np.testing.assert_allclose((v2 - v0) / (2 * H_S), a, rtol=0, atol=1e-7 * np.abs(a).max())
        np.testing.assert_allclose((w2 - w0) / (2 * H_S), alpha, rtol=0, atol=1e-7 * np.abs(alpha).max())
        assert np.abs(np.cross(w1, v1)).max() > 1e-3 * np.abs(a).max()  # the transport term omega x v counts


def test_world_rates_use_the_wave_they_are_given():
    ship = ShipMotion()
    still = np.zeros((4, ship.n_points))
    assert all(np.array_equal(v, np.zeros(3)) for v in ship.world_rates(still))  # at rest in still water
    risen = still.copy()
    risen[0] = 0.5  # a uniform rise of 0.5 m lifts the ship: a_z = C33 eta / m (Lloyd 1989)
    rates = ship.world_rates(risen)
    assert rates.acceleration_m_s2[2] == pytest.approx(ship.hull.c33_n_m * 0.5 / ship.hull.mass_matrix_diag[2],
                                                       rel=1e-12)
    with pytest.raises(ValueError, match="wave must have shape"):
        ship.world_rates(np.zeros((4, 3)))


def test_the_point_motion_is_the_lever_arm_transform_of_the_sample():
    r = np.array([-50.0, 6.0, 14.0])
    ship = SampledShip(ShipMotion(ShipConfig(point_m=r)))
    with pytest.raises(RuntimeError, match="needs a sample first"):
        ship.point_motion()
    ship.motion.reset((0.3, -0.2, 0.5), (0.1, -0.05, 0.2), (0.5, -0.3, 0.2, 0.05, -0.02, 0.03))
    wave = random_wave(ship.motion)
    position, rpy = ship.sample(0, wave)
    point = ship.point_motion()
    rates = ship.motion.world_rates(wave)
    rot = rotation_matrix(*rpy)
    rho = rot @ r
    np.testing.assert_allclose(point.position_m, position + rho, rtol=0, atol=1e-12)
    np.testing.assert_allclose(point.velocity_m_s, rates.velocity_m_s + np.cross(rates.omega_rad_s, rho), atol=1e-12)
    np.testing.assert_array_equal(point.omega_rad_s, rates.omega_rad_s)
    np.testing.assert_array_equal(point.alpha_rad_s2, rates.alpha_rad_s2)
    # the point at the CG is the CG
    cg = SampledShip(ShipMotion())
    cg.motion.reset((0.3, -0.2, 0.5), (0.1, -0.05, 0.2), (0.5, -0.3, 0.2, 0.05, -0.02, 0.03))
    cg_position, _ = cg.sample(0, wave)
    at_cg = cg.point_motion()
    np.testing.assert_array_equal(at_cg.position_m, cg_position)
    np.testing.assert_array_equal(at_cg.velocity_m_s, rates.velocity_m_s)
    np.testing.assert_array_equal(at_cg.acceleration_m_s2, rates.acceleration_m_s2)


def test_point_m_takes_three_numbers_and_refuses_anything_else_by_name():
    assert ShipConfig().point_m == (0.0, 0.0, 0.0)
    assert ShipConfig(point_m=[1, -2, 3]).point_m == (1.0, -2.0, 3.0)  # integers from a parameter file
    assert ShipConfig(point_m=(-1000.0, 0.0, 1000.0)).point_m == (-1000.0, 0.0, 1000.0)
    for bad in ([1.0, 2.0], [0.0, 0.0, 0.0, 0.0], [], [0.0, math.nan, 0.0], [0.0, math.inf, 0.0],
                [1000.5, 0.0, 0.0], ["a", "b", "c"]):
        with pytest.raises(ConfigError, match=r"point_m must be 3 finite numbers \[m\], each in \[-1000, 1000\]"):
            ShipConfig(point_m=bad)
    with pytest.raises(ConfigError, match="point_m must be a list"):
        ShipConfig(point_m="0 0 1")
