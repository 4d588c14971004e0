"""The plant at the graph's sample rate: one leg set-point in, one measured state out.

Shared by the ``hexapod_plant`` node and the offline runner. On set-point k (time t_k)
the closed loop is first integrated from t_{k-1} to t_k at the control rate with
set-point k-1 held (it was the active command over that interval), then the state at
t_k is returned, then set-point k becomes the active command. The set-point rate fed to
the D term is the backward difference of the last two set-points (causal). Sample 0
returns the initial state.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from shipvib_common.constants import STANDARD_GRAVITY_M_S2
from shipvib_common.errors import ConfigError, DivergedError
from shipvib_common.schema import Config, param
from shipvib_platform.geometry import emotion_1500
from shipvib_platform.pid import PidGains
from shipvib_platform.plant import HexapodPlant


@dataclasses.dataclass(frozen=True)
class PlantSettings(Config):
    """Plant parameters besides the PID gains: set-point and control rates [Hz], payload [kg], bumpless start."""

    sample_rate_hz: float = param(100.0, "rate of the leg set-points [Hz] (shared with the graph through /**)",
                                  "Hz", low=1.0, high=10_000.0)
    control_rate_hz: float = param(1000.0, "internal control and integration rate of the plant [Hz]", "Hz",
                                   low=10.0, high=100_000.0, rule="a whole multiple of sample_rate_hz")
    payload_kg: float = param(0.0, "payload on the top platform [kg] (eMotion-1500 maximum: 1500 kg)", "kg",
                              low=0.0, high=1500.0)
    preload_integrator: bool = param(True, "start the PID integrators at the static leg forces (bumpless start)")
    gravity_m_s2: float = param(STANDARD_GRAVITY_M_S2, "gravity acting on the top platform [m/s^2] (0: diagnostics)",
                                "m/s^2", low=0.0, high=100.0)

    def check(self) -> None:
        """The plant integrates a whole number of control periods per set-point."""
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
        self._rate = np.zeros(6)
        self._t_ns = 0

    def sample(self, t_ns: int, setpoint_m: np.ndarray) -> None:
        """Integrate up to ``t_ns`` [ns] under the previous set-point, then take ``setpoint_m`` (6,) [m]."""
        setpoint = np.array(setpoint_m, dtype=float)
        if self._setpoint is not None:
            if t_ns <= self._t_ns:
                raise ValueError(f"sample times must increase, got {t_ns} ns after {self._t_ns} ns")
            dt_s = (t_ns - self._t_ns) * 1e-9
            self.plant.advance(self._setpoint, self._rate, dt_s)
            self._check_bounded(t_ns)
            self._rate = (setpoint - self._setpoint) / dt_s
        self._setpoint = setpoint
        self._t_ns = t_ns


    def _check_bounded(self, t_ns: int) -> None:
        """Raise DivergedError once a leg is a stroke from mid-stroke (half a stroke past its end)."""
        geometry = self.plant.hexapod.geometry
        lengths = self.plant.leg_state[0]
        # the model has no end stops: half a stroke beyond them is only reached by a diverging loop
        if not np.all(np.abs(lengths - geometry.mid_leg_length_m) <= geometry.stroke_m):
            raise DivergedError(
                f"platform state diverged at t = {t_ns * 1e-9:.3f} s: leg lengths {np.round(lengths, 3)} m, "
                f"stroke [{geometry.min_leg_length_m:.3f}, {geometry.max_leg_length_m:.3f}] m (check the PID gains)"
            )


def build_plant(gains: PidGains, settings: PlantSettings) -> SampledPlant:
    """The eMotion-1500 under PID control at its neutral pose, driven per sample."""
    plant = HexapodPlant(emotion_1500(settings.payload_kg), gains, settings.control_rate_hz, settings.gravity_m_s2)
    plant.reset(plant.hexapod.geometry.neutral_position_m, (0.0, 0.0, 0.0), preload=settings.preload_integrator)
    return SampledPlant(plant)
