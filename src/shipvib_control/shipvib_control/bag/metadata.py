"""A bag's rosbag2 metadata, read without rosbags or ROS (the launcher reads it before anything runs)."""

from __future__ import annotations

from pathlib import Path

import yaml

from shipvib_common.errors import ConfigError


def custom_data(bag: Path) -> dict[str, str]:
    """The bag's ``custom_data`` (rosbag2 metadata, version 9); ConfigError if it has no readable metadata."""
    try:
        info = yaml.safe_load((Path(bag) / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    except (OSError, yaml.YAMLError, KeyError, TypeError) as err:
        raise ConfigError(f"{bag}: not a rosbag2 bag with readable metadata: {err}") from None
    return info.get("custom_data") or {}
