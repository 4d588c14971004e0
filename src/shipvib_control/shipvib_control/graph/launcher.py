"""``shipvib-run``: start the graph of the manifest, one process per node, and supervise the run.

    shipvib-run [--case 1|2] [--level 0-9] [--vessel NAME] [--model waterplane|bem|rao]
                [--hs M] [--tp S] [--heading DEG] [--spectrum NAME] [--spreading NAME]
                [--duration S] [--seed N] [--mode lockstep|realtime]
                [--controller pid|feedforward] [--payload KG]
                [--replay BAG | --motion CSV [--convention ned-frd|enu-flu] [--angles deg|rad]]
                [--params FILE]... [--bag DIR] [--view [0|1]] [--view-port PORT] [--report]
                [--print-commands] [--workspace DIR] [--log-dir DIR]

Parameters come from the workspace's ``params/graph.yaml`` and ``params/case<N>.yaml``, then the
``--level`` reset (the level's own Hs and modal Tp replace the case's), the ``--vessel`` (its hull, mass
and database: ``shipvib_ship.vessels``), the ``--params`` files,
and last the options, each mapped to its parameter in :data:`OPTIONS` and written to a
parameter file in the run's directory, ``log/<run-id>/`` (the nodes' ROS logs go there too).
Everything is checked before any node starts (a bad value or a misspelt name: one line, exit
status 2). Each node is started as ``ros2 run <package> <executable>`` when ``ros2`` is on PATH
and as the colcon install executable (the file ``ros2 run`` would start) otherwise; the command
lines are printed first (``--print-commands`` prints them and stops).

The run ends when the recorder has closed the bag; a node that exits first stops the run (exit
status 1), and so does a recorder that closed the bag with samples missing (an optional node, the
live view, is the exception: its exit is reported in one line and the run goes on); Ctrl-C, SIGTERM or a
closed terminal stop every node with the bag closed (exit status 130). The bag's path is printed
in every case (``bag: <path>``; ``bag: none (...)`` if the run stopped before the recorder had
created it).

``--view`` adds the live view to the run's graph (``manifest.with_live_view``: a run or a replay):
a Foxglove WebSocket server on localhost (``ws://127.0.0.1:8765``; ``--view-port`` sets its
``port``) that shows the run as it goes; its address is printed with the commands. A port taken
refuses the run before any node starts (``--print-commands`` does not look).
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import shlex
import shutil
import socket
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import yaml

from shipvib_common import contract
from shipvib_common.constants import NS_PER_S
from shipvib_common.errors import ConfigError
from shipvib_common.manifest import GRAPH, LIVE_VIEW, PLAYER, REPLAY_GRAPH, NodeSpec, recorded_topics, with_live_view
from shipvib_common.param_files import param_file_text
from shipvib_common.schema import Spec, specs
from shipvib_control.bag.metadata import custom_data
from shipvib_control.bag.playback import Playback
from shipvib_control.graph.configuration import check_param_files, config_of, node_parameters
from shipvib_control.graph.domain import domain_environment
from shipvib_control.graph.supervisor import Supervisor
from shipvib_control.motion.record import ANGLE_UNITS, CONVENTIONS, DEFAULT_ANGLES, DEFAULT_CONVENTION
from shipvib_control.view.config import ViewConfig
from shipvib_ship.config import ShipConfig
from shipvib_ship.models import load_ship_database
from shipvib_ship.vessels import VESSELS, vessel
from shipvib_waves.config import SeaConfig

PROG = "shipvib-run"
#: Exit statuses: the run is over and the bag complete; a node failed or the bag lost samples; an
#: option or parameter was refused before any node started; stopped by a signal.
EXIT_OK, EXIT_FAILED, EXIT_REFUSED, EXIT_INTERRUPTED = 0, 1, 2, 130


@dataclasses.dataclass(frozen=True)
class Option:
    """A launcher option that sets one parameter: ``--flag VALUE`` -> ``parameter`` (after ``to_parameter``)."""

    flag: str
    parameter: str
    help: str
    make_variable: str = ""
    unit: str = ""  # unit of VALUE when it is not the parameter's own
    to_parameter: Callable[[Any], Any] | None = None


#: Every user-facing option that sets a parameter, in one table (make variables in the Makefile).
OPTIONS: tuple[Option, ...] = (
    Option("--hs", "hs_m", "significant wave height [m] (over the case's or the level's)", "HS"),
    Option("--tp", "tp_s", "peak period [s] (over the case's or the level's)", "TP"),
    Option("--heading", "direction_rad", "wave direction relative to the bow [deg]: 180 head seas (from the bow), "
           "90 beam seas (from starboard), 0 following seas", "HEADING", "deg", math.radians),
    Option("--spectrum", "spectrum", "wave spectrum", "SPECTRUM"),
    Option("--spreading", "spreading", "directional spreading: long-crested (one direction) or short-crested",
           "SPREADING"),
    Option("--duration", "duration_s", "simulated duration [s] (a replay: how much of the bag)", "DURATION"),
    Option("--seed", "seed", "seed of the random wave phases", "SEED"),
    Option("--mode", "mode", "lockstep (sim time, lossless) or realtime (wall-paced)", "MODE"),
    Option("--model", "model", "ship model: waterplane (the paper's box hull), bem (Cummins' equation on a "
           "hydrodynamic database) or rao (the database's RAOs)", "MODEL"),
    Option("--point", "point_m", "point on board whose motion the platform reproduces: 'X Y Z' [m] in the ship "
           "body frame (FLU: x forward, y port, z up) from the CG", "POINT"),
    Option("--controller", "controller", "leg controller: pid (the seed's) or feedforward (model-based)",
           "CONTROLLER"),
    Option("--conditioner", "conditioning", "signal conditioning: paper (the seed's scales and washout) or auto "
           "(angles 1:1, translations by the largest gain that fits)", "CONDITIONER"),
    Option("--payload", "payload_kg", "payload on the platform [kg] (the feed-forward's model believes the same "
           "unless controller_payload_kg says otherwise)", "PAYLOAD"),
    Option("--bag", "bag_path", "bag directory to create (default: bags/run-<UTC time>-<sea>)"),
)
#: Make variables of the launcher's own options (the others are in OPTIONS).
LAUNCHER_MAKE_VARIABLES = {"CASE": "--case", "LEVEL": "--level", "VESSEL": "--vessel", "PARAMS": "--params",
                           "BAG": "--replay",
                           "MOTION": "--motion", "CONVENTION": "--convention", "ANGLES": "--angles", "VIEW": "--view"}
#: ``--view-port``: the live view's parameter, for a run with ``--view`` only (so not in OPTIONS).
VIEW_PORT = Option("--view-port", "port", "--view: the live view's TCP port")
VIEW_HINT = "open it in Foxglove: Open connection -> Foxglove WebSocket"


def declared_specs(graph: tuple[NodeSpec, ...] = GRAPH) -> dict[str, Spec]:
    """The schema of every parameter a node of ``graph`` declares, by name."""
    return {name: spec for node in graph for cls in node.config_classes() for name, spec in specs(cls).items()}


def option_value(option: Option, text: str, spec: Spec) -> Any:
    """The parameter value of ``option VALUE``, checked against the parameter's schema.

    ConfigError names the option as typed and the parameter it sets.
    """
    shown = f"{option.flag} {text!r}" + (f" {option.unit}" if option.unit else "")
    try:
        if spec.kind is float:
            value: Any = float(text)
            if not math.isfinite(value):
                raise ValueError
        elif spec.kind is int:
            value = int(text)
        elif spec.kind is tuple:  # numbers apart by spaces or commas: "40 5 10"
            value = tuple(float(v) for v in text.replace(",", " ").split())
        else:
            value = text
    except ValueError:
        kind = {int: "a whole number", tuple: "numbers apart by spaces"}.get(spec.kind, "a finite number")
        raise ConfigError(f"{shown}: must be {kind}") from None
    if option.to_parameter is not None:
        value = option.to_parameter(value)
    try:
        return spec.check(option.parameter, value)
    except ConfigError as err:
        raise ConfigError(f"{shown}: {err}") from None


def override_sections(values: dict[str, Any], graph: tuple[NodeSpec, ...] = GRAPH) -> dict[str, dict[str, Any]]:
    """Each value in the section of every node that declares it (a node's section wins over ``/**`` in rcl)."""
    sections: dict[str, dict[str, Any]] = {}
    for node, names in node_parameters(graph).items():
        mine = {k: v for k, v in values.items() if k in names}
        if mine:
            sections[node] = mine
    unknown = set(values) - {k for s in sections.values() for k in s}
    if unknown:
        raise ConfigError(f"no node of the graph declares {', '.join(sorted(unknown))}")
    return sections


def recorder_parameters(graph: tuple[NodeSpec, ...], bag: Path, param_files: list[Path]) -> dict[str, Any]:
    """What the recorder of a run of ``graph`` must know: its bag, the run's files, nodes and topics."""
    return {"bag_path": str(bag), "params_files": [str(f) for f in param_files], "nodes": [n.name for n in graph],
            "record_topics": list(recorded_topics(graph))}


def node_command(node: NodeSpec, workspace: Path, param_files: list[Path], env: dict[str, str]) -> list[str]:
    """The command that starts ``node``: ``ros2 run`` if ``env``'s PATH has it, else the colcon install executable."""
    if shutil.which("ros2", path=env.get("PATH")):
        start = ["ros2", "run", node.package, node.executable]
    else:
        start = [str(workspace / "install" / node.package / "lib" / node.package / node.executable)]
    args = [a for f in param_files for a in ("--params-file", str(f))]
    return [*start, "--ros-args", *args]


def find_workspace(given: Path | None) -> Path:
    """The colcon workspace: ``--workspace``, else the first ``ros2_ws`` with params/graph.yaml from the cwd up."""
    if given is not None:
        if not (given / "params" / "graph.yaml").is_file():
            raise ConfigError(f"--workspace {given}: no params/graph.yaml there")
        return given.resolve()
    for parent in (Path.cwd(), *Path.cwd().parents):
        if (parent / "ros2_ws" / "params" / "graph.yaml").is_file():
            return (parent / "ros2_ws").resolve()
    raise ConfigError(f"no ros2_ws/params/graph.yaml in {Path.cwd()} or above: pass --workspace")


def parse_args(argv: list[str] | None, graph: tuple[NodeSpec, ...] = GRAPH) -> argparse.Namespace:
    """The command line; ``help`` of each option states the allowed values from the schema."""
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0].split(": ", 1)[1],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--case", default="1", help="seed case: params/case<N>.yaml (1 head sea, 2 beam sea)")
    parser.add_argument("--level", type=int, choices=range(10), metavar="0-9",
                        help="WMO sea state: the level's Hs and modal Tp replace the case's")
    parser.add_argument("--vessel", choices=tuple(VESSELS), metavar="NAME",
                        help=f"the ship: one of {', '.join(VESSELS)} (seed: the paper's box hull, the default); "
                        "sets ship_motion's hull, mass and hydrodynamic database (docs/hydrodynamics.md)")
    known = declared_specs(graph)
    for option in OPTIONS:
        spec = known[option.parameter]
        parser.add_argument(option.flag, metavar="VALUE",
                            help=f"{option.help} -> {option.parameter}, which allows {spec.allowed}")
    parser.add_argument("--params", action="append", default=[], type=Path, metavar="FILE",
                        help="an extra ROS 2 parameter file (repeatable), applied after the case")
    parser.add_argument("--replay", type=Path, metavar="BAG",
                        help="re-drive the platform from a bag's /ship/pose (a run's, or an imported motion record)")
    parser.add_argument("--motion", type=Path, metavar="CSV",
                        help="import a measured motion record (shipvib-motion import) and replay it")
    parser.add_argument("--convention", choices=CONVENTIONS, default=DEFAULT_CONVENTION,
                        help="--motion: the record's frames (ned-frd: the usual marine one; enu-flu: REP 103)")
    parser.add_argument("--angles", choices=ANGLE_UNITS, default=DEFAULT_ANGLES, help="--motion: unit of the angles")
    parser.add_argument("--view", nargs="?", const="1", default="0", choices=("0", "1"), metavar="0|1",
                        help="1 (or no value): add the live view, a Foxglove WebSocket server on localhost that shows "
                        "the run as it goes; 0: none (the default)")
    parser.add_argument("--view-port", metavar="PORT", help=f"{VIEW_PORT.help} -> {VIEW_PORT.parameter} (default "
                        f"{ViewConfig().port}), which allows {specs(ViewConfig)[VIEW_PORT.parameter].allowed}")
    parser.add_argument("--report", action="store_true", help="print the tracking report of the bag at the end")
    parser.add_argument("--print-commands", action="store_true", help="print the per-node commands and stop")
    parser.add_argument("--workspace", type=Path, help="the colcon workspace (default: ros2_ws above the cwd)")
    parser.add_argument("--log-dir", type=Path, help="where the run's directory goes (default: log/ beside ros2_ws)")
    return parser.parse_args(argv)


@dataclasses.dataclass
class RunPlan:
    """Everything a run needs, checked: its id, bag, parameter files, commands and environment."""

    run_id: str
    bag: Path
    run_dir: Path
    param_files: list[Path]
    configs: dict[str, tuple]
    commands: list[tuple[str, list[str]]]
    env: dict[str, str]
    graph: tuple[NodeSpec, ...] = GRAPH
    sea: str = ""  # what drives the run, in one line
    view_url: str = ""  # the live view's address (--view), or ""


def plan_run(args: argparse.Namespace, graph: tuple[NodeSpec, ...] = GRAPH,
             environ: dict[str, str] | None = None) -> RunPlan:
    """Check the options and the parameters, name the run, write its parameter files: ConfigError if refused.

    With ``--replay BAG`` the graph is the manifest's replay graph (the player in place of the wave
    generator and the ship), whatever ``graph`` says; ``--view`` adds the live view to it.
    """
    workspace = find_workspace(args.workspace)
    root = workspace.parent
    env = domain_environment(dict(os.environ if environ is None else environ))
    if not shutil.which("ros2", path=env.get("PATH")) and not (workspace / "install" / "setup.sh").is_file():
        raise ConfigError(f"no colcon install in {workspace / 'install'}: run 'make build' first")
    extra = []
    for path in args.params:
        if not path.is_file():
            raise ConfigError(f"--params: no such file: {path}")
        extra.append(path.resolve())
    if args.motion is not None:
        if args.replay is not None:
            raise ConfigError("--motion and --replay: give one (a motion record is imported, then replayed)")
        args.replay = import_motion(args.motion, args.convention, args.angles, (args.log_dir or root / "log"))
    if args.replay is not None:
        graph = REPLAY_GRAPH
    if args.view == "1":
        graph = with_live_view(graph)
    elif args.view_port is not None:
        raise ConfigError(f"{VIEW_PORT.flag}: only with --view (it is the live view's port)")
    known = declared_specs(graph)
    values = {}
    for o in OPTIONS:
        text = getattr(args, o.flag[2:])
        if text is not None:
            if o.parameter not in known:
                raise ConfigError(f"{o.flag}: not for this run (no node of it declares {o.parameter})")
            values[o.parameter] = option_value(o, text, known[o.parameter])
    if args.view_port is not None:
        values[VIEW_PORT.parameter] = option_value(VIEW_PORT, args.view_port, known[VIEW_PORT.parameter])
    sources = _sea_sources(args, workspace, graph) if args.replay is None else _replay_sources(args, graph)
    head = [workspace / "params" / "graph.yaml", *sources.files]
    generated = [(comment, sections) for _, comment, sections in sources.generated]
    configs = check_param_files([*head, *generated, *extra, ("the options", override_sections(values, graph))], graph)
    for ship in (c for node in configs.values() for c in node if isinstance(c, ShipConfig)):
        load_ship_database(ship)  # bem, rao: the hydrodynamic database read and checked before any node starts
    view = config_of(configs, ViewConfig) if LIVE_VIEW in graph else None
    if view is not None and not args.print_commands:  # only printing: the port may be busy now
        check_port_free(view)
    run_id, run_dir = _new_run_dir((args.log_dir or root / "log").absolute(), sources.kind, sources.label(configs))
    bag = Path(values.pop("bag_path", root / "bags" / run_id)).absolute()
    if bag.exists():
        run_dir.rmdir()
        raise ConfigError(f"--bag: the bag directory {bag} exists already")
    files = [*head]
    for name, comment, sections in sources.generated:
        files.append(run_dir / f"{name}.yaml")
        files[-1].write_text(param_file_text(sections, comment))
    files += extra
    files.append(run_dir / "overrides.yaml")
    run_values = {**values, **recorder_parameters(graph, bag, files)}
    if any("run_id" in specs(c) for n in graph for c in n.config_classes()):
        run_values["run_id"] = run_id
    files[-1].write_text(param_file_text(override_sections(run_values, graph), f"options of {PROG} for {run_id}"))
    configs = check_param_files(files, graph)
    env.setdefault("ROS_LOG_DIR", str(run_dir / "ros"))
    commands = [(f"{n.package}/{n.executable}", node_command(n, workspace, files, env)) for n in graph]
    return RunPlan(run_id, bag, run_dir, files, configs, commands, env, graph, sources.describe(configs),
                   view.url if view is not None else "")


def check_port_free(view: ViewConfig) -> None:
    """ConfigError if something listens on the live view's address already (another run's live view, say)."""
    family = socket.AF_INET6 if ":" in view.host else socket.AF_INET
    with socket.socket(family, socket.SOCK_STREAM) as probe:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)  # as a server binds: a closed one may linger
        try:
            probe.bind((view.host, view.port))
        except OSError as err:
            raise ConfigError(f"--view: the live view cannot listen on {view.host}:{view.port} ({err.strerror}); "
                              f"another port with {VIEW_PORT.flag}") from None


def _new_run_dir(log_dir: Path, kind: str, label: str) -> tuple[str, Path]:
    """A run id (UTC to the millisecond, then what ran) and its directory, created atomically (never shared)."""
    log_dir.mkdir(parents=True, exist_ok=True)
    now = time.time()
    stamp = time.strftime("%Y%m%dT%H%M%S", time.gmtime(now)) + f".{int(now * 1000) % 1000:03d}Z"
    for attempt in range(100):
        run_id = f"{kind}-{stamp}-{label}" + (f"-{attempt + 1}" if attempt else "")
        try:
            (log_dir / run_id).mkdir()
        except FileExistsError:
            continue  # another run started in the same millisecond: take the next name
        return run_id, log_dir / run_id
    raise ConfigError(f"cannot create a run directory in {log_dir}: every name of this millisecond is taken")


def import_motion(record: Path, convention: str, angles: str, log_dir: Path) -> Path:
    """``shipvib-motion import`` of a motion record into ``log/imports/``; the bag, or ConfigError."""
    from shipvib_control.motion import cli

    out_dir = log_dir.absolute() / "imports"
    out_dir.mkdir(parents=True, exist_ok=True)
    stamp = time.strftime("%Y%m%dT%H%M%SZ", time.gmtime())
    out = out_dir / f"{record.stem}-{stamp}-{os.getpid()}"
    if cli.main(["import", str(record), "--out", str(out), "--convention", convention, "--angles", angles]) != 0:
        raise ConfigError(f"--motion: {record} was not imported (above)")
    return out


@dataclasses.dataclass(frozen=True)
class Sources:
    """What a kind of run adds to ``graph.yaml``: files, generated files (name, comment, sections), its name."""

    kind: str  # "run" or "replay": the run id's first word
    files: list[Path]
    generated: list[tuple[str, str, dict]]
    label: Callable[[dict], str]  # the run id's last part, from every node's configurations
    describe: Callable[[dict], str]  # what drives the run, in one line


def _sea_sources(args: argparse.Namespace, workspace: Path, graph: tuple[NodeSpec, ...]) -> Sources:
    """A simulated sea: the case file and the ``--level`` reset; runs are named after their sea."""
    case_file = workspace / "params" / f"case{args.case}.yaml"
    if not case_file.is_file():
        cases = sorted(p.stem.removeprefix("case") for p in (workspace / "params").glob("case*.yaml"))
        raise ConfigError(f"--case must be one of {', '.join(cases)}, got {args.case!r}")
    generated = []
    if args.level is not None:
        level = {"level": args.level, "hs_m": 0.0, "tp_s": 0.0}
        generated.append(("level", "--level: the level's Hs and modal Tp", override_sections(level, graph)))
    if args.vessel is not None:
        ship = vessel(args.vessel).parameters()
        generated.append(("vessel", f"--vessel {args.vessel}: its hull, mass and hydrodynamic database",
                          override_sections(ship, graph)))
    return Sources("run", [case_file], generated, lambda configs: config_of(configs, SeaConfig).label(),
                   lambda configs: config_of(configs, SeaConfig).describe())


def _replay_sources(args: argparse.Namespace, graph: tuple[NodeSpec, ...]) -> Sources:
    """A replay: the player plays the bag's /ship/pose and /clock in lockstep.

    The conditioner's and the plant's parameters are those stored in the bag (``--params`` files
    and options win over them); the sample rate is the bag's, and so is the run's end (``duration_s``:
    the bag's span, unless ``--duration`` says less). A bag's /waves/elevation is not played: the scene draws
    no sea (``waves: false``, not the run's stored value; ``--params`` may still say true: its scenes then go
    without the sea at the player's /shipvib/run_complete).
    """
    for flag in ("case", "level", "vessel"):
        if getattr(args, flag) not in (None, "1"):
            raise ConfigError(f"--{flag}: not for a replay (the motion comes from the bag)")
    source = args.replay.absolute()
    playback = Playback(source, topics=(contract.SHIP_POSE,), clock=True)
    stored = custom_data(source)
    sections = {}
    if stored.get("shipvib.parameters"):
        kept = {n.name for n in graph if not n.ends_run and n not in (PLAYER, LIVE_VIEW)}  # the view: as asked now
        sections = {k: v for k, v in yaml.safe_load(stored["shipvib.parameters"]).items() if k in kept}
    sections = {k: dict(v["ros__parameters"]) for k, v in sections.items()}
    rate = playback.sample_rate_hz()
    span_s = (playback.end_ns - playback.start_ns) / NS_PER_S  # the run's end: the bag's last stamp
    try:
        longer = args.duration is not None and float(args.duration) > span_s
    except ValueError:
        longer = False  # not a number: refused with the option's own message
    if longer:  # the conditioner would park after the last sample played
        raise ConfigError(f"--duration {args.duration}: a replay is at most the bag's {span_s:g} s")
    for node in graph:
        declared = {f for c in node.config_classes() for f in specs(c)}
        if "sample_rate_hz" in declared:
            sections.setdefault(node.name, {}).setdefault("sample_rate_hz", rate)  # the stored one wins
        if "duration_s" in declared:  # the player plays it all, the conditioner parks at its end (--duration wins)
            sections.setdefault(node.name, {})["duration_s"] = span_s
    if any(node.name == "scene" for node in graph):  # no sea to wait for
        sections.setdefault("scene", {})["waves"] = False
    player = {"source_bag": str(source), "topics": [contract.SHIP_POSE], "clock": True, "lockstep": True,
              "wait_for_recorder": True, "linger": True}
    sections[PLAYER.name] = {**sections.get(PLAYER.name, {}), **player}
    sea = stored.get("shipvib.sea", "")
    described = f"replay of {source.name}" + (f": {sea}" if sea else "")
    sections.setdefault("recorder", {})["sea"] = described
    comment = f"--replay: the player, and the conditioner and plant of {source}"
    return Sources("replay", [], [("replay", comment, sections)], lambda _: source.name, lambda _: described)


def _say(text: str, stream=None) -> None:
    """Print (to stdout unless ``stream``), even when the terminal has gone: nothing printed may stop the run's end."""
    try:
        print(text, file=sys.stdout if stream is None else stream, flush=True)
    except OSError:
        pass


def print_plan(plan: RunPlan) -> None:
    """The run's name, sea, domain and the per-node command lines."""
    _say(f"run {plan.run_id}")
    _say(f"sea: {plan.sea}")
    _say(f"domain {plan.env['ROS_DOMAIN_ID']} ({plan.env['ROS_AUTOMATIC_DISCOVERY_RANGE']}), logs {plan.run_dir}")
    if plan.view_url:
        _say(f"live view: {plan.view_url} ({VIEW_HINT})")
    for _, argv in plan.commands:
        _say("  " + shlex.join(argv))


def supervise(plan: RunPlan, graph: tuple[NodeSpec, ...] = GRAPH, grace_s: float = 20.0) -> int:
    """Run the nodes until the run ends (see the module docstring); the exit status."""
    ends_run = {f"{n.package}/{n.executable}" for n in graph if n.ends_run}
    optional = frozenset(f"{n.package}/{n.executable}" for n in graph if n.optional)  # its exit: logged, run goes on
    log = lambda text: _say(f"{PROG}: {text}", sys.stderr)  # noqa: E731
    with Supervisor(plan.commands, env=plan.env, grace_s=grace_s, log=log, optional=optional) as sup:
        try:
            sup.start()
        except OSError as err:  # an executable that cannot be started (a broken ros2 on PATH, say)
            _say(f"{PROG}: cannot start {err.filename}: {err.strerror}", sys.stderr)
            sup.stop_all()
            return EXIT_FAILED
        first = sup.wait_first_exit()
        if first is None:
            _say(f"{PROG}: interrupted, stopping every node", sys.stderr)
            code = EXIT_INTERRUPTED
        else:
            child, status = first
            if child.name not in ends_run:
                _say(f"{PROG}: {child.name} exited (status {status}) before the run was complete", sys.stderr)
                code = EXIT_FAILED
            elif status != 0:
                _say(f"{PROG}: {child.name} exited with status {status}", sys.stderr)
                code = EXIT_FAILED
            else:
                code = EXIT_OK
        sup.stop_all()
    if plan.bag.exists():
        _say(f"bag: {plan.bag}")
    else:  # stopped (or failed) before the recorder had created the bag
        _say(f"bag: none ({plan.bag} was never created)")
    return code


def grace_seconds(environ: dict[str, str]) -> float:
    """SHIPVIB_STOP_GRACE_S: seconds a node may take to stop after SIGTERM before it is killed (default 20)."""
    text = environ.get("SHIPVIB_STOP_GRACE_S", "20")
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value >= 0.0):
        raise ConfigError(f"SHIPVIB_STOP_GRACE_S must be a number of seconds >= 0, got {text!r}")
    return value


def main(argv: list[str] | None = None, graph: tuple[NodeSpec, ...] = GRAPH) -> int:
    """Plan, print and run; exit statuses 0, 1, 2 and 130 as in the module docstring."""
    try:
        return _main(argv, graph)
    except KeyboardInterrupt:  # Ctrl-C before the nodes run (supervision takes the signals over)
        _say(f"{PROG}: interrupted before the run started", sys.stderr)
        return EXIT_INTERRUPTED


def _main(argv: list[str] | None, graph: tuple[NodeSpec, ...]) -> int:
    args = parse_args(argv, graph)
    try:
        grace_s = grace_seconds(dict(os.environ))
        plan = plan_run(args, graph)
    except (ConfigError, OSError) as err:
        _say(f"{PROG}: {err}", sys.stderr)
        return EXIT_REFUSED
    print_plan(plan)
    if args.print_commands:
        return EXIT_OK
    missing = [argv[0] for _, argv in plan.commands if os.sep in argv[0] and not os.access(argv[0], os.X_OK)]
    if missing:
        _say(f"{PROG}: no executable {missing[0]}: run 'make build' first", sys.stderr)
        return EXIT_REFUSED  # the install lacks a node of the manifest (not rebuilt since it was added)
    code = supervise(plan, plan.graph, grace_s)
    if code == EXIT_OK and args.report:
        from shipvib_control.bag import report

        return report.main([str(plan.bag)])
    return code


if __name__ == "__main__":
    raise SystemExit(main())
