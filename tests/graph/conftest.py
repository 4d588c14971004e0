"""Graph tests across processes need the colcon install: built once per session if it is missing.

``make test`` builds it before pytest starts; this fixture only covers a bare ``pytest`` run.
"""

import subprocess

import pytest
from harness import ROOT


@pytest.fixture(scope="session")
def installed():
    """The colcon install of ros2_ws (built with ``make build`` if absent)."""
    install = ROOT / "ros2_ws" / "install"
    if not (install / "setup.sh").is_file():
        result = subprocess.run(["make", "build"], cwd=ROOT, capture_output=True, text=True, timeout=900)
        assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    return install
