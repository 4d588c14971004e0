"""The per-sample lever-arm form on floats equals the array form (the readable reference)."""

import numpy as np

from shipvib_common.lever_arm import point_acceleration, point_motion_rows, point_position, point_velocity
from shipvib_common.rotation import rotation_matrix, rotation_rows


def test_the_float_form_equals_the_array_form():
    rng = np.random.default_rng(7)
    for _ in range(200):
        rpy, r, p, v, w, a, b = (rng.normal(size=3) * s for s in (0.5, 30.0, 5.0, 2.0, 0.3, 1.0, 0.2))
        rot = rotation_matrix(*rpy)
        fast = point_motion_rows(tuple(p), rotation_rows(*rpy), tuple(r), tuple(v), tuple(w), tuple(a), tuple(b))
        reference = (point_position(p, rot, r), point_velocity(v, w, rot, r), point_acceleration(a, w, b, rot, r))
        for got, expected in zip(fast, reference, strict=True):
            np.testing.assert_allclose(got, expected, rtol=1e-13, atol=1e-12)
