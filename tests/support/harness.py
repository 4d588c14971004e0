"""Shared pieces of the graph-level tests: paths, parameter overrides, the in-process graph."""

from __future__ import annotations

from pathlib import Path

from shipvib_common.param_files import param_file_text
from shipvib_control.graph.inprocess import run_graph_in_process
from shipvib_control.graph.launcher import override_sections

__all__ = ["PARAMS", "ROOT", "run_graph_in_process", "write_overrides"]

ROOT = Path(__file__).resolve().parents[2]
PARAMS = ROOT / "ros2_ws" / "params"


def write_overrides(path: Path, **values) -> Path:
    """A ROS 2 parameter file that sets each of ``values`` in the section of every node that declares it.

    The same sections as the launcher writes for its options (a node's own section wins over
    ``/**`` whatever the file order).
    """
    path.write_text(param_file_text(override_sections(values)))
    return path
