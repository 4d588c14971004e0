"""No core module imports rclpy or a message package: cores run (and are tested) without ROS.

The ROS adapters are the node modules of the manifest and the few modules that build messages,
declare parameters or spin nodes; every other module of the five packages is a core.
"""

import pkgutil
import subprocess
import sys

import pytest
from harness import ROOT

from shipvib_common.manifest import ALL_NODES

PACKAGES = ("shipvib_common", "shipvib_waves", "shipvib_ship", "shipvib_platform", "shipvib_control")
ADAPTERS = {
    *(node.node_class.partition(":")[0] for node in ALL_NODES),
    "shipvib_common.node_main",  # the nodes' main(): rclpy init, executor, shutdown
    "shipvib_common.parameters",  # ROS parameter declaration and descriptors
    "shipvib_common.qos",  # rclpy QoS profiles
    "shipvib_common.multiarray",  # std_msgs Float64MultiArray builders and parsers
    "shipvib_common.pose",  # geometry_msgs PoseStamped conversion, the legs' sensor_msgs JointState
    "shipvib_control.scene.messages",  # the scene's markers and inputs (visualization_msgs, geometry_msgs, std_msgs)
    "shipvib_control.bag.reader",  # parses bag messages with the multiarray helpers
    "shipvib_control.bag.stream",  # the same, sample by sample
    "shipvib_control.graph.inprocess",  # spins the nodes in one process
}


def modules() -> list[str]:
    found = []
    for package in PACKAGES:
        path = ROOT / "src" / package / package
        found += [m.name for m in pkgutil.walk_packages([str(path)], f"{package}.") if not m.ispkg]
    return sorted(found)


CORES = [m for m in modules() if m not in ADAPTERS]


def test_the_adapter_list_names_real_modules():
    assert ADAPTERS <= set(modules())
    assert "shipvib_control.graph.offline" in CORES and "shipvib_control.graph.launcher" in CORES


@pytest.mark.parametrize("module", CORES)
def test_a_core_module_imports_no_ros(module):
    code = (f"import sys, importlib; importlib.import_module({module!r}); "
            "bad = sorted(m for m in sys.modules if m.split('.')[0] in ('rclpy', 'rosidl_parser', 'rpyutils') "
            "or m.split('.')[0].endswith(('_msgs', '_interfaces'))); print(bad); sys.exit(bool(bad))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert result.returncode == 0, f"{module} pulls in {result.stdout.strip()} {result.stderr[-500:]}"


#: Which of the five packages each may import (docs/architecture.md "Packages and dependency direction").
ALLOWED = {
    "shipvib_common": {"shipvib_common"},
    "shipvib_waves": {"shipvib_common", "shipvib_waves"},
    "shipvib_ship": {"shipvib_common", "shipvib_ship"},
    "shipvib_platform": {"shipvib_common", "shipvib_platform"},
    "shipvib_control": set(PACKAGES),
}


@pytest.mark.parametrize("package", [p for p in PACKAGES if ALLOWED[p] != set(PACKAGES)])  # control may import all
def test_the_dependency_direction_holds_in_every_import_even_a_deferred_one(package):
    import ast

    found = {}
    for path in sorted((ROOT / "src" / package / package).rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else \
                [node.module or ""] if isinstance(node, ast.ImportFrom) and node.level == 0 else []
            for name in names:
                top = name.split(".")[0]
                if top in PACKAGES and top not in ALLOWED[package]:
                    found.setdefault(str(path.relative_to(ROOT)), []).append(name)
    assert not found, f"{package} imports what it must not: {found}"
