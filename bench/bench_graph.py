"""Graph benchmark: the lockstep graph in one process vs the offline runner, side by side.

Both compute the same samples (the graph test proves they are equal); the ratio is the
cost of the ROS layer. Prints simulated seconds per wall second for each and their ratio, and
the graph's speed without the scene node (one process: the scene's whole cost falls on the
graph's one core here, its worst case; in a launched run it has a process of its own).
``python bench/bench_graph.py [DURATION_S]``. No thresholds.
"""

from __future__ import annotations

import os
import sys
import tempfile
import time
from pathlib import Path

from shipvib_common.manifest import GRAPH
from shipvib_control.graph.domain import domain_environment

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "support"))
os.environ.update(domain_environment(dict(os.environ)))  # the launcher's choice of domain and discovery

from harness import PARAMS, write_overrides  # noqa: E402

from shipvib_control.graph.inprocess import run_graph_in_process  # noqa: E402
from shipvib_control.graph.offline import GraphConfig, run_offline  # noqa: E402


def main(duration_s: float = 30.0) -> dict:
    """Measure both paths for ``duration_s`` simulated seconds of seed Case 1."""
    with tempfile.TemporaryDirectory() as tmp:
        files = [PARAMS / "graph.yaml", PARAMS / "case1.yaml",
                 write_overrides(Path(tmp) / "o.yaml", duration_s=duration_s)]
        config = GraphConfig.from_param_files(files)
        t0 = time.perf_counter()
        run_offline(config)
        offline_s = time.perf_counter() - t0
        t0 = time.perf_counter()
        state = run_graph_in_process(files, Path(tmp) / "bag")
        graph_s = time.perf_counter() - t0
        t0 = time.perf_counter()
        sceneless = run_graph_in_process(files, Path(tmp) / "bag-sceneless",
                                         graph=tuple(n for n in GRAPH if n.name != "scene"))
        sceneless_s = time.perf_counter() - t0
    assert state["done"] and sceneless["done"], "graph run did not complete"
    results = {
        "simulated_s": duration_s,
        "samples": config.run.n_samples,
        "offline_sim_s_per_wall_s": duration_s / offline_s,
        "graph_sim_s_per_wall_s": duration_s / graph_s,
        "offline_over_graph_speed": graph_s / offline_s,
        "graph_without_scene_sim_s_per_wall_s": duration_s / sceneless_s,
        "scene_share_of_graph_time": 1.0 - sceneless_s / graph_s,
    }
    for key, value in results.items():
        print(f"  {key:28s} {value:.4g}" if isinstance(value, float) else f"  {key:28s} {value}")
    return results


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 30.0)
