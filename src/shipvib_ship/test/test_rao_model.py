"""RAO superposition: equals the frequency-domain response, and Cummins' equation in steady state."""

import math
from dataclasses import replace

import numpy as np
import pytest

from shipvib_ship.config import ShipConfig
from shipvib_ship.cummins import CumminsShip
from shipvib_ship.excitation import SeaComponents
from shipvib_ship.frequency_domain import response
from shipvib_ship.rao_model import RaoShip

LINEAR = replace(ShipConfig(), quadratic_roll_damping=0.0)


def test_one_component_is_the_frequency_domain_response(seed):
    omega, heading, amp, eps = 1.1, 2.2, 0.7, 0.4
    ship = RaoShip(seed, LINEAR, SeaComponents.regular(omega, amp, heading, phase_rad=eps))
    h = response(seed, [omega], heading, LINEAR)[0]
    for _ in range(37):
        ship.step(None, None, 0.1)
    t = ship.time_s
    expected = (h * amp * np.exp(1j * (omega * t + eps))).real
    np.testing.assert_allclose(np.concatenate([ship.position_m, ship.rpy_rad]), expected, rtol=0, atol=1e-14)
    rates = ship.world_rates(None)
    np.testing.assert_allclose(rates.velocity_m_s, (1j * omega * h[:3] * amp * np.exp(1j * (omega * t + eps))).real,
                               atol=1e-14)


def test_rao_table_is_used_when_the_database_has_one(seed):
    table = response(seed, seed.omega_rad_s, seed.heading_rad, LINEAR)  # (W, H, 6)
    db = replace(seed, rao=2.0 * table)
    sea = SeaComponents.regular(0.9, 1.0, 1.0)
    np.testing.assert_allclose(RaoShip(db, LINEAR, sea).rao, 2.0 * db.at_headings(table, [0.9], [1.0]), rtol=1e-12)


@pytest.mark.parametrize(("omega", "heading", "dofs"), [(1.0, 0.5 * math.pi, (2, 3)), (1.3, math.pi, (2, 4)),
                                                        (0.8, 0.75 * math.pi, (2, 3, 4))])
def test_equals_cummins_in_steady_state(seed, omega, heading, dofs):
    sea = SeaComponents.regular(omega, 1.0, heading)
    rao, td = RaoShip(seed, LINEAR, sea), CumminsShip(seed, LINEAR, sea)
    dt, n = 0.05, 2400
    t = np.empty(n)
    x_rao, x_td = np.empty((n, 6)), np.empty((n, 6))
    for k in range(n):
        rao.step(None, None, dt)
        td.step(None, None, dt)
        t[k] = rao.time_s
        x_rao[k] = np.concatenate([rao.position_m, rao.rpy_rad])
        x_td[k] = td.state[:6]
    late = t > t[-1] - 8 * 2 * math.pi / omega
    for dof in dofs:
        amplitude = np.max(np.abs(x_rao[late, dof]))
        assert np.max(np.abs(x_td[late, dof] - x_rao[late, dof])) <= 0.02 * amplitude


def test_rates_are_the_derivatives_of_the_pose(seed):
    sea = SeaComponents(np.array([0.7, 1.2]), np.array([0.05, 0.147]), np.array([2.0, 2.6]), np.array([0.5, 0.3]),
                        np.array([0.1, 1.9]), ramp_s=20.0)
    h = 1e-4
    ships = [RaoShip(seed, LINEAR, sea) for _ in range(3)]
    for ship, t in zip(ships, (5.0 - h, 5.0, 5.0 + h), strict=True):
        for _ in range(10):
            ship.step(None, None, t / 10)
    rates = ships[1].world_rates(None)
    np.testing.assert_allclose(rates.velocity_m_s, (ships[2].position_m - ships[0].position_m) / (2 * h), rtol=1e-6)
    omega_of = [s.world_rates(None).omega_rad_s for s in ships]
    np.testing.assert_allclose(rates.alpha_rad_s2, (omega_of[2] - omega_of[0]) / (2 * h), rtol=1e-5,
                               atol=1e-9)
