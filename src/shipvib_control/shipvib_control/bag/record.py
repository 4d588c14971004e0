"""One run as arrays: what a bag holds and what the offline runner computes, sample by sample."""

from __future__ import annotations

import dataclasses

import numpy as np


@dataclasses.dataclass
class RunRecord:
    """The per-sample signals of a run (N samples; angles roll, pitch, yaw in rad).

    Attributes
    ----------
    t_ns : (N,) int64, ns
        Sample times (simulation time).
    waves : (N, 4, P)
        /waves/elevation rows (eta [m], eta_dot [m/s], slope_x, slope_y) at P hull points.
    ship_position_m, ship_rpy_rad : (N, 3)
        /ship/pose (CG, frame world).
    reference_position_m, reference_rpy_rad : (N, 3)
        /platform/reference (top-frame origin, frame platform_base).
    setpoints_m : (N, 6)
        /platform/leg_setpoints.
    platform_position_m, platform_rpy_rad : (N, 3)
        /platform/pose (simulated actual pose, frame platform_base).
    leg_state : (N, 3, 6)
        /platform/leg_state rows (length [m], velocity [m/s], force [N]) per leg.
    parameters : str
        Every node's parameters as the run resolved them (a parameter file) as stored in the bag; "" offline.
    sea : str
        The sea of the run in one line (``SeaConfig.describe``); "" if unknown.
    """

    t_ns: np.ndarray
    waves: np.ndarray
    ship_position_m: np.ndarray
    ship_rpy_rad: np.ndarray
    reference_position_m: np.ndarray
    reference_rpy_rad: np.ndarray
    setpoints_m: np.ndarray
    platform_position_m: np.ndarray
    platform_rpy_rad: np.ndarray
    leg_state: np.ndarray
    parameters: str = ""
    sea: str = ""

    @property
    def t_s(self) -> np.ndarray:
        """Sample times [s]."""
        return self.t_ns * 1e-9

    def __len__(self) -> int:
        """Number of samples."""
        return int(self.t_ns.size)

    def signals(self) -> dict[str, np.ndarray]:
        """Every per-sample array by name (for comparisons)."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.name not in ("parameters", "sea")}
