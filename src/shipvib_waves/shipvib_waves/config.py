"""Validated sea configuration: one flat dataclass of parameters, their allowed values, and defaults.

``SeaConfig`` is flat, typed and SI-suffixed so that a ROS node can map its parameters onto it
1:1. "Not given" is spelled with a value a ROS parameter can hold: 0 for hs_m, tp_s, gamma,
omega_min_rad_s, omega_max_rad_s and -1 for level (``None`` is accepted too). Every bad value
raises ConfigError naming the parameter and its allowed range (``shipvib_common.schema``).

Directions: ``direction_rad`` is the mean wave *propagation* direction relative to the ship's
bow, counter-clockwise in the body FLU frame (REP 103): pi = head seas (waves coming from the
bow, travelling aft), pi/2 = beam seas travelling to port, 0 = following seas. The ship's
mean heading is world +x, so in the world (ENU) frame the waves travel towards ``direction_rad``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from shipvib_common.errors import ConfigError
from shipvib_common.schema import Config, param, spec_of, specs
from shipvib_waves.constants import GRAVITY_M_S2
from shipvib_waves.discretisation import FREQUENCY_SAMPLINGS
from shipvib_waves.sea_state import sea_state
from shipvib_waves.spectra import (
    SPECTRUM_NAMES,
    ittc_peak_period_s,
    jonswap_gamma_dnv,
    pierson_moskowitz_peak_period_s,
    spectrum,
)
from shipvib_waves.spreading import SPREADING_NAMES

_TWO_PI = 2.0 * math.pi

#: Steepest sea accepted, as the spectral steepness Hs / Lp = 2 pi Hs / (g Tp^2): the limiting
#: steepness H / L = 1/7 of a regular wave (Michell 1893). No spectral sea is steeper; the
#: practical limits of DNV-RP-C205 2010 sec. 3.5.11 (1/15 to 1/25) are well below it.
MAX_STEEPNESS = 1.0 / 7.0

#: Most wave components of one field: the evaluator holds 8 doubles per component and point
#: (20000 components x 140 hull points = 180 MB).
MAX_COMPONENTS = 20000

@dataclass(frozen=True)
class ResolvedSea:
    """Sea state after defaults are applied.

    Attributes
    ----------
    spectrum : str
        Canonical spectrum name.
    hs_m : float
        Significant wave height [m] (0 = calm).
    tp_s : float or None
        Peak period passed to the spectrum [s]; None = one-parameter Pierson-Moskowitz.
    gamma : float or None
        JONSWAP gamma [-] (filled with the DNV default); None for other spectra.
    t1_s, tz_s : float or None
        ITTC given by its mean or zero-crossing period [s] (then ``tp_s`` is None).
    """

    spectrum: str
    hs_m: float
    tp_s: float | None
    gamma: float | None
    t1_s: float | None = None
    tz_s: float | None = None

    @property
    def peak_period_s(self) -> float:
        """Peak period [s] (derived from Hs for the one-parameter Pierson-Moskowitz form)."""
        if self.t1_s is not None or self.tz_s is not None:
            return ittc_peak_period_s(self.t1_s, self.tz_s)
        if self.tp_s is None:
            return pierson_moskowitz_peak_period_s(self.hs_m)
        return self.tp_s

    def density(self, omega_rad_s: ArrayLike) -> np.ndarray:
        """Target spectrum S(omega) [m^2 s/rad] at omega [rad/s]."""
        if self.hs_m == 0.0:
            return np.zeros_like(np.asarray(omega_rad_s, dtype=float))
        return spectrum(self.spectrum, omega_rad_s, self.hs_m, self.tp_s, self.gamma, t1_s=self.t1_s, tz_s=self.tz_s)


@dataclass(frozen=True)
class SeaConfig(Config):
    """Sea state, directional model and discretisation of one wave field.

    Validated on construction: a bad value raises ConfigError naming the parameter and range.
    """

    spectrum: str = param("bretschneider", "wave spectrum", choices=SPECTRUM_NAMES)
    level: int = param(6, "WMO/Douglas sea-state code; fills hs_m and tp_s when they are not given (Bales 1983 "
                       "North Atlantic defaults)", low=0, high=9, unset=-1, unset_meaning="not given")
    hs_m: float = param(0.0, "significant wave height Hs [m]", "m", low=0.0, high=30.0, low_open=True, unset=0.0,
                        unset_meaning="from level")
    tp_s: float = param(0.0, "peak (modal) period Tp [s]", "s", low=0.5, high=40.0, unset=0.0,
                        unset_meaning="from level; pierson-moskowitz without level: from hs_m")
    t1_s: float = param(0.0, "ittc only, instead of tp_s: mean period T1 = 2 pi m0/m1 [s]", "s", low=0.5,
                        high=40.0, unset=0.0, unset_meaning="not given")
    tz_s: float = param(0.0, "ittc only, instead of tp_s: zero-crossing period Tz = 2 pi sqrt(m0/m2) [s]", "s",
                        low=0.5, high=40.0, unset=0.0, unset_meaning="not given")
    gamma: float = param(0.0, "JONSWAP peak-enhancement factor [-]", low=1.0, high=10.0, unset=0.0,
                         unset_meaning="DNV-RP-C205 default from Tp/sqrt(Hs)")
    spreading: str = param("long-crested", "directional model", choices=SPREADING_NAMES)
    spreading_s: float = param(10.0, "cos-2s spreading exponent s [-] (larger = narrower)", low=0.0, high=200.0,
                               low_open=True)
    direction_rad: float = param(math.pi, "mean propagation direction relative to the bow, CCW in the ship FLU "
                                 "frame [rad]; pi = head seas, pi/2 = beam seas travelling to port", "rad",
                                 low=-_TWO_PI, high=_TWO_PI)
    depth_m: float = param(math.inf, "water depth [m]; inf = deep water", "m", low=0.0, high=math.inf,
                           low_open=True)
    seed: int = param(0, "seed of the random phases and in-bin frequencies", low=0, high=2**63 - 1)
    n_components: int = param(200, "frequency components per direction", low=1, high=10000,
                              rule=f"n_components * n_directions at most {MAX_COMPONENTS}")
    n_directions: int = param(16, "directions of a short-crested sea (long-crested: ignored, 1)", low=1, high=360)
    frequency_sampling: str = param("random-in-bin", "frequency bins: equal width with random in-bin frequencies, "
                                    "or equal energy", choices=FREQUENCY_SAMPLINGS)
    omega_min_rad_s: float = param(0.0, "lower end of the frequency band [rad/s]", "rad/s", low=0.0, high=50.0,
                                   low_open=True, high_open=True, unset=0.0,
                                   unset_meaning="automatic, from energy_fraction")
    omega_max_rad_s: float = param(0.0, "upper end of the frequency band [rad/s]", "rad/s", low=0.0, high=50.0,
                                   low_open=True, unset=0.0, unset_meaning="automatic, from energy_fraction",
                                   rule="above omega_min_rad_s")
    energy_fraction: float = param(0.999, "fraction of m0 held by the automatic frequency band [-]", low=0.9,
                                   high=0.99999)
    ramp_s: float = param(0.0, "start-up ramp duration [s] (raised cosine, 0 = none)", "s", low=0.0, high=3600.0)

    def __post_init__(self) -> None:
        """``None`` for a parameter with a "not given" value means that value; then check as every configuration."""
        for f in dataclasses.fields(self):
            if getattr(self, f.name) is None and spec_of(f).unset is not None:
                object.__setattr__(self, f.name, spec_of(f).unset)
        super().__post_init__()

    def check(self) -> None:
        """The rules that involve several fields; raise ConfigError naming the parameter."""
        if self.hs_m == 0.0 and self.level == -1:
            raise ConfigError(f"hs_m must be in {specs(SeaConfig)['hs_m'].interval} (or set level to 0..9), "
                              f"got {self.hs_m!r}")
        ittc_period = self._check_ittc_period()
        if self.tp_s == 0.0 and self.level == -1 and self.spectrum != "pierson-moskowitz" and not ittc_period:
            raise ConfigError(f"tp_s must be in {specs(SeaConfig)['tp_s'].interval} for spectrum {self.spectrum!r} "
                              f"(or set level to 0..9), got {self.tp_s!r}")
        n_total = self.n_components * (1 if self.spreading == "long-crested" else self.n_directions)
        if n_total > MAX_COMPONENTS:
            raise ConfigError(f"n_components * n_directions must be at most {MAX_COMPONENTS} (memory of the point "
                             f"evaluator), got {self.n_components} * {self.n_directions} = {n_total}")
        if 0.0 < self.omega_max_rad_s <= self.omega_min_rad_s:
            raise ConfigError(f"omega_max_rad_s must be greater than omega_min_rad_s = "
                             f"{self.omega_min_rad_s:g} rad/s, got {self.omega_max_rad_s!r}")
        sea = self.resolve()
        steepness = 2.0 * math.pi * sea.hs_m / (GRAVITY_M_S2 * sea.peak_period_s**2)
        if steepness > MAX_STEEPNESS:
            raise ConfigError(
                f"hs_m must give a steepness 2 pi Hs / (g Tp^2) of at most 1/7 (a breaking sea beyond), got "
                f"Hs {sea.hs_m:g} m with Tp {sea.peak_period_s:g} s: {steepness:.3f}; lower hs_m or raise tp_s"
            )

    def _check_ittc_period(self) -> bool:
        """Whether ITTC is given by T1 or Tz; ConfigError for T1/Tz with another spectrum, both, or with tp_s."""
        given = [name for name in ("t1_s", "tz_s") if getattr(self, name) != 0.0]
        if not given:
            return False
        name = given[0]
        if self.spectrum != "ittc":
            raise ConfigError(f"{name} must be 0 (not given) for spectrum {self.spectrum!r}: it is for ittc only")
        if len(given) > 1:
            raise ConfigError(f"tz_s must be 0 (not given) when t1_s is given: ittc takes one period, "
                              f"got {self.tz_s!r}")
        if self.tp_s != 0.0:
            raise ConfigError(f"tp_s must be 0 (not given) when {name} is given for ittc, got {self.tp_s!r}")
        return True

    def warnings(self) -> list[str]:
        """Valid but probably unintended settings, for the log."""
        notes = []
        if self.level != -1 and self.hs_m != 0.0:
            row = sea_state(self.level)
            if not row.hs_min_m <= self.hs_m <= row.hs_max_m:
                notes.append(f"hs_m {self.hs_m:g} m lies outside sea state {self.level}'s {row.hs_min_m:g}-"
                             f"{row.hs_max_m:g} m: level only fills what is not given")
        return notes

    @classmethod
    def from_mapping(cls, params: Mapping[str, object]) -> SeaConfig:
        """Build from a name -> value mapping (e.g. ROS parameters); unknown names are an error."""
        known = [f.name for f in dataclasses.fields(cls)]
        unknown = sorted(set(params) - set(known))
        if unknown:
            raise ConfigError(f"unknown sea parameter(s) {', '.join(unknown)}; known: {', '.join(known)}")
        return cls(**dict(params))

    def replace(self, **changes) -> SeaConfig:
        """Copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)

    def resolve(self) -> ResolvedSea:
        """Apply level defaults and the DNV gamma: the spectrum actually synthesised."""
        hs = self.hs_m
        tp: float | None = self.tp_s
        if self.level != -1:
            row = sea_state(self.level)
            hs = row.hs_m if hs == 0.0 else hs
            tp = row.tp_s if tp == 0.0 else tp
        if self.t1_s != 0.0 or self.tz_s != 0.0:
            return ResolvedSea(self.spectrum, hs, None, None, self.t1_s or None, self.tz_s or None)
        if tp == 0.0:
            tp = None  # only reachable for pierson-moskowitz: fully developed one-parameter form
        gamma = None
        if self.spectrum == "jonswap":
            gamma = self.gamma if self.gamma != 0.0 else (jonswap_gamma_dnv(hs, tp) if hs > 0 else 1.0)
        return ResolvedSea(self.spectrum, hs, tp, gamma)

    @property
    def mean_direction_world_rad(self) -> float:
        """Mean propagation direction in the world frame [rad], CCW from world +x (east).

        The ship's mean heading is world +x (docs/topics.md), so it equals ``direction_rad``.
        """
        return self.direction_rad

    @property
    def heading_deg(self) -> float:
        """The wave direction as the launcher's ``--heading`` states it [deg]: 180 head seas, 90 beam seas."""
        return math.degrees(self.direction_rad)

    def describe(self) -> str:
        """The sea actually synthesised, in one line (spectrum, Hs, Tp, heading, spreading, seed)."""
        sea = self.resolve()
        spreading = self.spreading if self.spreading == "long-crested" else f"{self.spreading} s={self.spreading_s:g}"
        return (f"{sea.spectrum}, Hs {sea.hs_m:g} m, Tp {sea.peak_period_s:.4g} s, heading {self.heading_deg:g} deg, "
                f"{spreading}, seed {self.seed}")

    def label(self) -> str:
        """A short name of the sea for file names, e.g. ``bretschneider-hs5-tp22.5-h180-seed1``."""
        sea = self.resolve()
        parts = [sea.spectrum, f"hs{sea.hs_m:g}", f"tp{sea.peak_period_s:.4g}", f"h{self.heading_deg:g}"]
        if self.spreading != "long-crested":
            parts.append(self.spreading)
        return "-".join([*parts, f"seed{self.seed}"])
