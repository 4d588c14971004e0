"""ship_motion latches /ship/hull_box: the box hull of its ShipConfig (length, beam, height, KG), once."""

import numpy as np
from harness import latched_messages
from rclpy.parameter import Parameter
from std_msgs.msg import Float64MultiArray

from shipvib_common import contract
from shipvib_common.multiarray import table_of
from shipvib_common.qos import LATCHED_QOS
from shipvib_ship.ship_motion import ShipMotionNode

HULL = {"length_m": 120.0, "beam_m": 18.0, "height_m": 11.0, "kg_m": 4.5, "mass_kg": 5.0e6}


def test_ship_motion_latches_the_hull_box_of_its_config(context):
    node = ShipMotionNode(context=context, parameter_overrides=[Parameter(k, value=v) for k, v in HULL.items()])
    try:
        (msg,) = latched_messages(context, node, contract.HULL_BOX, Float64MultiArray)  # a late subscriber's
        (publisher,) = [p for p in node.publishers if p.topic_name == contract.HULL_BOX]
        assert publisher.qos_profile.durability == LATCHED_QOS.durability and publisher.qos_profile.depth == 1
        assert [(d.label, d.size) for d in msg.layout.dim] == [(",".join(contract.HULL_BOX_FIELDS), 4), ("hull", 1)]
        np.testing.assert_array_equal(table_of(msg, contract.HULL_BOX_FIELDS)[:, 0],
                                      [HULL["length_m"], HULL["beam_m"], HULL["height_m"], HULL["kg_m"]])
    finally:
        node.destroy_node()
