"""Radiation memory: K(t) and A_inf from A(omega), B(omega) (Ogilvie 1964), and its state-space fit."""

import math

import numpy as np
import pytest
from scipy.linalg import expm

from shipvib_ship import radiation
from shipvib_ship.cummins import memory_of

# A known kernel: K(s) = r/(s - p) + conj, with r = i c p so that K(0) = 2 Re(-r/p) = 0 (deep water),
# relative degree one (B ~ omega^-2 at high frequency, the tail ``retardation_function`` assumes).
P, C, A_INF = -0.3 + 1.1j, 2.0e6, 5.0e6
R = 1j * C * P


def _known(omega):
    k = R / (1j * omega - P) + np.conj(R) / (1j * omega - np.conj(P))
    return k.real, A_INF + k.imag / omega  # B(omega), A(omega) = A_inf + Im K / omega


def test_retardation_function_of_a_known_kernel():
    omega = np.linspace(0.02, 8.0, 400)
    b, _ = _known(omega)
    t = np.linspace(0.0, 30.0, 301)
    exact = 2.0 * (R * np.exp(P * t)).real  # the impulse response of K(s)
    k = radiation.retardation_function(omega, b, t)
    assert np.max(np.abs(k - exact)) < 2e-3 * np.max(np.abs(exact))


def test_ogilvie_recovers_a_inf_of_a_known_kernel():
    omega = np.linspace(0.02, 8.0, 400)
    b, a = _known(omega)
    recovered, _ = radiation.recovered_added_mass_inf(omega, a[:, None, None] * np.ones((1, 6, 6)),
                                                      b[:, None, None] * np.ones((1, 6, 6)))
    assert recovered[0, 0] == pytest.approx(A_INF, rel=2e-3)


@pytest.mark.parametrize("name", ["seed_box", "cargo120"])
def test_a_inf_recovered_within_2_percent(name, seed, cargo):
    # Capytaine's own A_inf (a solve at omega = inf) against Ogilvie's relation on A(omega), B(omega).
    db = seed if name == "seed_box" else cargo
    memory = memory_of(db)
    for dof in (2, 3, 4):  # heave, roll, pitch
        assert memory.a_inf_recovered[dof, dof] == pytest.approx(db.added_mass_inf[dof, dof], rel=0.02)


def test_the_band_stops_before_unphysical_damping_and_the_committed_grids_need_no_cut(seed, cargo):
    for db in (seed, cargo):  # converged meshes up to 2.8 rad/s (docs/hydrodynamics.md "Mesh convergence")
        assert radiation.valid_band(db.omega_rad_s, db.radiation_damping) == db.omega_rad_s.size
    # an under-resolved top of the grid: heave and pitch damping that turn negative from 2.5 rad/s
    bad = seed.radiation_damping.copy()
    top = seed.omega_rad_s >= 2.5
    bad[top, 2, 2] = -0.2 * bad[:, 2, 2].max()
    bad[top, 4, 4] = -0.2 * bad[:, 4, 4].max()
    n = radiation.valid_band(seed.omega_rad_s, bad)
    assert seed.omega_rad_s[n - 1] < 2.5  # cut before the first bad frequency (with its 10 % margin)
    assert np.all(np.diagonal(bad[:n], axis1=1, axis2=2) >= 0.0)


@pytest.mark.parametrize("name", ["seed_box", "cargo120"])
def test_state_space_reproduces_k_within_its_documented_error(name, seed, cargo):
    db = seed if name == "seed_box" else cargo
    memory = memory_of(db)
    a, b, c = memory.state_matrices()
    assert np.all(np.linalg.eigvals(a).real < 0)  # stable
    w = np.asarray(db.omega_rad_s)[:radiation.valid_band(db.omega_rad_s, db.radiation_damping)]
    t = np.arange(0.0, radiation.KERNEL_FIT_DURATION_S, math.pi / (4.0 * w[-1]))
    b_sym = 0.5 * (db.radiation_damping[:w.size] + np.swapaxes(db.radiation_damping[:w.size], 1, 2))
    k_t = radiation.retardation_function(w, b_sym, t)
    a_mat = db.added_mass[:w.size]
    k_w = db.radiation_damping[:w.size] + 1j * w[:, None, None] * (a_mat - memory.a_inf)
    # the realisation's own responses (matrix exponential and resolvent), not the pole-residue sums
    impulse = np.stack([c @ expm(a * tk) @ b for tk in t[::8]])
    freq = np.stack([c @ np.linalg.solve(1j * wk * np.eye(a.shape[0]) - a, b) for wk in w])
    for (i, j), fit in memory.fits.items():
        assert fit.error_time < 2 * radiation.FIT_TOLERANCE  # the order search stops at 1 %, max order 12
        err_t = np.linalg.norm(impulse[:, i, j] - k_t[::8, i, j]) / np.linalg.norm(k_t[::8, i, j])
        assert err_t <= 1.5 * fit.error_time + 1e-3
        k_sym = 0.5 * (k_w[:, i, j] + k_w[:, j, i])
        err_w = np.linalg.norm(freq[:, i, j] - k_sym) / np.linalg.norm(k_sym)
        assert err_w == pytest.approx(fit.error_frequency, rel=1e-6, abs=1e-9)
        np.testing.assert_allclose(freq[:, j, i], freq[:, i, j], rtol=1e-9, atol=1e-9 * np.max(np.abs(freq[:, i, i])))
    assert radiation.passivity_margin(memory, np.linspace(0.0, 3.0 * w[-1], 300)) > -0.05


def test_uncoupled_pairs_have_no_states(seed):
    # The box is symmetric port-starboard and fore-aft: heave-roll, surge-heave and sway-yaw do not couple.
    memory = memory_of(seed)
    assert set(memory.fits) == {(0, 0), (0, 4), (1, 1), (1, 3), (2, 2), (3, 3), (4, 4), (5, 5)}
