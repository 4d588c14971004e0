"""RAOs of any ship model from time-domain runs in regular waves, and its free decay in still water.

A regular wave of amplitude a, frequency omega and heading beta is one wave component (the same
``WaveComponents`` the graph uses: the elevation at the hull points for the waterplane model, the
component table for bem and rao), raised by a smooth ramp. After the transient has died out, each
degree of freedom is fitted over whole wave periods by x(t) ~ Re(Z e^{i omega t}) + c
(``harmonics.harmonic_amplitude``); the RAO is Z / a: per metre of wave amplitude, the phase a lead
over the wave crest at the CG (e^{+i omega t}, the convention of ``shipvib_ship.hydro.database``).
"""

from __future__ import annotations

import math

import numpy as np

from shipvib_common.constants import STANDARD_GRAVITY_M_S2
from shipvib_common.dispersion import wavenumber
from shipvib_common.errors import ConfigError
from shipvib_common.harmonics import harmonic_amplitude
from shipvib_ship.config import ShipConfig
from shipvib_ship.excitation import SeaComponents
from shipvib_ship.hydro.database import DOFS, HydroDatabase
from shipvib_ship.models import build_ship_model, hull_points, load_ship_database
from shipvib_waves.components import WaveComponents

#: Default regular-wave run: the ramp and the settling time [s] before the fit, the periods fitted.
RAMP_S = 60.0
SETTLE_S = 400.0
FIT_PERIODS = 10
#: Samples per wave period (capped at MAX_DT_S).
STEPS_PER_PERIOD = 40
MAX_DT_S = 0.1


def regular_wave(omega_rad_s: float, heading_rad: float, amplitude_m: float, ramp_s: float,
                 depth_m: float = math.inf, g_m_s2: float = STANDARD_GRAVITY_M_S2) -> WaveComponents:
    """One wave component, crest at the origin at t = 0: eta = r(t) a cos(omega t - k (x cos b + y sin b))."""
    k = wavenumber(np.array([omega_rad_s]), depth_m, g_m_s2)
    return WaveComponents(np.array([omega_rad_s]), k, np.array([amplitude_m]), np.array([heading_rad]),
                          np.zeros(1), ramp_s)


def motion_in_regular_waves(config: ShipConfig, omega_rad_s: float, heading_rad: float, amplitude_m: float,
                            duration_s: float, *, ramp_s: float = RAMP_S,
                            database: HydroDatabase | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Times [s] and the six motions of ``config``'s model in one regular wave: arrays (n,), (n, 6).

    The motions: surge, sway, heave [m] of the CG about its mean position, roll, pitch, yaw [rad].
    """
    period = 2.0 * math.pi / omega_rad_s
    dt = min(period / STEPS_PER_PERIOD, MAX_DT_S)
    n = int(math.ceil(duration_s / dt)) + 1
    wave = regular_wave(omega_rad_s, heading_rad, amplitude_m, ramp_s, g_m_s2=config.gravity_m_s2)
    model = build_ship_model(config, SeaComponents.from_rows(wave.table()),
                             database if database is not None else load_ship_database(config))
    x_m, y_m, _ = hull_points(config)
    field = wave.point_evaluator(x_m, y_m)
    t = dt * np.arange(n)
    motion = np.empty((n, 6))
    before = field.evaluate(0.0).copy()
    motion[0] = (*model.position_m, *model.rpy_rad)
    for i in range(1, n):
        after = field.evaluate(t[i]).copy()
        model.step(before, after, dt)
        motion[i] = (*model.position_m, *model.rpy_rad)
        before = after
    return t, motion


def rao_from_time_domain(config: ShipConfig, omega_rad_s: float, heading_rad: float, amplitude_m: float = 0.1,
                         *, settle_s: float = SETTLE_S, fit_periods: int = FIT_PERIODS,
                         database: HydroDatabase | None = None) -> np.ndarray:
    """The complex RAO (6,) of ``config``'s model at one frequency and heading, from one regular-wave run."""
    period = 2.0 * math.pi / omega_rad_s
    t, motion = motion_in_regular_waves(config, omega_rad_s, heading_rad, amplitude_m,
                                        settle_s + fit_periods * period, ramp_s=min(RAMP_S, 0.5 * settle_s),
                                        database=database)
    steady = t >= t[-1] - fit_periods * period - 1e-9
    return harmonic_amplitude(t[steady], motion[steady], omega_rad_s) / amplitude_m


#: Default initial offset of a free-decay run, per degree of freedom [m or rad].
DECAY_OFFSET = {"heave": 0.1, "roll": 0.05, "pitch": 0.005}


def free_decay(config: ShipConfig, dof: str, offset: float | None = None, duration_s: float = 120.0,
               dt_s: float = 0.05) -> tuple[np.ndarray, np.ndarray]:
    """Free decay in still water from an offset in heave [m], roll or pitch [rad]: times [s] and that motion."""
    if dof not in DECAY_OFFSET:
        raise ConfigError(f"dof must be one of {', '.join(DECAY_OFFSET)}, got {dof!r}")
    if config.model == "rao":
        raise ConfigError("model rao has no free motion (it is the steady response to the waves): use waterplane "
                          "or bem")
    offset = DECAY_OFFSET[dof] if offset is None else offset
    still = regular_wave(1.0, 0.0, 0.0, 0.0)  # no wave: the model still wants a sea
    model = build_ship_model(config, SeaComponents.from_rows(still.table()))
    index = DOFS.index(dof)
    position, rpy = np.zeros(3), np.zeros(3)
    (position if index < 3 else rpy)[index % 3] = offset
    model.reset(position_m=position, rpy_rad=rpy)
    x_m, _, _ = hull_points(config)
    calm = np.zeros((4, x_m.size))
    n = int(math.ceil(duration_s / dt_s)) + 1
    values = np.empty(n)
    values[0] = offset
    for i in range(1, n):
        model.step(calm, calm, dt_s)
        values[i] = (*model.position_m, *model.rpy_rad)[index]
    return dt_s * np.arange(n), values
