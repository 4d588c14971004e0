"""Import benchmark: rows of an MRU record (CSV) imported and written to a bag per wall second (``shipvib-motion``).

``python bench/bench_import.py``; ``main()`` returns the results as a dict. A generated 1-hour 50 Hz ned-frd
record (180 000 rows, irregular by +-2 ms) is imported at 100 Hz, the whole command (read, parse, convert,
resample, write the bag) timed in wall time (``time.perf_counter``), as a user waits for it. Side by side: the
same count for reading and resampling alone (no bag), and the bag writing alone. No thresholds.
"""

from __future__ import annotations

import contextlib
import io
import tempfile
import time
from pathlib import Path

import numpy as np

from shipvib_control.motion import cli
from shipvib_control.motion.record import import_record

DURATION_S = 3600.0
RATE_HZ = 50.0


def record_text(duration_s: float = DURATION_S, rate_hz: float = RATE_HZ, seed: int = 1) -> str:
    """A ned-frd record in degrees: irregular times, roll/pitch/heave of a few periods, a heading through north."""
    rng = np.random.default_rng(seed)
    n = int(duration_s * rate_hz)
    t = np.arange(n) / rate_hz + rng.uniform(-0.002, 0.002, n)
    t[0] = 0.0
    rows = np.column_stack([
        1718000000.0 + t,
        4.0 * np.sin(2 * np.pi * t / 9.0), 1.5 * np.sin(2 * np.pi * t / 7.0 + 1.0),
        (358.0 + 3.0 * np.sin(2 * np.pi * t / 60.0)) % 360.0,
        0.3 * np.sin(2 * np.pi * t / 11.0), 0.2 * np.sin(2 * np.pi * t / 13.0), 1.1 * np.sin(2 * np.pi * t / 8.0),
    ])
    body = "\n".join(",".join(f"{v:.6f}" for v in row) for row in rows)
    return "# generated MRU record, ned-frd, degrees\nt,roll,pitch,yaw,surge,sway,heave\n" + body + "\n"


def main() -> dict:
    """Time the full import and its parts on the generated record; print them, return the results."""
    text = record_text()
    rows = text.count("\n") - 2
    with tempfile.TemporaryDirectory() as tmp:
        src = Path(tmp) / "mru_1h_50hz.csv"
        src.write_text(text)
        start = time.perf_counter()
        with contextlib.redirect_stdout(io.StringIO()):
            status = cli.main(["import", str(src), "--out", str(Path(tmp) / "bag")])
        full_s = time.perf_counter() - start
        assert status == 0, "the generated record did not import"
        bag_bytes = sum(f.stat().st_size for f in (Path(tmp) / "bag").iterdir())
        start = time.perf_counter()
        motion = import_record(src.read_text())
        core_s = time.perf_counter() - start
        start = time.perf_counter()
        cli.write_bag(Path(tmp) / "bag2", motion, {})
        write_s = time.perf_counter() - start
    results = {
        "rows": rows,
        "samples_written": motion.samples,
        "bag_mb": bag_bytes / 1e6,
        "import_wall_s": full_s,
        "import_rows_per_s": rows / full_s,
        "read_resample_rows_per_s": rows / core_s,
        "bag_write_samples_per_s": motion.samples / write_s,
        "bag_write_share_of_import": write_s / full_s,
    }
    for key, value in results.items():
        if key != "import_rows_per_s":
            print(f"  {key:28s} {value:.4g}" if isinstance(value, float) else f"  {key:28s} {value}")
    print(f"bench import_rows_per_s: {results['import_rows_per_s']:.0f} rows/s")
    return results


if __name__ == "__main__":
    main()
