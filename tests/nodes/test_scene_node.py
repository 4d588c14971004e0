"""The scene node: markers at the due poses only, from each sample's own pose and sea, whatever is missing.

The node is built without spinning and fed serialized messages by hand through its own subscription
callbacks (raw, as rclpy hands them over), with no publisher on the graph: what it waits for is its
configuration (``waves``), not who is there. One test spins it with real publishers.
"""

import numpy as np
import pytest
from geometry_msgs.msg import PoseStamped
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.serialization import deserialize_message, serialize_message
from std_msgs.msg import Float64MultiArray, UInt64
from visualization_msgs.msg import Marker, MarkerArray

from shipvib_common import contract
from shipvib_common.errors import ConfigError
from shipvib_common.multiarray import labelled_table
from shipvib_common.pose import ns_from_stamp, pose_stamped
from shipvib_common.qos import DATA_QOS, LATCHED_QOS
from shipvib_common.rotation import rotation_matrix
from shipvib_control.scene.markers import NS_BASE, NS_HULL, NS_LEGS, NS_SEA, NS_TOP, leg_cylinders, stroke_rgba
from shipvib_control.scene.scene_node import SceneNode
from shipvib_platform.geometry import emotion_1500
from shipvib_platform.kinematics import inverse_kinematics

GEOMETRY = emotion_1500().geometry
PERIOD_NS = 10_000_000  # 100 Hz
N_SAMPLES = 30
N_POINTS = 4
BOX = (120.0, 18.0, 11.0, 4.5)  # length, beam, height, KG [m]
XY = np.array([[-30.0, -10.0, 10.0, 30.0], [2.0, -2.0, 2.0, -2.0]])
PLATFORM_KEYS = [(NS_BASE, 0), (NS_TOP, 0), *((NS_LEGS, i) for i in range(1, 7))]
FRAMES = {NS_BASE: contract.PLATFORM_BASE_FRAME, NS_TOP: contract.PLATFORM_TOP_FRAME,
          NS_LEGS: contract.PLATFORM_BASE_FRAME, NS_HULL: contract.SHIP_FRAME, NS_SEA: contract.WORLD_FRAME}
TYPES = {contract.PLATFORM_POSE: PoseStamped, contract.WAVE_ELEVATION: Float64MultiArray,
         contract.HULL_BOX: Float64MultiArray, contract.HULL_POINTS: Float64MultiArray, contract.RUN_COMPLETE: UInt64}
LATCHED = (contract.HULL_BOX, contract.HULL_POINTS, contract.RUN_COMPLETE)


def platform_pose(k: int) -> tuple[np.ndarray, np.ndarray]:
    """Sample k's platform pose: a heave and roll, different at every sample."""
    return GEOMETRY.neutral_position_m + [0.0, 0.0, 0.002 * k], np.array([0.004 * k, 0.0, 0.0])


def eta(k: int) -> np.ndarray:
    return 0.01 * k + 0.1 * np.arange(N_POINTS)


def sample_messages(k: int) -> dict[str, bytes]:
    """Sample k's serialized per-sample messages the scene reads, by topic, in the order the graph publishes them."""
    t_ns = k * PERIOD_NS
    return {
        contract.WAVE_ELEVATION: serialize_message(labelled_table(np.vstack([eta(k), np.zeros((3, N_POINTS))]),
                                                                  contract.WAVE_FIELDS, "point")),
        contract.PLATFORM_POSE: serialize_message(pose_stamped(t_ns, contract.PLATFORM_BASE_FRAME, *platform_pose(k))),
    }


def hull_box() -> Float64MultiArray:
    return labelled_table(np.array(BOX)[:, None], contract.HULL_BOX_FIELDS, "hull")


def hull_points() -> Float64MultiArray:
    return labelled_table(XY, contract.HULL_POINT_FIELDS, "point")


class Scene:
    """A scene node; what it publishes, copied at once, and what it warns."""

    def __init__(self, context, **params):
        self.node = SceneNode(context=context, parameter_overrides=[Parameter(k, value=v) for k, v in params.items()])
        self.callbacks = {s.topic_name: s.callback for s in self.node.subscriptions}
        self.raw = {s.topic_name: s.raw for s in self.node.subscriptions}
        self.published: list[MarkerArray] = []
        self.node.pub.publish = lambda msg: self.published.append(
            deserialize_message(serialize_message(msg), MarkerArray))  # as a subscriber gets it

    def feed(self, topic: str, message) -> None:
        """Hand the node one message of ``topic`` as its subscription would."""
        assert self.raw[topic] == isinstance(message, bytes)  # per-sample topics raw, latched ones decoded
        self.callbacks[topic](message)

    def close(self):
        self.node.destroy_node()


@pytest.fixture
def scene(context):
    made = []

    def make(**kwargs) -> Scene:
        made.append(Scene(context, **kwargs))
        return made[-1]

    yield make
    for s in made:
        s.close()


def feed_in_sample_order(scene: Scene, topics=tuple(TYPES)) -> None:
    """The latched topics, then each sample's messages in the order the graph publishes them."""
    for topic, msg in ((contract.HULL_BOX, hull_box()), (contract.HULL_POINTS, hull_points())):
        if topic in topics:
            scene.feed(topic, msg)
    for k in range(N_SAMPLES):
        for topic, raw in sample_messages(k).items():
            if topic in topics:
                scene.feed(topic, raw)


def stamps(arrays: list[MarkerArray]) -> list[int]:
    """The stamp of each array, after checking that every marker in it has the same."""
    out = []
    for array in arrays:
        (t_ns,) = {ns_from_stamp(m.header.stamp) for m in array.markers}
        out.append(t_ns)
    return out


def keys(array: MarkerArray) -> list[tuple[str, int]]:
    return [(m.ns, m.id) for m in array.markers]


def test_markers_come_at_every_tenth_sample_with_its_stamp_namespaces_ids_and_frames(scene):
    s = scene()
    feed_in_sample_order(s)
    assert stamps(s.published) == [0, 100_000_000, 200_000_000]  # 10 Hz of a 100 Hz graph: samples 0, 10, 20
    for array, k in zip(s.published, (0, 10, 20), strict=True):
        assert keys(array) == [*PLATFORM_KEYS, (NS_HULL, 0), (NS_SEA, 0)]
        for marker in array.markers:
            assert marker.header.frame_id == FRAMES[marker.ns]
            assert marker.action == Marker.ADD and (marker.lifetime.sec, marker.lifetime.nanosec) == (0, 0)
        position, rpy = platform_pose(k)
        legs = leg_cylinders(GEOMETRY, position, rotation_matrix(*rpy))
        colours = stroke_rgba(GEOMETRY, inverse_kinematics(GEOMETRY, position, rpy))  # the plant's leg lengths
        assert k == 0 or len({tuple(c) for c in colours.round(3)}) > 1  # off the neutral pose the colours differ
        for i, marker in enumerate(array.markers[2:8]):
            assert marker.type == Marker.CYLINDER
            p, q = marker.pose.position, marker.pose.orientation
            np.testing.assert_array_equal([p.x, p.y, p.z], legs.midpoints_m[i])  # sample k's pose, no other
            np.testing.assert_array_equal([q.x, q.y, q.z, q.w], legs.orientations[i])
            assert marker.scale.z == legs.lengths_m[i]
            c = marker.color
            np.testing.assert_allclose([c.r, c.g, c.b, c.a], colours[i], atol=1e-6)  # ColorRGBA is float32
        hull, sea = array.markers[8:]
        assert (hull.type, hull.scale.x, hull.scale.y, hull.scale.z) == (Marker.CUBE, *BOX[:3])
        assert hull.pose.position.z == BOX[2] / 2 - BOX[3]
        assert sea.type == Marker.SPHERE_LIST
        np.testing.assert_array_equal([[p.x, p.y, p.z] for p in sea.points], np.vstack([XY, eta(k)]).T)


def test_the_scene_subscribes_to_two_per_sample_topics_raw_and_to_the_latched_ones_decoded(scene):
    s = scene()
    assert s.raw == {contract.PLATFORM_POSE: True, contract.WAVE_ELEVATION: True, contract.HULL_BOX: False,
                     contract.HULL_POINTS: False, contract.RUN_COMPLETE: False}
    assert set(scene(waves=False).raw) == {contract.PLATFORM_POSE, contract.HULL_BOX, contract.HULL_POINTS}


def test_the_markers_do_not_depend_on_the_order_the_inputs_arrive_in(scene):
    in_order = scene()
    feed_in_sample_order(in_order)
    shuffled = scene()
    samples = [sample_messages(k) for k in range(N_SAMPLES)]
    shuffled.feed(contract.HULL_POINTS, hull_points())
    for k in range(N_SAMPLES):  # every pose before any elevation
        shuffled.feed(contract.PLATFORM_POSE, samples[k][contract.PLATFORM_POSE])
    shuffled.feed(contract.HULL_BOX, hull_box())
    for k in range(N_SAMPLES):
        assert len(shuffled.published) == (k + 9) // 10  # each scene once its elevation is in, not before
        shuffled.feed(contract.WAVE_ELEVATION, samples[k][contract.WAVE_ELEVATION])
    assert len(in_order.published) == 3 and shuffled.published == in_order.published  # every field equal


def test_a_due_pose_waits_for_its_elevation_until_the_run_says_there_is_none(scene):
    """A realtime park on lost set-points that outlasts the run: the plant publishes poses past the sea's end."""
    s = scene()
    s.feed(contract.HULL_BOX, hull_box())
    s.feed(contract.HULL_POINTS, hull_points())
    for k in range(15):
        for topic, raw in sample_messages(k).items():
            s.feed(topic, raw)
    for k in range(15, N_SAMPLES):
        s.feed(contract.PLATFORM_POSE, sample_messages(k)[contract.PLATFORM_POSE])
    assert stamps(s.published) == [0, 100_000_000]  # sample 20 waits: its elevation may still come
    s.feed(contract.RUN_COMPLETE, UInt64(data=15))
    assert stamps(s.published) == [0, 100_000_000, 200_000_000]
    assert [keys(a)[-1] for a in s.published] == [(NS_SEA, 0), (NS_SEA, 0), (NS_HULL, 0)]


def test_each_scene_shows_the_sea_of_its_own_sample_even_if_a_pose_is_missing(scene):
    s = scene()
    s.feed(contract.HULL_POINTS, hull_points())
    for k in range(N_SAMPLES):
        for topic, raw in sample_messages(k).items():
            if (topic, k) != (contract.PLATFORM_POSE, 5):
                s.feed(topic, raw)
    assert stamps(s.published) == [0, 100_000_000, 200_000_000]
    for array, k in zip(s.published, (0, 10, 20), strict=True):
        np.testing.assert_array_equal([p.z for p in array.markers[-1].points], eta(k))


REPLAY = (contract.PLATFORM_POSE, contract.HULL_BOX)  # the player's: no sea; a hull box when its bag has one


@pytest.mark.parametrize(("waves", "fed", "expected"), [
    (False, (contract.PLATFORM_POSE,), PLATFORM_KEYS),  # a replay of a bag recorded before /ship/hull_box
    (False, REPLAY, [*PLATFORM_KEYS, (NS_HULL, 0)]),  # a replay as the launcher configures it: no sea
    (True, (*REPLAY, contract.WAVE_ELEVATION), [*PLATFORM_KEYS, (NS_HULL, 0)]),  # the sea, but no hull points
], ids=["replay-of-an-old-bag", "replay", "no-hull-points"])
def test_a_missing_input_still_gives_the_platform_markers(scene, waves, fed, expected):
    s = scene(waves=waves)
    feed_in_sample_order(s, fed)
    assert stamps(s.published) == [0, 100_000_000, 200_000_000]
    assert all(keys(a) == expected for a in s.published)


def test_a_pose_before_the_first_elevation_waits_for_it_with_waves_on(scene):
    """Pose 0 before the scene has discovered the wave generator (no publisher on the graph at all here)."""
    s = scene()
    s.feed(contract.HULL_POINTS, hull_points())
    samples = [sample_messages(k) for k in range(N_SAMPLES)]
    for k in range(11):
        s.feed(contract.PLATFORM_POSE, samples[k][contract.PLATFORM_POSE])
    assert s.published == [] and s.node.gather.pending == 2  # scenes 0 and 10 wait
    s.feed(contract.WAVE_ELEVATION, samples[0][contract.WAVE_ELEVATION])
    assert stamps(s.published) == [0]
    np.testing.assert_array_equal([p.z for p in s.published[0].markers[-1].points], eta(0))  # its own sea


def test_a_replay_given_waves_true_hands_on_its_scenes_at_the_player_s_run_complete(scene):
    s = scene()
    feed_in_sample_order(s, REPLAY)
    assert s.published == []  # the sea is configured: it may still come ...
    s.feed(contract.RUN_COMPLETE, UInt64(data=N_SAMPLES))  # ... until the run ends with none
    assert stamps(s.published) == [0, 100_000_000, 200_000_000]
    assert all(keys(a) == [*PLATFORM_KEYS, (NS_HULL, 0)] for a in s.published)


def test_a_scene_started_on_a_running_graph_draws_no_sea_and_waits_for_none(scene):
    """Its first pose is sample 12: the elevations it gets cannot be counted from sample 0."""
    s = scene()
    s.feed(contract.HULL_POINTS, hull_points())
    for k in range(12, N_SAMPLES):
        for topic, raw in sample_messages(k).items():
            s.feed(topic, raw)
    assert stamps(s.published) == [200_000_000]
    assert keys(s.published[0]) == PLATFORM_KEYS and not s.node.gather.sea


def test_without_waves_the_sea_is_neither_drawn_nor_awaited(scene):
    s = scene(waves=False)
    feed_in_sample_order(s, tuple(t for t in TYPES if t != contract.WAVE_ELEVATION))
    assert stamps(s.published) == [0, 100_000_000, 200_000_000]
    assert all(keys(a) == [*PLATFORM_KEYS, (NS_HULL, 0)] for a in s.published)


def test_a_rate_of_25_hz_gives_every_fourth_sample(scene):
    s = scene(rate_hz=25.0)
    feed_in_sample_order(s)
    assert stamps(s.published) == [k * PERIOD_NS for k in range(0, N_SAMPLES, 4)]


@pytest.mark.integration
def test_spun_with_real_publishers_the_scene_comes_at_the_due_samples(context):
    node = SceneNode(context=context)
    feeder = Node("feeder", context=context)
    pubs = {t: feeder.create_publisher(TYPES[t], t, LATCHED_QOS if t in LATCHED else DATA_QOS) for t in TYPES}
    got = []
    feeder.create_subscription(MarkerArray, contract.SCENE_MARKERS, got.append, DATA_QOS)
    executor = EventsExecutor(context=context)
    try:
        for n in (node, feeder):
            executor.add_node(n)
        pubs[contract.HULL_BOX].publish(hull_box())
        pubs[contract.HULL_POINTS].publish(hull_points())
        for k in range(N_SAMPLES):
            for topic, raw in sample_messages(k).items():
                pubs[topic].publish(raw)
        for _ in range(200):  # until the three scenes are in (each spin returns as soon as work is done)
            if len(got) == 3:
                break
            executor.spin_once(timeout_sec=0.1)
        assert stamps(got) == [0, 100_000_000, 200_000_000]
        assert all(keys(a)[:8] == PLATFORM_KEYS for a in got)
    finally:
        executor.shutdown()
        feeder.destroy_node()
        node.destroy_node()


@pytest.mark.parametrize(("value", "message"), [
    (0.0, r"rate_hz must be in \(0, 100\] Hz"),
    (30.0, r"rate_hz must divide sample_rate_hz = 100 Hz into a whole number of samples"),
])
def test_a_bad_rate_is_refused_by_name_at_start(context, value, message):
    with pytest.raises(ConfigError, match=message):
        SceneNode(context=context, parameter_overrides=[Parameter("rate_hz", value=value)])
