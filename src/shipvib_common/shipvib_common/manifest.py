"""The graph manifest: every node of a shipvib run, listed once.

Everything that needs the list of nodes derives it from :data:`GRAPH`: the launcher
(``shipvib-run``: which processes, in which order, with which ``ros2 run`` command), the
in-process harness (which node classes to spin), the configuration checker (which parameters
each node declares, so a misspelt name is refused) and the generated parameter reference.
Classes are named by dotted path and imported only when asked for, so reading the manifest
(the launcher, the checker, the offline runner) never imports rclpy.

A node class takes its ROS name from here too (:func:`node_name`). Adding a node is one
:class:`NodeSpec` here plus its own package code: a ROS node class whose constructor takes
``**node_kwargs``, its configuration dataclasses (``shipvib_common.schema``) and a console entry
point ``executable`` in its package's setup.py. The manifest names the other packages' classes
as text only: shipvib_common still imports none of them.
"""

from __future__ import annotations

import dataclasses
import importlib
import sys
from typing import Any

from shipvib_common import contract


def load(path: str) -> Any:
    """The object named by ``"package.module:Name"``."""
    module, _, name = path.partition(":")
    return getattr(importlib.import_module(module), name)


@dataclasses.dataclass(frozen=True)
class NodeSpec:
    """One node of the graph.

    Attributes
    ----------
    name : str
        ROS node name (the parameter-file section).
    package, executable : str
        What ``ros2 run <package> <executable>`` starts.
    node_class : str
        ``"module:Class"`` of the rclpy node (for the in-process harness).
    configs : tuple of str
        ``"module:Class"`` of each configuration dataclass the node declares its parameters from.
    inputs, outputs : tuple of str
        Topics it subscribes to and publishes.
    ends_run : bool
        Its exit (status 0) means the run is over: the recorder, once the bag is closed.
    optional : bool
        A viewer the run does not need: its exit, whatever its status, is reported and leaves the run
        going (the run's exit status does not change).
    """

    name: str
    package: str
    executable: str
    node_class: str
    configs: tuple[str, ...]
    inputs: tuple[str, ...] = ()
    outputs: tuple[str, ...] = ()
    ends_run: bool = False
    optional: bool = False

    def config_classes(self) -> tuple[type, ...]:
        """The configuration dataclasses (imported now)."""
        return tuple(load(path) for path in self.configs)

    def load_node_class(self) -> type:
        """The rclpy node class (imports rclpy)."""
        return load(self.node_class)


def node_name(module: str, graph: tuple[NodeSpec, ...] | None = None) -> str:
    """The ROS name of the node whose class lives in ``module`` (a node module passes ``__name__``).

    A module run as a script (``python -m``) is ``__main__``: its real name is in its spec.
    """
    if module == "__main__":
        module = getattr(sys.modules["__main__"].__spec__, "name", module)
    for spec in ALL_NODES if graph is None else graph:
        if spec.node_class.partition(":")[0] == module:
            return spec.name
    raise LookupError(f"no node of the graph manifest has its class in {module}")


def recorded_topics(graph: tuple[NodeSpec, ...]) -> tuple[str, ...]:
    """The contract topics the nodes of ``graph`` publish: what its recorder records."""
    return tuple(dict.fromkeys(t for node in graph for t in node.outputs if t in contract.TOPIC_TYPES))


#: The nodes of a run, in start order: downstream first, so each node's subscribers exist when
#: its inputs start to flow; the wave generator, which paces the run, last.
GRAPH: tuple[NodeSpec, ...] = (
    NodeSpec(
        "recorder", "shipvib_control", "recorder", "shipvib_control.bag.recorder:Recorder",
        ("shipvib_control.bag.recorder_config:RecorderConfig",),
        inputs=tuple(t for t in contract.TOPIC_TYPES if t not in contract.SYNTHESISED_TOPICS),
        outputs=(contract.RECORDER_READY, contract.RECORDED),
        ends_run=True,
    ),
    NodeSpec(
        "scene", "shipvib_control", "scene", "shipvib_control.scene.scene_node:SceneNode",
        ("shipvib_control.scene.config:SceneConfig",),
        inputs=(contract.PLATFORM_POSE, contract.HULL_BOX, contract.WAVE_ELEVATION, contract.HULL_POINTS,
                contract.RUN_COMPLETE),
        outputs=(contract.SCENE_MARKERS,),
    ),
    NodeSpec(
        "hexapod_plant", "shipvib_platform", "hexapod_plant", "shipvib_platform.hexapod_plant:HexapodPlantNode",
        ("shipvib_platform.sampling:PlantSettings", "shipvib_platform.controller:ControllerSettings",
         "shipvib_platform.pid:PidGains", "shipvib_platform.actuator:ActuatorLimits",
         "shipvib_platform.actuator:DriveModel", "shipvib_platform.envelope:EnvelopeConfig"),
        inputs=(contract.PLATFORM_REFERENCE, contract.LEG_SETPOINTS),
        outputs=(contract.PLATFORM_POSE, contract.LEG_STATE, contract.JOINT_STATES, contract.TRACKING_ERROR),
    ),
    NodeSpec(
        "signal_conditioner", "shipvib_control", "signal_conditioner",
        "shipvib_control.signal_conditioner:SignalConditioner",
        ("shipvib_control.conditioning:ConditionerConfig", "shipvib_platform.actuator:ActuatorLimits",
         "shipvib_platform.envelope:EnvelopeConfig"),
        inputs=(contract.SHIP_POSE,),
        outputs=(contract.PLATFORM_REFERENCE, contract.LEG_SETPOINTS, contract.PLATFORM_CONDITIONING),
    ),
    NodeSpec(
        "ship_motion", "shipvib_ship", "ship_motion", "shipvib_ship.ship_motion:ShipMotionNode",
        ("shipvib_ship.config:ShipConfig",),
        inputs=(contract.CLOCK, contract.WAVE_ELEVATION, contract.WAVE_COMPONENTS),
        outputs=(contract.SHIP_POSE, *contract.SHIP_POINT_TOPICS, contract.HULL_POINTS, contract.HULL_BOX),
    ),
    NodeSpec(
        "wave_generator", "shipvib_waves", "wave_generator", "shipvib_waves.wave_generator:WaveGenerator",
        ("shipvib_waves.config:SeaConfig", "shipvib_waves.timing:RunConfig"),
        inputs=(contract.HULL_POINTS, contract.RECORDER_READY, contract.PLATFORM_POSE, contract.RECORDED),
        outputs=(contract.CLOCK, contract.WAVE_ELEVATION, contract.WAVE_COMPONENTS, contract.RUN_COMPLETE),
    ),
)

#: The bag player: plays a recorded /ship/pose (and /clock) in place of the wave generator and the ship.
PLAYER = NodeSpec(
    "player", "shipvib_control", "shipvib-play", "shipvib_control.bag.player:Player",
    ("shipvib_control.bag.player:PlayerConfig",),
    inputs=(contract.PLATFORM_POSE, contract.RECORDER_READY, contract.RECORDED),
    outputs=(contract.CLOCK, contract.SHIP_POSE, contract.HULL_BOX, contract.RUN_COMPLETE),
)

#: A replay: the platform's side of the graph driven by the player (the same nodes, the same start order).
REPLAY_GRAPH: tuple[NodeSpec, ...] = (
    *(spec for spec in GRAPH if spec.name in ("recorder", "scene", "hexapod_plant", "signal_conditioner")),
    PLAYER,
)

#: The live view (``--view``): a Foxglove WebSocket server on localhost forwarding the graph's topics and
#: frames. Not part of a run unless asked for; it records nothing and paces nothing, and a run goes on
#: without it if it fails (optional).
LIVE_VIEW = NodeSpec(
    "live_view", "shipvib_control", "live_view", "shipvib_control.view.live_view:LiveView",
    ("shipvib_control.view.config:ViewConfig",),
    inputs=tuple(t for t in contract.TOPIC_TYPES if t not in contract.SYNTHESISED_TOPICS),
    optional=True,
)


def with_live_view(graph: tuple[NodeSpec, ...]) -> tuple[NodeSpec, ...]:
    """``graph`` with the live view, started before the node that paces the run (the last)."""
    return (*graph[:-1], LIVE_VIEW, graph[-1])


#: Every node the manifest knows (the run's graph, the player and the live view).
ALL_NODES: tuple[NodeSpec, ...] = (*GRAPH, PLAYER, LIVE_VIEW)
