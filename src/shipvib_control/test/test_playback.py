"""The player's core: which messages a replay publishes, in which order, with which stamps."""

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "tests" / "support"))
from pose_bag import write_pose_bag  # noqa: E402

from shipvib_common import contract  # noqa: E402
from shipvib_common.errors import ConfigError  # noqa: E402
from shipvib_control.bag.cdr import stamp_ns_of_cdr  # noqa: E402
from shipvib_control.bag.playback import Playback, parse_remaps  # noqa: E402

PERIOD_NS = 10_000_000


@pytest.fixture(scope="module")
def bag(tmp_path_factory):
    return write_pose_bag(tmp_path_factory.mktemp("bag") / "bag", 50)


def test_every_message_in_bag_order_unchanged(bag):
    play = Playback(bag)
    messages = list(play.messages())
    assert [m.topic for m in messages[:4]] == [contract.CLOCK, contract.SHIP_POSE] * 2
    poses = [m for m in messages if m.topic == contract.SHIP_POSE]
    assert [stamp_ns_of_cdr(m.data) for m in poses] == [k * PERIOD_NS for k in range(50)]
    assert all(m.t_ns == stamp_ns_of_cdr(m.data) for m in poses)
    assert play.count(contract.SHIP_POSE) == 50 and play.sample_rate_hz() == 100.0


def test_topics_exclude_remap_offset_and_duration(bag):
    play = Playback(bag, topics=(contract.SHIP_POSE,), remaps=("/ship/pose:=/mru/pose",), start_offset_s=0.1,
                    duration_s=0.2)
    messages = list(play.messages())
    assert {m.topic for m in messages} == {"/mru/pose"}
    assert [m.t_ns for m in messages] == [k * PERIOD_NS for k in range(10, 31)]  # [0.1, 0.3] s, both ends
    assert {m.topic for m in Playback(bag, exclude=(contract.CLOCK,)).messages()} == {contract.SHIP_POSE}


def test_clock_from_the_poses_when_the_bag_has_none(tmp_path):
    play = Playback(write_pose_bag(tmp_path / "bag", 5, with_clock=False), clock=True)
    messages = list(play.messages())
    assert [m.topic for m in messages] == [contract.CLOCK, contract.SHIP_POSE] * 5
    assert [stamp_ns_of_cdr(m.data) for m in messages[::2]] == [k * PERIOD_NS for k in range(5)]


def test_a_loop_shifts_every_stamp_by_one_span(bag):
    play = Playback(bag, topics=(contract.SHIP_POSE,))
    assert play.span_ns == 50 * PERIOD_NS  # 49 periods from the first pose to the last, and one more
    second = list(play.messages(shift_ns=play.span_ns))
    assert [stamp_ns_of_cdr(m.data) for m in second] == [50 * PERIOD_NS + k * PERIOD_NS for k in range(50)]
    assert second[0].t_ns == 50 * PERIOD_NS


def test_samples_end_with_the_pace_topic(bag):
    samples = list(Playback(bag, clock=True).samples())
    assert len(samples) == 50 and all([m.topic for m in s] == [contract.CLOCK, contract.SHIP_POSE] for s in samples)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"topics": ("/nope",)}, "topic /nope is not in the bag"),
    ({"remaps": ("/ship/pose=/x",)}, "remap must be OLD:=NEW"),
    ({"start_offset_s": -1.0}, "start offset and duration must be >= 0 s"),
    ({"start_offset_s": 5.0}, "start offset 5 s is beyond the bag's 0.49 s"),
])
def test_bad_input_is_refused_by_name(bag, kwargs, message):
    with pytest.raises(ConfigError, match=message):
        Playback(bag, **kwargs)


def test_a_directory_that_is_not_a_bag_is_refused(tmp_path):
    with pytest.raises(ConfigError, match="is not a rosbag2 bag"):
        Playback(tmp_path)
    assert parse_remaps(("/a:=/b",)) == {"/a": "/b"}


def test_messages_after_the_last_pace_message_go_with_the_last_sample(tmp_path):
    # a bag of the graph's own: per sample /ship/pose then /platform/pose at the same time; played in lockstep
    # with both, the last sample must carry the last /platform/pose too (as many samples as poses)
    from pose_bag import pose_message

    from shipvib_common import contract as c
    from shipvib_control.bag.sink import BagSink, bag_qos

    qos = bag_qos(100, reliable=True, transient_local=True)
    sink = BagSink(tmp_path / "bag", {c.SHIP_POSE: qos, c.PLATFORM_POSE: qos})
    for k in range(3):
        sink.write(c.SHIP_POSE, pose_message(k * PERIOD_NS, 0.0, 0.0))
        sink.write(c.PLATFORM_POSE, pose_message(k * PERIOD_NS, 1.6, 0.0))
    sink.close()
    samples = list(Playback(tmp_path / "bag").samples())
    assert [[m.topic for m in s] for s in samples] == [
        [c.SHIP_POSE], [c.PLATFORM_POSE, c.SHIP_POSE], [c.PLATFORM_POSE, c.SHIP_POSE, c.PLATFORM_POSE]]


def test_an_empty_bag_is_refused_as_such(tmp_path):
    from shipvib_control.bag.sink import BagSink, bag_qos

    BagSink(tmp_path / "bag", {contract.SHIP_POSE: bag_qos(100, True, True)}).close()
    with pytest.raises(ConfigError, match="holds no messages"):
        Playback(tmp_path / "bag")
