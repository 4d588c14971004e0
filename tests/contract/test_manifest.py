"""The graph manifest is the one list of nodes: launcher, harness, checker and docs derive from it."""

import dataclasses
import subprocess
import sys

import pytest
from harness import ROOT

from shipvib_common.errors import ConfigError
from shipvib_common.manifest import GRAPH, NodeSpec, node_name
from shipvib_control.graph import launcher
from shipvib_control.graph.configuration import check_param_files, node_parameters
from shipvib_control.graph.inprocess import run_graph_in_process
from shipvib_control.graph.parameter_docs import render

DUMMY = NodeSpec("dummy", "shipvib_control", "dummy", "dummy_node:DummyNode", ("dummy_node:DummyConfig",),
                 ends_run=True)
GRAPH_WITH_DUMMY = (*(dataclasses.replace(n, ends_run=False) for n in GRAPH), DUMMY)


def test_every_node_is_listed_once_and_takes_its_name_from_the_manifest():
    names = [n.name for n in GRAPH]
    assert len(set(names)) == len(names) and sum(n.ends_run for n in GRAPH) == 1
    for spec in GRAPH:
        assert node_name(spec.node_class.partition(":")[0]) == spec.name
        assert spec.config_classes(), spec.name


def test_reading_the_manifest_imports_no_ros():
    code = ("import sys; from shipvib_common.manifest import GRAPH; [n.config_classes() for n in GRAPH]; "
            "from shipvib_control.graph import configuration, launcher, offline; "
            "bad = sorted(m for m in sys.modules if m.split('.')[0] in ('rclpy', 'rosidl_parser') "
            "or m.split('.')[0].endswith('_msgs')); print(bad); sys.exit(bool(bad))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert result.returncode == 0, result.stdout + result.stderr


def test_a_dummy_entry_reaches_the_checker(tmp_path):
    good = tmp_path / "dummy.yaml"
    good.write_text("dummy:\n  ros__parameters:\n    dummy_gain: 1.5\n")
    configs = check_param_files([good], GRAPH_WITH_DUMMY)
    assert configs["dummy"][0].dummy_gain == 1.5
    assert "dummy_gain" in node_parameters(GRAPH_WITH_DUMMY)["dummy"]
    with pytest.raises(ConfigError, match="unknown node section 'dummy'"):
        check_param_files([good])  # the real graph has no such node
    bad = tmp_path / "bad.yaml"
    bad.write_text("dummy:\n  ros__parameters:\n    dummy_gian: 1.5\n")
    with pytest.raises(ConfigError, match="unknown parameter 'dummy_gian'; did you mean 'dummy_gain'"):
        check_param_files([bad], GRAPH_WITH_DUMMY)
    bad.write_text("dummy:\n  ros__parameters:\n    dummy_gain: 3.0\n")
    with pytest.raises(ConfigError, match=r"dummy: dummy_gain must be in \[0, 2\], got 3.0"):
        check_param_files([bad], GRAPH_WITH_DUMMY)


def test_a_dummy_entry_reaches_the_launcher(tmp_path):
    workspace = tmp_path / "ros2_ws"
    (workspace / "params").mkdir(parents=True)
    (workspace / "install").mkdir()
    (workspace / "install" / "setup.sh").write_text("")
    for name in ("graph.yaml", "case1.yaml"):
        (workspace / "params" / name).write_text((ROOT / "ros2_ws" / "params" / name).read_text())
    args = launcher.parse_args(["--workspace", str(workspace), "--print-commands"], GRAPH_WITH_DUMMY)
    plan = launcher.plan_run(args, GRAPH_WITH_DUMMY, environ={"PATH": "/nonexistent"})
    names = [name for name, _ in plan.commands]
    assert names[-1] == "shipvib_control/dummy" and len(names) == len(GRAPH) + 1
    dummy_argv = plan.commands[-1][1]
    assert dummy_argv[0] == str(workspace / "install" / "shipvib_control" / "lib" / "shipvib_control" / "dummy")
    assert dummy_argv[1:3] == ["--ros-args", "--params-file"]
    assert "dummy" in plan.configs


@pytest.mark.integration
def test_a_dummy_entry_reaches_the_in_process_harness(tmp_path):
    params = tmp_path / "dummy.yaml"
    params.write_text("dummy:\n  ros__parameters:\n    dummy_gain: 0.5\n")
    state = run_graph_in_process([params], tmp_path / "bag", timeout_s=10.0, graph=(DUMMY,))
    assert state["done"] and state["nodes"] == ["dummy"]


def test_a_dummy_entry_reaches_the_parameter_reference():
    text = render((*GRAPH_WITH_DUMMY, ))
    assert "## `dummy`" in text and "`dummy_gain`" in text and "a gain of the dummy node" in text
