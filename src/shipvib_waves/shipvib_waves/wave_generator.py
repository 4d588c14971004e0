"""Node ``wave_generator``: the sea and the run's clock -> /clock + /waves/elevation.

Parameters: the fields of :class:`SeaConfig` (spectrum, Hs, Tp or level, spreading,
direction, depth, seed, components, ramp) and of :class:`RunConfig` (mode, sample
rate, duration, real-time factor, whether to wait for the recorder). It samples the sea
at the hull points latched by ship_motion on /ship/hull_points, then publishes sample k
(/clock, then /waves/elevation). At start it latches the sea's components on /waves/components (a
ship model that synthesises its own wave loads reads them). In realtime, it sends sample 0 and starts the wall clock
once sample 0's platform pose is back (a link that matched late would otherwise lose the
samples beyond its history). In lockstep, it keeps ``lockstep_window`` samples in
flight: sample k + W goes out once the platform pose of sample k is back (and, with
``wait_for_recorder``, once the recorder holds sample k: /shipvib/recorded). After the last
sample it latches /shipvib/run_complete. What may go out when is decided by
:class:`shipvib_waves.timing.Pacer`.
"""

from __future__ import annotations

import time

from geometry_msgs.msg import PoseStamped
from rclpy.clock import Clock as WallClock
from rclpy.clock import ClockType
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Bool, Float64MultiArray, UInt64

from shipvib_common import contract
from shipvib_common.manifest import node_name
from shipvib_common.multiarray import labelled_table, table_of
from shipvib_common.node_main import run_node
from shipvib_common.parameters import declare_config
from shipvib_common.pose import ns_from_stamp, stamp_from_ns
from shipvib_common.qos import DATA_QOS, LATCHED_QOS
from shipvib_waves.config import SeaConfig
from shipvib_waves.synthesis import build_wave_field
from shipvib_waves.timing import Pacer, RunConfig


class WaveGenerator(Node):
    """Wiring: hull points in, the run's samples out, paced by what comes back (a :class:`Pacer`)."""

    def __init__(self, **node_kwargs) -> None:
        super().__init__(node_name(__name__), **node_kwargs)
        self.sea = declare_config(self, SeaConfig)
        self.run = declare_config(self, RunConfig)
        self.field = build_wave_field(self.sea)
        self.pacer = Pacer(self.run.n_samples, self.run.lockstep_window, self.run.wait_for_recorder)
        self.evaluator = None
        self.recorder_ready = not self.run.wait_for_recorder
        self.started = False
        self.timer = None
        self.wall_start = 0.0
        self.paced_wall_s = 0.0  # wall time of the paced part of the run, once it is over
        self.clock_pub = self.create_publisher(Clock, contract.CLOCK, DATA_QOS)
        self.wave_pub = self.create_publisher(Float64MultiArray, contract.WAVE_ELEVATION, DATA_QOS)
        self.complete_pub = self.create_publisher(UInt64, contract.RUN_COMPLETE, LATCHED_QOS)
        self.components_pub = self.create_publisher(Float64MultiArray, contract.WAVE_COMPONENTS, LATCHED_QOS)
        self.components_pub.publish(labelled_table(self.field.table(), contract.WAVE_COMPONENT_FIELDS, "component"))
        self.create_subscription(Float64MultiArray, contract.HULL_POINTS, self.on_hull_points, LATCHED_QOS)
        self.create_subscription(Bool, contract.RECORDER_READY, self.on_recorder_ready, LATCHED_QOS)
        self.create_subscription(PoseStamped, contract.PLATFORM_POSE, self.on_platform_pose, DATA_QOS)
        self.create_subscription(UInt64, contract.RECORDED, self.on_recorded, DATA_QOS)
        for note in self.sea.warnings():
            self.get_logger().warning(note)
        self.get_logger().info(
            f"{self.run.mode}: {self.run.n_samples} samples at {self.run.sample_rate_hz:g} Hz, "
            f"{self.field.n_components} wave components; waiting for the hull points"
            + ("" if self.recorder_ready else " and the recorder")
        )

    def on_hull_points(self, msg: Float64MultiArray) -> None:
        """Build the evaluator at the hull's sample points (once)."""
        if self.evaluator is None:
            x_m, y_m = table_of(msg, contract.HULL_POINT_FIELDS)
            self.evaluator = self.field.point_evaluator(x_m, y_m)
            self.start_if_ready()

    def on_recorder_ready(self, msg: Bool) -> None:
        """The recorder has matched every topic."""
        self.recorder_ready = self.recorder_ready or msg.data
        self.start_if_ready()

    def start_if_ready(self) -> None:
        """Publish the first window (lockstep) or the first sample (realtime, see ``on_platform_pose``)."""
        if self.started or self.evaluator is None or not self.recorder_ready:
            return
        self.started = True
        self.wall_start = time.monotonic()
        if self.run.mode == "lockstep":
            self.publish_due()
        else:
            self.publish_next()

    def start_wall_clock(self) -> None:
        """Realtime: sample 0 is back, so every link of the chain is connected; pace the rest on the wall."""
        answered_s = time.monotonic() - self.wall_start
        self.get_logger().info(f"realtime: the graph answered sample 0 after {answered_s:.2f} s")
        self.wall_start = time.monotonic()
        period_s = 1.0 / (self.run.sample_rate_hz * self.run.realtime_factor)
        self.timer = self.create_timer(period_s, self.on_tick, clock=WallClock(clock_type=ClockType.STEADY_TIME))

    def publish_due(self) -> None:
        """Lockstep: publish what the pacer allows."""
        if self.started:
            for _ in range(self.pacer.due()):
                self.publish_next()

    def publish_next(self) -> None:
        """Publish the next sample: its clock tick, then the sea at the hull points."""
        t_ns = self.run.sample_time_ns(self.pacer.published)
        self.clock_pub.publish(Clock(clock=stamp_from_ns(t_ns)))
        wave = self.evaluator.evaluate(t_ns * 1e-9)
        self.wave_pub.publish(labelled_table(wave, contract.WAVE_FIELDS, "point"))
        self.pacer.published += 1

    def on_platform_pose(self, msg: PoseStamped) -> None:
        """A sample has been through the whole graph; in lockstep, send the next ones."""
        self.pacer.pose_back(ns_from_stamp(msg.header.stamp) // self.run.sample_period_ns)
        if self.run.mode == "lockstep":
            if self.pacer.all_back:
                self.finish()
            else:
                self.publish_due()
        elif self.timer is None:
            self.start_wall_clock()

    def on_recorded(self, msg: UInt64) -> None:
        """The recorder holds ``msg.data`` samples on every topic; in lockstep, send the next ones."""
        self.pacer.recorder_holds(msg.data)  # no effect unless the pacer waits for the recorder
        if self.run.mode == "lockstep":
            self.publish_due()

    def on_tick(self) -> None:
        """Real time: publish on the wall clock; count samples whose pose was not back in time."""
        self.pacer.tick()
        if not self.pacer.all_published:
            self.publish_next()
        else:
            self.timer.cancel()
            self.finish()

    def finish(self) -> None:
        """Latch the number of samples on /shipvib/run_complete and report the pace."""
        wall_s = self.paced_wall_s = time.monotonic() - self.wall_start
        sim_s = self.run.sample_time_ns(self.run.n_samples - 1) * 1e-9
        self.complete_pub.publish(UInt64(data=self.run.n_samples))
        misses = f", deadline misses: {self.pacer.deadline_misses}" if self.run.mode == "realtime" else ""
        self.get_logger().info(
            f"run complete: {self.run.n_samples} samples, {sim_s:g} s simulated in {wall_s:.2f} s wall "
            f"({sim_s / wall_s:.1f}x real time){misses}"
        )


def main(args: list[str] | None = None) -> int:
    """Run the wave generator until Ctrl-C."""
    return run_node(WaveGenerator, args)


if __name__ == "__main__":
    raise SystemExit(main())
