"""The ship at the graph's sample rate: one wave sample in, one CG pose and the motion of a point on board out.

Shared by the ``ship_motion`` node and the offline runner, so both compute the same
samples. On sample k (time t_k) the ship is integrated from t_{k-1} to t_k with the wave
input interpolated between samples k-1 and k (causal: the pose at t_k depends on waves up
to t_k only); sample 0 is the initial state, at rest.

The point on board P sits at ``ShipConfig.point_m`` = r (body FLU, from the CG). Its motion at
sample k is the lever-arm transform (``shipvib_common.lever_arm``; Fossen 2011, eqs. (2.93),
(2.94)) of the CG's state at t_k, whose velocities and accelerations are the state's own
derivative under the wave sample of t_k (``ShipMotion.world_rates``), not differences of samples.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from shipvib_common.lever_arm import point_motion_rows
from shipvib_common.rotation import rotation_rows
from shipvib_ship.models import ShipModel


class PointMotion(NamedTuple):
    """Motion of the point on board, world frame (``world``), each shape (3,); its orientation is the ship's."""

    position_m: np.ndarray  # p + R r
    velocity_m_s: np.ndarray  # v + omega x R r
    omega_rad_s: np.ndarray  # omega (the ship's)
    acceleration_m_s2: np.ndarray  # a + alpha x rho + omega x (omega x rho), rho = R r
    alpha_rad_s2: np.ndarray  # alpha (the ship's)


class SampledShip:
    """Per-sample driver of a ship model (world pose of the CG at each sample, motion of the point on board)."""

    def __init__(self, motion: ShipModel) -> None:
        self.motion = motion
        # World ENU origin on the still-water surface above the mean CG position:
        # the CG rests KG - T above the water plane.
        self._rest = np.array([0.0, 0.0, motion.cg_above_waterline_m])
        self._point = tuple(motion.config.point_m)
        self._wave: np.ndarray | None = None
        self._t_ns = 0

    def sample(self, t_ns: int, wave: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Advance to ``t_ns`` [ns] under ``wave`` (4, N); return CG position [m] (world) and rpy [rad]."""
        if self._wave is not None:
            if t_ns <= self._t_ns:
                raise ValueError(f"sample times must increase, got {t_ns} ns after {self._t_ns} ns")
            self.motion.step(self._wave, wave, (t_ns - self._t_ns) * 1e-9)
        self._wave = np.array(wave, dtype=float)
        self._t_ns = t_ns
        return self._rest + self.motion.position_m, self.motion.rpy_rad

    def point_motion(self) -> PointMotion:
        """Motion of the point on board at the last sample (world), from the state and the wave of that sample."""
        if self._wave is None:
            raise RuntimeError("point_motion needs a sample first")
        v, omega, a, alpha = self.motion.world_rates(self._wave)
        position, velocity, acceleration = point_motion_rows(
            tuple((self._rest + self.motion.position_m).tolist()), rotation_rows(*self.motion.rpy_rad.tolist()),
            self._point, tuple(v.tolist()), tuple(omega.tolist()), tuple(a.tolist()), tuple(alpha.tolist()))
        return PointMotion(np.array(position), np.array(velocity), omega, np.array(acceleration), alpha)
