"""Signal conditioning: ship motion at the CG -> a reference pose inside the platform's envelope.

Two modes, ``conditioning``:

- ``paper``, the seed's processing (sections 3.2-3.3): "X and Y channel signals [processed] into
  small oscillations, while the Z channel is regulated for the maximum motion capability" of the
  eMotion-1500, angles passed: washout of surge, sway, heave and yaw at their cut-offs, fixed
  scales ``xy_scale``, ``z_scale``, ``angle_scale``, a soft limit per axis;
- ``auto``, the most faithful reference the platform can follow: washout of surge, sway, heave
  and yaw at ``auto_washout_hz`` only (the drift and the mean; roll and pitch pass), angles 1:1,
  translations scaled by one gain, the largest whose legs fit the stroke for the motion so far
  (``workspace_gain``); the soft limit of the angles at ``angle_limit_rad``, of each translation
  at the platform's reach along it.

Per sample, in both modes:

0. the point on board: with ``point_m`` = r (body FLU, from the CG) not zero, the CG pose
   (p, R) becomes the pose of that point, p + R r with the same orientation (lever-arm
   transform, ``shipvib_common.lever_arm``; R of seed eq. (4));
1. washout: second-order high-pass (``filters.HighPass``), started in the steady state of the
   first pose so the ship's rest position is not a step;
2. scaling (paper: the scales; auto: the gain) -- the *unlimited* conditioned motion;
3. limiting: a soft limiter (identity below ``knee`` of the limit, tanh above) per axis;
4. engage and park (``shipvib_platform.engagement``): the motion is weighted from 0 at the first
   sample up to 1 over ``engage_s`` and back to 0 over ``park_s`` before the last sample, the
   run's end (``duration_s`` after the first sample): the platform starts and ends at the neutral
   pose, at rest;
5. the workspace soft limit (``limits.WorkspaceLimit``): a pose whose legs would use more than
   ``knee`` of the stroke inside the margins is scaled, every axis alike, so its legs near the
   margins smoothly instead of meeting the envelope;
6. the envelope (``shipvib_platform.envelope``): the neutral pose plus the weighted motion is
   the desired pose; the envelope passes it when its legs are inside the stroke margins and the
   leg velocity and acceleration limits, else brakes and blends towards it; the set-points are the
   inverse kinematics (seed eq. (16)) of the pose it returns, so they always agree.

What each step did is the sample's *account* (``contract.CONDITIONING_FIELDS``), published on
/platform/conditioning.
"""

from __future__ import annotations

import dataclasses
from typing import NamedTuple

import numpy as np

from shipvib_common.errors import ConfigError
from shipvib_common.lever_arm import check_point, point_param, point_position
from shipvib_common.rotation import rotation_matrix
from shipvib_common.run_timing import duration_param, last_sample_s
from shipvib_common.schema import Config, param
from shipvib_control.filters import HighPass
from shipvib_control.limits import WorkspaceLimit, soft_limit
from shipvib_control.workspace_gain import WorkspaceGain
from shipvib_platform.actuator import ActuatorLimits
from shipvib_platform.engagement import EngagePark
from shipvib_platform.envelope import Envelope, EnvelopeConfig
from shipvib_platform.geometry import HexapodGeometry
from shipvib_platform.kinematics import inverse_kinematics, jacobian

CUTOFF_RULE = "at most 0.1 * sample_rate_hz"
CONDITIONINGS = ("paper", "auto")


@dataclasses.dataclass(frozen=True)
class ConditionerConfig(Config):
    """Parameters of the conditioning; units in the names, angles in rad."""

    conditioning: str = param("paper", "paper: the seed's washout, fixed scales and soft limits; auto: angles 1:1, "
                              "translations by the largest gain that fits, washout at auto_washout_hz",
                              choices=CONDITIONINGS)
    sample_rate_hz: float = param(100.0, "rate of the ship poses [Hz] (the washout filters are designed for it)",
                                  "Hz", low=1.0, high=10_000.0)
    xy_scale: float = param(0.05, "paper: scale of surge and sway after washout [-]", low=0.0, high=1.0)
    xy_cutoff_hz: float = param(0.05, "paper: washout (2nd-order high-pass) cut-off of surge and sway [Hz]", "Hz",
                                low=0.0, rule=CUTOFF_RULE)
    xy_limit_m: float = param(0.10, "paper: soft limit of the platform x, y excursion [m]", "m", low=0.0, high=1.0,
                              low_open=True)
    z_scale: float = param(0.04, "paper: scale of heave after washout [-]", low=0.0, high=1.0)
    z_cutoff_hz: float = param(0.02, "paper: washout cut-off of heave [Hz]", "Hz", low=0.0, rule=CUTOFF_RULE)
    z_limit_m: float = param(0.20, "paper: soft limit of the platform heave about the neutral height [m]", "m",
                             low=0.0, high=1.0, low_open=True)
    angle_scale: float = param(1.0, "paper: scale of roll, pitch and yaw [-] (auto: 1)", low=0.0, high=1.0)
    yaw_cutoff_hz: float = param(0.02, "paper: washout cut-off of yaw [Hz] (roll and pitch are not washed out)",
                                 "Hz", low=0.0, rule=CUTOFF_RULE)
    angle_limit_rad: float = param(0.26, "soft limit of roll, pitch and yaw [rad] (both modes)", "rad", low=0.0,
                                   high=0.6, low_open=True)
    knee: float = param(0.8, "fraction of a limit up to which the signal passes unchanged [-] (both modes; also the "
                        "workspace soft limit's and the auto gain's share of the stroke)", low=0.0, high=1.0,
                        low_open=True, high_open=True)
    auto_washout_hz: float = param(0.01, "auto: washout cut-off of surge, sway, heave and yaw [Hz]", "Hz", low=0.0,
                                   rule=CUTOFF_RULE)
    auto_peak_factor: float = param(3.5, "auto: peaks of this many standard deviations of each leg's excursion "
                                    "must fit the stroke [-]", low=1.0, high=10.0)
    auto_attack_s: float = param(60.0, "auto: window of the fast estimate of the motion, by which the gain falls [s]",
                                 "s", low=0.1, high=3600.0)
    auto_release_s: float = param(600.0, "auto: window of the slow estimate, by which the gain recovers [s]", "s",
                                  low=0.1, high=86_400.0, rule="at least auto_attack_s")
    engage_s: float = param(5.0, "engage: the motion is blended in from the neutral pose over this time after the "
                            "first sample [s] (0: none, the run starts mid-motion)", "s", low=0.0, high=600.0,
                            rule="0 or at least 1 s")
    park_s: float = param(5.0, "park: the motion is blended out to the neutral pose over this time before the "
                          "run's end [s] (0: none, the run ends mid-motion)", "s", low=0.0, high=600.0,
                          rule="0 or at least 1 s")
    duration_s: float = duration_param()
    point_m: tuple = point_param()  # the same parameter as the ship's: one launcher option sets both

    def check(self) -> None:
        """Washout cut-offs below a tenth of the sample rate; engage and park of 0 or >= 1 s; the windows; point_m."""
        for name in ("xy_cutoff_hz", "z_cutoff_hz", "yaw_cutoff_hz", "auto_washout_hz"):
            value = getattr(self, name)
            if value > 0.1 * self.sample_rate_hz:
                raise ConfigError(f"{name} must be at most 0.1 * sample_rate_hz = {0.1 * self.sample_rate_hz:g} Hz, "
                                  f"got {value!r}")
        for name in ("engage_s", "park_s"):  # shorter, the envelope cannot follow the blend of a rough sea
            if 0.0 < getattr(self, name) < 1.0:
                raise ConfigError(f"{name} must be 0 (none) or at least 1 s, got {getattr(self, name)!r}")
        if self.auto_release_s < self.auto_attack_s:
            raise ConfigError(f"auto_release_s must be at least auto_attack_s = {self.auto_attack_s:g} s, "
                              f"got {self.auto_release_s!r}")
        check_point(self.point_m)

    @property
    def span_s(self) -> float:
        """Time from the first sample to the last, the run's end [s]."""
        return last_sample_s(self.duration_s, self.sample_rate_hz)


class Conditioned(NamedTuple):
    """One conditioned sample: the reference pose, its leg set-points and the account of what was done."""

    position_m: np.ndarray  # (3,) top-frame origin in platform_base [m]
    rpy_rad: np.ndarray  # (3,) roll, pitch, yaw [rad]
    legs_m: np.ndarray  # (6,) leg-length set-points, the inverse kinematics of the pose [m]
    account: np.ndarray  # (5, 6) rows contract.CONDITIONING_FIELDS, columns contract.AXES


class Conditioner:
    """Stateful per-sample conditioning and IK (module docstring; seed sections 2.2 and 3.2).

    Parameters
    ----------
    config : ConditionerConfig
    geometry : HexapodGeometry
        The platform (neutral height, stroke, joints).
    limits : ActuatorLimits
        The legs' velocity and acceleration limits (the plant's).
    envelope : EnvelopeConfig
        The stroke margins and the braking deceleration.
    """

    def __init__(self, config: ConditionerConfig, geometry: HexapodGeometry, limits: ActuatorLimits | None = None,
                 envelope: EnvelopeConfig | None = None) -> None:
        self.config = config
        self.geometry = geometry
        c = config
        limits = ActuatorLimits() if limits is None else limits
        envelope = EnvelopeConfig() if envelope is None else envelope
        self.envelope = Envelope(geometry, limits, envelope, c.sample_rate_hz)
        self._neutral = geometry.neutral_pose
        self._gain: WorkspaceGain | None = None
        if c.conditioning == "auto":  # channels: x, y, z, roll, pitch, yaw
            cutoffs = [c.auto_washout_hz] * 3 + [0.0, 0.0, c.auto_washout_hz]
            self._scale = np.ones(6)
            budget = 0.5 * geometry.stroke_m - envelope.leg_margin_m
            self._gain = WorkspaceGain(jacobian(geometry, geometry.neutral_position_m, np.zeros(3)), budget,
                                       c.auto_peak_factor, c.auto_attack_s, c.auto_release_s, c.sample_rate_hz,
                                       peak_share=c.knee)
            self._limit = np.array([*axis_reach_m(geometry, self.envelope.low_m, self.envelope.high_m),
                                    *[c.angle_limit_rad] * 3])
        else:
            cutoffs = [c.xy_cutoff_hz, c.xy_cutoff_hz, c.z_cutoff_hz, 0.0, 0.0, c.yaw_cutoff_hz]
            self._scale = np.array([c.xy_scale, c.xy_scale, c.z_scale, c.angle_scale, c.angle_scale, c.angle_scale])
            self._limit = np.array([c.xy_limit_m, c.xy_limit_m, c.z_limit_m] + [c.angle_limit_rad] * 3)
        self._washout = HighPass(cutoffs, c.sample_rate_hz)
        self._workspace = WorkspaceLimit(geometry, self.envelope.low_m, self.envelope.high_m, c.knee)
        self._engagement = EngagePark(c.engage_s, c.park_s, c.span_s)
        # None at the CG: the CG pose passes as it is (bit for bit, no work)
        self._point = np.array(c.point_m) if any(c.point_m) else None
        self._first_ns: int | None = None
        self._last_pose: np.ndarray | None = None
        self.limited_samples = 0
        self.envelope_samples = 0
        self.invalid_samples = 0  # ship poses with a value that is not finite, replaced by the last finite one

    def step(self, t_ns: int, position_m: np.ndarray, rpy_rad: np.ndarray) -> Conditioned:
        """Condition the ship pose (CG, world) of the sample at ``t_ns`` [ns] into a reference and its set-points.

        The first call's sample is the run's first: the engage starts there and the park ends
        ``duration_s`` after it. A pose with a value that is not finite is replaced by the last finite
        one and counted (``invalid_samples``).
        """
        if self._point is not None:
            position_m = point_position(position_m, rotation_matrix(*rpy_rad), self._point)
        pose = np.concatenate([position_m, rpy_rad])
        if self._first_ns is None:  # the run's first sample: the engage starts here
            self._first_ns = t_ns
        if not np.all(np.isfinite(pose)):  # a pose that is no pose: the last one holds
            self.invalid_samples += 1
            if self._last_pose is None:  # none yet: the platform stays at neutral
                return self._hold(t_ns)
            pose = self._last_pose
        if self._last_pose is None:  # washout from the first pose: the ship's rest position is not a step
            self._washout.reset(pose)
        self._last_pose = pose
        washed = self._washout.step(pose)
        scale = self._scale.copy()
        if self._gain is not None:
            scale[:3] = self._gain.step(washed)
        unlimited = scale * washed
        limited = soft_limit(unlimited, self._limit, self.config.knee)
        weight = self._engagement.weight((t_ns - self._first_ns) * 1e-9)
        offset, inside, legs = self._workspace.apply(weight * limited)
        pose, legs, held_back = self.envelope.step(self._neutral + offset, legs)
        clipped = (limited != unlimited) | (inside < 1.0)
        self.limited_samples += bool(clipped.any())
        self.envelope_samples += held_back > 0.0
        account = np.stack([unlimited, scale, clipped.astype(float), np.full(6, held_back), np.full(6, weight)])
        return Conditioned(pose[:3], pose[3:], legs, account)

    def _hold(self, t_ns: int) -> Conditioned:
        """Before the first finite ship pose: the envelope's way to neutral (at rest there already), no motion."""
        pose, legs, held_back = self.envelope.step(self._neutral)
        weight = self._engagement.weight((t_ns - self._first_ns) * 1e-9)
        account = np.stack([np.zeros(6), self._scale, np.zeros(6), np.full(6, held_back), np.full(6, weight)])
        return Conditioned(pose[:3], pose[3:], legs, account)


def axis_reach_m(geometry: HexapodGeometry, low_m: float, high_m: float) -> tuple[float, float, float]:
    """How far [m] the top can translate from neutral along x, y and z, either way, with every leg in [low, high]."""
    neutral = geometry.neutral_position_m
    steps = np.linspace(0.0, geometry.stroke_m, 4097)[:, None]
    reach = []
    for axis in np.eye(3):
        lengths = inverse_kinematics(geometry, np.concatenate([neutral + steps * axis, neutral - steps * axis]),
                                     np.zeros(3))
        inside = np.all((lengths >= low_m) & (lengths <= high_m), axis=1).reshape(2, -1)
        reach.append(float(steps[np.argmin(inside, axis=1).min() - 1, 0]))
    return reach[0], reach[1], reach[2]
