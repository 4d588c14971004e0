"""The refactor onto the graph manifest and the parameter schema changed no sample.

``data/samples_before_manifest.json`` holds SHA-256 digests of every per-sample signal of the
offline runner (which equals the graph bit for bit) for 20 s of seed Cases 1 and 2, computed
with the implementation before that refactor. Signals added since (the point on board) are not
pinned here. A change of the physics that is meant changes them: record the new digests with the
commit that makes it, and say why. Changed since: the platform's signals (platform pose, leg state),
when the plant became the realistic one (cylinder and rod legs, drive lag and limits, end stops,
RK4), and again by rounding (1e-16 m, 3e-11 N) when its kernels stopped allocating; the reference and
everything downstream of it when the conditioner engaged from and parked at the neutral pose and kept its
reference inside the envelope (the run is now 20 s long for the conditioner too: it parks at its end);
every signal upstream of the conditioner is still the one pinned before the refactor.
"""

import hashlib
import json
from pathlib import Path

import numpy as np
import pytest
from harness import PARAMS

from shipvib_control.graph.offline import GraphConfig, run_offline

DIGESTS = json.loads((Path(__file__).parent / "data" / "samples_before_manifest.json").read_text())


@pytest.mark.parametrize("case", [1, 2])
def test_every_sample_is_bit_for_bit_what_it_was(case):
    cfg = GraphConfig.from_param_files([PARAMS / "graph.yaml", PARAMS / f"case{case}.yaml"])
    record = run_offline(cfg.with_duration(20.0))
    signals = record.signals()
    pinned = DIGESTS[f"case{case}"]
    digests = {name: hashlib.sha256(np.ascontiguousarray(signals[name]).tobytes()).hexdigest() for name in pinned}
    assert digests == pinned
