"""Hot-loop evaluator against the direct sum, finite differences and the direction convention."""

import math

import numpy as np
import pytest

from shipvib_common.contract import WAVE_FIELDS
from shipvib_common.ramp import ramp_factor
from shipvib_waves.config import SeaConfig
from shipvib_waves.evaluator import FIELDS
from shipvib_waves.synthesis import build_wave_field

RNG = np.random.default_rng(20240611)
X = RNG.uniform(-70.0, 70.0, 9)
Y = RNG.uniform(-8.0, 8.0, 9)

CONFIGS = [
    SeaConfig(level=6, seed=1),
    SeaConfig(level=5, seed=2, spreading="cos2s", spreading_s=8.0, n_directions=8, n_components=80,
              depth_m=20.0, direction_rad=0.7),
    SeaConfig(level=4, seed=3, spreading="cos2", n_directions=5, n_components=60, ramp_s=20.0),
]


def test_rows_follow_the_contract():
    assert FIELDS == WAVE_FIELDS == ("eta_m", "eta_dot_m_s", "slope_x", "slope_y")
    ev = build_wave_field(SeaConfig(level=3)).point_evaluator(X, Y)
    assert ev.evaluate(1.0).shape == (4, X.size)


@pytest.mark.parametrize("cfg", CONFIGS, ids=["long", "cos2s-finite-depth", "cos2-ramp"])
def test_eta_equals_direct_sum(cfg):
    comps = build_wave_field(cfg)
    ev = comps.point_evaluator(X, Y)
    for t in (0.0, 3.3, 17.9, 1234.5):
        eta = ev.evaluate(t)[0]
        ref = [comps.elevation(t, x, y) for x, y in zip(X, Y, strict=True)]
        np.testing.assert_allclose(eta, ref, atol=1e-11)


@pytest.mark.parametrize("cfg", CONFIGS, ids=["long", "cos2s-finite-depth", "cos2-ramp"])
def test_rate_and_slopes_are_derivatives_of_eta(cfg):
    # Central differences, step h: error h^2/6 |eta'''| ~ 1e-10 m/s for h = 1e-5 s (1e-4 m).
    comps = build_wave_field(cfg)
    h_t, h_x = 1e-5, 1e-4

    def eta(x, y, t):
        return comps.point_evaluator(x, y).evaluate(t)[0].copy()

    ev = comps.point_evaluator(X, Y)
    for t in (5.0, 12.3, 400.0):
        out = ev.evaluate(t).copy()
        d_t = (eta(X, Y, t + h_t) - eta(X, Y, t - h_t)) / (2 * h_t)
        d_x = (eta(X + h_x, Y, t) - eta(X - h_x, Y, t)) / (2 * h_x)
        d_y = (eta(X, Y + h_x, t) - eta(X, Y - h_x, t)) / (2 * h_x)
        np.testing.assert_allclose(out[1], d_t, atol=1e-7)
        np.testing.assert_allclose(out[2], d_x, atol=1e-8)
        np.testing.assert_allclose(out[3], d_y, atol=1e-8)


def test_ramp_is_smooth_and_applied():
    # r = 0.5 (1 - cos(pi t/T)): r(0) = 0, r(T/2) = 1/2, r(T) = 1, dr/dt(T/2) = pi/(2T).
    r, rd = ramp_factor(np.array([-1.0, 0.0, 5.0, 10.0, 20.0]), 10.0)
    np.testing.assert_allclose(r, [0.0, 0.0, 0.5, 1.0, 1.0], atol=1e-15)
    np.testing.assert_allclose(rd, [0.0, 0.0, math.pi / 20, 0.0, 0.0], atol=1e-15)
    cfg = SeaConfig(level=5, seed=4, ramp_s=30.0)
    ramped = build_wave_field(cfg).point_evaluator(X, Y)
    plain = build_wave_field(cfg.replace(ramp_s=0.0)).point_evaluator(X, Y)
    assert np.all(ramped.evaluate(0.0) == 0.0)
    np.testing.assert_allclose(ramped.evaluate(15.0)[[0, 2, 3]], 0.5 * plain.evaluate(15.0)[[0, 2, 3]])
    np.testing.assert_array_equal(ramped.evaluate(31.0), plain.evaluate(31.0))


def test_out_argument_and_buffer_reuse():
    ev = build_wave_field(SeaConfig(level=4)).point_evaluator(X, Y)
    first = ev.evaluate(1.0).copy()
    buf = np.empty((4, X.size))
    assert ev.evaluate(1.0, out=buf) is buf
    np.testing.assert_array_equal(buf, first)
    assert ev.evaluate(2.0) is ev.evaluate(3.0)  # one internal buffer, documented
    with pytest.raises(ValueError, match="out must be"):
        ev.evaluate(1.0, out=np.empty((X.size, 4)).T)


@pytest.mark.parametrize("direction, sign_x, sign_y", [
    (math.pi, -1, 0),  # head seas: travel from the bow (+x) aft
    (math.pi / 2, 0, 1),  # beam seas travelling to port (+y)
    (0.0, 1, 0),  # following seas
])
def test_propagation_direction(direction, sign_x, sign_y):
    # One component a cos(w t - k (x cos mu + y sin mu) + eps) moves with phase velocity
    # c = w/k along mu: eta_t + c (cos mu eta_x + sin mu eta_y) = 0 (linear wave, any a, eps).
    comps = build_wave_field(SeaConfig(level=5, n_components=1, direction_rad=direction))
    c = comps.omega_rad_s[0] / comps.k_rad_m[0]
    out = comps.point_evaluator(X, Y).evaluate(7.0)
    np.testing.assert_allclose(out[1], -c * (sign_x * out[2] + sign_y * out[3]), atol=1e-12)
