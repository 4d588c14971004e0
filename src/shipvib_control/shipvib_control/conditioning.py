"""Signal conditioning: ship motion at the CG -> a reference pose the platform can follow.

The seed's processing (section 3.2-3.3): "X and Y channel signals [processed] into small
oscillations, while the Z channel is regulated for the maximum motion capability" of the
eMotion-1500, angles passed. Per sample:

0. the point on board: with ``point_m`` = r (body FLU, from the CG) not zero, the CG pose
   (p, R) becomes the pose of that point, p + R r with the same orientation (lever-arm
   transform, ``shipvib_common.lever_arm``; R of seed eq. (4)), so a recorded, replayed or
   imported CG motion is reproduced at any point on board;
1. washout: second-order high-pass of surge, sway, heave and yaw (removes the mean and the
   anchor drift; roll and pitch have a restoring moment and pass unfiltered), started in
   the steady state of the first pose so the ship's rest position is not a step;
2. scaling: x, y by ``xy_scale``, z by ``z_scale``, angles by ``angle_scale``;
3. limiting: a soft limiter (identity below ``knee`` of the limit, tanh above) per channel;
4. the neutral pose is added and the inverse kinematics (seed eq. (16)) gives the six leg
   set-points; a leg outside the stroke is clamped to it and counted (a later stage will
   guarantee feasibility).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from shipvib_common.errors import ConfigError
from shipvib_common.lever_arm import check_point, point_param, point_position
from shipvib_common.rotation import rotation_matrix
from shipvib_common.schema import Config, param
from shipvib_control.filters import HighPass
from shipvib_control.limits import soft_limit
from shipvib_platform.geometry import HexapodGeometry
from shipvib_platform.kinematics import inverse_kinematics

CUTOFF_RULE = "at most 0.1 * sample_rate_hz"


@dataclasses.dataclass(frozen=True)
class ConditionerConfig(Config):
    """Parameters of the conditioning; units in the names, angles in rad."""

    sample_rate_hz: float = param(100.0, "rate of the ship poses [Hz] (the washout filters are designed for it)",
                                  "Hz", low=1.0, high=10_000.0)
    xy_scale: float = param(0.05, "scale of surge and sway after washout [-]", low=0.0, high=1.0)
    xy_cutoff_hz: float = param(0.05, "washout (2nd-order high-pass) cut-off of surge and sway [Hz]", "Hz",
                                low=0.0, rule=CUTOFF_RULE)
    xy_limit_m: float = param(0.10, "soft limit of the platform x, y excursion [m]", "m", low=0.0, high=1.0,
                              low_open=True)
    z_scale: float = param(0.04, "scale of heave after washout [-]", low=0.0, high=1.0)
    z_cutoff_hz: float = param(0.02, "washout cut-off of heave [Hz]", "Hz", low=0.0, rule=CUTOFF_RULE)
    z_limit_m: float = param(0.20, "soft limit of the platform heave about the neutral height [m]", "m", low=0.0,
                             high=1.0, low_open=True)
    angle_scale: float = param(1.0, "scale of roll, pitch and yaw [-]", low=0.0, high=1.0)
    yaw_cutoff_hz: float = param(0.02, "washout cut-off of yaw [Hz] (roll and pitch are not washed out)", "Hz",
                                 low=0.0, rule=CUTOFF_RULE)
    angle_limit_rad: float = param(0.26, "soft limit of roll, pitch and yaw [rad]", "rad", low=0.0, high=0.6,
                                   low_open=True)
    knee: float = param(0.8, "fraction of a limit up to which the signal passes unchanged [-]", low=0.0, high=1.0,
                        low_open=True, high_open=True)
    point_m: tuple = point_param()  # the same parameter as the ship's: one launcher option sets both

    def check(self) -> None:
        """A washout cut-off well below the Nyquist frequency (a tenth of the sample rate); point_m."""
        for name in ("xy_cutoff_hz", "z_cutoff_hz", "yaw_cutoff_hz"):
            value = getattr(self, name)
            if value > 0.1 * self.sample_rate_hz:
                raise ConfigError(f"{name} must be at most 0.1 * sample_rate_hz = {0.1 * self.sample_rate_hz:g} Hz, "
                                  f"got {value!r}")
        check_point(self.point_m)


class Conditioner:
    """Stateful per-sample conditioning and IK (seed sections 2.2 and 3.2).

    Parameters
    ----------
    config : ConditionerConfig
    geometry : HexapodGeometry
        The platform (neutral height, stroke, joints).
    """

    def __init__(self, config: ConditionerConfig, geometry: HexapodGeometry) -> None:
        self.config = config
        self.geometry = geometry
        c = config
        # channels: x, y, z, roll, pitch, yaw
        self._washout = HighPass(
            [c.xy_cutoff_hz, c.xy_cutoff_hz, c.z_cutoff_hz, 0.0, 0.0, c.yaw_cutoff_hz], c.sample_rate_hz
        )
        self._scale = np.array([c.xy_scale, c.xy_scale, c.z_scale, c.angle_scale, c.angle_scale, c.angle_scale])
        self._limit = np.array([c.xy_limit_m, c.xy_limit_m, c.z_limit_m] + [c.angle_limit_rad] * 3)
        self._neutral = np.array([0.0, 0.0, geometry.neutral_height_m])
        # None at the CG: the CG pose passes as it is (bit for bit, no work)
        self._point = np.array(c.point_m) if any(c.point_m) else None
        self._started = False
        self.limited_samples = 0
        self.clamped_samples = 0

    def step(self, position_m: np.ndarray, rpy_rad: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Condition one ship pose (CG, world) into a platform reference and its leg set-points.

        The pose is first moved to the point on board (``point_m``): position p + R r, same orientation.

        Returns
        -------
        ref_position_m : (3,) top-frame origin in platform_base [m]
        ref_rpy_rad : (3,) roll, pitch, yaw [rad]
        legs_m : (6,) leg-length set-points [m], within the stroke
        """
        if self._point is not None:
            position_m = point_position(position_m, rotation_matrix(*rpy_rad), self._point)
        pose = np.concatenate([position_m, rpy_rad])
        if not self._started:  # washout from the first pose: the ship's rest height is not a step
            self._washout.reset(pose)
            self._started = True
        motion = self._scale * self._washout.step(pose)
        limited = soft_limit(motion, self._limit, self.config.knee)
        if np.any(limited != motion):
            self.limited_samples += 1
        ref_position = self._neutral + limited[:3]
        ref_rpy = limited[3:]
        legs = inverse_kinematics(self.geometry, ref_position, ref_rpy)
        g = self.geometry
        clamped = np.clip(legs, g.min_leg_length_m, g.max_leg_length_m)
        if np.any(clamped != legs):
            self.clamped_samples += 1
        return ref_position, ref_rpy, clamped
