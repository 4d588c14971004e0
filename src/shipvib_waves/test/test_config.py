"""SeaConfig: defaults, resolution and validation messages."""

import math
import re

import pytest

from shipvib_common.errors import ConfigError
from shipvib_common.schema import specs
from shipvib_waves.config import SeaConfig
from shipvib_waves.spectra import jonswap_gamma_dnv, pierson_moskowitz_peak_period_s


def test_level_fills_what_is_not_given():
    # Level 6: Bales (1983) North Atlantic Hs 5.0 m, modal Tp 12.4 s.
    sea = SeaConfig(level=6).resolve()
    assert (sea.hs_m, sea.tp_s) == (5.0, 12.4)
    sea = SeaConfig(level=6, hs_m=4.5).resolve()
    assert (sea.hs_m, sea.tp_s) == (4.5, 12.4)
    sea = SeaConfig(level=6, tp_s=10.0, hs_m=None).resolve()
    assert (sea.hs_m, sea.tp_s) == (5.0, 10.0)


def test_pm_without_tp_is_fully_developed():
    sea = SeaConfig(spectrum="pierson-moskowitz", hs_m=3.0, level=-1).resolve()  # no level: no Tp
    assert sea.tp_s is None
    assert sea.peak_period_s == pytest.approx(pierson_moskowitz_peak_period_s(3.0))


def test_jonswap_default_gamma():
    # DNV-RP-C205 2010 sec. 3.5.5.5 default when gamma is not given.
    assert SeaConfig(spectrum="jonswap", hs_m=4.0, tp_s=8.0).resolve().gamma == jonswap_gamma_dnv(4.0, 8.0)
    assert SeaConfig(spectrum="jonswap", hs_m=4.0, tp_s=8.0, gamma=2.0).resolve().gamma == 2.0


def test_names_are_canonicalised_and_ros_types_accepted():
    cfg = SeaConfig(spectrum="Pierson_Moskowitz", hs_m=2, tp_s=8, spreading="COS2S", seed=3.0)
    assert (cfg.spectrum, cfg.spreading, cfg.seed) == ("pierson-moskowitz", "cos2s", 3)
    assert isinstance(cfg.hs_m, float) and isinstance(cfg.seed, int)
    assert SeaConfig.from_mapping({"level": 6, "depth_m": math.inf}).depth_m == math.inf


BAD = [
    ("spectrum", "gauss"), ("level", 10), ("level", -2), ("level", 2.5), ("hs_m", -1.0), ("hs_m", 31.0),
    ("hs_m", math.nan), ("tp_s", 0.2), ("tp_s", 41.0), ("gamma", 0.5), ("gamma", 11.0),
    ("spreading", "cos4"), ("spreading_s", 0.0), ("direction_rad", 7.0), ("direction_rad", math.inf),
    ("depth_m", 0.0), ("depth_m", -5.0), ("seed", -1), ("seed", 1.5),
    ("n_components", 0), ("n_components", 20000), ("n_directions", 0), ("frequency_sampling", "grid"),
    ("omega_min_rad_s", -0.1), ("omega_max_rad_s", 60.0), ("energy_fraction", 0.5),
    ("energy_fraction", 1.0), ("ramp_s", -1.0), ("hs_m", "3"), ("seed", True),
]


@pytest.mark.parametrize("name, value", BAD)
def test_bad_values_name_the_parameter_and_range(name, value):
    with pytest.raises(ConfigError) as err:
        SeaConfig(**{"hs_m": 2.0, "tp_s": 8.0, name: value})
    msg = str(err.value)
    assert msg.startswith(f"{name} must be ")
    assert specs(SeaConfig)[name].allowed in msg
    assert repr(value) in msg or str(value) in msg


def test_cross_field_rules():
    with pytest.raises(ValueError, match=r"^hs_m must be in \(0, 30\] m"):
        SeaConfig(tp_s=8.0, level=-1)
    with pytest.raises(ValueError, match=r"^tp_s must be in \[0.5, 40\] s"):
        SeaConfig(spectrum="jonswap", hs_m=2.0, level=-1)
    with pytest.raises(ValueError, match="^omega_max_rad_s must be greater than omega_min_rad_s"):
        SeaConfig(level=4, omega_min_rad_s=2.0, omega_max_rad_s=1.0)
    with pytest.raises(ValueError, match="unknown sea parameter"):
        SeaConfig.from_mapping({"hs": 2.0})


def _moments(sea, orders=(0, 1, 2)):
    from scipy.integrate import quad

    return [quad(lambda w, n=n: w**n * float(sea.density(w)), 1e-3, 20.0, limit=400)[0] for n in orders]


@pytest.mark.parametrize(("given", "period"), [("t1_s", 8.0), ("tz_s", 7.0)])
def test_ittc_given_by_t1_or_tz_holds_that_period_and_hs(given, period):
    # ITTC 1978 two-parameter spectrum (Fossen 2011 sec. 8.1.2): T1 = 2 pi m0/m1, Tz = 2 pi sqrt(m0/m2);
    # its coefficients are rounded, hence 1 % (and the m0 = Hs^2/16 within 1 %).
    sea = SeaConfig(spectrum="ittc", hs_m=4.0, **{given: period}).resolve()
    m0, m1, m2 = _moments(sea)
    assert 4.0 * math.sqrt(m0) == pytest.approx(4.0, rel=0.01)
    measured = 2 * math.pi * m0 / m1 if given == "t1_s" else 2 * math.pi * math.sqrt(m0 / m2)
    assert measured == pytest.approx(period, rel=0.01)
    omega = [0.2 + 1e-4 * i for i in range(20000)]
    peak = max(omega, key=lambda w: float(sea.density(w)))
    assert 2 * math.pi / sea.peak_period_s == pytest.approx(peak, abs=2e-4)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"spectrum": "jonswap", "hs_m": 3.0, "tp_s": 0.0, "t1_s": 7.0}, "t1_s must be 0 (not given) for spectrum"),
        ({"spectrum": "ittc", "hs_m": 3.0, "tp_s": 0.0, "t1_s": 7.0, "tz_s": 6.0}, "tz_s must be 0 (not given) when"),
        ({"spectrum": "ittc", "hs_m": 3.0, "tp_s": 9.0, "tz_s": 6.0}, "tp_s must be 0 (not given) when tz_s"),
        ({"spectrum": "ittc", "hs_m": 3.0, "t1_s": 0.2}, "t1_s must be 0 (not given) or in [0.5, 40] s"),
    ],
)
def test_ittc_periods_are_refused_where_they_do_not_apply(kwargs, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        SeaConfig(**kwargs)


def test_a_sea_steeper_than_a_breaking_wave_is_refused():
    # Michell (1893): a regular wave breaks beyond H / L = 1/7; Hs 30 m at Tp 2 s is 2 pi Hs / (g Tp^2) = 4.8
    with pytest.raises(ValueError, match=r"hs_m must give a steepness .* at most 1/7 .* got Hs 30 m with Tp 2 s"):
        SeaConfig(spectrum="torsethaugen", hs_m=30.0, tp_s=2.0)
    SeaConfig(spectrum="torsethaugen", hs_m=30.0, tp_s=40.0)  # the same height as a long swell is fine


def test_an_explicit_hs_outside_the_level_is_kept_with_a_warning():
    # WMO sea state 6: Hs 4-6 m
    sea = SeaConfig(level=6, hs_m=10.0)
    assert sea.resolve().hs_m == 10.0
    assert sea.warnings() == ["hs_m 10 m lies outside sea state 6's 4-6 m: level only fills what is not given"]
    assert SeaConfig(level=6, hs_m=5.5).warnings() == []
