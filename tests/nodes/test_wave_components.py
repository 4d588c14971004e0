"""wave_generator latches /waves/components: the very components whose sum is /waves/elevation."""

import numpy as np
from harness import latched_messages
from rclpy.parameter import Parameter
from std_msgs.msg import Float64MultiArray

from shipvib_common import contract
from shipvib_common.multiarray import labelled_table, table_of
from shipvib_common.ramp import ramp_factor
from shipvib_ship.excitation import SeaComponents
from shipvib_waves.config import SeaConfig
from shipvib_waves.synthesis import build_wave_field
from shipvib_waves.wave_generator import WaveGenerator

SEA = {"spreading": "cos2s", "n_components": 12, "n_directions": 5, "seed": 4, "ramp_s": 3.0, "hs_m": 2.0,
       "tp_s": 9.0}


def test_the_latched_table_is_the_sea_and_sums_to_the_elevation_topic(context):
    node = WaveGenerator(context=context, parameter_overrides=[Parameter(k, value=v) for k, v in SEA.items()])
    try:
        (msg,) = latched_messages(context, node, contract.WAVE_COMPONENTS, Float64MultiArray)  # a late subscriber's
        k_count = SEA["n_components"] * SEA["n_directions"]
        assert [(d.label, d.size) for d in msg.layout.dim] == [(",".join(contract.WAVE_COMPONENT_FIELDS), 6),
                                                                 ("component", k_count)]
        sea = SeaComponents.from_rows(table_of(msg, contract.WAVE_COMPONENT_FIELDS))
        field = build_wave_field(SeaConfig(**SEA))
        np.testing.assert_array_equal(sea.omega_rad_s, field.omega_rad_s)
        np.testing.assert_array_equal(sea.amplitude_m, field.amplitude_m)
        assert sea.ramp_s == SEA["ramp_s"]
        # The table's law, summed by hand at two points and two times (one inside the ramp), is the elevation
        # row the wave generator publishes on /waves/elevation at those points.
        x, y = np.array([0.0, 31.0]), np.array([0.0, -4.0])
        node.on_hull_points(labelled_table(np.vstack([x, y]), contract.HULL_POINT_FIELDS, "point"))
        for t in (1.2, 7.5):
            r = float(ramp_factor(t, sea.ramp_s)[0])
            phase = (sea.omega_rad_s * t - sea.k_rad_m * (np.outer(x, np.cos(sea.direction_rad))
                                                            + np.outer(y, np.sin(sea.direction_rad))) + sea.phase_rad)
            by_hand = r * (sea.amplitude_m * np.cos(phase)).sum(axis=1)
            np.testing.assert_allclose(node.evaluator.evaluate(t)[0], by_hand, rtol=0, atol=1e-12)
    finally:
        node.destroy_node()


def test_a_bad_table_is_refused_with_its_reason():
    rows = np.ones((6, 3))
    rows[5] = [0.0, 1.0, 0.0]  # a ramp that differs between components
    for bad, words in ((np.ones((5, 3)), "table"), (rows, "ramp_s"), (np.full((6, 2), np.nan), "finite")):
        try:
            SeaComponents.from_rows(bad)
        except ValueError as err:
            assert words in str(err)
        else:
            raise AssertionError(f"accepted {bad}")
