"""No change of the code changed a sample of the seed's two cases that it did not mean to change.

``data/pinned_samples.npz`` holds, for 20 s of seed Cases 1 and 2, every per-sample signal of the
offline runner (which equals the graph bit for bit) at every 50th sample, the wave rows at three hull
points (the first, the middle and the last). They are compared within 1e-9 of each signal's largest
magnitude, not bit for bit: numpy's vectorised sine and cosine differ in the last bit between CPUs
(the digests of the same code differed between two machines of this project), and a pinned sample
must hold on every machine. A rounding difference stays far below 1e-9 here: every model of the chain is
stable, so it does not grow. Signals added since the pin (the point on board) are not pinned here.

History of the pinned values (a change of the physics that is meant changes them: record the new values
with ``python tests/contract/test_unchanged_samples.py record`` in the commit that makes it, and say why):
the digests of the implementation before the graph manifest, changed since for the platform's signals
(the realistic plant, and rounding of its kernels) and the reference and everything downstream (the
conditioner's engage and park, the envelope); then recorded as values from commit 2b47075 (nothing
upstream of the conditioner changed since the first pin) on an AMD EPYC machine.
"""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "support"))
from harness import PARAMS  # noqa: E402

from shipvib_control.graph.offline import GraphConfig, run_offline  # noqa: E402

PINNED = Path(__file__).parent / "data" / "pinned_samples.npz"
SIGNALS = ("t_ns", "waves", "ship_position_m", "ship_rpy_rad", "reference_position_m", "reference_rpy_rad",
           "setpoints_m", "platform_position_m", "platform_rpy_rad", "leg_state")
EVERY = 50
RELATIVE = 1e-9


def samples(case: int) -> dict[str, np.ndarray]:
    """The pinned signals of ``case``: every ``EVERY``-th sample of 20 s; the waves at three hull points."""
    cfg = GraphConfig.from_param_files([PARAMS / "graph.yaml", PARAMS / f"case{case}.yaml"])
    signals = run_offline(cfg.with_duration(20.0)).signals()
    out = {name: np.asarray(signals[name])[::EVERY] for name in SIGNALS}
    n_points = out["waves"].shape[-1]
    out["waves"] = out["waves"][..., [0, n_points // 2, n_points - 1]]
    return out


@pytest.mark.parametrize("case", [1, 2])
def test_every_pinned_sample_is_what_it_was(case):
    pinned = np.load(PINNED)
    got = samples(case)
    for name in SIGNALS:
        expected = pinned[f"case{case}/{name}"]
        assert got[name].shape == expected.shape, name
        scale = max(float(np.abs(expected).max()), 1e-300)
        np.testing.assert_allclose(got[name], expected, rtol=0, atol=RELATIVE * scale, err_msg=f"case {case}: {name}")


if __name__ == "__main__" and sys.argv[1:] == ["record"]:
    np.savez_compressed(PINNED, **{f"case{c}/{k}": v for c in (1, 2) for k, v in samples(c).items()})
    print(f"recorded {PINNED}")
