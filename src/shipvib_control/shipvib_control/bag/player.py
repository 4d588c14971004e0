"""``shipvib-play``: a rosbag2 player without the ros2 CLI (node ``player``).

    shipvib-play BAG [--topics T [T ...]] [--exclude T [T ...]] [--remap OLD:=NEW ...]
                 [--rate R | --lockstep] [--clock] [--start-offset S] [--duration S]
                 [--loop] [--wait-for-subscribers]

Publishes a bag's messages unchanged (the recorded CDR bytes) with the QoS recorded in its
metadata (:class:`~shipvib_control.bag.playback.Playback` decides what and in which order).

- ``--rate R`` (default 1): paced by the wall clock at R times the recorded speed.
- ``--lockstep``: as fast as the graph takes it, lossless, with the wave generator's flow control
  (``shipvib_waves.timing.Pacer``): it waits for the recorder's ready signal, keeps
  ``lockstep_window`` samples (pace-topic messages, /ship/pose) in flight, each released by the
  /platform/pose of its stamp and by the recorder's progress, and ends the run the same way, with
  /shipvib/run_complete.
- ``--clock``: publish /clock from the bag, or at the poses' stamps when the bag has none.
- /ship/hull_box, the ship's hull for the 3D scene: forwarded once at the start, latched, whatever the played
  topics (not with ``--exclude /ship/hull_box``), when the bag has it; a bag recorded before it existed, or an
  imported motion record, has none, and then nothing is published on it (the publisher is there all the same).

The options are the node's parameters (:class:`PlayerConfig`); the launcher's replay graph sets
them in a parameter file. Bad input (not a bag, a topic not in it, a malformed remap, a negative
offset) stops it in one line with exit status 2; Ctrl-C with 130. On a terminal it shows the
simulated time played, the total and the rate.
"""

from __future__ import annotations

import dataclasses
import importlib
import sys
import time
from collections.abc import Iterator
from pathlib import Path

from geometry_msgs.msg import PoseStamped
from rclpy.clock import Clock as WallClock
from rclpy.clock import ClockType
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.task import Future
from rclpy.utilities import remove_ros_args
from rosbags.rosbag2 import Reader, ReaderError
from std_msgs.msg import Bool, Float64MultiArray, UInt64

from shipvib_common import contract
from shipvib_common.cli import InputError, OneLineParser
from shipvib_common.constants import NS_PER_S
from shipvib_common.errors import ConfigError
from shipvib_common.manifest import node_name
from shipvib_common.node_main import run_node
from shipvib_common.parameters import declare_config
from shipvib_common.pose import ns_from_stamp
from shipvib_common.qos import DATA_QOS, LATCHED_QOS
from shipvib_common.schema import Config, param
from shipvib_control.bag.cdr import stamp_ns_of_cdr
from shipvib_control.bag.playback import Message, Playback
from shipvib_waves.timing import Pacer

#: What a lockstep play listens to: the graph's answer and the recorder's progress.
LOCKSTEP_INPUTS = (contract.PLATFORM_POSE, contract.RECORDER_READY, contract.RECORDED)
#: How often the rate-paced player looks at the wall clock [s], and how often progress is shown [s].
TICK_S = 0.002
PROGRESS_S = 0.5


@dataclasses.dataclass(frozen=True)
class PlayerConfig(Config):
    """Parameters of the player (the options of ``shipvib-play``)."""

    source_bag: str = param("", "the bag to play (a rosbag2 directory)")
    topics: tuple = param((), "topics to play (empty: every topic of the bag a node published; not /tf, /tf_static "
                          "and /shipvib/run_parameters, which the recorder wrote)")
    exclude: tuple = param((), "topics not to play")
    remap: tuple = param((), "topic renames OLD:=NEW")
    rate: float = param(1.0, "wall-paced play: times the recorded speed [-]", low=0.01, high=1000.0)
    lockstep: bool = param(False, "play as fast as the graph takes it, lossless (the wave generator's flow control)")
    lockstep_window: int = param(16, "lockstep: samples in flight (1: strict step by step)", low=1, high=50)
    wait_for_recorder: bool = param(False, "lockstep: start once the recorder is ready and keep the window within "
                                    "what it holds")
    clock: bool = param(False, "publish /clock from the bag (or at the poses' stamps if it has none)")
    start_offset_s: float = param(0.0, "start this far into the bag [s]", "s", low=0.0, high=1e9)
    duration_s: float = param(0.0, "play this much of the bag [s] (0: to the end)", "s", low=0.0, high=1e9)
    loop: bool = param(False, "play again and again, stamps offset so they keep increasing (not with lockstep)")
    wait_for_subscribers: bool = param(False, "wall-paced play: start once every played topic has a subscriber")
    linger: bool = param(False, "keep running after the last message (latched topics stay available) until "
                         "stopped; set by the launcher")

    def check(self) -> None:
        """A bag to play; looping never ends, so it cannot end a lockstep run."""
        if not self.source_bag:
            raise ConfigError("source_bag must name a bag to play (shipvib-play BAG), got ''")
        if self.loop and self.lockstep:
            raise ConfigError("loop must be false with lockstep: a lockstep replay ends its run")


def message_class(msgtype: str) -> type:
    """The rclpy message class of ``pkg/msg/Type``; ConfigError if no such message package is installed."""
    package, _, name = msgtype.partition("/msg/")
    try:
        return getattr(importlib.import_module(f"{package}.msg"), name)
    except (ImportError, AttributeError):
        raise ConfigError(f"bag: its type {msgtype} has no message package installed here; leave its topic out "
                          "with --exclude") from None


def qos_of(profiles: list) -> QoSProfile:
    """The rclpy QoS of a topic's first recorded offered profile (default: the data QoS)."""
    if not profiles:
        return DATA_QOS
    p = profiles[0]
    keep_all = p.history.name == "KEEP_ALL"
    return QoSProfile(  # depth 0 is what rosbag2 records for a publisher it only discovered: the data depth then
        history=HistoryPolicy.KEEP_ALL if keep_all else HistoryPolicy.KEEP_LAST,
        depth=int(p.depth) if p.depth > 0 else DATA_QOS.depth,
        reliability=ReliabilityPolicy.RELIABLE if p.reliability.name == "RELIABLE" else ReliabilityPolicy.BEST_EFFORT,
        durability=(DurabilityPolicy.TRANSIENT_LOCAL if p.durability.name == "TRANSIENT_LOCAL"
                    else DurabilityPolicy.VOLATILE),
    )


def first_message(bag: str, topic: str) -> bytes | None:
    """The CDR bytes of the first message of ``topic`` in ``bag``; None if it has none (or is not a bag)."""
    try:
        with Reader(Path(bag)) as reader:
            connections = [c for c in reader.connections if c.topic == topic]
            return next((bytes(raw) for _, _, raw in reader.messages(connections)), None) if connections else None
    except (ReaderError, OSError, KeyError, ValueError):
        return None  # not a bag: Playback says so


class Player(Node):
    """Wiring: the bag's messages out, paced by the wall clock or, in lockstep, by what comes back."""

    def __init__(self, **node_kwargs) -> None:
        super().__init__(node_name(__name__), **node_kwargs)
        self.config = cfg = declare_config(self, PlayerConfig)
        hull_box = None if contract.HULL_BOX in cfg.exclude else first_message(cfg.source_bag, contract.HULL_BOX)
        exclude = cfg.exclude if hull_box is None else (*cfg.exclude, contract.HULL_BOX)  # once, not in the stream
        self.playback = Playback(cfg.source_bag, cfg.topics, exclude, cfg.remap, cfg.start_offset_s,
                                 cfg.duration_s, cfg.clock)
        self.done = Future()
        self.pubs = {topic: self.create_publisher(message_class(kind), topic, qos_of(qos))
                     for topic, (kind, qos) in self.playback.topics().items()}
        hull_box_pub = self.create_publisher(Float64MultiArray, self.playback.out_topic(contract.HULL_BOX),
                                             LATCHED_QOS)
        if hull_box is not None:
            hull_box_pub.publish(hull_box)
        self.n_samples = self.playback.count(self.playback.pace_topic)
        self.pacer = Pacer(self.n_samples, cfg.lockstep_window, cfg.wait_for_recorder)
        self.sample_of_stamp: dict[int, int] = {}
        self.samples: Iterator[list[Message]] = self.playback.samples()
        self.progress_wall = 0.0
        self.started = False
        if cfg.lockstep:
            if self.n_samples == 0:
                raise ConfigError(f"lockstep needs {self.playback.pace_topic} in the played topics")
            echo = sorted(set(self.pubs) & set(LOCKSTEP_INPUTS))
            if echo:
                raise ConfigError(f"topics: a lockstep play paces itself on {', '.join(LOCKSTEP_INPUTS)}: it cannot "
                                  f"also play {echo[0]} (leave it out with --exclude)")
            self.recorder_ready = not cfg.wait_for_recorder
            self.complete_pub = self.create_publisher(UInt64, contract.RUN_COMPLETE, LATCHED_QOS)
            self.create_subscription(PoseStamped, contract.PLATFORM_POSE, self.on_platform_pose, DATA_QOS)
            self.create_subscription(Bool, contract.RECORDER_READY, self.on_recorder_ready, LATCHED_QOS)
            self.create_subscription(UInt64, contract.RECORDED, self.on_recorded, DATA_QOS)
            self.on_recorder_ready(Bool(data=False))
        else:
            self.passes = 0
            self.stream = self.playback.messages()
            self.pending: Message | None = None
            self.wall_start = 0.0
            self.timer = self.create_timer(TICK_S, self.on_tick, clock=WallClock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info(f"playing {cfg.source_bag}: {', '.join(self.pubs)}; "
                               + (f"lockstep, {self.n_samples} samples" if cfg.lockstep else f"rate {cfg.rate:g}"))

    # --- lockstep -----------------------------------------------------------------------------
    def on_recorder_ready(self, msg: Bool) -> None:
        """Start once the recorder (if it paces the run) has matched every topic."""
        self.recorder_ready = self.recorder_ready or msg.data
        if self.recorder_ready and not self.started:
            self.started = True
            self.wall_start = time.monotonic()
            self.publish_due()

    def on_platform_pose(self, msg: PoseStamped) -> None:
        """A sample is through the graph: release the next ones, or end the run."""
        k = self.sample_of_stamp.get(ns_from_stamp(msg.header.stamp))
        if k is None:
            return
        self.pacer.pose_back(k)
        if self.pacer.all_back:
            self.finish()
        else:
            self.publish_due()

    def on_recorded(self, msg: UInt64) -> None:
        """The recorder holds ``msg.data`` samples."""
        self.pacer.recorder_holds(msg.data)
        self.publish_due()

    def publish_due(self) -> None:
        """Publish the samples the window allows."""
        if not self.started:
            return
        for _ in range(self.pacer.due()):
            for message in next(self.samples):
                if message.topic == self.playback.out_topic(self.playback.pace_topic):  # by header stamp, as the
                    self.sample_of_stamp[stamp_ns_of_cdr(message.data)] = self.pacer.published  # poses come back
                self.pubs[message.topic].publish(message.data)
            self.pacer.published += 1
            self.show_progress(self.pacer.published, self.n_samples)

    def finish(self) -> None:
        """Latch the sample count on /shipvib/run_complete; done unless told to linger."""
        if self.done.done():
            return
        self.complete_pub.publish(UInt64(data=self.n_samples))
        wall_s = time.monotonic() - self.wall_start
        sim_s = (self.n_samples - 1) / self.playback.sample_rate_hz()  # first to last sample
        self.get_logger().info(f"replay complete: {self.n_samples} samples, {sim_s:g} s of the bag in {wall_s:.2f} s "
                               f"wall ({sim_s / max(wall_s, 1e-9):.1f}x real time)")
        self.samples.close()  # the bag's reader
        if not self.config.linger:
            self.done.set_result(True)

    # --- wall-paced ---------------------------------------------------------------------------
    def on_tick(self) -> None:
        """Publish every message whose bag time (from the start, divided by the rate) has come."""
        if not self.started:
            if self.config.wait_for_subscribers and any(p.get_subscription_count() == 0 for p in self.pubs.values()):
                return
            self.started = True
            self.wall_start = time.monotonic()
        elapsed_ns = (time.monotonic() - self.wall_start) * self.config.rate * NS_PER_S
        while True:
            message = self.pending or next(self.stream, None)
            if message is None:  # the pass is over
                self.passes += 1
                if not self.config.loop:
                    self.timer.cancel()
                    if not self.config.linger:
                        self.done.set_result(True)
                    return
                self.stream = self.playback.messages(shift_ns=self.passes * self.playback.span_ns)
                continue
            if message.t_ns - self.playback.from_ns > elapsed_ns:
                self.pending = message
                break
            self.pending = None
            self.pubs[message.topic].publish(message.data)
        self.show_progress(None, None)

    def show_progress(self, done: int | None, total: int | None) -> None:
        """On a terminal, at most every PROGRESS_S: simulated time played / total and the rate."""
        now = time.monotonic()
        if not sys.stderr.isatty() or now - self.progress_wall < PROGRESS_S:
            return
        self.progress_wall = now
        wall_s = max(now - self.wall_start, 1e-9)
        total_s = self.playback.span_ns / NS_PER_S
        if done is not None:
            played_s = total_s * done / max(total, 1)
        else:
            played_s = min(wall_s * self.config.rate, total_s * (self.passes + 1))
        print(f"\r{played_s:9.2f} / {total_s:.2f} s  ({played_s / wall_s:.1f}x real time)", end="", file=sys.stderr,
              flush=True)


def parse_args(argv: list[str]) -> list[tuple[str, object]]:
    """The command line as (parameter, value) overrides of :class:`PlayerConfig` (ROS arguments removed)."""
    parser = OneLineParser(prog="shipvib-play", description=__doc__.splitlines()[0].split(": ", 1)[1])
    parser.add_argument("bag", nargs="?", help="the bag to play (rosbag2 directory)")
    parser.add_argument("--topics", nargs="+", default=None, metavar="T", help="topics to play (default: all)")
    parser.add_argument("--exclude", nargs="+", default=None, metavar="T", help="topics not to play")
    parser.add_argument("--remap", nargs="+", default=None, metavar="OLD:=NEW", help="rename topics")
    pace = parser.add_mutually_exclusive_group()
    pace.add_argument("--rate", type=float, help="wall-paced at R times the recorded speed (default 1)")
    pace.add_argument("--lockstep", action="store_true", default=None, help="as fast as the graph takes it, lossless")
    parser.add_argument("--clock", action="store_true", default=None, help="publish /clock")
    parser.add_argument("--start-offset", type=float, dest="start_offset_s", metavar="S", help="start S s in")
    parser.add_argument("--duration", type=float, dest="duration_s", metavar="S", help="play S s")
    parser.add_argument("--loop", action="store_true", default=None, help="play again and again")
    parser.add_argument("--wait-for-subscribers", action="store_true", default=None,
                        help="start once every played topic has a subscriber")
    args = vars(parser.parse_args(argv))
    args["source_bag"] = args.pop("bag")
    return [(name, list(v) if isinstance(v, list) else v) for name, v in args.items() if v is not None]


def main(args: list[str] | None = None) -> int:
    """Play a bag until it is over, or Ctrl-C."""
    argv = sys.argv if args is None else ["shipvib-play", *args]
    from rclpy.parameter import Parameter

    try:
        overrides = [Parameter(name, value=value) for name, value in parse_args(remove_ros_args(argv)[1:])]
    except InputError as err:
        print(f"shipvib-play: error: {err}", file=sys.stderr)
        return 2
    return run_node(lambda **kw: Player(parameter_overrides=overrides, **kw), argv)


if __name__ == "__main__":
    raise SystemExit(main())
