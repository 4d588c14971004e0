"""ShipMotion: still water, free decay, regular-wave response, symmetry, validation.

Regular waves are Airy waves in deep water (DNV-RP-C205 sec. 3.2: eta = a cos(omega t - k . x),
omega^2 = g k), synthesised directly at the hull sample points.
"""

import math

import numpy as np
import pytest

from shipvib_common.contract import WAVE_FIELDS
from shipvib_common.harmonics import harmonic_amplitude
from shipvib_ship.config import ShipConfig
from shipvib_ship.motion import ShipMotion

G = 9.80665  # standard gravity (CGPM 1901)


class RegularWave:
    """Long-crested Airy wave of amplitude a [m] and wavelength [m] travelling towards beta [rad] (world)."""

    def __init__(self, ship, amplitude_m, wavelength_m, beta_rad):
        x, y, _ = ship.sample_points()
        self.a = amplitude_m
        self.k = 2 * math.pi / wavelength_m
        self.omega = math.sqrt(G * self.k)  # deep-water dispersion, DNV-RP-C205 sec. 3.2
        self.kx, self.ky = self.k * math.cos(beta_rad), self.k * math.sin(beta_rad)
        self.x, self.y = x, y
        self._rows = [WAVE_FIELDS.index(n) for n in ("eta_m", "eta_dot_m_s", "slope_x", "slope_y")]

    def sample(self, t):
        phase = self.omega * t - self.kx * self.x - self.ky * self.y
        c, s = np.cos(phase), np.sin(phase)
        out = np.empty((4, self.x.size))
        out[self._rows[0]] = self.a * c
        out[self._rows[1]] = -self.a * self.omega * s
        out[self._rows[2]] = self.a * self.kx * s
        out[self._rows[3]] = self.a * self.ky * s
        return out


def simulate(ship, wave, t_end_s, dt_s):
    """Run the ship in ``wave`` (None: still water); return t and the (n, 12) history of pose and nu."""
    n = int(round(t_end_s / dt_s))
    zero = np.zeros((4, ship.n_points))
    hist = np.empty((n + 1, 12))
    hist[0] = np.concatenate([ship.position_m, ship.rpy_rad, ship.nu])
    w0 = zero if wave is None else wave.sample(0.0)
    for i in range(1, n + 1):
        w1 = zero if wave is None else wave.sample(i * dt_s)
        ship.step(w0, w1, dt_s)
        w0 = w1
        hist[i, :3], hist[i, 3:6], hist[i, 6:] = ship.position_m, ship.rpy_rad, ship.nu
    return np.arange(n + 1) * dt_s, hist


def decay_parameters(t, x, n_peaks):
    """Damped period [s] and damping ratio from the first maxima (log decrement, e.g. Rao ch. 2)."""
    i = np.flatnonzero((x[1:-1] > x[:-2]) & (x[1:-1] >= x[2:])) + 1
    i = i[:n_peaks]
    assert i.size == n_peaks
    y0, y1, y2 = x[i - 1], x[i], x[i + 1]
    off = 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2)  # parabolic peak refinement
    t_pk = t[i] + off * (t[1] - t[0])
    x_pk = y1 - 0.25 * (y0 - y2) * off
    period = np.mean(np.diff(t_pk))
    delta = np.mean(np.log(x_pk[:-1] / x_pk[1:]))
    zeta = delta / math.sqrt(4 * math.pi**2 + delta**2)
    return period, zeta


def test_still_water_keeps_the_ship_exactly_at_rest():
    ship = ShipMotion()
    zero = np.zeros((4, ship.n_points))
    for _ in range(500):
        ship.step(zero, zero, 0.01)
    assert np.all(ship.position_m == 0.0) and np.all(ship.rpy_rad == 0.0) and np.all(ship.nu == 0.0)
    assert ship.time_s == pytest.approx(5.0)


@pytest.mark.parametrize(
    ("dof", "offset", "config"),
    [
        (2, 0.05, ShipConfig()),  # heave [m], zeta 0.2
        (2, 0.05, ShipConfig(heave_damping_ratio=0.05, added_mass_ratio=0.8)),
        (3, 0.02, ShipConfig()),  # roll [rad], zeta 0.1
        (3, 0.02, ShipConfig(roll_damping_ratio=0.03, roll_gyration_ratio=0.4)),
        (4, 0.003, ShipConfig()),  # pitch [rad], zeta 0.2
    ],
)
def test_free_decay_period_and_damping(dof, offset, config):
    ship = ShipMotion(config)
    hull = ship.hull
    pose0 = np.zeros(6)
    pose0[dof] = offset
    ship.reset(pose0[:3], pose0[3:])
    mass = {2: hull.mass_matrix_diag[2], 3: hull.mass_matrix_diag[3], 4: hull.mass_matrix_diag[4]}[dof]
    stiffness = {2: hull.c33_n_m, 3: hull.c44_n_m_rad, 4: hull.c55_n_m_rad}[dof]
    zeta_set = {2: config.heave_damping_ratio, 3: config.roll_damping_ratio}.get(
        dof, config.pitch_damping_ratio
    )
    t_n = 2 * math.pi * math.sqrt(mass / stiffness)  # undamped natural period, sqrt(C / M)
    t, hist = simulate(ship, None, 5 * t_n, 0.01)
    period_d, zeta = decay_parameters(t, hist[:, dof], 4)
    assert period_d * math.sqrt(1 - zeta**2) == pytest.approx(t_n, rel=0.01)
    assert zeta == pytest.approx(zeta_set, rel=0.02)


@pytest.mark.parametrize("dof", [0, 5])
def test_mooring_period(dof):
    cfg = ShipConfig(mooring_period_s=60.0, mooring_damping_ratio=0.05)
    ship = ShipMotion(cfg)
    pose0 = np.zeros(6)
    pose0[dof] = 1.0 if dof == 0 else 0.02  # surge 1 m, yaw 0.02 rad
    ship.reset(pose0[:3], pose0[3:])
    t, hist = simulate(ship, None, 200.0, 0.08)
    period_d, zeta = decay_parameters(t, hist[:, dof], 3)
    assert period_d * math.sqrt(1 - zeta**2) == pytest.approx(60.0, rel=0.01)
    assert zeta == pytest.approx(0.05, rel=0.05)


def _steady_amplitude(t, x, omega, t_from):
    """Complex amplitude X of x ~ Re(X exp(i omega t)) + c over t >= t_from (``harmonics.harmonic_amplitude``)."""
    sel = t >= t_from
    return harmonic_amplitude(t[sel], x[sel], omega)


@pytest.mark.parametrize("wavelength_m", [2000.0, 300.0])
def test_heave_in_regular_head_waves_matches_linear_theory(wavelength_m):
    cfg = ShipConfig()
    ship = ShipMotion(cfg)
    a = 1.0
    wave = RegularWave(ship, a, wavelength_m, math.pi)  # head waves, travelling along -x
    periods = 2 * math.pi / wave.omega
    t, hist = simulate(ship, wave, 30.0 + 2 * periods, 0.05)
    z = _steady_amplitude(t, hist[:, 2], wave.omega, 30.0)
    # Linear heave RAO of a box (FK + hydrostatics, no added mass): the vertical FK force on the
    # waterplane is rho g a L B sinc(kL/2) e^{i omega t}; m z'' + b z' + C33 z = F.
    m, c33 = 2.5e6, 1025.0 * G * 137.0 * 15.0
    b33 = 2 * cfg.heave_damping_ratio * math.sqrt(c33 * m)
    u = wave.k * 137.0 / 2
    z_expected = a * (math.sin(u) / u) * c33 / (c33 - m * wave.omega**2 + 1j * wave.omega * b33)
    assert abs(z - z_expected) < 0.01 * abs(z_expected)
    if wavelength_m >= 1000.0:
        # Long-wave limit (lambda >> L, omega << omega_heave): the ship follows the surface.
        assert abs(z) == pytest.approx(a, rel=0.02)


def test_head_waves_excite_no_roll_sway_or_yaw():
    ship = ShipMotion()
    wave = RegularWave(ship, 2.0, 200.0, math.pi)
    _, hist = simulate(ship, wave, 40.0, 0.05)
    amp = np.max(np.abs(hist), axis=0)
    assert amp[0] > 1e-2 and amp[2] > 1e-1 and amp[4] > 1e-3  # surge, heave, pitch are driven
    assert amp[1] < 1e-9 and amp[3] < 1e-12 and amp[5] < 1e-12  # sway [m], roll, yaw [rad]


def test_beam_waves_excite_no_pitch_or_surge():
    ship = ShipMotion()
    wave = RegularWave(ship, 2.0, 200.0, -math.pi / 2)  # from port, travelling along -y
    _, hist = simulate(ship, wave, 40.0, 0.05)
    amp = np.max(np.abs(hist), axis=0)
    assert amp[1] > 1e-2 and amp[2] > 1e-1 and amp[3] > 1e-3  # sway, heave, roll are driven
    assert amp[0] < 1e-9 and amp[4] < 1e-12 and amp[5] < 1e-12  # surge [m], pitch, yaw [rad]


def test_long_beam_wave_roll_follows_the_wave_slope():
    """Quasi-static roll (omega << omega_roll, lambda >> B): roll amplitude ~ wave slope k a (Lloyd 1989)."""
    ship = ShipMotion()
    a = 1.0
    wave = RegularWave(ship, a, 1000.0, -math.pi / 2)
    periods = 2 * math.pi / wave.omega
    t, hist = simulate(ship, wave, 30.0 + 2 * periods, 0.05)
    roll = _steady_amplitude(t, hist[:, 3], wave.omega, 30.0)
    assert abs(roll) == pytest.approx(wave.k * a, rel=0.03)


def test_long_step_equals_substeps_with_interpolated_wave():
    """A 0.6 s step is split into substeps <= max_substep_s; the same as stepping by hand through the
    linearly interpolated wave (the loads are linear in the wave)."""
    wave = RegularWave(ShipMotion(), 1.5, 120.0, 0.75 * math.pi)
    w0, w1 = wave.sample(0.0), wave.sample(0.6)
    one = ShipMotion()
    one.reset(rpy_rad=(0.01, -0.002, 0.003))
    one.step(w0, w1, 0.6)
    many = ShipMotion()
    many.reset(rpy_rad=(0.01, -0.002, 0.003))
    n = math.ceil(0.6 / many.max_substep_s)
    assert n > 1
    for i in range(n):
        many.step(w0 + (w1 - w0) * (i / n), w0 + (w1 - w0) * ((i + 1) / n), 0.6 / n)
    np.testing.assert_allclose(one.nu, many.nu, rtol=1e-10, atol=1e-14)
    np.testing.assert_allclose(one.rpy_rad, many.rpy_rad, rtol=1e-10, atol=1e-14)
    assert one.time_s == pytest.approx(0.6)


def test_invalid_step_inputs_are_rejected():
    ship = ShipMotion()
    zero = np.zeros((4, ship.n_points))
    with pytest.raises(ValueError, match="dt_s"):
        ship.step(zero, zero, 0.0)
    with pytest.raises(ValueError, match="dt_s"):
        ship.step(zero, zero, 2.0)
    with pytest.raises(ValueError, match="dt_s"):
        ship.step(zero, zero, float("nan"))
    with pytest.raises(ValueError, match="wave_end"):
        ship.step(zero, np.zeros((3, ship.n_points)), 0.01)
    bad = zero.copy()
    bad[0, 3] = np.nan
    with pytest.raises(ValueError, match="finite"):
        ship.step(bad, zero, 0.01)
    with pytest.raises(ValueError, match="pitch"):
        ship.reset(rpy_rad=(0.0, 2.0, 0.0))
