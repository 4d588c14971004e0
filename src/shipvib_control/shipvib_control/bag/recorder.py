"""Node ``recorder``: every shipvib topic, unchanged, into a rosbag2 MCAP bag.

Subscribes raw (serialized) to the topics the run's nodes publish (``record_topics``, which the
launcher derives from the graph manifest; default: every topic of the contract a node publishes),
writes them through :class:`BagSink`, and stores the run's parameters in the bag: every
parameter of every node as resolved from the run's parameter files (a complete parameter file,
in metadata ``custom_data["shipvib.parameters"]`` and on the latched topic
/shipvib/run_parameters), the files' names and the sea in one line (``shipvib.sea``). The sink
also writes TF from the poses (``bag.tf``: /tf_static at t = 0, one /tf message per pose;
world -> ship_point only when ship_motion's ``point_m`` is set), and the bag names the recorder
(``shipvib.recorder``). Once every subscription has matched a publisher it latches
/shipvib/recorder_ready, which the wave generator waits for in lockstep. It publishes on
/shipvib/recorded how many samples it holds on every per-sample topic, so that in lockstep the
wave generator never gets further ahead of the bag than its window. When /shipvib/run_complete
says N samples were published and every per-sample topic holds N messages, it closes the bag and
exits; a run that closes with samples missing exits with status 1. When the run has the scene, it also
waits, up to :data:`SCENE_GRACE_S`, for the /scene/markers of every due sample (``SceneConfig.due`` of
each recorded /platform/pose stamp), so that a lockstep bag holds the last scene too; a scene still
missing then is a warning, not a loss (the scene is a view, not a sample).
"""

from __future__ import annotations

import time
from pathlib import Path

from geometry_msgs.msg import AccelStamped, PoseStamped, TwistStamped
from rclpy.node import Node
from rclpy.serialization import deserialize_message, serialize_message
from rclpy.task import Future
from rosbags.rosbag2 import WriterError
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool, Float64MultiArray, String, UInt64
from visualization_msgs.msg import MarkerArray

from shipvib_common import contract
from shipvib_common.errors import ConfigError
from shipvib_common.manifest import node_name
from shipvib_common.node_main import run_node
from shipvib_common.parameters import declare_config
from shipvib_common.qos import DATA_QOS, LATCHED_QOS
from shipvib_control.bag.recorder_config import RecorderConfig
from shipvib_control.bag.run_info import stored_sections
from shipvib_control.bag.sink import BagSink, bag_qos
from shipvib_control.bag.tf import PoseTransforms
from shipvib_control.graph.configuration import run_record
from shipvib_control.scene.config import SceneConfig

MESSAGE_CLASSES = {
    "rosgraph_msgs/msg/Clock": Clock,
    "std_msgs/msg/Float64MultiArray": Float64MultiArray,
    "geometry_msgs/msg/PoseStamped": PoseStamped,
    "geometry_msgs/msg/TwistStamped": TwistStamped,
    "geometry_msgs/msg/AccelStamped": AccelStamped,
    "std_msgs/msg/UInt64": UInt64,
    "std_msgs/msg/String": String,
    "sensor_msgs/msg/JointState": JointState,
    "visualization_msgs/msg/MarkerArray": MarkerArray,
}
LATCHED_TOPICS = contract.LATCHED_TOPICS
#: After the run's samples are all in: wall time to wait for the scenes still on their way [s]. The last scene
#: is built from the run's last /platform/pose, which the recorder has by then: in lockstep it comes within
#: milliseconds; 2 s covers a loaded machine and keeps the end of a run prompt when the scene lost some.
SCENE_GRACE_S = 2.0
#: What the recorder subscribes to by default: every topic of the contract that a node publishes.
DEFAULT_TOPICS = tuple(t for t in contract.TOPIC_TYPES if t not in contract.SYNTHESISED_TOPICS)


def recorded_qos(topics: tuple[str, ...]) -> dict:
    """Offered QoS of each recorded topic, as written to the bag metadata."""
    data = bag_qos(DATA_QOS.depth, reliable=True, transient_local=True)
    latched = bag_qos(LATCHED_QOS.depth, reliable=True, transient_local=True)
    return {t: latched if t in LATCHED_TOPICS else data for t in topics}


class Recorder(Node):
    """Records the run; completes ``done`` when the bag is closed."""

    def __init__(self, **node_kwargs) -> None:
        super().__init__(node_name(__name__), **node_kwargs)
        cfg = declare_config(self, RecorderConfig)
        path = Path(cfg.bag_path or time.strftime("bags/run-%Y%m%dT%H%M%SZ", time.gmtime()))
        files = [Path(p) for p in cfg.params_files]
        try:
            parameters, sea = run_record(files, cfg.nodes, cfg.sea)
        except ConfigError as err:
            raise ConfigError(f"params_files: {err}") from None
        subscribed = cfg.record_topics or DEFAULT_TOPICS
        self.per_sample = tuple(t for t in contract.PER_SAMPLE_TOPICS if t in subscribed)
        sections = stored_sections(parameters)
        self._scene = (SceneConfig.from_values(sections["scene"])
                       if contract.SCENE_MARKERS in subscribed and "scene" in sections else None)
        self._scenes_due = 0
        self._samples_in_wall: float | None = None
        try:
            self.sink = BagSink(path, recorded_qos((*subscribed, *contract.SYNTHESISED_TOPICS)),
                                stamped_at_zero=LATCHED_TOPICS - {contract.RUN_COMPLETE},
                                transforms=PoseTransforms.of_run(sections), tool="recorder")
        except (WriterError, OSError) as err:
            raise ConfigError(f"bag_path: cannot create the bag {path}: {err}") from err
        self.done = Future()
        self.exit_code = 0
        self._recorded = 0
        self._expected: int | None = None
        self._complete_wall = 0.0
        self._timeout = cfg.idle_timeout_s
        self._subs = [
            self.create_subscription(
                MESSAGE_CLASSES[kind],
                topic,
                lambda data, topic=topic: self._on_message(topic, data),
                LATCHED_QOS if topic in LATCHED_TOPICS else DATA_QOS,
                raw=True,
            )
            for topic, kind in ((t, contract.TOPIC_TYPES[t]) for t in subscribed)
        ]
        self._store_parameters(files, parameters, sea)
        self._ready_pub = self.create_publisher(Bool, contract.RECORDER_READY, LATCHED_QOS)
        self._recorded_pub = self.create_publisher(UInt64, contract.RECORDED, DATA_QOS)
        self._ready = False
        self._timer = self.create_timer(0.05, self._poll)
        self.get_logger().info(f"recording to {path}")

    def _store_parameters(self, files: list[Path], parameters: str, sea: str) -> None:
        """The run's files by name, every node's parameters as they run, and the sea."""
        self.sink.set_custom_data("shipvib.params_files", ",".join(str(p) for p in files))
        self.sink.set_custom_data("shipvib.parameters", parameters)
        self.sink.set_custom_data("shipvib.sea", sea)
        self.sink.synthesise(contract.RUN_PARAMETERS, 0, serialize_message(String(data=parameters)))

    def _on_message(self, topic: str, data: bytes) -> None:
        if not self.done.done():
            stamp = self.sink.write(topic, data)
            self._report_progress()
            if topic == contract.PLATFORM_POSE and self._scene is not None and self._scene.due(stamp):
                self._scenes_due += 1
        if topic == contract.RUN_COMPLETE:
            self._expected = deserialize_message(data, UInt64).data
            self._complete_wall = time.monotonic()
        self._check_complete()

    def held(self) -> int:
        """Samples the bag holds on every per-sample topic."""
        return min(self.sink.counts[t] for t in self.per_sample)

    def _report_progress(self) -> None:
        """Publish the number of samples held on every per-sample topic when it grows."""
        recorded = self.held()
        if recorded > self._recorded:
            self._recorded = recorded
            self._recorded_pub.publish(UInt64(data=recorded))

    def _poll(self) -> None:
        waiting_for = [s for s in self._subs if s.topic_name != contract.RUN_COMPLETE and s.get_publisher_count() == 0]
        if not self._ready and not waiting_for:
            self._ready = True
            self._ready_pub.publish(Bool(data=True))
        self._check_complete()

    def _check_complete(self) -> None:
        if self._expected is None or self.done.done():
            return
        if self.held() >= self._expected:
            self._samples_in_wall = self._samples_in_wall or time.monotonic()
            scenes = self.sink.counts.get(contract.SCENE_MARKERS, 0)
            if self._scene is None or scenes >= self._scenes_due:
                self._close(f"run complete: {self._expected} samples on each topic")
            elif time.monotonic() - self._samples_in_wall > SCENE_GRACE_S:
                self.get_logger().warning(f"{contract.SCENE_MARKERS}: {scenes} of the {self._scenes_due} due scenes "
                                          f"came within {SCENE_GRACE_S:g} s of the last sample")
                self._close(f"run complete: {self._expected} samples on each topic")
        elif time.monotonic() - self._complete_wall > self._timeout:
            missing = {t: self._expected - self.sink.counts[t] for t in self.per_sample
                       if self.sink.counts[t] < self._expected}
            self.get_logger().error(f"closing with samples missing after {self._timeout} s: {missing}")
            self.exit_code = 1
            self._close("run complete with losses")

    def _close(self, why: str) -> None:
        self.sink.close()
        for warning in self.sink.warnings:
            self.get_logger().warning(warning)
        self.get_logger().info(f"{why}; bag closed: {self.sink.path}")
        self.done.set_result(str(self.sink.path))

    def destroy_node(self) -> None:
        """Close the bag on any exit path (Ctrl-C included), then destroy the node.

        A bag closed before the run was complete gives exit status 3.
        """
        if not self.done.done():
            self.exit_code = 3
            self._close("stopped before the run was complete")
        super().destroy_node()


def main(args: list[str] | None = None) -> int:
    """Run the recorder until the run is complete or Ctrl-C."""
    return run_node(Recorder, args)


if __name__ == "__main__":
    raise SystemExit(main())
