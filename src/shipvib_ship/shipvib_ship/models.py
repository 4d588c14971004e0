"""The three ship models behind ``ship_motion``'s ``model`` parameter, and what the graph needs of each.

- ``waterplane`` (:class:`shipvib_ship.motion.ShipMotion`, the default and the paper's): the box hull's
  hydrostatics and Froude-Krylov load integrated on the waterplane from the wave elevation at the hull
  points, with damping as fractions of critical; nonlinear rigid-body dynamics.
- ``bem`` (:class:`shipvib_ship.cummins.CumminsShip`): Cummins' equation on a hydrodynamic database
  (added mass, radiation damping through a fitted memory, diffraction and Froude-Krylov excitation
  from the sea's components); linear seakeeping theory plus quadratic roll damping.
- ``rao`` (:class:`shipvib_ship.rao_model.RaoShip`): the database's motion RAOs times the sea's
  components, summed (exact in linear theory, no state).

``bem`` and ``rao`` take the sea from the wave generator's component table (/waves/components), not from
the elevation at the hull points; the graph still pairs each sample with its /waves/elevation.
"""

from __future__ import annotations

from pathlib import Path
from typing import Protocol

import numpy as np

from shipvib_ship.config import ShipConfig
from shipvib_ship.excitation import SeaComponents
from shipvib_ship.hull import BoxHull
from shipvib_ship.hydro.database import HydroDatabase


class ShipModel(Protocol):
    """What :class:`shipvib_ship.sampling.SampledShip` asks of a ship model (``ShipMotion`` is the reference)."""

    config: ShipConfig

    def step(self, wave_start: np.ndarray, wave_end: np.ndarray, dt_s: float) -> None:
        """Advance by ``dt_s`` [s]; the wave samples at both ends (ignored by models that use the components)."""

    @property
    def position_m(self) -> np.ndarray:
        """CG position relative to its mean position [m], world ENU."""

    @property
    def rpy_rad(self) -> np.ndarray:
        """Roll, pitch, yaw [rad]."""

    @property
    def cg_above_waterline_m(self) -> float:
        """Height of the CG above the still waterline at rest [m]."""

    def world_rates(self, wave: np.ndarray):
        """CG velocity and acceleration, angular velocity and acceleration, world (``motion.WorldRates``)."""


def needs_sea_components(config: ShipConfig) -> bool:
    """Whether the model synthesises its own wave loads from /waves/components (bem, rao)."""
    return config.model != "waterplane"


def database_file(config: ShipConfig) -> Path:
    """The hydrodynamic database a bem or rao ship reads: ``hydro_database``, or the seed box hull's."""
    from shipvib_ship.vessels import database_path

    return Path(config.hydro_database) if config.hydro_database else database_path("seed")


def load_ship_database(config: ShipConfig) -> HydroDatabase | None:
    """The database of a bem or rao ship, checked against its parameters (ConfigError); None for waterplane."""
    if not needs_sea_components(config):
        return None
    from shipvib_ship.hydro.load import load_database

    return load_database(database_file(config), model=config.model, config=config)


def build_ship_model(config: ShipConfig, sea: SeaComponents | None = None,
                     database: HydroDatabase | None = None) -> ShipModel:
    """The model ``config.model`` names; bem and rao need the sea's components and their database (read if None)."""
    if config.model == "waterplane":
        from shipvib_ship.motion import ShipMotion

        return ShipMotion(config)
    if sea is None:
        raise ValueError(f"model {config.model} needs the sea's components")
    database = load_ship_database(config) if database is None else database
    if config.model == "bem":
        from shipvib_ship.cummins import CumminsShip

        return CumminsShip(database, config, sea)
    from shipvib_ship.rao_model import RaoShip

    return RaoShip(database, config, sea)


def hull_points(config: ShipConfig) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Where the sea is sampled for the ship: the waterplane grid of the hull's box (``BoxHull.sample_points``)."""
    return BoxHull(config).sample_points()
