"""A run's bag written without ROS (rosbags' typestore, BagSink): any RunRecord as the recorder would store it.

Every per-sample topic the report reads (and /clock, which a run's bag must hold) is written in
the order the nodes publish a sample; the stored parameters and the hull points go in at t = 0,
latched, as the recorder writes them. /ship/point/twist and /ship/point/accel are not written.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from shipvib_common import contract
from shipvib_common.rotation import quaternion_from_euler
from shipvib_control.bag.cdr import TYPESTORE, clock_message, pose_message
from shipvib_control.bag.record import RunRecord
from shipvib_control.bag.sink import BagSink, bag_qos
from shipvib_platform.geometry import emotion_1500

_T = TYPESTORE.types
_ARRAY = contract.TOPIC_TYPES[contract.LEG_STATE]  # std_msgs/msg/Float64MultiArray


def _array(data: np.ndarray, dims: list[tuple[str, int, int]]) -> bytes:
    layout = _T["std_msgs/msg/MultiArrayLayout"](
        dim=[_T["std_msgs/msg/MultiArrayDimension"](label=label, size=size, stride=stride)
             for label, size, stride in dims], data_offset=0)
    msg = _T[_ARRAY](layout=layout, data=np.ascontiguousarray(data, dtype=np.float64).ravel())
    return bytes(TYPESTORE.serialize_cdr(msg, _ARRAY))


def table_message(rows: np.ndarray, fields: tuple[str, ...], item: str) -> bytes:
    """A serialized labelled table (shipvib_common.multiarray's 2-D layout): ``rows[f, i]``."""
    n_fields, n_items = rows.shape
    return _array(rows, [(",".join(fields), n_fields, n_fields * n_items), (item, n_items, n_items)])


def vector_message(values: np.ndarray, item: str) -> bytes:
    """A serialized labelled vector (the 1-D layout)."""
    return _array(values, [(item, len(values), len(values))])


def _poses(t_ns: np.ndarray, frame: str, position: np.ndarray, rpy: np.ndarray) -> list[bytes]:
    quaternions = quaternion_from_euler(*np.asarray(rpy).T)
    return [pose_message(int(t), frame, tuple(p.tolist()), tuple(q.tolist()))
            for t, p, q in zip(t_ns, position, quaternions, strict=True)]


def write_record_bag(path: Path, record: RunRecord, hull_points_m: np.ndarray | None = None,
                     parameters: str = "", sea: str = "", pose_delay_ns: int = 0) -> Path:
    """The bag of ``record``: its per-sample topics (waves only with ``hull_points_m``, (2, P)), set-up at t = 0.

    ``pose_delay_ns`` stamps /platform/pose (and so /platform/leg_state) that much late: a broken bag.
    """
    qos, latched = bag_qos(100, reliable=True, transient_local=True), bag_qos(1, reliable=True, transient_local=True)
    waves = hull_points_m is not None and record.waves.shape[2] > 0
    point = len(record.point_position_m) > 0
    conditioned = len(record.conditioning) > 0
    topics = [contract.CLOCK, *([contract.WAVE_ELEVATION] if waves else []), contract.SHIP_POSE,
              *([contract.SHIP_POINT_POSE] if point else []), contract.PLATFORM_REFERENCE, contract.LEG_SETPOINTS,
              *([contract.PLATFORM_CONDITIONING] if conditioned else []), contract.PLATFORM_POSE, contract.LEG_STATE]
    setup = [contract.RUN_PARAMETERS, *([contract.HULL_POINTS] if waves else [])]
    sink = BagSink(path, {**{t: qos for t in topics}, **{t: latched for t in setup}}, stamped_at_zero=frozenset(setup))
    sink.set_custom_data("shipvib.parameters", parameters)
    sink.set_custom_data("shipvib.sea", sea)
    sink.write(contract.RUN_PARAMETERS, bytes(TYPESTORE.serialize_cdr(_T["std_msgs/msg/String"](data=parameters),
                                                                      "std_msgs/msg/String")))
    if waves:
        sink.write(contract.HULL_POINTS, table_message(np.asarray(hull_points_m), contract.HULL_POINT_FIELDS, "point"))
    ship = _poses(record.t_ns, contract.WORLD_FRAME, record.ship_position_m, record.ship_rpy_rad)
    points = _poses(record.t_ns, contract.WORLD_FRAME, record.point_position_m, record.ship_rpy_rad) if point else []
    reference = _poses(record.t_ns, contract.PLATFORM_BASE_FRAME, record.reference_position_m, record.reference_rpy_rad)
    platform = _poses(record.t_ns + pose_delay_ns, contract.PLATFORM_BASE_FRAME, record.platform_position_m,
                      record.platform_rpy_rad)
    for k, t_ns in enumerate(record.t_ns):
        sink.write(contract.CLOCK, clock_message(int(t_ns)))
        if waves:
            sink.write(contract.WAVE_ELEVATION, table_message(record.waves[k], contract.WAVE_FIELDS, "point"))
        sink.write(contract.SHIP_POSE, ship[k])
        if point:
            sink.write(contract.SHIP_POINT_POSE, points[k])
        sink.write(contract.PLATFORM_REFERENCE, reference[k])
        sink.write(contract.LEG_SETPOINTS, vector_message(record.setpoints_m[k], "leg"))
        if conditioned:
            sink.write(contract.PLATFORM_CONDITIONING,
                       table_message(record.conditioning[k], contract.CONDITIONING_FIELDS, "axis"))
        sink.write(contract.PLATFORM_POSE, platform[k])
        sink.write(contract.LEG_STATE, table_message(record.leg_state[k], contract.LEG_STATE_FIELDS, "leg"))
    sink.close()
    return path


def synthetic_record(n: int, rate_hz: float = 100.0, points: int = 3) -> RunRecord:
    """``n`` samples of a ship heaving and pitching at 0.1 Hz, reproduced at 4 % and 1:1 with a small lag.

    Every signal is a deterministic function of time; the conditioner is fully engaged from the
    start and never limits. ``points`` hull points (waves of the same period).
    """
    geometry = emotion_1500().geometry
    t_ns = np.arange(n, dtype=np.int64) * round(1e9 / rate_hz)
    t = t_ns * 1e-9
    phase = 2 * np.pi * 0.1 * t
    ship_position = np.column_stack([0.2 * np.sin(0.5 * phase), np.zeros(n), 1.0 * np.sin(phase)])
    ship_rpy = np.column_stack([np.zeros(n), 0.03 * np.sin(phase + 0.3), 0.01 * np.cos(0.2 * phase)])
    unlimited = np.hstack([0.05 * ship_position, ship_rpy])
    unlimited[:, 2] = 0.04 * ship_position[:, 2]
    reference = geometry.neutral_position_m + unlimited[:, :3]
    lag = np.column_stack([np.zeros(n), np.zeros(n), 0.0005 * np.cos(phase)])
    legs = np.zeros((n, len(contract.LEG_STATE_FIELDS), contract.N_LEGS))
    legs[:, 0] = geometry.mid_leg_length_m + 0.02 * np.sin(phase)[:, None]
    legs[:, 1] = 0.02 * 2 * np.pi * 0.1 * np.cos(phase)[:, None]
    legs[:, 3] = 3000.0 + 500.0 * np.sin(phase)[:, None]
    conditioning = np.zeros((n, len(contract.CONDITIONING_FIELDS), len(contract.AXES)))
    conditioning[:, 0] = unlimited
    conditioning[:, 1] = [0.05, 0.05, 0.04, 1.0, 1.0, 1.0]
    conditioning[:, 4] = 1.0
    waves = np.zeros((n, len(contract.WAVE_FIELDS), points))
    waves[:, 0] = 2.0 * np.sin(phase)[:, None]
    return RunRecord(
        t_ns=t_ns, waves=waves, ship_position_m=ship_position, ship_rpy_rad=ship_rpy,
        reference_position_m=reference, reference_rpy_rad=unlimited[:, 3:], setpoints_m=legs[:, 0].copy(),
        platform_position_m=reference + lag, platform_rpy_rad=unlimited[:, 3:] + 0.5 * lag, leg_state=legs,
        conditioning=conditioning, point_position_m=ship_position.copy(), sea="synthetic: 0.1 Hz heave and pitch",
    )


def hull_points(points: int = 3) -> np.ndarray:
    """``points`` hull points along the centre line, x from -10 to 10 m (rows x_m, y_m)."""
    return np.vstack([np.linspace(-10.0, 10.0, points), np.zeros(points)])
