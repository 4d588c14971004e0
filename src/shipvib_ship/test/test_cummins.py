"""Cummins' equation on the seed box's database: against the frequency domain, free decay, symmetry, kinematics."""

import math
from dataclasses import replace

import numpy as np
import pytest

from shipvib_common.errors import ConfigError
from shipvib_common.harmonics import harmonic_amplitude
from shipvib_common.rotation import euler_rate_matrix, rotation_matrix
from shipvib_ship.config import ShipConfig
from shipvib_ship.cummins import CumminsShip, barge_quadratic_roll_damping, euler_rates_to_world
from shipvib_ship.excitation import SeaComponents
from shipvib_ship.frequency_domain import natural_periods_s, response
from shipvib_ship.hull import BoxHull

LINEAR = replace(ShipConfig(), quadratic_roll_damping=0.0)
HEAD, BEAM = math.pi, 0.5 * math.pi


def run(db, sea, config=LINEAR, t_end=120.0, dt=0.05, reset=None):
    ship = CumminsShip(db, config, sea)
    if reset:
        ship.reset(**reset)
    n = int(round(t_end / dt))
    t, x = np.empty(n), np.empty((n, 6))
    for k in range(n):
        ship.step(None, None, dt)
        t[k], x[k] = ship.time_s, ship.state[:6]
    return t, x


def steady_harmonic(t, x, omega, periods=8):
    """Complex amplitude of the omega harmonic over the last whole periods (``harmonics.harmonic_amplitude``)."""
    sel = t >= t[-1] - periods * 2 * math.pi / omega - 1e-9
    return harmonic_amplitude(t[sel], x[sel], omega)


@pytest.mark.parametrize(("heading", "dofs"), [(HEAD, (2, 4)), (BEAM, (2, 3))])
def test_regular_wave_raos_equal_the_frequency_domain(seed, heading, dofs):
    # Wave-energy band of the seed's sea (periods 3..12 s) within the database's physical band.
    for omega in (0.6, 1.0, 1.3, 2.0):  # the full sweep (0.4..2.0 rad/s, worst 1.97 % in roll) is in the docs
        t, x = run(seed, SeaComponents.regular(omega, 1.0, heading))
        h_td = steady_harmonic(t, x, omega)
        h_fd = response(seed, [omega], heading, LINEAR)[0]
        for dof in dofs:
            assert abs(h_td[dof] - h_fd[dof]) <= 0.02 * abs(h_fd[dof]), (omega, dof, h_td[dof], h_fd[dof])


def test_long_wave_limits(seed):
    # omega -> 0: the ship follows the surface: heave RAO -> 1, head-sea pitch -> the wave slope k
    # (bow down = positive pitch, the slope -k a sin(omega t) of a head sea at the CG: H5 -> -i k). Pitch only
    # within 1 % (not monotonic: near 0.06 rad/s the moored surge resonance couples in through A15).
    w = np.asarray(seed.omega_rad_s[:2])
    h_head = response(seed, w, HEAD, LINEAR)
    k = w**2 / seed.gravity_m_s2
    errors = np.abs(h_head[:, 2] - 1.0)
    assert errors[0] < 0.01 and errors[0] < errors[1]
    pitch = h_head[:, 4] / (-1j * k)
    assert np.all(np.abs(pitch - 1.0) < 0.01)


@pytest.mark.parametrize(("vessel", "dof", "name", "start"), [
    ("cargo120", 2, "heave", {"position_m": (0, 0, 0.5)}), ("cargo120", 3, "roll", {"rpy_rad": (0.05, 0, 0)}),
    ("cargo120", 4, "pitch", {"rpy_rad": (0, 0.005, 0)}), ("seed", 3, "roll", {"rpy_rad": (0.05, 0, 0)})])
def test_free_decay_periods(seed, cargo, vessel, dof, name, start):
    # The seed box's heave and pitch (radiation damping 26 % and 24 % of critical, with memory) have no
    # clean decay period: they are over after one swing. Period from the first four half-periods.
    db = seed if vessel == "seed" else cargo
    t, x = run(db, SeaComponents.regular(1.0, 0.0, 0.0), t_end=40.0, dt=0.02, reset=start)
    y = x[:, dof]
    i = np.nonzero(np.sign(y[:-1]) != np.sign(y[1:]))[0]
    crossings = t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])
    period = 0.5 * (crossings[4] - crossings[0])
    assert period == pytest.approx(natural_periods_s(db)[name], rel=0.03)


@pytest.mark.parametrize(("heading", "quiet", "loud"), [(HEAD, (1, 3, 5), (0, 2, 4)), (BEAM, (0, 4), (1, 2, 3))])
def test_symmetry_of_head_and_beam_seas(seed, heading, quiet, loud):
    _, x = run(seed, SeaComponents.regular(1.2, 1.0, heading), t_end=30.0, config=ShipConfig())
    scale = np.max(np.abs(x[:, list(loud)]))
    assert np.max(np.abs(x[:, list(quiet)])) < 1e-9 * scale


def test_world_rates_are_the_pose_derivative(seed):
    sea = SeaComponents.regular(1.3, 1.0, 2.4, ramp_s=5.0)
    ship = CumminsShip(seed, ShipConfig(), sea)
    ship.reset(rpy_rad=(0.03, -0.02, 0.05), nu=(0.1, -0.1, 0.05, 0.02, -0.01, 0.015))
    for _ in range(60):
        ship.step(None, None, 0.05)
    x, xd = ship.state[:6], ship.state[6:12]
    rates = ship.world_rates(None)
    r, t_mat = rotation_matrix(*x[3:6]), euler_rate_matrix(x[3], x[4])
    np.testing.assert_allclose(rates.omega_rad_s, r @ np.linalg.solve(t_mat, xd[3:6]), atol=1e-14)
    np.testing.assert_allclose(ship.nu[3:6], np.linalg.solve(t_mat, xd[3:6]), atol=1e-14)
    np.testing.assert_allclose(ship.nu[0:3], r.T @ xd[0:3], atol=1e-14)
    # alpha and the CG acceleration against central differences of omega and v over +-h
    h = 1e-3
    before = CumminsShip(seed, ShipConfig(), sea)
    before._x, before._time_s, before._u = ship.state, ship.time_s, ship._u.copy()
    after = CumminsShip(seed, ShipConfig(), sea)
    after._x, after._time_s, after._u = ship.state, ship.time_s, ship._u.copy()
    after.step(None, None, h)
    before.step(None, None, h)  # two steps of h: then central difference about t + h
    before.step(None, None, h)
    omega_of = lambda s: euler_rates_to_world(s.state[3:6], s.state[9:12], np.zeros(3))[0]  # noqa: E731
    mid = after.world_rates(None)
    alpha_fd = (omega_of(before) - euler_rates_to_world(x[3:6], xd[3:6], np.zeros(3))[0]) / (2 * h)
    np.testing.assert_allclose(mid.alpha_rad_s2, alpha_fd, rtol=1e-4, atol=1e-6 * np.max(np.abs(alpha_fd)))
    a_fd = (before.state[6:9] - xd[0:3]) / (2 * h)
    np.testing.assert_allclose(mid.acceleration_m_s2, a_fd, rtol=1e-4, atol=1e-6 * np.max(np.abs(a_fd)))


def test_energy_outside_grid_and_rao_table_refused(seed):
    sea = SeaComponents(np.array([1.0, 9.0]), np.array([0.1, 8.3]), np.zeros(2), np.array([1.0, 1.0]), np.zeros(2))
    assert CumminsShip(seed, ShipConfig(), sea).energy_outside_grid == pytest.approx(0.5)
    with pytest.raises(ConfigError, match="bem model"):
        CumminsShip(replace(seed, added_mass=None, radiation_damping=None, rao=seed.excitation), ShipConfig(), sea)
    with pytest.raises(ValueError, match="dt_s"):
        CumminsShip(seed, ShipConfig(), sea).step(None, None, 1.5)


def _first_trough(t, y):
    """Time and value of the first local minimum of y(t), refined by the parabola through its three samples."""
    i = int(np.argmax((y[1:-1] < y[:-2]) & (y[1:-1] <= y[2:]))) + 1
    y0, y1, y2 = y[i - 1 : i + 2]
    s = 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2)
    return t[i] + s * (t[1] - t[0]), y1 - 0.25 * (y0 - y2) * s


@pytest.mark.parametrize("phi0", [0.1, 0.05])
def test_quadratic_roll_damping_obeys_the_energy_balance_of_a_roll_decay(seed, phi0):
    """Roll decay of the seed box from phi0 at rest with the quadratic damping alone (no viscous linear part).

    Energy balance (Krylov-Bogoliubov averaging): for I phi_dd + B_q |phi_d| phi_d + C phi = 0 and a motion
    close to phi_a cos(omega t) over one half cycle, the quadratic moment does the work
    int_0^{pi/omega} B_q |phi_d|^3 dt = B_q omega^2 phi_a^3 int_0^pi sin^3 u du = (4/3) B_q omega^2 phi_a^3, and the
    energy C phi_a^2 / 2 then falls by C phi_a delta_phi: delta_phi = (4/3) (B_q omega^2 / C) phi_a^2
    = (4/3) (B_q / I_eff) phi_a^2, with I_eff = C / omega^2 (rigid inertia plus added inertia at omega).

    The radiation damping takes the amplitude too, a fixed fraction per half cycle: per half cycle n the averaged
    amplitude obeys d phi_a / dn = -a phi_a - b phi_a^2, b = (4/3) B_q omega^2 / C, whose solution over one half
    cycle (Bernoulli's equation in 1 / phi_a) is 1 / phi_1 + b / a = (1 / phi_0 + b / a) e^a. A run without the
    quadratic damping gives the radiation's a = ln(phi_0 / phi_1) and omega = pi / (its half period); the run with
    it gives phi_1, hence b, which must be the energy balance's. Approximated: the sinusoidal motion within the
    half cycle (from 0.1 rad the quadratic run's half period is 1.1 % longer), the radiation memory's effect as a
    linear decrement independent of the quadratic one, and the energy stored in the memory at the extremes.
    Measured (dt 0.01 s): b / b_energy = 1.019 from 0.1 rad, 1.012 from 0.05 rad (the same b from both: the loss
    is quadratic in the amplitude); from 0.1 rad the quadratic moment takes 0.021 rad of amplitude in the first
    half cycle, the radiation 0.0085 rad.
    """
    sea = SeaComponents.regular(1.0, 0.0, 0.0)
    seed_value = ShipConfig().quadratic_roll_damping
    out = {}
    for q in (0.0, seed_value):
        config = replace(ShipConfig(), viscous_roll_damping_ratio=0.0, quadratic_roll_damping=q)
        t, x = run(seed, sea, config=config, t_end=3.0, dt=0.01, reset={"rpy_rad": (phi0, 0.0, 0.0)})
        out[q] = _first_trough(t, x[:, 3])
    half_period, trough_linear = out[0.0]
    _, trough = out[seed_value]
    omega = math.pi / half_period
    a = math.log(phi0 / abs(trough_linear))
    b = a * (1 / abs(trough) - math.exp(a) / phi0) / math.expm1(a)
    b_q = seed_value * seed.rho_kg_m3 * seed.displacement_m3 * ShipConfig().beam_m**2
    b_energy = 4 / 3 * b_q * omega**2 / seed.hydrostatic_stiffness[3, 3]
    assert b == pytest.approx(b_energy, rel=0.10)
    # and the configured default is Ikeda's sharp-cornered barge estimate for the seed box (Ikeda et al. 1993)
    draft = BoxHull(ShipConfig()).draft_m
    ikeda = barge_quadratic_roll_damping(137.0, 15.0, draft, -(2.5 - draft), 1025.0, 137.0 * 15.0 * draft)
    assert seed_value == pytest.approx(ikeda, abs=0.005)


def test_reset_and_body_velocities_invert_each_other(seed):
    """reset maps body rates through Theta_d = T nu2 (``rotation.euler_rate_matrix``); ``nu`` maps them back, and
    equals T^-1 = [[1, 0, -s theta], [0, c phi, c theta s phi], [0, -s phi, c theta c phi]] (Fossen 2011 eq. 2.41)."""
    ship = CumminsShip(seed, LINEAR, SeaComponents.regular(1.0, 0.0, 0.0))
    nu = np.array([0.3, -0.2, 0.1, 0.04, -0.03, 0.02])
    rpy = (0.4, -0.7, 1.1)
    ship.reset(rpy_rad=rpy, nu=nu)
    np.testing.assert_allclose(ship.nu, nu, rtol=0, atol=1e-15)
    phi, theta = rpy[0], rpy[1]
    t_inv = np.array([[1.0, 0.0, -math.sin(theta)],
                      [0.0, math.cos(phi), math.cos(theta) * math.sin(phi)],
                      [0.0, -math.sin(phi), math.cos(theta) * math.cos(phi)]])
    rates = ship.state[9:12]
    np.testing.assert_allclose(t_inv @ rates, nu[3:6], rtol=0, atol=1e-15)
    np.testing.assert_allclose(ship.state[6:9], rotation_matrix(*rpy) @ nu[0:3], rtol=0, atol=1e-15)
