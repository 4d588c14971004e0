import numpy as np
import pytest

from shipvib_common.multiarray import labelled_table, labelled_vector, table_of, vector_of
from shipvib_common.pose import (
    accel_of,
    accel_stamped,
    ns_from_stamp,
    pose_of,
    pose_stamped,
    stamp_from_ns,
    twist_of,
    twist_stamped,
)
from shipvib_common.rotation import wire_rpy


def test_table_round_trip_and_row_major_layout():
    rows = np.arange(18.0).reshape(3, 6)
    msg = labelled_table(rows, ("length_m", "velocity_m_s", "force_n"), "leg")
    assert [d.label for d in msg.layout.dim] == ["length_m,velocity_m_s,force_n", "leg"]
    assert [d.size for d in msg.layout.dim] == [3, 6]
    assert [d.stride for d in msg.layout.dim] == [18, 6]
    assert list(msg.data[:6]) == list(rows[0])  # field 0 of every leg first
    np.testing.assert_array_equal(table_of(msg, ("length_m", "velocity_m_s", "force_n")), rows)


def test_table_rejects_wrong_fields():
    msg = labelled_table(np.zeros((2, 4)), ("x_m", "y_m"), "point")
    with pytest.raises(ValueError, match="do not match"):
        table_of(msg, ("eta_m", "y_m"))
    with pytest.raises(ValueError, match="shape"):
        labelled_table(np.zeros((3, 4)), ("x_m", "y_m"), "point")


def test_vector_round_trip():
    msg = labelled_vector(np.linspace(1.0, 2.0, 6), "leg")
    assert msg.layout.dim[0].label == "leg" and msg.layout.dim[0].size == 6
    np.testing.assert_array_equal(vector_of(msg, 6), np.linspace(1.0, 2.0, 6))
    with pytest.raises(ValueError, match="expected 5"):
        vector_of(msg, 5)


def test_stamps_are_exact_integers():
    for t_ns in (0, 1, 999_999_999, 1_000_000_000, 299_990_000_000, 2**40 + 7):
        assert ns_from_stamp(stamp_from_ns(t_ns)) == t_ns


def test_pose_round_trip_and_wire_rpy():
    rpy = np.array([0.1, -0.2, 2.5])
    msg = pose_stamped(10_000_000, "world", np.array([1.0, -2.0, 3.0]), rpy)
    assert msg.header.frame_id == "world" and ns_from_stamp(msg.header.stamp) == 10_000_000
    position, decoded = pose_of(msg)
    np.testing.assert_array_equal(position, [1.0, -2.0, 3.0])
    np.testing.assert_allclose(decoded, rpy, atol=1e-14)
    np.testing.assert_array_equal(wire_rpy(rpy), decoded)  # the offline runner's model of the wire is exact


@pytest.mark.parametrize(("build", "parse", "body"), [(twist_stamped, twist_of, "twist"),
                                                      (accel_stamped, accel_of, "accel")])
def test_twist_and_accel_round_trip_exactly(build, parse, body):
    linear, angular = np.array([0.1, -2.0, 1.0 / 3.0]), np.array([np.pi, -1e-300, 7.0])
    msg = build(2**40 + 7, "world", linear, angular)
    assert msg.header.frame_id == "world" and ns_from_stamp(msg.header.stamp) == 2**40 + 7
    assert type(getattr(msg, body).linear.x) is float  # Python floats, as pose_stamped writes them
    got_linear, got_angular = parse(msg)
    np.testing.assert_array_equal(got_linear, linear)  # float64 passes unchanged
    np.testing.assert_array_equal(got_angular, angular)
