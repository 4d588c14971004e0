"""Node ``ship_motion``: /clock + /waves/elevation -> /ship/pose (CG) and /ship/point/* (frame ``world``).

Parameters: the fields of :class:`ShipConfig` (model, hull, mass, damping, mooring, grid, point on board,
hydrodynamic database). The ``bem`` and ``rao`` models (``shipvib_ship.models``) read their database at
start (a bad one: exit 2) and take the sea from the latched /waves/components; samples that come before it
wait for it.
Per sample, after the CG's pose: the point on board's pose, twist and accel (``point_m``,
``SampledShip.point_motion``), same stamp. Publishes once, latched: the hull sample points on
/ship/hull_points, so the wave generator samples the sea where this hull integrates it, and the hull's box
(length, beam, height keel to deck, KG) on /ship/hull_box, for the 3D scene.
"""

from __future__ import annotations

import numpy as np
from geometry_msgs.msg import AccelStamped, PoseStamped, TwistStamped
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Float64MultiArray

from shipvib_common import contract
from shipvib_common.manifest import node_name
from shipvib_common.multiarray import labelled_table, table_of
from shipvib_common.node_main import run_node
from shipvib_common.pairing import KthPairer
from shipvib_common.parameters import declare_config
from shipvib_common.pose import accel_stamped, ns_from_stamp, pose_stamped, twist_stamped
from shipvib_common.qos import DATA_QOS, LATCHED_QOS
from shipvib_ship.config import ShipConfig
from shipvib_ship.excitation import SeaComponents
from shipvib_ship.models import build_ship_model, hull_points, load_ship_database, needs_sea_components
from shipvib_ship.sampling import SampledShip

#: Fraction of the sea's variance outside the database's frequency grid above which ship_motion warns.
OUTSIDE_WARNING = 0.01


class ShipMotionNode(Node):
    """Wiring: wave samples in, ship CG pose and the point on board's pose, twist and accel out, one per sample."""

    def __init__(self, **node_kwargs) -> None:
        super().__init__(node_name(__name__), **node_kwargs)
        config = self.config = declare_config(self, ShipConfig)
        self.database = load_ship_database(config)  # bem, rao: read and checked now, before any sample
        self.core = None if needs_sea_components(config) else SampledShip(build_ship_model(config))
        self.waiting: list[tuple[Clock, Float64MultiArray]] = []  # samples that came before the sea's components
        self.pose_pub = self.create_publisher(PoseStamped, contract.SHIP_POSE, DATA_QOS)
        self.point_pose_pub = self.create_publisher(PoseStamped, contract.SHIP_POINT_POSE, DATA_QOS)
        self.point_twist_pub = self.create_publisher(TwistStamped, contract.SHIP_POINT_TWIST, DATA_QOS)
        self.point_accel_pub = self.create_publisher(AccelStamped, contract.SHIP_POINT_ACCEL, DATA_QOS)
        x_m, y_m, _ = hull_points(config)
        self.latch(contract.HULL_POINTS, labelled_table(np.vstack([x_m, y_m]), contract.HULL_POINT_FIELDS, "point"))
        box = [[getattr(config, field)] for field in contract.HULL_BOX_FIELDS]  # its fields are ShipConfig's
        self.latch(contract.HULL_BOX, labelled_table(np.array(box), contract.HULL_BOX_FIELDS, "hull"))
        self.create_subscription(Float64MultiArray, contract.WAVE_COMPONENTS, self.on_components, LATCHED_QOS)
        self.pairer = KthPairer(self.on_sample)
        self.create_subscription(Clock, contract.CLOCK, self.pairer.stamped, DATA_QOS)
        self.create_subscription(Float64MultiArray, contract.WAVE_ELEVATION, self.pairer.data, DATA_QOS)

    def latch(self, topic: str, msg: Float64MultiArray) -> None:
        """Publish ``msg`` once on ``topic``, latched (late subscribers still get it)."""
        self.create_publisher(Float64MultiArray, topic, LATCHED_QOS).publish(msg)

    def on_components(self, msg: Float64MultiArray) -> None:
        """bem, rao: the sea's components; build the model (once) and run the samples that waited for them."""
        if self.core is not None:  # waterplane (it reads the elevation), or built already
            return
        sea = SeaComponents.from_rows(table_of(msg, contract.WAVE_COMPONENT_FIELDS))
        model = build_ship_model(self.config, sea, self.database)
        outside = model.energy_outside_grid  # bem and rao: the sea's variance outside the database's grid
        if outside > OUTSIDE_WARNING:
            self.get_logger().warning(f"{outside:.1%} of the sea's variance lies outside the frequency grid of "
                                      f"{self.config.hydro_database or 'the seed database'}: those below it load "
                                      "the ship as its lowest frequency does, those above it not at all "
                                      "(docs/hydrodynamics.md)")
        self.core = SampledShip(model)
        waiting, self.waiting = self.waiting, []
        for clock, elevation in waiting:
            self.on_sample(clock, elevation)

    def on_sample(self, clock: Clock, elevation: Float64MultiArray) -> None:
        """Integrate the ship to this sample's time; publish its pose, then the point's pose, twist and accel."""
        if self.core is None:
            self.waiting.append((clock, elevation))
            return
        t_ns = ns_from_stamp(clock.clock)
        position, rpy = self.core.sample(t_ns, table_of(elevation, contract.WAVE_FIELDS))
        point = self.core.point_motion()
        frame = contract.WORLD_FRAME
        self.pose_pub.publish(pose_stamped(t_ns, frame, position, rpy))
        self.point_pose_pub.publish(pose_stamped(t_ns, frame, point.position_m, rpy))
        self.point_twist_pub.publish(twist_stamped(t_ns, frame, point.velocity_m_s, point.omega_rad_s))
        self.point_accel_pub.publish(accel_stamped(t_ns, frame, point.acceleration_m_s2, point.alpha_rad_s2))


def main(args: list[str] | None = None) -> int:
    """Run the ship-motion node until Ctrl-C."""
    return run_node(ShipMotionNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
