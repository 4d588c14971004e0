"""Replay benchmark: `make replay` of a 60 s bag, lockstep, one process per node.

Records 60 s of seed Case 1 with the launcher, replays its /ship/pose with ``--replay``, and prints
``bench replay_rtf: <value> x``: simulated seconds per wall second of the replay, from the launcher's
start to its exit (process start-up included), then the player's own figure (from the first sample
out) and the recording run's, side by side. Needs ``make build``. No thresholds.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "ros2_ws" / "run_graph.sh"
PACE = re.compile(r"complete: \d+ samples, ([\d.]+) s (?:simulated|of the bag) in ([\d.]+) s wall")


def run(args: list[str], log_dir: Path) -> tuple[float, float]:
    """Wall time [s] of one launcher run, and the simulated seconds per wall second of its paced part."""
    start = time.monotonic()
    result = subprocess.run([str(SCRIPT), "--log-dir", str(log_dir), *args], capture_output=True, text=True,
                            cwd=ROOT, env=dict(os.environ), timeout=900)
    wall_s = time.monotonic() - start
    if result.returncode != 0:
        sys.exit(f"bench_replay: {' '.join(args)} failed:\n{result.stderr[-2000:]}")
    sim_s, paced_s = (float(v) for v in PACE.search(result.stderr).groups())
    return wall_s, sim_s / paced_s


def main(duration_s: float = 60.0) -> dict:
    """Record ``duration_s`` of Case 1, replay it; print the figures."""
    with tempfile.TemporaryDirectory() as tmp:
        source = Path(tmp) / "source"
        run_wall_s, run_rate = run(["--duration", f"{duration_s:g}", "--bag", str(source)], Path(tmp) / "log")
        replay_wall_s, replay_rate = run(["--replay", str(source), "--bag", str(Path(tmp) / "replay")],
                                         Path(tmp) / "log")
    results = {"replay_rtf": duration_s / replay_wall_s, "replay_paced_rtf": replay_rate,
               "run_rtf": duration_s / run_wall_s, "run_paced_rtf": run_rate}
    print(f"bench replay_rtf: {results['replay_rtf']:.3g} x")
    print(f"  replay, from the first sample out: {replay_rate:.3g}x real time")
    print(f"  the recording run (the whole graph): {results['run_rtf']:.3g}x with start-up, {run_rate:.3g}x paced")
    return results


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 60.0)
