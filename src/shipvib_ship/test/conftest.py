"""Shared fixtures of shipvib_ship's tests: the committed hydrodynamic databases, each read once per session.

One object per database for the whole session also shares ``cummins.memory_of``'s fit (cached per database
object). Its arrays are made read-only, so a test that wrote into the shared database would fail at the write
instead of changing what the tests after it read; a test that needs a changed database copies it
(``dataclasses.replace`` with copied arrays).
"""

import numpy as np
import pytest

from shipvib_ship.hydro.capytaine_io import load
from shipvib_ship.hydro.database import HydroDatabase
from shipvib_ship.vessels import database_path


def _committed(name: str) -> HydroDatabase:
    """The committed database of vessel ``name``, its arrays read-only."""
    db = load(database_path(name))
    for value in vars(db).values():
        if isinstance(value, np.ndarray):
            value.setflags(write=False)
    return db


@pytest.fixture(scope="session")
def seed() -> HydroDatabase:
    """The seed box's committed database (data/seed_box.nc)."""
    return _committed("seed")


@pytest.fixture(scope="session")
def cargo() -> HydroDatabase:
    """cargo120's committed database (data/cargo120.nc)."""
    return _committed("cargo120")
