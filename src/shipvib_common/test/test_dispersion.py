"""Finite-depth dispersion omega^2 = g k tanh(k h) against its limits and an independent root."""

import math

import numpy as np
import pytest
from scipy import optimize

from shipvib_common.constants import STANDARD_GRAVITY_M_S2 as G
from shipvib_common.dispersion import wavenumber


def test_deep_water_default():
    # Deep water: omega^2 = g k (DNV-RP-C205 2010 sec. 3.2.2).
    w = np.linspace(0.0, 5.0, 51)
    np.testing.assert_allclose(wavenumber(w), w**2 / G, rtol=0, atol=0)


def test_deep_limit_of_finite_depth():
    # kh > 20: tanh(kh) = 1 to 1e-17, so k -> omega^2/g.
    w = np.linspace(0.5, 3.0, 26)
    np.testing.assert_allclose(wavenumber(w, depth_m=2000.0), w**2 / G, rtol=1e-14)


def test_shallow_limit():
    # Long waves: omega = k sqrt(g h) (1 - (kh)^2/6 + ...), i.e. k = k0 (1 + (k0 h)^2/6),
    # k0 = omega/sqrt(g h); the next term is O((k0 h)^4).
    h = 0.5
    w = np.linspace(0.001, 0.05, 20)
    k0 = w / math.sqrt(G * h)
    np.testing.assert_allclose(wavenumber(w, h), k0 * (1 + (k0 * h) ** 2 / 6), rtol=1e-8)
    np.testing.assert_allclose(wavenumber(w, h), k0, rtol=1e-4)


@pytest.mark.parametrize("h", [0.3, 5.0, 30.0, 200.0])
def test_root_against_bracketing_solver(h):
    # Independent formulation: Brent's method on omega^2 - g k tanh(k h) = 0.
    w = np.geomspace(0.05, 4.0, 15)
    k = wavenumber(w, h)
    for wi, ki in zip(w, k, strict=True):
        ref = optimize.brentq(lambda kk, wi=wi: wi**2 - G * kk * math.tanh(kk * h), 1e-12, 10 * wi**2 / G + 10 * wi,
                              xtol=1e-15, rtol=1e-15)
        assert ki == pytest.approx(ref, rel=1e-12)
    np.testing.assert_allclose(w**2, G * k * np.tanh(k * h), rtol=1e-13)


def test_x_tanh_x_equals_one():
    # omega^2 h / g = 1 <=> kh tanh(kh) = 1 (linear dispersion, DNV-RP-C205 2010 sec. 3.2.2). The
    # reference root x = 1.19967864025773 of x tanh x = 1 is its own source: it is checked against
    # that equation here, independently of the solver under test.
    root = 1.19967864025773
    assert root * math.tanh(root) == pytest.approx(1.0, abs=1e-14)
    h = 10.0
    w = math.sqrt(G / h)
    assert wavenumber(w, h) * h == pytest.approx(root, rel=1e-13)


def test_bad_depth():
    with pytest.raises(ValueError, match="depth_m"):
        wavenumber(1.0, 0.0)
