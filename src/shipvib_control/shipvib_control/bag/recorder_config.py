"""Parameters of the recorder node (kept apart from the node so that the checker needs no rclpy)."""

from __future__ import annotations

import dataclasses

from shipvib_common.schema import Config, param


@dataclasses.dataclass(frozen=True)
class RecorderConfig(Config):
    """Parameters of the recorder node."""

    bag_path: str = param("", "bag directory to create; empty: bags/run-<UTC time>")
    params_files: tuple = param((), "the run's parameter files, stored in the bag")
    idle_timeout_s: float = param(10.0, "after run_complete: wall time to wait for missing samples [s]", "s",
                                  low=0.0, high=3600.0, low_open=True)
