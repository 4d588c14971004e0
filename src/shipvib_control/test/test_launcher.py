"""The launcher's planning, without ROS: options -> parameters, checks, the run's files and commands."""

import math
from pathlib import Path

import pytest
import yaml

from shipvib_common.errors import ConfigError
from shipvib_common.manifest import GRAPH
from shipvib_control.graph import launcher
from shipvib_control.graph.configuration import check_param_files, config_of
from shipvib_waves.config import SeaConfig

PARAMS = Path(__file__).resolve().parents[3] / "ros2_ws" / "params"
OPTION = {o.flag: o for o in launcher.OPTIONS}
SPECS = launcher.declared_specs()


@pytest.fixture
def workspace(tmp_path):
    """A copy of the workspace's parameter files with an (empty) install, under tmp_path."""
    ws = tmp_path / "ros2_ws"
    (ws / "params").mkdir(parents=True)
    for f in PARAMS.glob("*.yaml"):
        (ws / "params" / f.name).write_text(f.read_text())
    (ws / "install").mkdir()
    (ws / "install" / "setup.sh").write_text("")
    return ws


def plan(workspace, *argv, environ=None):
    args = launcher.parse_args(["--workspace", str(workspace), *argv])
    return launcher.plan_run(args, environ=environ if environ is not None else {"PATH": "/nonexistent"})


def test_heading_in_degrees_becomes_direction_rad_checked_by_its_schema():
    assert launcher.option_value(OPTION["--heading"], "90", SPECS["direction_rad"]) == math.pi / 2
    with pytest.raises(ConfigError, match=r"^--heading '400' deg: direction_rad must be in \[-6.28319, 6.28319\] "
                                          r"rad, got 6.98"):
        launcher.option_value(OPTION["--heading"], "400", SPECS["direction_rad"])


@pytest.mark.parametrize(("flag", "text", "message"), [
    ("--hs", "four", "--hs 'four': must be a finite number"),
    ("--hs", "inf", "--hs 'inf': must be a finite number"),
    ("--seed", "1.5", "--seed '1.5': must be a whole number"),
    ("--spectrum", "", "--spectrum '': spectrum must be one of bretschneider"),
    ("--duration", "-5", "--duration '-5': duration_s must be in (0, 86400] s"),
    ("--point", "40 five 10", "--point '40 five 10': must be numbers apart by spaces"),
])
def test_a_bad_option_value_names_the_option_and_its_parameter(flag, text, message):
    with pytest.raises(ConfigError) as err:
        launcher.option_value(OPTION[flag], text, SPECS[OPTION[flag].parameter])
    assert str(err.value).startswith(message)


def test_a_point_on_board_is_three_numbers_for_the_ship_and_the_conditioner():
    assert launcher.option_value(OPTION["--point"], "40 5 10", SPECS["point_m"]) == (40.0, 5.0, 10.0)
    assert launcher.option_value(OPTION["--point"], "40,-5,10", SPECS["point_m"]) == (40.0, -5.0, 10.0)
    sections = launcher.override_sections({"point_m": (40.0, 5.0, 10.0)})
    assert set(sections) == {"ship_motion", "signal_conditioner"}


def test_overrides_go_to_the_section_of_every_node_that_declares_them():
    sections = launcher.override_sections({"sample_rate_hz": 50.0, "hs_m": 3.0, "bag_path": "b"})
    assert sections == {"recorder": {"bag_path": "b"},
                        "scene": {"sample_rate_hz": 50.0},
                        "hexapod_plant": {"sample_rate_hz": 50.0},
                        "signal_conditioner": {"sample_rate_hz": 50.0},
                        "wave_generator": {"hs_m": 3.0, "sample_rate_hz": 50.0}}
    with pytest.raises(ConfigError, match="no node of the graph declares gravty"):
        launcher.override_sections({"gravty": 0.0})


def test_a_plan_names_the_run_after_its_sea_and_writes_what_every_node_reads(workspace):
    p = plan(workspace, "--case", "2", "--level", "5", "--tp", "10", "--seed", "4", "--duration", "7")
    assert p.run_id.endswith("-bretschneider-hs3.25-tp10-h90-seed4")  # Bales 1983 level 5: Hs 3.25 m
    assert p.bag == workspace.parent / "bags" / p.run_id and not p.bag.exists()
    assert p.run_dir == workspace.parent / "log" / p.run_id
    names = [f.name for f in p.param_files]
    assert names == ["graph.yaml", "case2.yaml", "level.yaml", "overrides.yaml"]
    # what the nodes will read resolves to the options, whatever the case file said
    sea = config_of(check_param_files(p.param_files), SeaConfig)
    assert (sea.level, sea.tp_s, sea.seed, sea.resolve().hs_m) == (5, 10.0, 4, 3.25)
    overrides = yaml.safe_load((p.run_dir / "overrides.yaml").read_text())
    assert overrides["recorder"]["ros__parameters"]["bag_path"] == str(p.bag)
    assert overrides["recorder"]["ros__parameters"]["params_files"] == [str(f) for f in p.param_files]
    assert overrides["wave_generator"]["ros__parameters"]["run_id"] == p.run_id
    assert [argv[0].rsplit("/", 1)[-1] for _, argv in p.commands] == [n.executable for n in GRAPH]
    assert p.env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST" and p.env["ROS_LOG_DIR"] == str(p.run_dir / "ros")


def test_a_vessel_sets_ship_motions_hull_and_database_and_a_model_selects_the_ship(workspace):
    from shipvib_ship.config import ShipConfig
    from shipvib_ship.vessels import database_path, vessel

    run = plan(workspace, "--vessel", "cargo120", "--model", "bem", "--params", str(write_ship(workspace, kg_m=5.7)))
    assert [f.name for f in run.param_files] == ["graph.yaml", "case1.yaml", "vessel.yaml", "ship.yaml",
                                                 "overrides.yaml"]
    ship = config_of(check_param_files(run.param_files), ShipConfig)
    expected = ShipConfig(**{**vessel("cargo120").parameters(), "model": "bem", "kg_m": 5.7})  # --params wins
    assert ship == expected and ship.hydro_database == str(database_path("cargo120"))
    with pytest.raises(SystemExit):  # argparse: not a vessel of the catalogue
        plan(workspace, "--vessel", "titanic")
    with pytest.raises(ConfigError, match=r"^--model 'cfd': model must be one of waterplane, bem, rao"):
        plan(workspace, "--model", "cfd")
    # the database is read and checked against the ship before any node starts, and no run directory is left
    with pytest.raises(ConfigError, match=r"mass_kg = 3e\+06 kg differs from the database's mass"):
        plan(workspace, "--model", "bem", "--params", str(write_ship(workspace, mass_kg=3.0e6)))
    with pytest.raises(ConfigError, match=r"hydro_database: no such file '/nonexistent.nc'"):
        plan(workspace, "--model", "rao", "--params", str(write_ship(workspace, hydro_database="/nonexistent.nc")))
    assert [p.name for p in (workspace.parent / "log").iterdir()] == [run.run_dir.name]


def write_ship(workspace, **values) -> Path:
    path = workspace / "ship.yaml"
    path.write_text(yaml.safe_dump({"ship_motion": {"ros__parameters": values}}))
    return path


def test_ros2_run_is_used_when_there_is_one(workspace, tmp_path):
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    (bin_dir / "ros2").write_text("#!/bin/sh\n")
    (bin_dir / "ros2").chmod(0o755)
    p = plan(workspace, environ={"PATH": str(bin_dir)})
    assert [argv[:4] for _, argv in p.commands] == [["ros2", "run", n.package, n.executable] for n in GRAPH]


@pytest.mark.parametrize(("argv", "environ", "message"), [
    (["--case", "9"], {}, "--case must be one of 1, 2, got '9'"),
    (["--params", "/no/such.yaml"], {}, "--params: no such file: /no/such.yaml"),
    (["--hs", "29", "--tp", "4"], {}, "hs_m must give a steepness"),
    ([], {"ROS_DOMAIN_ID": "300"}, "ROS_DOMAIN_ID must be a whole number in [0, 232], got '300'"),
    ([], {"ROS_DOMAIN_ID": "abc"}, "ROS_DOMAIN_ID must be a whole number in [0, 232], got 'abc'"),
])
def test_a_refused_plan_starts_nothing(workspace, argv, environ, message):
    with pytest.raises(ConfigError) as err:
        plan(workspace, *argv, environ={"PATH": "/nonexistent", **environ})
    assert message in str(err.value)
    assert not (workspace.parent / "bags").exists() and not (workspace.parent / "log").exists()


def test_an_existing_bag_is_refused(workspace, tmp_path):
    with pytest.raises(ConfigError, match="exists already"):
        plan(workspace, "--bag", str(tmp_path))


def test_a_workspace_without_an_install_is_refused(workspace):
    (workspace / "install" / "setup.sh").unlink()
    with pytest.raises(ConfigError, match="run 'make build' first"):
        plan(workspace)


def test_the_stop_grace_time_is_a_number_of_seconds():
    assert launcher.grace_seconds({}) == 20.0 and launcher.grace_seconds({"SHIPVIB_STOP_GRACE_S": "2.5"}) == 2.5
    with pytest.raises(ConfigError, match="SHIPVIB_STOP_GRACE_S must be a number of seconds >= 0, got 'soon'"):
        launcher.grace_seconds({"SHIPVIB_STOP_GRACE_S": "soon"})


def test_the_point_option_sets_the_ship_and_the_conditioner_and_the_report_names_it(workspace, capsys):
    from shipvib_control.graph import offline

    p = plan(workspace, "--point", "40 5 10", "--duration", "2")
    overrides = yaml.safe_load((p.run_dir / "overrides.yaml").read_text())
    for node in ("ship_motion", "signal_conditioner"):
        assert overrides[node]["ros__parameters"]["point_m"] == [40.0, 5.0, 10.0]
    assert offline.main([str(f) for f in p.param_files]) == 0
    assert "point on board: x 40 y 5 z 10 m from the CG (body FLU)" in capsys.readouterr().out


def test_a_replay_ends_at_the_bag_s_last_stamp_and_refuses_a_longer_duration(workspace, tmp_path):
    # the conditioner parks at the run's end: a replay's duration_s is the played span of the bag (2 s here,
    # 201 poses at 100 Hz), set for the player and the conditioner alike (run-wide), --duration at most that
    from pose_bag import write_pose_bag

    from shipvib_control.graph.configuration import RUN_WIDE

    bag = write_pose_bag(tmp_path / "bag", 201)
    replay = plan(workspace, "--replay", str(bag), "--log-dir", str(tmp_path / "log"))
    durations = {node: c.duration_s for node, configs in replay.configs.items() for c in configs
                 if hasattr(c, "duration_s")}
    assert "duration_s" in RUN_WIDE and durations == {"signal_conditioner": 2.0, "hexapod_plant": 2.0, "player": 2.0}
    shorter = plan(workspace, "--replay", str(bag), "--duration", "1.5", "--log-dir", str(tmp_path / "log"))
    assert {c.duration_s for configs in shorter.configs.values() for c in configs if hasattr(c, "duration_s")} == {1.5}
    with pytest.raises(ConfigError, match=r"^--duration 3: a replay is at most the bag's 2 s$"):
        plan(workspace, "--replay", str(bag), "--duration", "3", "--log-dir", str(tmp_path / "log"))


def _free_port():
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_view_adds_the_live_view_before_the_node_that_paces_the_run_and_prints_its_address(workspace, capsys):
    from shipvib_common.manifest import LIVE_VIEW, with_live_view

    port = _free_port()
    p = plan(workspace, "--view", "--view-port", str(port), "--duration", "2")
    assert p.graph == with_live_view(GRAPH) and LIVE_VIEW in p.graph
    assert [name for name, _ in p.commands][-2:] == ["shipvib_control/live_view", "shipvib_waves/wave_generator"]
    overrides = yaml.safe_load((p.run_dir / "overrides.yaml").read_text())
    assert overrides["live_view"]["ros__parameters"]["port"] == port
    assert overrides["recorder"]["ros__parameters"]["nodes"][-2:] == ["live_view", "wave_generator"]
    launcher.print_plan(p)
    assert f"live view: ws://127.0.0.1:{port} (open it in Foxglove: Open connection -> Foxglove WebSocket)\n" \
        in capsys.readouterr().out
    off = plan(workspace, "--view", "0")
    assert off.graph == GRAPH and off.view_url == ""


def test_view_port_needs_view_and_a_free_port_and_a_replay_takes_the_view_too(workspace, tmp_path):
    import socket

    from pose_bag import write_pose_bag

    from shipvib_common.manifest import PLAYER, REPLAY_GRAPH, with_live_view

    with pytest.raises(ConfigError, match=r"^--view-port: only with --view"):
        plan(workspace, "--view-port", "9000")
    with pytest.raises(ConfigError, match=r"^--view-port '80': port must be an integer in \[1024, 65535\]"):
        plan(workspace, "--view", "--view-port", "80")
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        with pytest.raises(ConfigError, match=rf"^--view: the live view cannot listen on 127.0.0.1:{port} "):
            plan(workspace, "--view", "--view-port", str(port))
    assert not (workspace.parent / "log").exists()  # refused before the run had a directory
    bag = write_pose_bag(tmp_path / "bag", 11)
    replay = plan(workspace, "--replay", str(bag), "--view", "--view-port", str(_free_port()),
                  "--log-dir", str(tmp_path / "log"))
    assert replay.graph == with_live_view(REPLAY_GRAPH) and replay.graph[-1] is PLAYER


def test_print_commands_does_not_look_at_the_live_view_s_port(workspace, capsys):
    import socket

    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        argv = ["--workspace", str(workspace), "--view", "--view-port", str(port)]
        assert launcher.main([*argv, "--print-commands"]) == launcher.EXIT_OK
        assert f"live view: ws://127.0.0.1:{port} " in capsys.readouterr().out
        with pytest.raises(ConfigError, match=rf"^--view: the live view cannot listen on 127.0.0.1:{port} "):
            plan(workspace, *argv[2:])  # a run is refused


def test_the_live_view_s_exit_is_reported_and_the_run_goes_on_to_its_own_status(tmp_path, capsys):
    import os
    import sys

    from shipvib_common.manifest import LIVE_VIEW, with_live_view

    graph = with_live_view(GRAPH)
    pid_file = tmp_path / "view.pid"
    view = [sys.executable, "-c", f"import os; open({str(pid_file)!r} + '.new', 'w').write(str(os.getpid())); "
            f"os.replace({str(pid_file)!r} + '.new', {str(pid_file)!r}); raise SystemExit(2)"]
    # the recorder closes the bag (status 0) once the view has exited: the supervisor sees both exits
    recorder = [sys.executable, "-c", f"""import os, time
while not os.path.exists({str(pid_file)!r}):
    time.sleep(0.01)
stat = f"/proc/{{open({str(pid_file)!r}).read()}}/stat"
def running():
    try:
        with open(stat) as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:  # reaped already
        return False
while running():
    time.sleep(0.01)
"""]
    sleeper = [sys.executable, "-c", "import time; time.sleep(60)"]
    commands = [(f"{n.package}/{n.executable}", view if n is LIVE_VIEW else recorder if n.ends_run else sleeper)
                for n in graph]
    run = launcher.RunPlan("run", tmp_path / "bag", tmp_path, [], {}, commands, dict(os.environ), graph)
    assert launcher.supervise(run, graph, grace_s=10) == launcher.EXIT_OK
    err = capsys.readouterr().err
    assert "shipvib-run: shipvib_control/live_view exited (status 2); it is optional: the run goes on without it" \
        in err
    assert "before the run was complete" not in err
