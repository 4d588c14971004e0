"""Replaying a run's /ship/pose re-drives the platform to the same samples, bit for bit."""

import pytest
from harness import PARAMS, raw_messages, run_graph_in_process, write_overrides
from rosbags.rosbag2 import Reader

from shipvib_common import contract
from shipvib_common.manifest import REPLAY_GRAPH
from shipvib_common.param_files import param_file_text
from shipvib_control.graph.launcher import override_sections

pytestmark = pytest.mark.integration

PLATFORM = (contract.PLATFORM_REFERENCE, contract.LEG_SETPOINTS, contract.PLATFORM_CONDITIONING, contract.PLATFORM_POSE,
            contract.LEG_STATE)
N = 401  # 4 s at 100 Hz, both ends


@pytest.fixture(scope="module")
def source(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("source")
    files = [PARAMS / "graph.yaml", PARAMS / "case2.yaml",
             write_overrides(tmp / "o.yaml", duration_s=4.0, ramp_s=1.0, seed=5, xy_scale=0.2)]
    state = run_graph_in_process(files, tmp / "bag")
    assert state["done"]
    return files, tmp / "bag"


def player_file(path, source_bag, **values):
    # as the launcher's replay: the run's end is the bag's (the player plays it all, the conditioner parks there)
    values = {"source_bag": str(source_bag), "topics": [contract.SHIP_POSE], "clock": True, "lockstep": True,
              "wait_for_recorder": True, "linger": True, "duration_s": 4.0, **values}
    path.write_text(param_file_text(override_sections(values, REPLAY_GRAPH)))
    return path


def test_a_lockstep_replay_of_the_ship_pose_reproduces_every_platform_sample(source, tmp_path):
    files, bag = source
    replayed = tmp_path / "replay"
    state = run_graph_in_process([*files, player_file(tmp_path / "p.yaml", bag)], replayed, graph=REPLAY_GRAPH)
    assert state["done"] and state["nodes"] == [n.name for n in REPLAY_GRAPH]
    expected = raw_messages(bag, (*PLATFORM, contract.SHIP_POSE, contract.CLOCK))
    got = raw_messages(replayed, (*PLATFORM, contract.SHIP_POSE, contract.CLOCK))
    for topic in expected:
        assert len(got[topic]) == len(expected[topic]) == N, topic
        assert got[topic] == expected[topic], topic  # same bytes at the same bag times
    with Reader(replayed) as reader:
        assert contract.WAVE_ELEVATION not in {c.topic for c in reader.connections}  # only what the graph publishes


def test_a_replay_with_other_conditioner_parameters_conditions_the_same_ship_differently(source, tmp_path):
    files, bag = source
    other = write_overrides(tmp_path / "z.yaml", z_scale=0.02)
    replayed = tmp_path / "replay"
    state = run_graph_in_process([*files, other, player_file(tmp_path / "p.yaml", bag)], replayed,
                                 graph=REPLAY_GRAPH)
    assert state["done"]
    assert raw_messages(replayed, (contract.SHIP_POSE,)) == raw_messages(bag, (contract.SHIP_POSE,))
    reference = (contract.PLATFORM_REFERENCE,)
    got, expected = raw_messages(replayed, reference), raw_messages(bag, reference)
    assert len(got[contract.PLATFORM_REFERENCE]) == N and got != expected
