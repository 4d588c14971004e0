"""The platform's envelope, guaranteed: a reference whose legs never leave it, for any input.

The envelope of the set-points: every leg length l_i within ``[l_min + margin, l_max - margin]``,
its rate within ``max_velocity_m_s`` and its acceleration within ``max_acceleration_m_s2`` (the
plant's :class:`~shipvib_platform.actuator.ActuatorLimits`), the rates and accelerations being the
backward differences of the set-points at the sample period dt, as the plant sees them.

:class:`Envelope` filters a stream of desired poses into poses inside it. It acts in pose space:
each output is a pose and its set-points are that pose's inverse kinematics (seed eq. (16)), so
the reference and its set-points always agree; no leg is ever clamped. Per sample:

1. the desired pose d, if its legs pass every check below, is taken as it is (the usual case:
   the output is then the input, bit for bit);
2. otherwise a *brake* pose B: every leg rate scaled by the same factor (1 - gamma),
   gamma = min(1, a_b dt / V), V the largest leg speed, a_b = ``braking_m_s2`` -- each leg
   decelerates by at most a_b and the legs keep their proportions, so the motion keeps its
   direction; B is the forward kinematics of those legs;
3. the output is the pose on the segment from B towards d, B + beta (d - B), with the largest
   beta of a grid (``COARSE``, refined by ``FINE``) whose legs, and those of every smaller beta,
   pass the checks; beta = 0, the brake, is always accepted.

The checks on candidate legs L (rate v = (L - l_prev)/dt, acceleration (v - v_prev)/dt):
position, velocity and acceleration within the envelope; *viability*: each leg's distance to
the margin it moves towards is at least |v_i| V / (2 a_b), the distance it covers while the
brake stops every leg together (all stop after V / a_b; leg i covers |v_i| V / (2 a_b)); and
*approach*: a leg closing on its desired length d_i faster than the desired moves does so no
faster than sqrt(2 a_b |d_i - L_i|) + a_b dt, the rate from which the brake would stop it there
(without it, a reference that lags a step would overshoot and swing about it for ever).

Why it cannot fail: the state at rest at the neutral pose passes the checks of position, velocity,
acceleration and viability, and if the state passes them, so does the brake (which is taken
whatever the approach check says: that one only shapes how a blend closes in): speeds fall, each
deceleration is gamma |v_i| / dt <= a_b <= the acceleration limit, and with V' = V - a_b dt and
v_i' = v_i V' / V the distance left,
``d_i - v_i' dt >= |v_i| V / (2 a_b) - |v_i'| dt``, is at least ``|v_i'| V' / (2 a_b)`` because
``(V^2 - V'^2) / (2 a_b) = dt (V + V') / 2 >= V' dt``. The forward kinematics of the brake legs
is solved to 1e-12 m, so the brake pose's set-points are the brake legs.

What it leaves out: the checks are on the set-points; the plant's tracking error comes on top
(the margin is for it). Joint angles of the universal joints are not limited.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shipvib_common.errors import ConfigError
from shipvib_common.schema import Config, param

from .actuator import ActuatorLimits
from .geometry import HexapodGeometry
from .kinematics import forward_kinematics, inverse_kinematics

#: The fractions beta of the way from the brake pose to the desired one that are tried, ascending: a
#: geometric grid (a desired pose far away is approached by steps of a millionth of the way), then a
#: linear one between the last that passed and the first that did not.
COARSE = np.geomspace(1e-6, 1.0, 48)
FINE = np.linspace(0.0, 1.0, 17)[1:-1]


@dataclass(frozen=True)
class EnvelopeConfig(Config):
    """The margins of the envelope; its rate limits are the plant's (``ActuatorLimits``)."""

    leg_margin_m: float = param(0.05, "distance every leg set-point keeps from both ends of the stroke [m] (room for "
                                "the tracking error of the PID, up to 45 mm in leg length in a seed sea)", "m",
                                low=0.0, high=0.1)
    braking_m_s2: float = param(2.0, "leg deceleration with which the envelope brakes a reference that would "
                                "leave it [m/s^2] (at most max_acceleration_m_s2)", "m/s^2", low=0.0, high=1000.0,
                                low_open=True)


class Envelope:
    """Per-sample filter of desired poses into poses inside the envelope (module docstring).

    Parameters
    ----------
    geometry : HexapodGeometry
        The platform (stroke, joints).
    limits : ActuatorLimits
        Leg velocity and acceleration limits.
    config : EnvelopeConfig
        Margin and braking deceleration.
    sample_rate_hz : Hz
        Rate of :meth:`step`.
    """

    def __init__(self, geometry: HexapodGeometry, limits: ActuatorLimits, config: EnvelopeConfig,
                 sample_rate_hz: float) -> None:
        if config.braking_m_s2 > limits.max_acceleration_m_s2:
            raise ConfigError(f"braking_m_s2 must be at most max_acceleration_m_s2 = "
                              f"{limits.max_acceleration_m_s2:g} m/s^2, got {config.braking_m_s2:g}")
        if 2.0 * config.leg_margin_m >= geometry.stroke_m:
            raise ConfigError(f"leg_margin_m must be below half the stroke, {geometry.stroke_m / 2:g} m, "
                              f"got {config.leg_margin_m:g}")
        self.geometry = geometry
        self.low_m = geometry.min_leg_length_m + config.leg_margin_m
        self.high_m = geometry.max_leg_length_m - config.leg_margin_m
        self.max_velocity_m_s = limits.max_velocity_m_s
        self.max_acceleration_m_s2 = limits.max_acceleration_m_s2
        self.braking_m_s2 = config.braking_m_s2
        self.dt_s = 1.0 / sample_rate_hz
        self.reset(geometry.neutral_pose)

    def reset(self, pose: np.ndarray) -> None:
        """Start at rest at ``pose`` [m, rad] (6,), which must be inside the envelope."""
        self.pose = np.array(pose, dtype=float)
        self.rate = np.zeros(6)
        self.legs_m = inverse_kinematics(self.geometry, self.pose[:3], self.pose[3:])
        self.leg_rates_m_s = np.zeros(6)
        self._desired_legs = self.legs_m.copy()
        if not self._passes(self.legs_m[None], self.legs_m, np.zeros(6))[0]:
            raise ValueError(f"the start pose {self.pose.round(4).tolist()} is outside the envelope")

    def resume(self, pose: np.ndarray, previous_pose: np.ndarray) -> None:
        """Continue a motion: at ``pose``, having come from ``previous_pose`` one sample before (both (6,) [m, rad]).

        Poses that passed an envelope of the same configuration leave a state that passes the checks.
        """
        self.reset(previous_pose)
        self._accept(np.asarray(pose, dtype=float), inverse_kinematics(self.geometry, pose[:3], pose[3:]), 0.0)
        self._desired_legs = self.legs_m.copy()

    def _passes(self, legs: np.ndarray, desired_legs: np.ndarray, desired_rates: np.ndarray) -> np.ndarray:
        """Which rows of candidate set-points ``legs`` (k, 6) pass every check of the module docstring."""
        dt, a_b = self.dt_s, self.braking_m_s2
        rates = (legs - self.legs_m) / dt
        accelerations = (rates - self.leg_rates_m_s) / dt
        fastest = np.abs(rates).max(axis=1, keepdims=True)
        room = np.where(rates > 0.0, self.high_m - legs, legs - self.low_m)
        error = desired_legs - legs
        closing = (rates - desired_rates) * np.sign(error)
        ok = ((legs >= self.low_m) & (legs <= self.high_m)
              & (np.abs(rates) <= self.max_velocity_m_s)
              & (np.abs(accelerations) <= self.max_acceleration_m_s2)
              & (room >= np.abs(rates) * fastest / (2.0 * a_b))
              & (closing <= np.sqrt(2.0 * a_b * np.abs(error)) + a_b * dt))
        return ok.all(axis=1)

    def _brake(self) -> np.ndarray:
        """The brake pose: every leg rate scaled by one factor, each deceleration at most ``braking_m_s2``."""
        fastest = float(np.abs(self.leg_rates_m_s).max())
        if fastest == 0.0:
            return self.pose.copy()
        keep = 1.0 - min(1.0, self.braking_m_s2 * self.dt_s / fastest)
        guess = self.pose + keep * self.dt_s * self.rate
        position, rpy = forward_kinematics(self.geometry, self.legs_m + keep * self.dt_s * self.leg_rates_m_s,
                                           guess[:3], guess[3:])
        return np.concatenate([position, rpy])

    def step(self, desired: np.ndarray, desired_legs: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, float]:
        """The next pose inside the envelope, towards ``desired`` (6,) [m, rad] (``desired_legs``: its IK, if known).

        Returns
        -------
        pose : (6,) m, rad
            The output pose (``desired`` itself when it passes).
        legs_m : (6,) m
            Its set-points, the inverse kinematics of ``pose``.
        held_back : float
            1 - beta: 0 when the desired pose was taken, 1 when the brake was.
        """
        desired = np.asarray(desired, dtype=float)
        brake = None
        if not np.all(np.isfinite(desired)):  # nothing to move towards: brake to rest where it is
            desired = brake = self._brake()
        if desired_legs is None or brake is not None:
            desired_legs = inverse_kinematics(self.geometry, desired[:3], desired[3:])
        desired_rates = (desired_legs - self._desired_legs) / self.dt_s
        self._desired_legs = desired_legs
        if self._passes(desired_legs[None], desired_legs, desired_rates)[0]:
            return self._accept(desired, desired_legs, 0.0)
        brake = self._brake() if brake is None else brake
        best = (brake, inverse_kinematics(self.geometry, brake[:3], brake[3:]), 0.0)
        low, high = 0.0, 1.0
        for grid in (COARSE, FINE):
            betas = low + grid * (high - low) if grid is FINE else grid
            candidates = brake + betas[:, None] * (desired - brake)
            legs = inverse_kinematics(self.geometry, candidates[:, :3], candidates[:, 3:])
            passed = self._passes(legs, desired_legs, desired_rates)
            count = int(np.argmin(passed)) if not passed.all() else len(passed)  # the feasible prefix
            if count:
                best = (candidates[count - 1], legs[count - 1], float(betas[count - 1]))
                low = best[2]
            if count == len(betas):
                break
            high = float(betas[count])
        return self._accept(best[0], best[1], 1.0 - best[2])

    def _accept(self, pose: np.ndarray, legs: np.ndarray, held_back: float) -> tuple[np.ndarray, np.ndarray, float]:
        dt = self.dt_s
        self.rate = (pose - self.pose) / dt
        self.pose = np.array(pose, dtype=float)
        self.leg_rates_m_s = (legs - self.legs_m) / dt
        self.legs_m = np.array(legs, dtype=float)
        return self.pose.copy(), self.legs_m.copy(), held_back

