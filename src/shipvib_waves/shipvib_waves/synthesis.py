"""Wave synthesis: a validated ``SeaConfig`` -> its harmonic wave components.

Seed eq. (1) with the amplitude typo fixed, a_i = sqrt(2 S(omega_i) d_omega) (variance = m0),
over a frequency band that holds the energy, with random phases from ``cfg.seed``; see
``discretisation`` for the bins and ``components`` for the sums and the hot-loop evaluator.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from shipvib_common.errors import ConfigError
from shipvib_waves.components import WaveComponents
from shipvib_waves.config import ResolvedSea, SeaConfig
from shipvib_waves.discretisation import discretise
from shipvib_waves.moments import energy_range
from shipvib_waves.spectra import bretschneider
from shipvib_waves.spreading import equal_energy_directions

__all__ = ["WaveComponents", "build_wave_field", "frequency_band"]


def frequency_band(cfg: SeaConfig, sea: ResolvedSea | None = None) -> tuple[float, float]:
    """Frequency band [rad/s] of the components: explicit bounds, else the energy-holding range."""
    sea = sea or cfg.resolve()
    wp = 2.0 * math.pi / sea.peak_period_s
    if sea.hs_m > 0.0:
        lo, hi = energy_range(sea.density, wp, cfg.energy_fraction)
    else:  # calm sea: place the (zero-amplitude) components where a Bretschneider sea would be
        lo, hi = energy_range(lambda w: bretschneider(w, 1.0, sea.peak_period_s), wp, cfg.energy_fraction)
    lo = cfg.omega_min_rad_s if cfg.omega_min_rad_s > 0.0 else lo
    hi = cfg.omega_max_rad_s if cfg.omega_max_rad_s > 0.0 else hi
    if not hi > lo:
        raise ConfigError(f"omega_max_rad_s must be greater than omega_min_rad_s, got band [{lo:g}, {hi:g}] "
                         "rad/s (set both, or neither)")
    return lo, hi


def build_wave_field(cfg: SeaConfig) -> WaveComponents:
    """Discretise the configured directional sea into harmonic components.

    Parameters
    ----------
    cfg : SeaConfig
        Validated configuration.

    Returns
    -------
    WaveComponents
        n_components (x n_directions if short-crested) components; ``info`` records the resolved
        sea (hs_m, tp_s, gamma), the band (omega_lo_rad_s, omega_hi_rad_s) and m0_target_m2.
        Use ``.point_evaluator(x_m, y_m)`` for the hot loop.
    """
    sea = cfg.resolve()
    lo, hi = frequency_band(cfg, sea)
    theta, weight = equal_energy_directions(cfg.spreading, cfg.n_directions, cfg.spreading_s)
    calm = sea.hs_m == 0.0
    comps = discretise(
        (lambda w: bretschneider(w, 1.0, sea.peak_period_s)) if calm else sea.density,
        lo, hi, cfg.n_components, np.random.default_rng(cfg.seed),
        theta_rel_rad=theta, direction_weight=weight,
        mean_direction_rad=cfg.mean_direction_world_rad, depth_m=cfg.depth_m,
        sampling=cfg.frequency_sampling, ramp_s=cfg.ramp_s,
    )
    if calm:  # WMO code 0: same frequencies and phases, no energy
        comps = dataclasses.replace(comps, amplitude_m=np.zeros_like(comps.amplitude_m))
    comps.info.update(spectrum=sea.spectrum, hs_m=sea.hs_m, tp_s=sea.peak_period_s, gamma=sea.gamma,
                      omega_lo_rad_s=lo, omega_hi_rad_s=hi, m0_target_m2=sea.hs_m**2 / 16.0)
    return comps
