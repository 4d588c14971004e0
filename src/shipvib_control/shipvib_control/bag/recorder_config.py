"""Parameters of the recorder node (kept apart from the node so that the checker needs no rclpy)."""

from __future__ import annotations

import dataclasses

from shipvib_common import contract
from shipvib_common.errors import ConfigError
from shipvib_common.schema import Config, param


@dataclasses.dataclass(frozen=True)
class RecorderConfig(Config):
    """Parameters of the recorder node."""

    bag_path: str = param("", "bag directory to create; empty: bags/run-<UTC time>")
    params_files: tuple = param((), "the run's parameter files, stored in the bag")
    record_topics: tuple = param((), "topics to record (empty: every topic of the contract that a node publishes); "
                          "the launcher sets the outputs of the graph's nodes")
    nodes: tuple = param((), "the nodes of the run (empty: the whole graph of the manifest), whose parameters "
                         "the bag stores")
    sea: str = param("", "what drives the run, in one line, for the bag's metadata (empty: the wave "
                     "generator's sea)")
    idle_timeout_s: float = param(10.0, "after run_complete: wall time to wait for missing samples [s]", "s",
                                  low=0.0, high=3600.0, low_open=True)

    def check(self) -> None:
        """Only topics of the contract can be recorded (the bag needs their types), none the recorder writes itself."""
        unknown = [t for t in self.record_topics if t not in contract.TOPIC_TYPES]
        if unknown:
            raise ConfigError(f"record_topics must be topics of the contract ({', '.join(contract.TOPIC_TYPES)}), "
                              f"got {unknown[0]!r}")
        own = [t for t in self.record_topics if t in contract.SYNTHESISED_TOPICS]
        if own:
            raise ConfigError(f"record_topics: {own[0]} is written by the recorder itself (as are "
                              f"{', '.join(contract.SYNTHESISED_TOPICS)}); no node publishes it, leave it out")
