"""Node ``hexapod_plant``: /platform/leg_setpoints -> /platform/pose, leg_state, joint_states, tracking_error.

The simulated eMotion-1500 (top and legs, drives, end stops; ``plant``) under its leg
controller (the seed's PID or the model feed-forward), integrated internally at
``control_rate_hz`` between set-points. Parameters: the fields of :class:`PlantSettings`,
:class:`ControllerSettings`, :class:`PidGains`, :class:`ActuatorLimits`, :class:`DriveModel` and
:class:`EnvelopeConfig`.
The k-th set-point takes its time, and the feed-forward its reference pose, from the k-th
/platform/reference. Each sample's state goes out as the measured pose, the leg-state table, the
legs as a JointState (same stamp as the pose) and the tracking error (``tracking_error``: the pose
minus that sample's reference, stamped by its pose).

In realtime mode the plant watches its set-points on the wall clock: when none came for
``setpoint_timeout_s`` before the run's last sample, it parks (``parking``: back to the neutral
pose along the engage/park generator, inside the envelope of :class:`EnvelopeConfig`), publishing
one sample per sample period of wall time (at ``realtime_factor``), and ignores set-points that come
after. In lockstep the set-points are the plant's clock: while none comes, no time passes.
"""

from __future__ import annotations

import time

from geometry_msgs.msg import PoseStamped
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from shipvib_common import contract
from shipvib_common.manifest import node_name
from shipvib_common.multiarray import labelled_table, vector_of
from shipvib_common.node_main import run_node
from shipvib_common.pairing import KthPairer
from shipvib_common.parameters import declare_config
from shipvib_common.pose import leg_joint_state, ns_from_stamp, pose_of, pose_stamped
from shipvib_common.qos import DATA_QOS
from shipvib_common.run_timing import last_sample_s
from shipvib_platform.actuator import ActuatorLimits, DriveModel
from shipvib_platform.controller import ControllerSettings
from shipvib_platform.envelope import Envelope, EnvelopeConfig
from shipvib_platform.parking import Parking
from shipvib_platform.pid import PidGains
from shipvib_platform.sampling import PlantSettings, build_plant
from shipvib_platform.tracking_error import tracking_error


class HexapodPlantNode(Node):
    """Wiring: leg set-points in; measured pose, leg state, joint states and tracking error out, one per sample."""

    def __init__(self, **node_kwargs) -> None:
        super().__init__(node_name(__name__), **node_kwargs)
        settings = declare_config(self, PlantSettings)
        control = declare_config(self, ControllerSettings)
        gains = declare_config(self, PidGains)
        limits = declare_config(self, ActuatorLimits)
        drive = declare_config(self, DriveModel)
        envelope = declare_config(self, EnvelopeConfig)
        self.core = build_plant(gains, settings, limits, drive, control)
        self.settings = settings
        self.period_ns = round(1e9 / settings.sample_rate_hz)
        self.span_ns = round(last_sample_s(settings.duration_s, settings.sample_rate_hz) * 1e9)
        self.make_envelope = lambda: Envelope(self.core.plant.hexapod.geometry, limits, envelope,
                                              settings.sample_rate_hz)
        self.parking: Parking | None = None
        self.first_ns: int | None = None
        self.last_arrival_s: float | None = None  # wall (monotonic) time of the last set-point
        self.pose_pub = self.create_publisher(PoseStamped, contract.PLATFORM_POSE, DATA_QOS)
        self.leg_pub = self.create_publisher(Float64MultiArray, contract.LEG_STATE, DATA_QOS)
        self.joint_pub = self.create_publisher(JointState, contract.JOINT_STATES, DATA_QOS)
        self.error_pub = self.create_publisher(Float64MultiArray, contract.TRACKING_ERROR, DATA_QOS)
        self.pairer = KthPairer(self.on_sample)
        self.create_subscription(PoseStamped, contract.PLATFORM_REFERENCE, self.pairer.stamped, DATA_QOS)
        self.create_subscription(Float64MultiArray, contract.LEG_SETPOINTS, self.pairer.data, DATA_QOS)
        if settings.mode == "realtime" and settings.setpoint_timeout_s > 0.0:
            wall_period_s = 1e-9 * self.period_ns / settings.realtime_factor  # the run's pace: one sample per tick
            self.create_timer(wall_period_s, lambda: self.on_tick(time.monotonic()),
                              clock=Clock(clock_type=ClockType.STEADY_TIME))

    def on_sample(self, reference: PoseStamped, setpoints: Float64MultiArray) -> None:
        """Run the loop up to this sample, publish the measured state, take the new set-point."""
        if self.parking is not None:
            self.get_logger().error("a set-point after the park on lost set-points: ignored (the run is over for "
                                    "the platform)", throttle_duration_sec=10.0)
            return
        t_ns = ns_from_stamp(reference.header.stamp)
        position, rpy = pose_of(reference)
        self.core.sample(t_ns, vector_of(setpoints, contract.N_LEGS), position, rpy)
        self.first_ns = t_ns if self.first_ns is None else self.first_ns
        self.last_arrival_s = time.monotonic()
        self.publish_state(t_ns)

    def on_tick(self, now_s: float) -> None:
        """Realtime watchdog at wall time ``now_s`` [s]: park when the set-points stopped before the run's end."""
        if self.parking is None:
            if (self.last_arrival_s is None or self.core.samples < 2
                    or self.core.t_ns - self.first_ns >= self.span_ns
                    or now_s - self.last_arrival_s < self.settings.setpoint_timeout_s):
                return
            self.get_logger().warning(
                f"no set-point for {now_s - self.last_arrival_s:.2f} s after t = {self.core.t_ns * 1e-9:.3f} s: "
                f"parking (back to the neutral pose over {self.settings.setpoint_park_s:g} s)")
            self.parking = Parking(self.core, self.make_envelope(), self.settings.setpoint_park_s, self.period_ns)
        if not self.parking.done:
            self.publish_state(self.parking.step())

    def publish_state(self, t_ns: int) -> None:
        """Publish the sample at ``t_ns``: pose, leg state, joint states, tracking error, in this order.

        The tracking error's reference is the sample's own (the plant's last: the k-th /platform/reference,
        or the park's pose), and its k-th message belongs to the k-th pose.
        """
        plant = self.core.plant
        position, rpy, legs = plant.position_m, plant.rpy_rad, plant.leg_state
        reference = self.core.last_references[0]
        self.pose_pub.publish(pose_stamped(t_ns, contract.PLATFORM_BASE_FRAME, position, rpy))
        self.leg_pub.publish(labelled_table(legs, contract.LEG_STATE_FIELDS, "leg"))
        self.joint_pub.publish(leg_joint_state(t_ns, legs))
        self.error_pub.publish(labelled_table(tracking_error(position, rpy, reference[:3], reference[3:]),
                                              contract.TRACKING_ERROR_FIELDS, "component"))


def main(args: list[str] | None = None) -> int:
    """Run the hexapod plant until Ctrl-C."""
    return run_node(HexapodPlantNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
