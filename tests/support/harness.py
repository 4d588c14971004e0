"""Shared pieces of the graph-level tests: paths, parameter overrides, the in-process graph."""

from __future__ import annotations

from pathlib import Path

from shipvib_common.param_files import param_file_text
from shipvib_control.graph.inprocess import run_graph_in_process
from shipvib_control.graph.launcher import override_sections

__all__ = ["PARAMS", "ROOT", "latched_messages", "raw_messages", "run_graph_in_process", "write_overrides"]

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


def latched_messages(context, node, topic: str, msg_type) -> list:
    """What a subscriber that joins after ``node`` published once on the latched ``topic`` receives.

    Spins ``node`` and the late subscriber until the message is in (each spin returns as soon as a message
    is handled; at most 10 s).
    """
    from rclpy.experimental import EventsExecutor
    from rclpy.node import Node

    from shipvib_common.qos import LATCHED_QOS

    late = Node("late_subscriber", context=context)
    got: list = []
    late.create_subscription(msg_type, topic, got.append, LATCHED_QOS)
    executor = EventsExecutor(context=context)
    try:
        for n in (node, late):
            executor.add_node(n)
        for _ in range(100):
            if got:
                break
            executor.spin_once(timeout_sec=0.1)
    finally:
        executor.shutdown()
        late.destroy_node()
    return got
