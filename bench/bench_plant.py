"""Plant benchmark: CPU time per 1 kHz control step of the hexapod plant (seed PID), and its real-time factor.

``python bench/bench_plant.py``; ``main()`` returns the results as a dict. CPU time
(``time.process_time``), not wall time: the machines are shared. No thresholds.
"""

from __future__ import annotations

import time

import numpy as np

from shipvib_platform.geometry import emotion_1500
from shipvib_platform.kinematics import inverse_kinematics
from shipvib_platform.plant import HexapodPlant


def main(samples: int = 2000) -> dict:
    """Drive the plant through ``samples`` 10 ms set-points of a heave-and-roll motion (10 control steps each)."""
    geometry = emotion_1500().geometry
    plant = HexapodPlant()
    t = np.arange(samples) * 0.01
    poses = np.stack([0 * t, 0 * t, geometry.neutral_height_m + 0.1 * np.sin(0.5 * t)], axis=1)
    rpy = np.stack([0.1 * np.sin(0.6 * t), 0 * t, 0 * t], axis=1)
    setpoints = inverse_kinematics(geometry, poses, rpy)
    plant.advance(setpoints[0], np.zeros(6), 0.01)  # compile or load the kernels outside the timing
    zeros = np.zeros(6)
    start = time.process_time()
    for legs in setpoints:
        plant.advance(legs, zeros, 0.01)
    cpu_s = time.process_time() - start
    steps = samples * 10
    results = {"control_steps": steps, "cpu_us_per_step": 1e6 * cpu_s / steps,
               "sim_s_per_cpu_s": samples * 0.01 / cpu_s}
    for key, value in results.items():
        print(f"  {key:28s} {value:.4g}" if isinstance(value, float) else f"  {key:28s} {value}")
    return results


if __name__ == "__main__":
    main()
