"""Parameters of the scene node (kept apart from the node and the geometry: the checker and the recorder read it)."""

from __future__ import annotations

import dataclasses

from shipvib_common.constants import NS_PER_S
from shipvib_common.errors import ConfigError
from shipvib_common.schema import Config, param


@dataclasses.dataclass(frozen=True)
class SceneConfig(Config):
    """Parameters of the scene node."""

    rate_hz: float = param(10.0, "rate of /scene/markers in simulated time [Hz]: the samples at whole multiples "
                           "of 1 / rate_hz", "Hz", low=0.0, high=100.0, low_open=True,
                           rule="at most sample_rate_hz and dividing it into a whole number of samples")
    waves: bool = param(True, "draw the sea elevation at the hull points (sea/elevation)")
    sample_rate_hz: float = param(100.0, "rate of the graph's samples [Hz] (shared with the graph through /**)",
                                  "Hz", low=1.0, high=10_000.0)

    def check(self) -> None:
        """A rate of at most the sample rate, a whole number of samples apart."""
        if self.rate_hz > self.sample_rate_hz:
            raise ConfigError(f"rate_hz must be at most sample_rate_hz = {self.sample_rate_hz:g} Hz, "
                              f"got {self.rate_hz!r}")
        ratio = self.sample_rate_hz / self.rate_hz
        if abs(ratio - round(ratio)) > 1e-9 * ratio:
            raise ConfigError(f"rate_hz must divide sample_rate_hz = {self.sample_rate_hz:g} Hz into a whole number "
                              f"of samples (sample_rate_hz / n), got {self.rate_hz!r}")

    @property
    def sample_period_ns(self) -> int:
        """Time between two samples [ns]: sample k is at k times this (docs/time.md, "Samples")."""
        return round(NS_PER_S / self.sample_rate_hz)

    @property
    def period_ns(self) -> int:
        """Time between two scenes [ns]: a whole number of sample periods."""
        return self.sample_period_ns * round(self.sample_rate_hz / self.rate_hz)

    def due(self, t_ns: int) -> bool:
        """Whether the sample at ``t_ns`` [ns] gets a scene: its time is a whole multiple of the period."""
        return t_ns % self.period_ns == 0
