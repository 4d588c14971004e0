"""The four nodes and the recorder in one process: lossless, equal to the offline runner, bags readable."""

import json
import shutil

import numpy as np
import pytest
import yaml
from harness import PARAMS, run_graph_in_process, write_overrides
from mcap.reader import make_reader
from rosbags.rosbag2 import Reader

from shipvib_common import contract
from shipvib_control.bag import report
from shipvib_control.bag.reader import read_run
from shipvib_control.bag.report import SEED_ORIENTATION_BOUND_RAD, SEED_POSITION_BOUND_M, tracking_stats
from shipvib_control.graph.offline import GraphConfig, run_offline

pytestmark = pytest.mark.integration

DURATION_S = 8.0
N = int(DURATION_S * 100) + 1  # t = 0 ... DURATION_S, both ends


@pytest.fixture(scope="module")
def lockstep(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("lockstep")
    files = [PARAMS / "graph.yaml", PARAMS / "case1.yaml",
             write_overrides(tmp / "overrides.yaml", duration_s=DURATION_S, ramp_s=2.0, seed=11)]
    bag = tmp / "bag"
    state = run_graph_in_process(files, bag)
    return files, bag, state


def test_every_sample_flows_through_every_topic(lockstep):
    _, bag, state = lockstep
    assert state["done"], "the recorder did not see the run complete"
    assert state["published"] == N
    for topic in contract.PER_SAMPLE_TOPICS:
        assert state["counts"][topic] == N, topic
    record = read_run(bag)
    np.testing.assert_array_equal(record.t_ns, np.arange(N) * 10_000_000)


def test_graph_samples_equal_the_offline_runner(lockstep):
    files, bag, _ = lockstep
    graph = read_run(bag)
    offline = run_offline(GraphConfig.from_param_files(files))
    for name, expected in offline.signals().items():
        np.testing.assert_array_equal(getattr(graph, name), expected, err_msg=name)


def test_tracking_error_is_small(lockstep):
    _, bag, _ = lockstep
    stats = tracking_stats(read_run(bag), settle_s=2.0)
    assert stats.ship_heave_range_m > 0.1  # the ship does move in this short level-6 run
    assert stats.position_max_m < SEED_POSITION_BOUND_M
    assert stats.orientation_max_rad < SEED_ORIENTATION_BOUND_RAD


def test_bag_reads_back_with_rosbags_and_mcap(lockstep):
    files, bag, _ = lockstep
    with Reader(bag) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
        types = {c.topic: c.msgtype for c in reader.connections}
        qos = {c.topic: c.ext.offered_qos_profiles for c in reader.connections}
    for topic in contract.PER_SAMPLE_TOPICS:
        assert counts[topic] == N and types[topic] == contract.TOPIC_TYPES[topic]
        assert qos[topic], f"{topic} has no offered QoS in the metadata"
    assert counts[contract.HULL_POINTS] == 1 and counts[contract.RUN_COMPLETE] == 1
    info = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert info["version"] == 9 and info["storage_identifier"] == "mcap"
    assert "sample_rate_hz" in info["custom_data"]["shipvib.parameters"]
    mcap_files = list(bag.glob("*.mcap"))
    assert len(mcap_files) == 1
    seen = {}
    with open(mcap_files[0], "rb") as f:
        reader = make_reader(f)
        for schema, channel, message in reader.iter_messages():
            assert channel.message_encoding == "cdr" and schema.encoding == "ros2msg"
            seen[channel.topic] = seen.get(channel.topic, 0) + 1
            if channel.topic == contract.PLATFORM_POSE:
                last_pose_time = message.log_time
    for topic in contract.PER_SAMPLE_TOPICS:
        assert seen[topic] == N, topic
    assert last_pose_time == (N - 1) * 10_000_000


def test_realtime_mode_is_paced_and_lossless(tmp_path):
    files = [PARAMS / "graph.yaml", PARAMS / "case2.yaml",
             write_overrides(tmp_path / "o.yaml", duration_s=1.0, mode="realtime", realtime_factor=4.0)]
    state = run_graph_in_process(files, tmp_path / "bag")
    # paced by the wall clock: samples 1..100 go out on ticks 1/400 s apart (1 s simulated at 4x)
    assert state["paced_wall_s"] >= 0.9 * 100 / (100 * 4.0)
    assert state["done"] and state["published"] == 101
    assert all(state["counts"][t] == 101 for t in contract.PER_SAMPLE_TOPICS)


def test_realtime_mode_counts_deadline_misses_and_stays_lossless_when_overloaded(tmp_path):
    # 100x real time (the most allowed): a 100 us tick, shorter than one pass through the graph
    files = [PARAMS / "graph.yaml", PARAMS / "case1.yaml",
             write_overrides(tmp_path / "o.yaml", duration_s=1.0, mode="realtime", realtime_factor=100.0)]
    state = run_graph_in_process(files, tmp_path / "bag")
    assert state["done"] and all(state["counts"][t] == 101 for t in contract.PER_SAMPLE_TOPICS)
    assert state["deadline_misses"] > 50


def test_report_cli_summarises_a_bag_and_refuses_what_is_not_one(lockstep, tmp_path, capsys):
    _, bag, _ = lockstep
    summary = tmp_path / "stats.json"
    assert report.main([str(bag), "--settle", "2", "--json", str(summary)]) == 0
    assert "position error" in capsys.readouterr().out
    assert json.loads(summary.read_text())["samples"] == tracking_stats(read_run(bag), settle_s=2.0).samples
    assert report.main([str(bag), "--settle", "100"]) == 0
    assert "warning: --settle 100 s is more than half of the 8 s run; using 4 s" in capsys.readouterr().err
    broken = tmp_path / "broken"
    broken.mkdir()
    shutil.copy(bag / "metadata.yaml", broken)
    (mcap_file,) = bag.glob("*.mcap")
    (broken / mcap_file.name).write_bytes(mcap_file.read_bytes()[:5000])  # a bag cut short
    for not_a_bag in (broken, tmp_path / "missing", summary.parent):
        assert report.main([str(not_a_bag)]) == 2
        assert capsys.readouterr().err.startswith("shipvib-report: ")
