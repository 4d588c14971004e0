"""The leg-force controller interface of ``HexapodPlant``.

Once per control period the plant measures its legs and calls the controller's compiled law

    law(error_m, error_rate_m_s, dt_s, params, state, force_n) -> None

- ``error_m`` (6,) [m]: e = l_set - l; ``error_rate_m_s`` (6,) [m/s]: e_dot = l_set_dot - l_dot;
- ``dt_s`` [s]: the control period;
- ``params``: the controller's constants (e.g. gains), ``state``: its state (e.g. integrators),
  both float64 arrays owned by the controller; the law updates ``state`` in place;
- ``force_n`` (6,) [N]: output, the leg forces held over the period (positive pushes the top
  away from the base).

All arrays are C-contiguous float64. The law must be a numba ``@njit`` function (ideally
``cache=True``, never fastmath if results are to be reproducible): the plant calls it from its
Python loop, once per period, as it calls its own compiled stages. ``pid.LegPid`` (the seed's
per-leg PID, ``pid.pid_law``) is the default implementation.

``reset(preload_force_n)`` is called by ``HexapodPlant.reset``: ``preload_force_n`` is the static
leg forces of the reset pose (or None when the plant is reset without preload); what the
controller does with them is its own business (the PID starts its integrators there: bumpless
start). It returns the forces [N] the plant reports before its first period.

Extension (not built): a model-based feed-forward needs the reference pose and twist. The plant
holds each set-point over a whole ``advance`` (zero-order hold), so the reference is constant
over the periods of one call too: give such a controller a method that takes the reference
(e.g. ``set_reference(position_m, rpy_rad, twist)``) and writes what its law needs (the
feed-forward forces, or the reference itself) into ``params`` or ``state``, and give
``HexapodPlant.advance`` an optional reference argument that calls it before its loop. The law's
signature and the loop stay as they are.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class Controller(Protocol):
    """Six leg-force loops run by ``HexapodPlant`` (see the module docstring for the law's contract)."""

    law: Callable[[np.ndarray, np.ndarray, float, np.ndarray, np.ndarray, np.ndarray], None]
    params: np.ndarray
    state: np.ndarray

    def reset(self, preload_force_n: np.ndarray | None = None) -> np.ndarray:
        """Start again (from the static leg forces [N], shape (6,), if given); return the initial forces [N]."""
        ...
