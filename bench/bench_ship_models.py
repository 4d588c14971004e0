"""Ship-model benchmark: waterplane, bem and rao side by side, alone and in the whole lockstep graph.

For seed Case 1 and each ``model``: the ship core alone (SampledShip per 10 ms sample, CPU time), the
offline runner and the graph in one process (simulated seconds per wall second, start-up included: the
database's reading, about 0.5 s, is part of a run), and each against the waterplane model's figure measured
in the same run. The models take turns, ``ROUNDS`` times, and each figure is its best round (the machine is
shared: the best is the least disturbed). ``python bench/bench_ship_models.py [DURATION_S]``. No thresholds.
"""

from __future__ import annotations

import os
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "support"))
from shipvib_control.graph.domain import domain_environment  # noqa: E402

os.environ.update(domain_environment(dict(os.environ)))  # the launcher's choice of domain and discovery

from harness import PARAMS, write_overrides  # noqa: E402

from shipvib_control.graph.inprocess import run_graph_in_process  # noqa: E402
from shipvib_control.graph.offline import GraphConfig, run_offline  # noqa: E402
from shipvib_ship.excitation import SeaComponents  # noqa: E402
from shipvib_ship.models import build_ship_model, hull_points  # noqa: E402
from shipvib_ship.sampling import SampledShip  # noqa: E402
from shipvib_waves.synthesis import build_wave_field  # noqa: E402

MODELS = ("waterplane", "bem", "rao")
ROUNDS = 2


def ship_alone_us(config: GraphConfig) -> float:
    """CPU microseconds per sample of the ship model alone (the wave samples computed beforehand)."""
    field = build_wave_field(config.sea)
    ship = SampledShip(build_ship_model(config.ship, SeaComponents.from_rows(field.table())))
    x_m, y_m, _ = hull_points(config.ship)
    evaluator = field.point_evaluator(x_m, y_m)
    n = config.run.n_samples
    period = config.run.sample_period_ns
    waves = [evaluator.evaluate(k * period * 1e-9).copy() for k in range(n)]
    t0 = time.process_time()
    for k in range(n):
        ship.sample(k * period, waves[k])
        ship.point_motion()
    return (time.process_time() - t0) / n * 1e6


def main(duration_s: float = 20.0) -> dict:
    """Measure the three models for ``duration_s`` simulated seconds of seed Case 1."""
    results = {m: {"ship_us_per_sample": float("inf"), "offline_rtf": 0.0, "graph_rtf": 0.0} for m in MODELS}
    with tempfile.TemporaryDirectory() as tmp:
        for round_ in range(ROUNDS):
            for model in MODELS:
                files = [PARAMS / "graph.yaml", PARAMS / "case1.yaml",
                         write_overrides(Path(tmp) / f"{model}.yaml", duration_s=duration_s, model=model)]
                config = GraphConfig.from_param_files(files)
                best = results[model]
                best["ship_us_per_sample"] = min(best["ship_us_per_sample"], ship_alone_us(config))
                t0 = time.perf_counter()
                run_offline(config)
                best["offline_rtf"] = max(best["offline_rtf"], duration_s / (time.perf_counter() - t0))
                t0 = time.perf_counter()
                state = run_graph_in_process(files, Path(tmp) / f"bag-{model}-{round_}")
                best["graph_rtf"] = max(best["graph_rtf"], duration_s / (time.perf_counter() - t0))
                assert state["done"], f"the {model} graph run did not complete"
    base = results["waterplane"]
    for model, figures in results.items():
        print(f"  {model:10s} ship alone {figures['ship_us_per_sample']:7.1f} us/sample (CPU)   "
              f"offline {figures['offline_rtf']:6.2f}x   graph {figures['graph_rtf']:6.2f}x real time   "
              f"graph vs waterplane {figures['graph_rtf'] / base['graph_rtf']:.3f}")
    return results


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 20.0)
