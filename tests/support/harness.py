"""Shared pieces of the graph-level tests: paths, parameter overrides, the in-process graph."""

from __future__ import annotations

from pathlib import Path

from shipvib_common.param_files import param_file_text
from shipvib_control.graph.inprocess import run_graph_in_process
from shipvib_control.graph.launcher import override_sections

__all__ = ["PARAMS", "ROOT", "raw_messages", "run_graph_in_process", "write_overrides"]

ROOT = Path(__file__).resolve().parents[2]
PARAMS = ROOT / "ros2_ws" / "params"


def write_overrides(path: Path, **values) -> Path:
    """A ROS 2 parameter file that sets each of ``values`` in the section of every node that declares it.

    The same sections as the launcher writes for its options (a node's own section wins over
    ``/**`` whatever the file order).
    """
    path.write_text(param_file_text(override_sections(values)))
    return path


def raw_messages(bag: Path, topics) -> dict[str, list[tuple[int, bytes]]]:
    """Bag time and CDR bytes of every message of each topic (byte-for-byte comparisons of bags)."""
    from rosbags.rosbag2 import Reader

    out = {t: [] for t in topics}
    with Reader(bag) as reader:
        for conn, t_ns, data in reader.messages([c for c in reader.connections if c.topic in out]):
            out[conn.topic].append((t_ns, bytes(data)))
    return out
