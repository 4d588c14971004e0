"""The platform's tracking error: its measured pose minus the reference pose of the same sample.

Three rows (``contract.TRACKING_ERROR_FIELDS``), columns x, y, z, all in ``platform_base``:

- ``position_m``: p_actual - p_reference [m];
- ``rotation_rad``: the rotation vector (axis times angle, the log map of SO(3)) of R_actual R_reference^T
  [rad]: the rotation that carries the reference orientation onto the actual one, in the base frame; its
  norm is the report's orientation error (the geodesic angle, ``shipvib_common.rotation.rotation_angle``);
- ``euler_rad``: the ZYX roll, pitch and yaw of the actual pose minus the reference's, each wrapped to
  (-pi, pi] [rad] (what a per-axis plot shows; near gimbal lock the rotation vector is the one to read).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from shipvib_common.rotation import rotation_matrix, rotation_vector, wrapped_angle


def tracking_error(position_m: ArrayLike, rpy_rad: ArrayLike, reference_position_m: ArrayLike,
                   reference_rpy_rad: ArrayLike) -> np.ndarray:
    """The (3, 3) tracking error of one sample: rows position_m, rotation_rad, euler_rad; columns x, y, z.

    ``position_m`` (3,) [m] and ``rpy_rad`` (3,) [rad] are the actual pose of the top in ``platform_base``,
    the ``reference_*`` the asked one.
    """
    roll, pitch, yaw = (float(a) for a in rpy_rad)
    reference = [float(a) for a in reference_rpy_rad]
    relative = rotation_matrix(roll, pitch, yaw) @ rotation_matrix(*reference).T  # R_actual R_reference^T
    return np.array([
        np.subtract(position_m, reference_position_m, dtype=float),
        rotation_vector(relative),
        wrapped_angle(np.subtract((roll, pitch, yaw), reference)),
    ])  # fmt: skip
