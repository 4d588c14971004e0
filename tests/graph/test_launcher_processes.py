"""The workspace as a user drives it: ros2_ws/run_graph.sh (shipvib-run) with one process per node."""

import os
import shlex
import signal
import subprocess
import sys

import pytest
from harness import ROOT, raw_messages
from rosbags.rosbag2 import Reader

from shipvib_common import contract
from shipvib_common.manifest import GRAPH
from shipvib_control.graph.domain import free_domain

pytestmark = pytest.mark.integration

TOOLS = {"shipvib_waves": ["shipvib-waves"],
         "shipvib_control": ["shipvib-report", "shipvib-offline", "shipvib-run", "shipvib-play", "shipvib-motion"]}
EXECUTABLES = {node.package: [] for node in GRAPH}
for node in GRAPH:
    EXECUTABLES[node.package].append(node.executable)
for pkg, tools in TOOLS.items():
    EXECUTABLES[pkg] += tools
SCRIPT = ROOT / "ros2_ws" / "run_graph.sh"


@pytest.fixture
def built(installed):
    """The colcon install (see conftest.py)."""
    return installed


def script_env(offset: int) -> dict:
    env = dict(os.environ)
    env["ROS_DOMAIN_ID"] = str(free_domain(51, 50, os.getpid() + offset))  # 51..100: apart from conftest's 1..50
    env["PATH"] = os.path.dirname(sys.executable) + os.pathsep + env["PATH"]
    return env


def run_script(args: list[str], tmp_path, env: dict | None = None, timeout: float = 300) -> subprocess.CompletedProcess:
    """run_graph.sh with the runs' directories under the test's tmp_path."""
    return subprocess.run([str(SCRIPT), "--log-dir", str(tmp_path / "log"), *args], cwd=ROOT,
                          env=env if env is not None else script_env(0), capture_output=True, text=True,
                          timeout=timeout)


def test_make_build_installs_every_node_where_ros2_run_looks(built):
    for pkg, exes in EXECUTABLES.items():
        for exe in exes:
            path = built / pkg / "lib" / pkg / exe
            assert path.is_file() and os.access(path, os.X_OK), path
        assert (built / pkg / "share" / "ament_index" / "resource_index" / "packages" / pkg).is_file()
        assert (built / pkg / "share" / pkg / "package.xml").is_file()


def test_run_script_records_a_bag_and_reports(built, tmp_path):
    bag = tmp_path / "bag"
    result = run_script(["--case", "2", "--duration", "2", "--seed", "3", "--bag", str(bag), "--report"], tmp_path,
                        script_env(1))
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    assert f"bag: {bag}" in result.stdout
    # the sea actually used is echoed at the start and in the report
    sea = "sea: bretschneider, Hs 5 m, Tp 22.5 s, heading 90 deg, long-crested, seed 3"
    assert result.stdout.count(sea) == 2, result.stdout
    assert "position error" in result.stdout and "orientation error" in result.stdout
    with Reader(bag) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
    assert all(counts[t] == 201 for t in contract.PER_SAMPLE_TOPICS), counts


def test_the_default_bag_is_named_for_the_sea_that_ran(built, tmp_path):
    # --print-commands: the plan (run id, bag, per-node commands) without starting anything
    env = script_env(8)
    result = run_script(["--level", "4", "--heading", "135", "--print-commands"], tmp_path, env)
    assert result.returncode == 0, result.stderr
    (run_line,) = [line for line in result.stdout.splitlines() if line.startswith("run ")]
    assert run_line.endswith("-bretschneider-hs1.88-tp8.8-h135-seed1"), run_line  # Bales 1983 level 4
    commands = [shlex.split(line) for line in result.stdout.splitlines() if line.startswith("  ")]
    # `ros2 run PKG EXE` with a ROS 2 install on PATH, the install executable without one
    executables = [c[3] if c[0] == "ros2" else c[0].rsplit("/", 1)[-1] for c in commands]
    assert executables == [node.executable for node in GRAPH]
    assert all(c[c.index("--ros-args") + 1] == "--params-file" for c in commands)
    assert f"domain {env['ROS_DOMAIN_ID']} " in result.stdout
    assert node_processes(env["ROS_DOMAIN_ID"]) == {}  # nothing was started


def test_realtime_run_across_processes_is_paced_and_lossless(built, tmp_path):
    bag = tmp_path / "bag"
    result = run_script(["--mode", "realtime", "--duration", "2", "--bag", str(bag)], tmp_path, script_env(7), 120)
    assert result.returncode == 0, result.stderr[-3000:]
    assert "realtime: the graph answered sample 0" in result.stderr
    with Reader(bag) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
    assert all(counts[t] == 201 for t in contract.PER_SAMPLE_TOPICS), counts


def test_bad_parameter_is_refused_by_name_before_any_node_starts(built, tmp_path):
    result = run_script(["--hs", "-1", "--duration", "2", "--bag", str(tmp_path / "bag")], tmp_path, script_env(2))
    assert result.returncode == 2
    assert "--hs '-1': hs_m must be 0 (from level) or in (0, 30] m, got -1.0" in result.stderr
    assert not (tmp_path / "bag").exists() and not (tmp_path / "log").exists()


def test_a_node_that_refuses_its_parameter_stops_the_run_without_a_hang(built, tmp_path):
    env = script_env(5)
    result = run_script(["--duration", "2", "--bag", "/proc/no-such-dir/bag"], tmp_path, env, 120)
    assert result.returncode == 1
    assert "bag_path: cannot create the bag /proc/no-such-dir/bag" in result.stderr
    assert "shipvib_control/recorder exited with status 2" in result.stderr
    assert node_processes(env["ROS_DOMAIN_ID"]) == {}


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--case", "7"], "--case must be one of 1, 2, got '7'"),
        (["--hs", "four"], "--hs 'four': must be a finite number"),
        (["--heading", "400"], "--heading '400' deg: direction_rad must be in [-6.28319, 6.28319] rad, got 6.98"),
        (["--spectrum", "jonswap: {x"], "--spectrum 'jonswap: {x': spectrum must be one of bretschneider"),
        (["--seed", "1.5"], "--seed '1.5': must be a whole number"),
        (["--speed", "3"], "unrecognized arguments: --speed 3"),
        (["--params", "/no/such/file.yaml"], "--params: no such file: /no/such/file.yaml"),
    ],
)
def test_bad_option_is_refused_before_any_node_starts(built, tmp_path, args, message):
    result = run_script(args, tmp_path, timeout=30)
    assert result.returncode == 2 and message in result.stderr, result.stderr
    assert not (tmp_path / "log").exists()


def start_long_run(bag, env: dict) -> subprocess.Popen:
    """Start an hour-long run in its own process group; return once the wave generator and the recorder are under way.

    (A node stopped while it is still importing its modules dies at once, before it has made anything.)
    """
    proc = subprocess.Popen(
        [str(SCRIPT), "--duration", "3600", "--bag", str(bag), "--log-dir", str(bag.parent / "log")],
        cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True,
    )
    under_way = {"wave generator": False, "recorder": False}
    for line in proc.stdout:
        under_way["wave generator"] |= "[wave_generator]" in line and "lockstep" in line
        under_way["recorder"] |= "[recorder]" in line and "recording to" in line
        if all(under_way.values()):
            break
    return proc


def interrupt(proc: subprocess.Popen, signum: int = signal.SIGINT) -> tuple[int, str]:
    """Send what a terminal sends the foreground process group (Ctrl-C: SIGINT); return exit code and output."""
    try:
        os.killpg(proc.pid, signum)
        out, _ = proc.communicate(timeout=90)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    return proc.returncode, out


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGHUP], ids=["ctrl-c", "hang-up"])
def test_ctrl_c_or_a_closed_terminal_stops_every_node_and_closes_the_bag(built, tmp_path, signum):
    bag = tmp_path / "bag"
    env = script_env(3)
    code, out = interrupt(start_long_run(bag, env), signum)
    assert code == 130, out
    assert "killing it" not in out, out  # every node stopped on its own
    assert_stopped_with_the_bag_closed(out, bag, env)


def test_a_node_that_ignores_sigterm_is_killed_and_named(built, tmp_path):
    bag = tmp_path / "bag"
    env = script_env(4) | {"SHIPVIB_STOP_GRACE_S": "2"}
    proc = start_long_run(bag, env)
    (ship,) = [pid for pid, cmd in node_processes(env["ROS_DOMAIN_ID"]).items() if b"ship_motion" in cmd]
    os.kill(ship, signal.SIGSTOP)  # a stopped process cannot act on SIGTERM: a stand-in for a hung node
    code, out = interrupt(proc)
    assert code == 130, out
    assert "shipvib_ship/ship_motion still running 2 s after SIGTERM; killing it" in out
    assert_stopped_with_the_bag_closed(out, bag, env)


def assert_stopped_with_the_bag_closed(out: str, bag, env: dict) -> None:
    assert f"bag: {bag}" in out
    assert node_processes(env["ROS_DOMAIN_ID"]) == {}, "nodes still running after Ctrl-C"
    assert (bag / "metadata.yaml").is_file()  # written when the bag is closed
    with Reader(bag) as reader:
        assert set(contract.PER_SAMPLE_TOPICS) <= {c.topic for c in reader.connections}


def node_processes(domain: str) -> dict[int, bytes]:
    """Command lines of the shipvib node processes running with this ROS_DOMAIN_ID, by pid."""
    found = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/cmdline", "rb") as f:
                cmdline = f.read()
            with open(f"/proc/{entry}/environ", "rb") as f:
                environ = f.read().split(b"\0")
        except OSError:
            continue
        node = b"ros2_ws/install" in cmdline and b"shipvib-run" not in cmdline
        if node and f"ROS_DOMAIN_ID={domain}".encode() in environ:
            found[int(entry)] = cmdline
    return found


def test_an_extra_parameter_file_with_a_typo_is_refused_naming_it(built, tmp_path):
    typo = tmp_path / "typo.yaml"
    typo.write_text("hexapod_plant:\n  ros__parameters:\n    gravty: 0.0\n")
    result = run_script(["--params", str(typo), "--bag", str(tmp_path / "bag")], tmp_path, script_env(6), 60)
    assert result.returncode == 2
    assert f"{typo}: hexapod_plant: unknown parameter 'gravty'; did you mean 'gravity_m_s2'?" in result.stderr
    assert not (tmp_path / "bag").exists()


def test_make_replay_re_drives_the_platform_from_a_run_bit_for_bit(built, tmp_path):
    # the run: one process per node; the replay: recorder, plant, conditioner and the player, each its own
    source = tmp_path / "source"
    result = run_script(["--case", "2", "--duration", "2", "--seed", "4", "--bag", str(source)], tmp_path,
                        script_env(9))
    assert result.returncode == 0, result.stderr[-3000:]
    replayed = tmp_path / "replayed"
    result = run_script(["--replay", str(source), "--bag", str(replayed), "--report"], tmp_path, script_env(10))
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    assert f"bag: {replayed}" in result.stdout and "position error" in result.stdout
    assert "sea: replay of source: bretschneider, Hs 5 m, Tp 22.5 s, heading 90 deg" in result.stdout
    topics = (contract.PLATFORM_REFERENCE, contract.LEG_SETPOINTS, contract.PLATFORM_POSE, contract.LEG_STATE,
              contract.SHIP_POSE, contract.CLOCK)
    expected, got = raw_messages(source, topics), raw_messages(replayed, topics)
    for topic in topics:
        assert len(expected[topic]) == 201 and got[topic] == expected[topic], topic


def test_make_run_motion_imports_a_measured_record_and_drives_the_platform(built, tmp_path):
    record = ROOT / "examples" / "mru_record.csv"
    bag = tmp_path / "bag"
    result = run_script(["--motion", str(record), "--convention", "ned-frd", "--angles", "deg", "--bag", str(bag)],
                        tmp_path, script_env(11))
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    assert "sea: replay of mru_record-" in result.stdout and "measured motion record mru_record.csv" in result.stdout
    imported = next((tmp_path / "log" / "imports").iterdir())
    with Reader(imported) as source, Reader(bag) as replayed:
        n = {c.topic: c.msgcount for c in source.connections}[contract.SHIP_POSE]
        counts = {c.topic: c.msgcount for c in replayed.connections}
    assert n > 1 and all(counts[t] == n for t in (contract.SHIP_POSE, contract.PLATFORM_POSE, contract.LEG_STATE))
