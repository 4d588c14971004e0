"""Run timing: how many samples, how far apart, and how they are paced (docs/time.md).

Sample k of a run is at ``t_k = k * sample_period_ns`` (integer nanoseconds, exact).
``lockstep`` publishes sample k + W once sample k has come back from the plant (and, with
``wait_for_recorder``, is in the bag), W = ``lockstep_window`` (sim time, as fast as the graph
goes, lossless, deterministic: every node computes from its ordered input stream alone, and at
most W samples are in flight on a link whose QoS keeps 100); ``realtime`` publishes on a wall
timer at ``sample_rate_hz * realtime_factor`` and counts the samples whose platform pose
was not back before the next tick (deadline misses).
"""

from __future__ import annotations

import dataclasses

from shipvib_common.errors import ConfigError
from shipvib_common.run_timing import duration_param, mode_param, realtime_factor_param, sample_count
from shipvib_common.schema import Config, param


@dataclasses.dataclass(frozen=True)
class RunConfig(Config):
    """Parameters of a run's time base (shared by every node through the /** parameter scope)."""

    mode: str = mode_param()
    sample_rate_hz: float = param(100.0, "samples per simulated second [Hz]", "Hz", low=1.0, high=10_000.0,
                                  rule="dividing 1 s into whole ns")
    duration_s: float = duration_param()
    realtime_factor: float = realtime_factor_param()
    lockstep_window: int = param(16, "lockstep: samples in flight through the graph (1: strict step by step; at most "
                                 "half the QoS depth of 100)", low=1, high=50)
    wait_for_recorder: bool = param(False, "start once the recorder latched /shipvib/recorder_ready; in lockstep, "
                                    "keep the window within what the recorder holds (/shipvib/recorded)")
    run_id: str = param("", "name of the run (set by the launcher), for the logs")

    def check(self) -> None:
        """A sample period of whole nanoseconds, and at least two samples."""
        period = 1e9 / self.sample_rate_hz
        if abs(period - round(period)) > 1e-6:
            raise ConfigError(f"sample_rate_hz must divide 1 s into whole nanoseconds, got {self.sample_rate_hz}")
        if self.n_samples < 2:
            raise ConfigError(
                f"duration_s must be at least one sample period, 1 / {self.sample_rate_hz:g} Hz, got {self.duration_s}"
            )

    @property
    def sample_period_ns(self) -> int:
        """Time between samples [ns]."""
        return round(1e9 / self.sample_rate_hz)

    @property
    def n_samples(self) -> int:
        """Samples of the run, t_k for k = 0 .. n_samples - 1: from 0 up to duration_s, never past it.

        Both ends are samples when duration_s is a whole number of periods.
        """
        return sample_count(self.duration_s, self.sample_rate_hz)

    def sample_time_ns(self, k: int) -> int:
        """Time of sample k [ns]."""
        return k * self.sample_period_ns


class Pacer:
    """Which samples of a run may go out, from what has come back (no ROS in here).

    Lockstep: at most ``window`` samples are in flight; a sample stops being in flight once
    its platform pose is back and, when the recorder paces the run, once the recorder holds
    it on every topic. Realtime: a tick whose previous sample is not back is a deadline miss.
    """

    def __init__(self, n_samples: int, window: int, paced_by_recorder: bool) -> None:
        self.n_samples = n_samples
        self.window = window
        self.published = 0  # samples sent
        self.returned = 0  # samples whose platform pose is back
        self.recorded = 0 if paced_by_recorder else n_samples  # samples the recorder holds
        self.deadline_misses = 0

    def due(self) -> int:
        """Lockstep: how many more samples may be published now."""
        completed = min(self.returned, self.recorded)
        return max(0, min(self.n_samples, completed + self.window) - self.published)

    def pose_back(self, k: int) -> None:
        """The platform pose of sample ``k`` is back (so are all before it: the links are ordered)."""
        self.returned = max(self.returned, k + 1)

    def recorder_holds(self, n: int) -> None:
        """The recorder holds the first ``n`` samples on every per-sample topic."""
        self.recorded = max(self.recorded, n)

    def tick(self) -> None:
        """Realtime: a wall-clock tick; counts a miss if the last published sample is not back."""
        if self.returned < self.published:
            self.deadline_misses += 1

    @property
    def all_published(self) -> bool:
        """Every sample of the run has been sent."""
        return self.published >= self.n_samples

    @property
    def all_back(self) -> bool:
        """Every sample of the run has come back from the plant."""
        return self.returned >= self.n_samples
