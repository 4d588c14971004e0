"""The plant at the graph's sample rate: one leg set-point and reference pose in, one measured state out.

Shared by the ``hexapod_plant`` node and the offline runner. On sample k (time t_k) the
closed loop is first integrated from t_{k-1} to t_k at the control rate under sample k-1's
command (it was the active command over that interval), then the state at t_k is returned,
then sample k becomes the active command (``Controller.begin``). The set-point rate handed
to the controller is the backward difference of the last two set-points (causal). Sample 0
returns the initial state.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from shipvib_common.constants import STANDARD_GRAVITY_M_S2
from shipvib_common.errors import ConfigError, DivergedError
from shipvib_common.run_timing import duration_param, mode_param, realtime_factor_param
from shipvib_common.schema import Config, param
from shipvib_platform.actuator import ActuatorLimits, DriveModel
from shipvib_platform.controller import ControllerSettings, build_controller
from shipvib_platform.geometry import LEG_MODELS, emotion_1500
from shipvib_platform.pid import PidGains
from shipvib_platform.plant import HexapodPlant


@dataclasses.dataclass(frozen=True)
class PlantSettings(Config):
    """Plant parameters besides the controller's and the drives'.

    Rates [Hz], payload [kg], legs, start, gravity, the park on lost set-points, the run's pacing and length.
    """

    sample_rate_hz: float = param(100.0, "rate of the leg set-points [Hz] (shared with the graph through /**)",
                                  "Hz", low=1.0, high=10_000.0)
    control_rate_hz: float = param(1000.0, "internal control and integration rate of the plant [Hz]", "Hz",
                                   low=10.0, high=100_000.0, rule="a whole multiple of sample_rate_hz")
    payload_kg: float = param(0.0, "payload on the top platform [kg] (eMotion-1500 maximum: 1500 kg)", "kg",
                              low=0.0, high=1500.0)
    leg_model: str = param("cylinder-rod", "how the plant models the legs' mass (lumped: half of each leg at its "
                           "top joint, the seed-era model)", choices=LEG_MODELS)
    preload_integrator: bool = param(True, "start the drives and the PID integrators at the static leg forces "
                                     "(bumpless start)")
    gravity_m_s2: float = param(STANDARD_GRAVITY_M_S2, "gravity acting on the top platform [m/s^2] (0: diagnostics)",
                                "m/s^2", low=0.0, high=100.0)
    setpoint_timeout_s: float = param(1.0, "realtime mode: park when no set-point came for this long [s of wall "
                                      "time] (0: never)", "s", low=0.0, high=3600.0,
                                      rule="0 or at least 10 sample periods of wall time")
    setpoint_park_s: float = param(5.0, "park on lost set-points: back to the neutral pose over this time [s]", "s",
                                   low=1.0, high=600.0)
    mode: str = mode_param()
    realtime_factor: float = realtime_factor_param()
    duration_s: float = duration_param()

    def check(self) -> None:
        """A whole number of control periods per set-point; a watchdog longer than 10 wall sample periods."""
        wall_period_s = 1.0 / (self.sample_rate_hz * self.realtime_factor)
        if self.mode == "realtime" and 0.0 < self.setpoint_timeout_s < 10.0 * wall_period_s:
            raise ConfigError(f"setpoint_timeout_s must be 0 or at least 10 sample periods of wall time, 10 / "
                              f"(sample_rate_hz * realtime_factor) = {10.0 * wall_period_s:g} s, got "
                              f"{self.setpoint_timeout_s!r}")
        ratio = self.control_rate_hz / self.sample_rate_hz
        if ratio < 1.0 or abs(ratio - round(ratio)) > 1e-9 * ratio:
            raise ConfigError(
                f"control_rate_hz must be a whole multiple of sample_rate_hz = {self.sample_rate_hz:g} Hz "
                f"(the plant integrates whole control periods per set-point), got {self.control_rate_hz:g}"
            )


class SampledPlant:
    """Per-sample driver of :class:`HexapodPlant`."""

    def __init__(self, plant: HexapodPlant) -> None:
        self.plant = plant
        self._setpoint: np.ndarray | None = None
        self._t_ns = 0
        self._references = np.zeros((2, 6))  # the last two reference poses [m, rad], the latest first
        self.samples = 0

    @property
    def t_ns(self) -> int:
        """Time of the last sample [ns]."""
        return self._t_ns

    @property
    def last_references(self) -> tuple[np.ndarray, np.ndarray]:
        """The last reference pose and the one before it, each (6,) [m, rad] (the park continues from them)."""
        return self._references[0].copy(), self._references[1].copy()

    def sample(self, t_ns: int, setpoint_m: np.ndarray, reference_position_m: np.ndarray,
               reference_rpy_rad: np.ndarray) -> None:
        """Integrate up to ``t_ns`` [ns] under the previous command, then take this sample's.

        ``setpoint_m`` (6,) [m]: the leg-length set-point; the reference pose [m, rad] it was
        computed from (the feed-forward controller follows it).
        """
        setpoint = np.array(setpoint_m, dtype=float)
        rate = np.zeros(6)
        if self._setpoint is not None:
            if t_ns <= self._t_ns:
                raise ValueError(f"sample times must increase, got {t_ns} ns after {self._t_ns} ns")
            dt_s = (t_ns - self._t_ns) * 1e-9
            self.plant.advance(dt_s)
            self._check_bounded(t_ns)
            rate = (setpoint - self._setpoint) / dt_s
        self.plant.controller.begin(self.plant.time_s, setpoint, rate, reference_position_m, reference_rpy_rad)
        self._setpoint = setpoint
        self._t_ns = t_ns
        self._references[1] = self._references[0]
        self._references[0, :3], self._references[0, 3:] = reference_position_m, reference_rpy_rad
        self.samples += 1

    def _check_bounded(self, t_ns: int) -> None:
        """Raise DivergedError when the state is not finite, a leg is far past a stop or ten times too fast."""
        geometry = self.plant.hexapod.geometry
        lengths, rates = self.plant.leg_lengths_m, self.plant.leg_velocities_m_s
        # the end stops hold a leg within millimetres of its stroke and the speed limiter near its
        # velocity limit: half a stroke past a stop, or ten times the limit, is an unstable loop
        if not (np.all(np.isfinite(self.plant.state))
                and np.all(np.abs(lengths - geometry.mid_leg_length_m) <= geometry.stroke_m)
                and np.all(np.abs(rates) <= 10.0 * self.plant.limits.max_velocity_m_s)):
            raise DivergedError(
                f"platform state diverged at t = {t_ns * 1e-9:.3f} s: leg lengths {np.round(lengths, 3)} m "
                f"(stroke [{geometry.min_leg_length_m:.3f}, {geometry.max_leg_length_m:.3f}] m), leg rates "
                f"{np.round(rates, 2)} m/s (limit {self.plant.limits.max_velocity_m_s:g}) "
                "(check the controller's gains)"
            )


def build_plant(gains: PidGains, settings: PlantSettings, limits: ActuatorLimits | None = None,
                drive: DriveModel | None = None, control: ControllerSettings | None = None) -> SampledPlant:
    """The eMotion-1500 under its controller at its neutral pose, driven per sample."""
    limits = ActuatorLimits() if limits is None else limits
    control = ControllerSettings() if control is None else control
    controller = build_controller(control, gains, limits, settings.payload_kg, settings.gravity_m_s2)
    plant = HexapodPlant(emotion_1500(settings.payload_kg, settings.leg_model), controller,
                         settings.control_rate_hz, settings.gravity_m_s2, limits, drive)
    plant.reset(plant.hexapod.geometry.neutral_position_m, (0.0, 0.0, 0.0), preload=settings.preload_integrator)
    return SampledPlant(plant)
