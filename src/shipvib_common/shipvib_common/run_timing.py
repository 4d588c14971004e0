"""How a run goes in time: its pacing (``mode``) and its length (``duration_s``), declared once.

The wave generator (or the player) paces the run and ends it after its samples; the signal
conditioner parks the platform at the last one; the plant watches for lost set-points in
realtime mode and knows the last sample is no loss. All take these parameters from the ``/**``
section of the parameter files, so they agree on them (docs/time.md).
"""

from __future__ import annotations

import math
from typing import Any

from shipvib_common.schema import param

MODES = ("lockstep", "realtime")


def mode_param() -> Any:
    """The ``mode`` field, declared once for every configuration that takes it."""
    return param("lockstep", "lockstep (sim time, lossless, as fast as it goes) or realtime (wall-paced) "
                 "(shared through /**)", choices=MODES)


def realtime_factor_param() -> Any:
    """The ``realtime_factor`` field, declared once for every configuration that takes it."""
    return param(1.0, "realtime mode: simulated seconds per wall second [-] (shared through /**)", low=0.01,
                 high=100.0)


def duration_param() -> Any:
    """The ``duration_s`` field, declared once for every configuration that takes it."""
    return param(300.0, "simulated duration of the run [s] (shared through /**)", "s", low=0.0, high=86_400.0,
                 low_open=True, rule="at least 1 sample period")


def sample_count(duration_s: float, sample_rate_hz: float) -> int:
    """Samples of a run, t_k = k / rate for k = 0 .. n - 1: from 0 up to ``duration_s``, never past it.

    Both ends are samples when ``duration_s`` is a whole number of periods.
    """
    return math.floor(duration_s * sample_rate_hz + 1e-6) + 1  # 1e-6: decimal round-off


def last_sample_s(duration_s: float, sample_rate_hz: float) -> float:
    """Time of a run's last sample after its first [s]."""
    return (sample_count(duration_s, sample_rate_hz) - 1) / sample_rate_hz
