"""The whole graph in one process: every node of the manifest on one EventsExecutor.

Same nodes, parameters and bag as the launcher (``shipvib-run``), without process start-up and
with intra-process wake-ups; used by the graph tests and ``bench/bench_graph.py``.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import rclpy
from rclpy.experimental import EventsExecutor

from shipvib_common.manifest import GRAPH, NodeSpec
from shipvib_common.param_files import param_file_text
from shipvib_control.graph.launcher import declared_specs, override_sections, recorder_parameters


def run_graph_in_process(param_files: list[Path], bag: Path, timeout_s: float = 300.0,
                         graph: tuple[NodeSpec, ...] = GRAPH) -> dict:
    """Spin every node of ``graph`` until the node that ends the run is done (or ``timeout_s`` of wall time).

    Returns the end state: whether the run completed, the node names, and for the graph's own
    nodes the messages per recorded topic, samples published, deadline misses, samples the
    conditioner limited, wall time from the first paced sample to the last.
    """
    with tempfile.TemporaryDirectory() as tmp:
        files = [*param_files, Path(tmp) / "run.yaml"]
        declared = declared_specs(graph)  # the recorder's run parameters, as the launcher writes them
        values = {k: v for k, v in recorder_parameters(graph, bag, files).items() if k in declared}
        files[-1].write_text(param_file_text(override_sections(values, graph)))
        args = ["--ros-args", *(a for f in files for a in ("--params-file", str(f)))]
        return _spin(args, timeout_s, graph)


def _spin(args: list[str], timeout_s: float, graph: tuple[NodeSpec, ...]) -> dict:
    context = rclpy.Context()
    rclpy.init(args=args, context=context)
    nodes = {}
    try:
        for spec in graph:
            nodes[spec.name] = spec.load_node_class()(context=context)
        executor = EventsExecutor(context=context)
        for node in nodes.values():
            executor.add_node(node)
        (end,) = [nodes[spec.name] for spec in graph if spec.ends_run]
        executor.spin_until_future_complete(end.done, timeout_sec=timeout_s)
        state = {"done": end.done.done(), "nodes": list(nodes)}
        if "recorder" in nodes:
            state["counts"] = dict(nodes["recorder"].sink.counts)
        if "wave_generator" in nodes:
            waves = nodes["wave_generator"]
            state.update(deadline_misses=waves.pacer.deadline_misses, published=waves.pacer.published,
                         paced_wall_s=waves.paced_wall_s)
        if "signal_conditioner" in nodes:
            state["limited"] = nodes["signal_conditioner"].core.limited_samples
        return state
    finally:
        for node in nodes.values():
            node.destroy_node()
        rclpy.try_shutdown(context=context)
