"""Read a shipvib bag (rosbag2 MCAP) into a :class:`RunRecord`, with rosbags.

The message helpers of shipvib_common only use message attributes, so they read rosbags'
deserialized messages as they read rclpy's.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml
from rosbags.rosbag2 import Reader

from shipvib_common import contract
from shipvib_common.multiarray import table_of, vector_of
from shipvib_common.pose import ns_from_stamp
from shipvib_common.rotation import euler_from_quaternion
from shipvib_control.bag.record import RunRecord
from shipvib_control.bag.sink import TYPESTORE


def _pose_arrays(msgs: list) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    stamps = np.array([ns_from_stamp(m.header.stamp) for m in msgs], dtype=np.int64)
    pos = np.array([[m.pose.position.x, m.pose.position.y, m.pose.position.z] for m in msgs]).reshape(-1, 3)
    quat = np.array(
        [[m.pose.orientation.x, m.pose.orientation.y, m.pose.orientation.z, m.pose.orientation.w] for m in msgs]
    ).reshape(-1, 4)
    return stamps, pos, euler_from_quaternion(quat) if len(msgs) else np.zeros((0, 3))


def messages(bag: Path) -> dict[str, list]:
    """Deserialized messages of every topic of the bag, in bag-timestamp order."""
    out: dict[str, list] = {}
    with Reader(bag) as reader:
        for conn, _stamp, raw in reader.messages():
            out.setdefault(conn.topic, []).append(TYPESTORE.deserialize_cdr(raw, conn.msgtype))
    return out


def custom_data(bag: Path) -> dict[str, str]:
    """The bag's ``custom_data`` (rosbag2 metadata, version 9)."""
    info = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    return info.get("custom_data") or {}


def read_run(bag: Path | str) -> RunRecord:
    """The per-sample signals of a recorded run.

    Raises ValueError if a per-sample topic is missing or the samples do not line up.
    """
    msgs = messages(Path(bag))
    missing = [t for t in contract.PER_SAMPLE_TOPICS if t not in msgs]
    if missing:
        raise ValueError(f"bag {bag} has no messages on {missing}")
    t_ship, ship_pos, ship_rpy = _pose_arrays(msgs[contract.SHIP_POSE])
    t_ref, ref_pos, ref_rpy = _pose_arrays(msgs[contract.PLATFORM_REFERENCE])
    t_plat, plat_pos, plat_rpy = _pose_arrays(msgs[contract.PLATFORM_POSE])
    n = min(len(t_ship), len(t_ref), len(t_plat))
    if not (np.array_equal(t_ship[:n], t_ref[:n]) and np.array_equal(t_ref[:n], t_plat[:n])):
        raise ValueError(f"bag {bag}: pose stamps of ship, reference and platform do not line up")
    params = msgs.get(contract.RUN_PARAMETERS, [])
    sea = custom_data(Path(bag)).get("shipvib.sea", "")
    return RunRecord(
        t_ns=t_ship[:n],
        waves=np.array([table_of(m, contract.WAVE_FIELDS) for m in msgs[contract.WAVE_ELEVATION][:n]]),
        ship_position_m=ship_pos[:n],
        ship_rpy_rad=ship_rpy[:n],
        reference_position_m=ref_pos[:n],
        reference_rpy_rad=ref_rpy[:n],
        setpoints_m=np.array([vector_of(m, contract.N_LEGS) for m in msgs[contract.LEG_SETPOINTS][:n]]),
        platform_position_m=plat_pos[:n],
        platform_rpy_rad=plat_rpy[:n],
        leg_state=np.array([table_of(m, contract.LEG_STATE_FIELDS) for m in msgs[contract.LEG_STATE][:n]]),
        parameters=params[0].data if params else "",
        sea=sea,
    )
