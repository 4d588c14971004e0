"""One run as arrays: what a bag holds and what the offline runner computes, sample by sample."""

from __future__ import annotations

import dataclasses

import numpy as np

from shipvib_common.contract import AXES, CONDITIONING_FIELDS


def _no_samples() -> np.ndarray:
    """A point signal of a bag without its topic: no samples, shape (0, 3)."""
    return np.zeros((0, 3))


def _no_conditioning() -> np.ndarray:
    """/platform/conditioning of a bag recorded before it existed: no samples, shape (0, 5, 6)."""
    return np.zeros((0, len(CONDITIONING_FIELDS), len(AXES)))


#: Fields of a record that describe the run rather than sample it.
_NOT_SIGNALS = ("parameters", "sea", "point_m")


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
    leg_state : (N, 10, 6)
        /platform/leg_state rows (``contract.LEG_STATE_FIELDS``) per leg.
    point_position_m : (N, 3) m
        (``"point_" +`` each field of ``shipvib_ship.sampling.PointMotion``)
        /ship/point/pose position: the point on board (``point_m``), frame world; its orientation
        is the ship's (``ship_rpy_rad``).
    point_velocity_m_s, point_omega_rad_s : (N, 3) m/s, rad/s
        /ship/point/twist: the point's linear velocity and the ship's angular velocity, frame world.
    point_acceleration_m_s2, point_alpha_rad_s2 : (N, 3) m/s^2, rad/s^2
        /ship/point/accel: the point's linear acceleration (centripetal and Euler terms included) and
        the ship's angular acceleration, frame world.
        Each point signal has shape (0, 3) when its topic is not in the bag (a bag recorded before these
        topics existed, a replay of a CG motion).
    conditioning : (N, 5, 6)
        /platform/conditioning rows (``contract.CONDITIONING_FIELDS``) per axis (``contract.AXES``); shape
        (0, 5, 6) for a bag recorded before the topic existed.
    parameters : str
        Every node's parameters as the run resolved them (a parameter file) as stored in the bag; "" offline.
    sea : str
        The sea of the run in one line (``SeaConfig.describe``); "" if unknown.
    point_m : (3,) m
        The point on board whose motion the conditioner reproduced (``point_m``; 0 0 0: the CG).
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
    point_position_m: np.ndarray = dataclasses.field(default_factory=_no_samples)
    point_velocity_m_s: np.ndarray = dataclasses.field(default_factory=_no_samples)
    point_omega_rad_s: np.ndarray = dataclasses.field(default_factory=_no_samples)
    point_acceleration_m_s2: np.ndarray = dataclasses.field(default_factory=_no_samples)
    point_alpha_rad_s2: np.ndarray = dataclasses.field(default_factory=_no_samples)
    conditioning: np.ndarray = dataclasses.field(default_factory=_no_conditioning)
    parameters: str = ""
    sea: str = ""
    point_m: tuple = (0.0, 0.0, 0.0)  # the conditioner's point on board (body FLU from the CG) [m]

    @property
    def t_s(self) -> np.ndarray:
        """Sample times [s]."""
        return self.t_ns * 1e-9

    def __len__(self) -> int:
        """Number of samples."""
        return int(self.t_ns.size)

    def signals(self) -> dict[str, np.ndarray]:
        """Every per-sample array by name (for comparisons)."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.name not in _NOT_SIGNALS}
