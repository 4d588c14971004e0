"""Graph tests across processes need the colcon install: built once per session if it is missing.

``make test`` builds it before pytest starts; this fixture only covers a bare ``pytest`` run.
"""

import subprocess

import pytest
from harness import PARAMS, ROOT, run_graph_in_process, write_overrides

from shipvib_common import contract

#: The shared recorded run: 2 s of seed Case 1 (seed 3), lockstep, the whole graph in one process.
RECORDED_RUN_S = 2.0


@pytest.fixture(scope="session")
def installed():
    """The colcon install of ros2_ws (built with ``make build`` if absent)."""
    install = ROOT / "ros2_ws" / "install"
    if not (install / "setup.sh").is_file():
        result = subprocess.run(["make", "build"], cwd=ROOT, capture_output=True, text=True, timeout=900)
        assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    return install


@pytest.fixture(scope="session")
def recorded_run(tmp_path_factory):
    """The bag of one short run of the whole graph, recorded once for every test that only reads it."""
    tmp = tmp_path_factory.mktemp("recorded_run")
    files = [PARAMS / "graph.yaml", PARAMS / "case1.yaml",
             write_overrides(tmp / "overrides.yaml", duration_s=RECORDED_RUN_S, seed=3)]
    state = run_graph_in_process(files, tmp / "bag", timeout_s=120.0)
    assert state["done"] and state["counts"][contract.PLATFORM_POSE] == round(RECORDED_RUN_S * 100) + 1
    return tmp / "bag"
