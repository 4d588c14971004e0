"""Node ``signal_conditioner``: /ship/pose -> /platform/reference, /platform/leg_setpoints, /platform/conditioning.

Parameters: the fields of :class:`ConditionerConfig` (the mode, scales, washout cut-offs, limits,
engage and park, the run's ``duration_s``, and ``point_m``, the point on board whose motion the
platform reproduces), :class:`ActuatorLimits` (the legs' limits, the plant's) and
:class:`EnvelopeConfig` (stroke margins, braking). The platform is the eMotion-1500 (seed sec. 3.3).
One reference, one set-point and one account message per ship pose, same stamp.
"""

from __future__ import annotations

from geometry_msgs.msg import PoseStamped
from rclpy.node import Node
from std_msgs.msg import Float64MultiArray

from shipvib_common import contract
from shipvib_common.manifest import node_name
from shipvib_common.multiarray import labelled_table, labelled_vector
from shipvib_common.node_main import run_node
from shipvib_common.parameters import declare_config
from shipvib_common.pose import ns_from_stamp, pose_of, pose_stamped
from shipvib_common.qos import DATA_QOS
from shipvib_control.conditioning import Conditioner, ConditionerConfig
from shipvib_platform.actuator import ActuatorLimits
from shipvib_platform.envelope import EnvelopeConfig
from shipvib_platform.geometry import emotion_1500


class SignalConditioner(Node):
    """Wiring: ship pose in, conditioned reference and IK leg set-points out."""

    def __init__(self, **node_kwargs) -> None:
        super().__init__(node_name(__name__), **node_kwargs)
        config = declare_config(self, ConditionerConfig)
        limits = declare_config(self, ActuatorLimits)
        envelope = declare_config(self, EnvelopeConfig)
        self.core = Conditioner(config, emotion_1500().geometry, limits, envelope)
        self.period_ns = round(1e9 / config.sample_rate_hz)
        self.last_ns: int | None = None
        self.reference_pub = self.create_publisher(PoseStamped, contract.PLATFORM_REFERENCE, DATA_QOS)
        self.setpoint_pub = self.create_publisher(Float64MultiArray, contract.LEG_SETPOINTS, DATA_QOS)
        self.account_pub = self.create_publisher(Float64MultiArray, contract.PLATFORM_CONDITIONING, DATA_QOS)
        self.create_subscription(PoseStamped, contract.SHIP_POSE, self.on_ship_pose, DATA_QOS)

    def on_ship_pose(self, msg: PoseStamped) -> None:
        """Condition one ship pose; publish the reference, then its leg set-points."""
        t_ns = ns_from_stamp(msg.header.stamp)
        if self.last_ns is not None and t_ns - self.last_ns != self.period_ns:
            self.get_logger().error(
                f"ship poses {t_ns - self.last_ns} ns apart, but sample_rate_hz gives {self.period_ns} ns: "
                "the washout filters are designed for the wrong rate",
                throttle_duration_sec=10.0,
            )
        self.last_ns = t_ns
        position, rpy = pose_of(msg)
        ref = self.core.step(t_ns, position, rpy)
        self.reference_pub.publish(pose_stamped(t_ns, contract.PLATFORM_BASE_FRAME, ref.position_m, ref.rpy_rad))
        self.setpoint_pub.publish(labelled_vector(ref.legs_m, "leg"))
        self.account_pub.publish(labelled_table(ref.account, contract.CONDITIONING_FIELDS, "axis"))

    def destroy_node(self) -> None:
        """Log how often the limiter and the envelope acted (if the context is still up), then destroy."""
        if self.context.ok():
            self.get_logger().info(f"samples limited: {self.core.limited_samples}, held back by the envelope: "
                                   f"{self.core.envelope_samples}, ship poses not finite (the last one held): "
                                   f"{self.core.invalid_samples}")
        super().destroy_node()


def main(args: list[str] | None = None) -> int:
    """Run the signal conditioner until Ctrl-C."""
    return run_node(SignalConditioner, args)


if __name__ == "__main__":
    raise SystemExit(main())
