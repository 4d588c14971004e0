"""Read a shipvib bag (rosbag2 MCAP) into a :class:`RunRecord`, with rosbags.

The message helpers of shipvib_common only use message attributes, so they read rosbags'
deserialized messages as they read rclpy's.
"""

from __future__ import annotations

from collections.abc import Collection
from pathlib import Path

import numpy as np
from rosbags.rosbag2 import Reader

from shipvib_common import contract
from shipvib_common.multiarray import table_of, vector_of
from shipvib_common.pose import accel_of, ns_from_stamp, twist_of
from shipvib_common.rotation import euler_from_quaternion
from shipvib_control.bag.cdr import TYPESTORE
from shipvib_control.bag.metadata import custom_data
from shipvib_control.bag.record import RunRecord
from shipvib_control.bag.run_info import conditioner_point, stored_sections


def _pose_arrays(msgs: list) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    stamps = np.array([ns_from_stamp(m.header.stamp) for m in msgs], dtype=np.int64)
    pos = np.array([[m.pose.position.x, m.pose.position.y, m.pose.position.z] for m in msgs]).reshape(-1, 3)
    quat = np.array(
        [[m.pose.orientation.x, m.pose.orientation.y, m.pose.orientation.z, m.pose.orientation.w] for m in msgs]
    ).reshape(-1, 4)
    return stamps, pos, euler_from_quaternion(quat) if len(msgs) else np.zeros((0, 3))


#: The linear and angular vectors of /ship/point/twist and /ship/point/accel: parser, RunRecord fields.
_POINT_VECTORS = {
    contract.SHIP_POINT_TWIST: (twist_of, "point_velocity_m_s", "point_omega_rad_s"),
    contract.SHIP_POINT_ACCEL: (accel_of, "point_acceleration_m_s2", "point_alpha_rad_s2"),
}


def _point_arrays(msgs: dict[str, list]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Stamps [ns] and values (N, 3) of each point signal whose /ship/point/* topic is in the bag, by field."""
    out = {}
    if contract.SHIP_POINT_POSE in msgs:
        stamps, position, _ = _pose_arrays(msgs[contract.SHIP_POINT_POSE])  # orientation: the ship's
        out["point_position_m"] = stamps, position
    for topic, (parse, linear_name, angular_name) in _POINT_VECTORS.items():
        if topic in msgs:
            stamps = np.array([ns_from_stamp(m.header.stamp) for m in msgs[topic]], dtype=np.int64)
            vectors = np.array([parse(m) for m in msgs[topic]]).reshape(-1, 2, 3)
            out[linear_name], out[angular_name] = (stamps, vectors[:, 0]), (stamps, vectors[:, 1])
    return out


def messages(bag: Path) -> dict[str, list]:
    """Deserialized messages of every topic of the bag, in bag-timestamp order."""
    out: dict[str, list] = {}
    with Reader(bag) as reader:
        for conn, _stamp, raw in reader.messages():
            out.setdefault(conn.topic, []).append(TYPESTORE.deserialize_cdr(raw, conn.msgtype))
    return out


#: Per-sample topics a run's bag may lack: a replay has neither the point's topics nor a sea; a bag recorded
#: before /platform/conditioning, /platform/joint_states or /platform/tracking_error existed lacks them (the
#: report reads neither of the last two: they repeat /platform/leg_state and the poses for viewers).
OPTIONAL_TOPICS = (*contract.SHIP_POINT_TOPICS, contract.WAVE_ELEVATION, contract.PLATFORM_CONDITIONING,
                   contract.JOINT_STATES, contract.TRACKING_ERROR)


def missing_topics(topics: Collection[str]) -> list[str]:
    """The per-sample topics every run's bag holds that are not among ``topics``."""
    return [t for t in contract.PER_SAMPLE_TOPICS if t not in topics and t not in OPTIONAL_TOPICS]


def read_run(bag: Path | str) -> RunRecord:
    """The per-sample signals of a recorded run.

    /platform/conditioning is optional too (a bag recorded before it existed: shape (0, 5, 6)).
    The point on board's signals (/ship/point/*) are optional: a point signal whose topic the bag
    does not hold (a bag recorded before these topics existed, a replay of a CG motion) is an
    empty array of shape (0, 3). So is /waves/elevation (a replay has no sea): then ``waves`` has
    no points, shape (N, 4, 0).

    Raises ValueError if a per-sample topic other than /ship/point/* is missing or the samples do
    not line up.
    """
    msgs = messages(Path(bag))
    missing = missing_topics(msgs)
    if missing:
        raise ValueError(f"bag {bag} has no messages on {missing}")
    params = msgs.get(contract.RUN_PARAMETERS, [])
    parameters = params[0].data if params else ""
    return record_of(msgs, f"bag {bag}", parameters, custom_data(Path(bag)).get("shipvib.sea", ""),
                     conditioner_point(stored_sections(parameters)))


def record_of(msgs: dict[str, list], where: str, parameters: str = "", sea: str = "",
              point_m: tuple = (0.0, 0.0, 0.0)) -> RunRecord:
    """The record of deserialized per-sample messages by topic, message k of each topic being sample k.

    The record ends with the shortest topic. A topic among ``OPTIONAL_TOPICS`` that ``msgs`` lacks
    is empty (see :func:`read_run`). ValueError (naming ``where``) if the stamps do not line up.
    """
    t_ship, ship_pos, ship_rpy = _pose_arrays(msgs[contract.SHIP_POSE])
    t_ref, ref_pos, ref_rpy = _pose_arrays(msgs[contract.PLATFORM_REFERENCE])
    t_plat, plat_pos, plat_rpy = _pose_arrays(msgs[contract.PLATFORM_POSE])
    n = min(len(t_ship), len(t_ref), len(t_plat))
    if not (np.array_equal(t_ship[:n], t_ref[:n]) and np.array_equal(t_ref[:n], t_plat[:n])):
        raise ValueError(f"{where}: pose stamps of ship, reference and platform do not line up")
    point = _point_arrays(msgs)
    n = min([n, *(len(stamps) for stamps, _ in point.values())])
    conditioning = msgs.get(contract.PLATFORM_CONDITIONING)
    if conditioning is not None:
        n = min(n, len(conditioning))
    if not all(np.array_equal(stamps[:n], t_ship[:n]) for stamps, _ in point.values()):
        raise ValueError(f"{where}: stamps of /ship/point/* and /ship/pose do not line up")
    return RunRecord(
        t_ns=t_ship[:n],
        waves=np.array([table_of(m, contract.WAVE_FIELDS) for m in msgs[contract.WAVE_ELEVATION][:n]])
        if contract.WAVE_ELEVATION in msgs else np.zeros((n, len(contract.WAVE_FIELDS), 0)),
        ship_position_m=ship_pos[:n],
        ship_rpy_rad=ship_rpy[:n],
        reference_position_m=ref_pos[:n],
        reference_rpy_rad=ref_rpy[:n],
        setpoints_m=np.array([vector_of(m, contract.N_LEGS) for m in msgs[contract.LEG_SETPOINTS][:n]]),
        platform_position_m=plat_pos[:n],
        platform_rpy_rad=plat_rpy[:n],
        leg_state=np.array([table_of(m, contract.LEG_STATE_FIELDS) for m in msgs[contract.LEG_STATE][:n]]),
        **{name: values[:n] for name, (_, values) in point.items()},
        **({"conditioning": np.array([table_of(m, contract.CONDITIONING_FIELDS) for m in conditioning[:n]])}
           if conditioning is not None else {}),
        parameters=parameters,
        sea=sea,
        point_m=point_m,
    )
