"""The ship as a linear filter of the sea: motion RAOs times the wave components (the MSS approach).

x(t) = r(t) Re sum_j H(omega_j, beta_j) a_j e^{i (omega_j t + eps_j)} for the 6 DOF of the CG, with H the
database's RAO table (``HydroDatabase.rao``, interpolated by ``at_headings``) when it has one, else the
frequency-domain response of its coefficients (``frequency_domain.response``: the same mooring and linear
viscous roll damping as the time-domain model). Perez, Smogeli, Fossen & Sorensen (2006), "An overview of the
Marine Systems Simulator (MSS)", the motion-RAO vessel model.

Stateless in time: the pose at t is the sum itself, its rates the sum's analytic derivatives
(``HarmonicSum.with_rates``, the ramp by the product rule). It is the steady state of the time-domain model
with no transient and no quadratic roll damping: a linear superposition, exact for linear theory, without the
memory of the start (the ramp stands in for it). Pose and rates are read as in ``cummins``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from shipvib_ship.config import ShipConfig
from shipvib_ship.cummins import body_velocities, world_rates_of
from shipvib_ship.excitation import HarmonicSum, SeaComponents
from shipvib_ship.frequency_domain import response
from shipvib_ship.motion import MAX_DT_S, WorldRates


class RaoShip:
    """Motion RAOs of a database times the sea's components (module docstring); same interface as ``CumminsShip``."""

    def __init__(self, database, config: ShipConfig, sea: SeaComponents) -> None:
        self.database, self.config, self.sea = database, config, sea
        if database.rao is not None:
            h = database.at_headings(database.rao, sea.omega_rad_s, sea.direction_rad)
        else:
            h = response(database, sea.omega_rad_s, sea.direction_rad, config, paired=True)
        self.rao = h
        self._sum = HarmonicSum(sea, h)
        w = np.asarray(database.omega_rad_s, float)
        self.energy_outside_grid = sea.energy_outside(float(w[0]), float(w[-1]))
        self.reset()

    def reset(self) -> None:
        """Time back to 0."""
        self._time_s = 0.0
        self._rates = self._sum.with_rates(0.0)

    def step(self, wave_start: ArrayLike | None, wave_end: ArrayLike | None, dt_s: float) -> None:
        """Advance the time by ``dt_s`` in (0, 1] s (the wave samples are ignored)."""
        if not (0.0 < dt_s <= MAX_DT_S):
            raise ValueError(f"dt_s must be in (0, {MAX_DT_S:g}] s, got {dt_s!r}")
        self._time_s += dt_s
        self._rates = self._sum.with_rates(self._time_s)

    @property
    def time_s(self) -> float:
        """Time [s] since the last ``reset``."""
        return self._time_s

    @property
    def position_m(self) -> np.ndarray:
        """CG position [m] relative to its mean position, world ENU, shape (3,)."""
        return self._rates[0][0:3].copy()

    @property
    def rpy_rad(self) -> np.ndarray:
        """Roll, pitch, yaw [rad] (linear angles read as ZYX), shape (3,)."""
        return self._rates[0][3:6].copy()

    @property
    def nu(self) -> np.ndarray:
        """Body velocities [u, v, w, p, q, r] [m/s, rad/s]: [R^T x_d[0:3], T^-1 Theta_d]."""
        x, xd, _ = self._rates
        return body_velocities(x[3:6], xd[0:3], xd[3:6])

    @property
    def cg_above_waterline_m(self) -> float:
        """Height of the CG above the still waterline at rest [m]."""
        return float(self.database.reference_point_m[2])

    def world_rates(self, wave: ArrayLike | None = None) -> WorldRates:
        """CG velocity and acceleration, angular velocity and acceleration (world), analytic (``wave`` ignored)."""
        return world_rates_of(*self._rates)
