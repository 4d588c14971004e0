"""ship_motion with model bem: samples that come before the sea's components wait for them, then run in order."""

import numpy as np
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock

from shipvib_common import contract
from shipvib_common.multiarray import labelled_table
from shipvib_common.pose import stamp_from_ns
from shipvib_ship.config import ShipConfig
from shipvib_ship.excitation import SeaComponents
from shipvib_ship.models import build_ship_model, hull_points
from shipvib_ship.sampling import SampledShip
from shipvib_ship.ship_motion import ShipMotionNode

PERIOD_NS = 10_000_000


def test_samples_wait_for_the_components_and_then_equal_the_model_run_by_hand(context):
    node = ShipMotionNode(context=context, parameter_overrides=[Parameter("model", value="bem")])
    try:
        sea = SeaComponents.regular(0.9, 1.5, 2.0, ramp_s=0.5)
        x_m, _, _ = hull_points(ShipConfig())
        calm = np.zeros((4, x_m.size))  # the elevation is only the pairing's partner for bem
        published = []
        node.pose_pub.publish = published.append
        for k in range(3):
            node.pairer.stamped(Clock(clock=stamp_from_ns(k * PERIOD_NS)))
            node.pairer.data(labelled_table(calm, contract.WAVE_FIELDS, "point"))
        assert published == [] and len(node.waiting) == 3  # no sea yet: nothing is computed
        node.on_components(labelled_table(np.vstack([sea.omega_rad_s, sea.k_rad_m, sea.direction_rad,
                                                     sea.amplitude_m, sea.phase_rad, [sea.ramp_s]]),
                                          contract.WAVE_COMPONENT_FIELDS, "component"))
        assert node.waiting == [] and len(published) == 3
        by_hand = SampledShip(build_ship_model(ShipConfig(model="bem"), sea))
        for k, msg in enumerate(published):
            position, _ = by_hand.sample(k * PERIOD_NS, calm)
            got = msg.pose.position
            np.testing.assert_array_equal([got.x, got.y, got.z], position)
        assert abs(published[-1].pose.position.z - published[0].pose.position.z) > 0  # the wave moved it
        core = node.core
        node.on_components(labelled_table(np.ones((6, 1)), contract.WAVE_COMPONENT_FIELDS, "component"))
        assert node.core is core  # built once: a second table changes nothing
    finally:
        node.destroy_node()
