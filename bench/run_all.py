"""Run every benchmark of bench/ (``make bench``); each prints its side-by-side ratios."""

import runpy
from pathlib import Path

HERE = Path(__file__).resolve().parent

for script in ("bench_waves.py", "bench_plant.py", "bench_graph.py", "bench_ship_models.py", "bench_scene.py",
               "bench_replay.py", "bench_import.py"):
    print(f"== {script}")
    runpy.run_path(str(HERE / script), run_name="__main__")
