"""Sea-state code table against the WMO code and Bales (1983)."""

import math

import pytest

from shipvib_waves import sea_state as ss
from shipvib_waves.constants import GRAVITY_M_S2

# WMO sea state code (Douglas scale) Hs ranges [m] (Tupper, Introduction to Naval Architecture,
# Table 5.4) and Bales (1983) North Atlantic mean Hs [m] / most probable modal period [s]
# (Journee & Massie 2001, Offshore Hydromechanics, ch. 5).
WMO = [(0, 0.0, 0.0), (1, 0.0, 0.1), (2, 0.1, 0.5), (3, 0.5, 1.25), (4, 1.25, 2.5), (5, 2.5, 4.0),
       (6, 4.0, 6.0), (7, 6.0, 9.0), (8, 9.0, 14.0), (9, 14.0, math.inf)]
BALES = {2: (0.3, 7.5), 3: (0.88, 7.5), 4: (1.88, 8.8), 5: (3.25, 9.7), 6: (5.0, 12.4), 7: (7.5, 15.0),
         8: (11.5, 16.4), 9: (14.0, 20.0)}


@pytest.mark.parametrize("code, lo, hi", WMO)
def test_hs_ranges_are_the_wmo_code(code, lo, hi):
    row = ss.sea_state(code)
    assert (row.code, row.hs_min_m, row.hs_max_m) == (code, lo, hi)
    assert lo <= row.hs_m <= hi


def test_level_6_is_4_to_6_m():
    # Seed paper sec. 3.1: level 6 = 4-6 m; Bales 1983: mean 5.0 m, modal Tp 12.4 s.
    row = ss.sea_state(6)
    assert (row.hs_min_m, row.hs_max_m, row.hs_m, row.tp_s) == (4.0, 6.0, 5.0, 12.4)


@pytest.mark.parametrize("code", sorted(BALES))
def test_defaults_are_bales_1983(code):
    row = ss.sea_state(code)
    assert (row.hs_m, row.tp_s) == BALES[code]


def test_ripples_use_fully_developed_pm_period():
    # No period in Bales for codes 0-1: Tp of the one-parameter PM, omega_p ~ 0.40 sqrt(g/Hs)
    # (Fossen 2011 sec. 8.1.2) at Hs = 0.05 m.
    tp = ss.sea_state(1).tp_s
    assert 2 * math.pi / tp == pytest.approx(0.40 * math.sqrt(GRAVITY_M_S2 / 0.05), rel=0.01)


def test_periods_increase_with_severity():
    tps = [ss.sea_state(c).tp_s for c in range(1, 10)]
    assert all(b >= a for a, b in zip(tps, tps[1:], strict=False))


@pytest.mark.parametrize("bad", [-1, 10, 2.5, True, "6"])
def test_bad_level(bad):
    with pytest.raises((ValueError, TypeError), match="level"):
        ss.sea_state(bad)
