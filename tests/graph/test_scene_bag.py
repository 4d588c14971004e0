"""The scene in a recorded bag: exactly one /scene/markers per due /platform/pose stamp, each with its own
sample's sea; a replay, configured by the launcher, has the same scenes without the sea.

The bag is read with rosbags (its own typestore, not the project's parsers); the k-th /waves/elevation in
bag order is sample k (one per sample from sample 0, in lockstep).
"""

from __future__ import annotations

import argparse

import numpy as np
import pytest
from harness import PARAMS, run_graph_in_process
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_typestore

from shipvib_common import contract
from shipvib_common.manifest import REPLAY_GRAPH
from shipvib_common.param_files import param_file_text
from shipvib_control.graph import launcher
from shipvib_control.scene.config import SceneConfig
from shipvib_control.scene.markers import NS_SEA

pytestmark = pytest.mark.integration

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
SCENE = SceneConfig()  # the run's: 10 Hz of 100 Hz
TOPICS = (contract.PLATFORM_POSE, contract.SCENE_MARKERS, contract.WAVE_ELEVATION, contract.HULL_POINTS)


def ns_of(stamp) -> int:
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def table(message, rows: int) -> np.ndarray:
    """A labelled Float64MultiArray as rows x items, from its layout (dim[0] rows, dim[1] items, row-major)."""
    dims = message.layout.dim
    assert dims[0].size == rows
    data = np.asarray(message.data, dtype=float)[message.layout.data_offset:]
    return data[: dims[0].size * dims[1].size].reshape(dims[0].size, dims[1].size)


def read(bag) -> dict[str, list]:
    """Every message of :data:`TOPICS` in bag order, deserialized."""
    out = {t: [] for t in TOPICS}
    with Reader(bag) as reader:
        for connection, _, data in reader.messages([c for c in reader.connections if c.topic in out]):
            out[connection.topic].append(TYPESTORE.deserialize_cdr(data, connection.msgtype))
    return out


def scene_stamps(arrays) -> list[int]:
    """The stamp of each MarkerArray, after checking that all its markers carry the same one."""
    out = []
    for array in arrays:
        (t_ns,) = {ns_of(m.header.stamp) for m in array.markers}
        out.append(t_ns)
    return out


def due_stamps(poses) -> list[int]:
    return [t for t in (ns_of(p.header.stamp) for p in poses) if SCENE.due(t)]


def sea_of(array):
    (sea,) = [m for m in array.markers if m.ns == NS_SEA] or [None]
    return sea


@pytest.fixture(scope="module")
def run(recorded_run):
    """The shared 2 s lockstep run of the whole graph (conftest.py), read."""
    return recorded_run, read(recorded_run)


def test_the_bag_holds_one_scene_per_due_pose_each_with_its_own_sample_s_sea(run):
    _, got = run
    poses, scenes, waves = got[contract.PLATFORM_POSE], got[contract.SCENE_MARKERS], got[contract.WAVE_ELEVATION]
    assert len(poses) == len(waves) == 201  # 2 s at 100 Hz, both ends
    assert scene_stamps(scenes) == due_stamps(poses) == [k * SCENE.period_ns for k in range(21)]
    (points,) = got[contract.HULL_POINTS]
    xy = table(points, len(contract.HULL_POINT_FIELDS))
    for array, t_ns in zip(scenes, due_stamps(poses), strict=True):
        k = t_ns // SCENE.sample_period_ns
        eta = table(waves[k], len(contract.WAVE_FIELDS))[contract.WAVE_FIELDS.index("eta_m")]
        sea = sea_of(array)
        assert sea is not None, f"scene {k} has no sea"
        np.testing.assert_array_equal([[p.x, p.y, p.z] for p in sea.points], np.vstack([xy, eta]).T)
    assert np.ptp([sea_of(a).points[0].z for a in scenes]) > 0  # the sea moves: another sample's would differ


def test_a_replay_as_the_launcher_configures_it_has_the_same_scenes_without_the_sea(run, tmp_path):
    bag, recorded = run
    args = argparse.Namespace(replay=bag, case=None, level=None, vessel=None, duration=None)
    ((name, comment, sections),) = launcher._replay_sources(args, REPLAY_GRAPH).generated
    assert sections["scene"]["waves"] is False  # not the run's stored true
    replay_file = tmp_path / f"{name}.yaml"
    replay_file.write_text(param_file_text(sections, comment))
    state = run_graph_in_process([PARAMS / "graph.yaml", replay_file], tmp_path / "replay", timeout_s=120.0,
                                 graph=REPLAY_GRAPH)
    assert state["done"]
    got = read(tmp_path / "replay")
    assert got[contract.WAVE_ELEVATION] == []
    assert scene_stamps(got[contract.SCENE_MARKERS]) == scene_stamps(recorded[contract.SCENE_MARKERS])
    assert all(sea_of(a) is None for a in got[contract.SCENE_MARKERS])
