"""The scene's pure parts: leg cylinders against an independent rotation, colours, hull box, config, and the
pairing of each due pose with its sample's sea (``SampleGather``) whatever the arrival order."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from shipvib_common import contract
from shipvib_common.errors import ConfigError
from shipvib_common.rotation import rotation_matrix
from shipvib_control.bag.cdr import pose_message, stamp_ns_of_cdr
from shipvib_control.scene.config import SceneConfig
from shipvib_control.scene.gather import AHEAD_SAMPLES, SampleGather
from shipvib_control.scene.markers import (
    LEG_DIAMETER_M,
    NS_BASE,
    NS_HULL,
    NS_LEGS,
    NS_SEA,
    NS_TOP,
    SceneShapes,
    hull_shape,
    leg_cylinders,
    leg_shapes,
    sea_shape,
    stroke_rgba,
    z_to_axis_quaternion,
)
from shipvib_platform.geometry import emotion_1500
from shipvib_platform.kinematics import inverse_kinematics

GEOMETRY = emotion_1500().geometry
Z = np.array([0.0, 0.0, 1.0])


def poses():
    """The neutral pose and a few reachable poses away from it (position [m], roll-pitch-yaw [rad])."""
    rng = np.random.default_rng(7)
    out = [(GEOMETRY.neutral_position_m, np.zeros(3))]
    for _ in range(5):
        out.append((GEOMETRY.neutral_position_m + rng.uniform(-0.1, 0.1, 3), rng.uniform(-0.12, 0.12, 3)))
    return out


def independent_top_joints(position_m, rpy_rad):
    """p + R P_i in platform_base, R = Rz(yaw) Ry(pitch) Rx(roll) by scipy (intrinsic ZYX)."""
    rotation = Rotation.from_euler("ZYX", [rpy_rad[2], rpy_rad[1], rpy_rad[0]])
    return position_m + rotation.apply(np.array(GEOMETRY.top_joints_m))  # a writable copy for scipy


@pytest.mark.parametrize(("position_m", "rpy_rad"), poses())
def test_each_leg_cylinder_joins_its_base_joint_to_its_top_joint_at_the_pose(position_m, rpy_rad):
    legs = leg_cylinders(GEOMETRY, position_m, rotation_matrix(*rpy_rad))
    axes = Rotation.from_quat(legs.orientations).apply(Z)  # the cylinders' z axes, scipy's [x, y, z, w]
    half = 0.5 * legs.lengths_m[:, None] * axes
    np.testing.assert_allclose(legs.midpoints_m - half, GEOMETRY.base_joints_m, atol=1e-12)
    np.testing.assert_allclose(legs.midpoints_m + half, independent_top_joints(position_m, rpy_rad), atol=1e-12)
    np.testing.assert_allclose(legs.lengths_m, inverse_kinematics(GEOMETRY, position_m, rpy_rad), rtol=0, atol=1e-12)


@pytest.mark.parametrize(("position_m", "rpy_rad"), poses())
def test_the_orientation_is_a_unit_quaternion_taking_z_onto_the_leg_axis(position_m, rpy_rad):
    legs = leg_cylinders(GEOMETRY, position_m, rotation_matrix(*rpy_rad))
    np.testing.assert_allclose(np.linalg.norm(legs.orientations, axis=1), 1.0, atol=1e-15)
    axis = independent_top_joints(position_m, rpy_rad) - GEOMETRY.base_joints_m
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    np.testing.assert_allclose(Rotation.from_quat(legs.orientations).apply(Z), axis, atol=1e-12)


def test_z_onto_z_is_no_rotation_and_onto_minus_z_a_half_turn():
    np.testing.assert_array_equal(z_to_axis_quaternion(Z), [0.0, 0.0, 0.0, 1.0])
    np.testing.assert_allclose(Rotation.from_quat(z_to_axis_quaternion(-Z)).apply(Z), -Z, atol=1e-15)
    u = np.array([0.6, 0.0, -0.8])
    np.testing.assert_allclose(Rotation.from_quat(z_to_axis_quaternion(u)).apply(Z), u, atol=1e-12)


def test_leg_shapes_are_cylinders_1_to_6_in_platform_base_of_the_documented_diameter():
    position, rpy = poses()[3]
    shapes = leg_shapes(GEOMETRY, position, rotation_matrix(*rpy))
    assert [(s.ns, s.id, s.kind, s.frame) for s in shapes] == [
        (NS_LEGS, i, "cylinder", contract.PLATFORM_BASE_FRAME) for i in range(1, 7)]
    lengths = inverse_kinematics(GEOMETRY, position, rpy)
    for shape, length in zip(shapes, lengths, strict=True):
        np.testing.assert_allclose(shape.scale_m, [LEG_DIAMETER_M, LEG_DIAMETER_M, length], atol=1e-12)


def test_colours_are_green_at_mid_stroke_and_red_at_both_ends():
    lo, mid, hi = GEOMETRY.min_leg_length_m, GEOMETRY.mid_leg_length_m, GEOMETRY.max_leg_length_m
    quarter = lo + 0.25 * GEOMETRY.stroke_m
    rgba = stroke_rgba(GEOMETRY, [mid, lo, hi, lo - 0.1, hi + 0.1, quarter])
    np.testing.assert_allclose(rgba, [[0, 1, 0, 1], [1, 0, 0, 1], [1, 0, 0, 1], [1, 0, 0, 1], [1, 0, 0, 1],
                                      [0.5, 0.5, 0, 1]], atol=1e-12)


def test_legs_are_coloured_by_the_stroke_their_own_lengths_use():
    neutral = leg_shapes(GEOMETRY, GEOMETRY.neutral_position_m, np.eye(3))  # every leg at mid-stroke
    np.testing.assert_allclose([s.rgba for s in neutral], [[0, 1, 0, 1]] * 6, atol=1e-9)
    position, rpy = poses()[4]
    shapes = leg_shapes(GEOMETRY, position, rotation_matrix(*rpy))
    np.testing.assert_array_equal([s.rgba for s in shapes],
                                  stroke_rgba(GEOMETRY, inverse_kinematics(GEOMETRY, position, rpy)))
    assert len({tuple(s.rgba) for s in shapes}) > 1  # the legs do differ at this pose


def test_the_cylinders_lengths_are_the_plant_s_leg_lengths_at_its_pose():
    """What lets the scene colour the legs without /platform/joint_states: its lengths are these, to rounding."""
    from harness import PARAMS

    from shipvib_control.graph.offline import GraphConfig, run_offline

    run = run_offline(GraphConfig.from_param_files([PARAMS / "graph.yaml", PARAMS / "case2.yaml"]).with_duration(12.0))
    lengths = np.array([leg_cylinders(GEOMETRY, p, rotation_matrix(*rpy)).lengths_m  # the pose as on the wire
                        for p, rpy in zip(run.platform_position_m, run.platform_rpy_rad, strict=True)])
    plant = run.leg_state[:, contract.LEG_STATE_FIELDS.index("length_m")]  # /platform/joint_states position
    assert np.ptp(plant) > 0.01  # the legs move
    np.testing.assert_allclose(lengths, plant, rtol=0, atol=1e-12)


def test_the_hull_box_goes_from_keel_to_deck_around_the_cg():
    length, beam, height, kg = 120.0, 18.0, 11.0, 4.5
    hull = hull_shape(length, beam, height, kg)
    assert (hull.ns, hull.id, hull.kind, hull.frame) == (NS_HULL, 0, "cube", contract.SHIP_FRAME)
    np.testing.assert_array_equal(hull.scale_m, [length, beam, height])
    np.testing.assert_array_equal(hull.position_m, [0.0, 0.0, height / 2 - kg])
    assert hull.position_m[2] - height / 2 == -kg  # the keel, KG below the CG
    assert hull.position_m[2] + height / 2 == height - kg  # the deck
    np.testing.assert_array_equal(hull.orientation, [0, 0, 0, 1])
    assert 0.0 < hull.rgba[3] < 1.0  # semi-transparent


def test_the_plates_are_closed_outlines_through_the_joints_in_their_frames():
    scene = SceneShapes(GEOMETRY)
    for shape, joints, frame, ns in ((scene.base, GEOMETRY.base_joints_m, contract.PLATFORM_BASE_FRAME, NS_BASE),
                                     (scene.top, GEOMETRY.top_joints_m, contract.PLATFORM_TOP_FRAME, NS_TOP)):
        assert (shape.ns, shape.id, shape.kind, shape.frame) == (ns, 0, "line_strip", frame)
        np.testing.assert_array_equal(shape.points_m, np.vstack([joints, joints[:1]]))


def test_the_sea_is_a_sphere_per_hull_point_at_its_elevation_in_world():
    x, y, eta = np.array([-10.0, 0.0, 10.0]), np.array([1.0, -2.0, 3.0]), np.array([0.3, -0.1, 0.0])
    sea = sea_shape(x, y, eta)
    assert (sea.ns, sea.id, sea.kind, sea.frame) == (NS_SEA, 0, "sphere_list", contract.WORLD_FRAME)
    np.testing.assert_array_equal(sea.points_m, np.stack([x, y, eta], axis=1))


def test_a_sample_s_shapes_are_what_its_parts_allow_with_stable_namespaces_and_ids():
    scene = SceneShapes(GEOMETRY)
    platform = (GEOMETRY.neutral_position_m, np.eye(3))
    keys = [(s.ns, s.id) for s in scene.shapes(platform, eta_m=np.zeros(3))]
    assert keys == [(NS_BASE, 0), (NS_TOP, 0), *((NS_LEGS, i) for i in range(1, 7))]  # no box, no points yet
    scene.set_hull_box([137.0, 15.0, 16.0, 2.5])
    scene.set_hull_points([[-10.0, 0.0, 10.0], [0.0, 0.0, 0.0]])
    shapes = scene.shapes(platform, eta_m=np.zeros(3))
    assert [(s.ns, s.id) for s in shapes][8:] == [(NS_HULL, 0), (NS_SEA, 0)]
    assert scene.shapes(platform, eta_m=np.zeros(3))[8] is shapes[8]  # the fixed hull: one object
    assert [s.ns for s in scene.shapes(platform)] == [NS_BASE, NS_TOP] + [NS_LEGS] * 6 + [NS_HULL]  # no sea
    assert [s.ns for s in scene.shapes(platform, eta_m=np.zeros(4))][8:] == [NS_HULL]  # not the hull points' sea
    assert [s.ns for s in scene.shapes(None)] == [NS_HULL]


@pytest.mark.parametrize("rate_hz", [0.0, -10.0])
def test_scene_config_refuses_a_rate_of_zero_or_below(rate_hz):
    with pytest.raises(ConfigError, match=r"rate_hz must be in \(0, 100\] Hz, at most sample_rate_hz and dividing "
                                          rf"it into a whole number of samples, got {rate_hz!r}"):
        SceneConfig(rate_hz=rate_hz)


def test_scene_config_refuses_a_rate_above_or_not_dividing_the_sample_rate():
    with pytest.raises(ConfigError, match=r"rate_hz must be at most sample_rate_hz = 50 Hz, got 100.0"):
        SceneConfig(rate_hz=100.0, sample_rate_hz=50.0)
    with pytest.raises(ConfigError, match=r"rate_hz must divide sample_rate_hz = 100 Hz into a whole number of "
                                          r"samples \(sample_rate_hz / n\), got 30.0"):
        SceneConfig(rate_hz=30.0)


def test_the_scene_is_due_at_whole_multiples_of_its_period():
    config = SceneConfig()
    assert (config.rate_hz, config.waves, config.period_ns) == (10.0, True, 100_000_000)
    assert [k for k in range(35) if config.due(k * 10_000_000)] == [0, 10, 20, 30]
    assert SceneConfig(rate_hz=25.0).period_ns == 40_000_000
    assert SceneConfig(rate_hz=100.0 / 3.0).period_ns == 30_000_000  # 3 samples apart, exactly


# The pairing (SampleGather): poses as real CDR (rosbags' serializer), elevations as tags; the decoders return
# the pose's stamp and the tag, so each scene shows which pose and which elevation it was built from.
P_NS = 10_000_000  # 100 Hz


def pose_cdr(k: int) -> bytes:
    return pose_message(k * P_NS, contract.PLATFORM_BASE_FRAME, (0.0, 0.0, 1.0), (0.0, 0.0, 0.0, 1.0))


def wave(k: int) -> bytes:
    return f"sea {k}".encode()  # the k-th /waves/elevation


class Gather:
    """A gather at 10 Hz of 100 Hz with what it hands on: (time [ns], pose stamp [ns], elevation tag or None)."""

    def __init__(self, waves=True, published=True, rate_hz=10.0):
        self.out = []
        self.gather = SampleGather(SceneConfig(rate_hz=rate_hz), stamp_ns_of_cdr, (lambda raw: raw) if waves else None,
                                   lambda: published, lambda t, pose, eta: self.out.append((t, pose, eta)))

    def feed(self, events):
        for kind, k in events:
            if kind == "pose":
                self.gather.pose(pose_cdr(k))
            elif kind == "wave":
                self.gather.elevation(wave(k))
            else:
                self.gather.waves_end(k)
        return self.out


def scenes(ks, sea=True):
    return [(k * P_NS, k * P_NS, wave(k) if sea else None) for k in ks]


def lockstep(n):
    """The order the graph publishes in: the k-th elevation before the k-th pose."""
    return [e for k in range(n) for e in (("wave", k), ("pose", k))]


def test_each_due_pose_gets_its_own_sample_s_elevation_in_stamp_order():
    assert Gather().feed(lockstep(31)) == scenes([0, 10, 20, 30])
    assert Gather(rate_hz=25.0).feed(lockstep(9)) == scenes([0, 4, 8])


def interleavings(n, seed):
    """Both streams each in its own order, merged at random (as two subscriptions may deliver them)."""
    rng = np.random.default_rng(seed)
    order = rng.permutation(np.r_[np.zeros(n, int), np.ones(n, int)])
    counts = {"pose": 0, "wave": 0}
    out = []
    for i in order:
        kind = ("pose", "wave")[i]
        out.append((kind, counts[kind]))
        counts[kind] += 1
    return out


@pytest.mark.parametrize("seed", range(6))
def test_the_scenes_do_not_depend_on_the_arrival_order(seed):
    n = 41
    every = [[("pose", k) for k in range(n)] + [("wave", k) for k in range(n)],  # all poses first
             [("wave", k) for k in range(n)] + [("pose", k) for k in range(n)]]  # all elevations first
    for events in (*every, interleavings(n, seed)):
        assert Gather().feed(events) == scenes([0, 10, 20, 30, 40])


def test_a_due_pose_waits_for_its_elevation_and_only_for_that():
    g = Gather()
    g.feed([("pose", k) for k in range(21)])
    assert g.out == []
    g.feed([("wave", k) for k in range(10)])
    assert g.out == scenes([0])  # pose 10 waits for the 11th elevation
    assert g.gather.pending == 2
    g.feed([("wave", 10)])
    assert g.out == scenes([0, 10])


def test_a_replay_has_no_sea_and_its_scenes_do_not_wait_for_one():
    assert Gather(published=False).feed([("pose", k) for k in range(21)]) == scenes([0, 10, 20], sea=False)
    assert Gather(waves=False).feed(lockstep(21)) == scenes([0, 10, 20], sea=False)  # the sea not drawn


def test_poses_past_the_run_s_last_elevation_go_without_the_sea_once_the_run_is_over():
    """A realtime park on lost set-points that outlasts the run: the plant publishes poses of its own."""
    g = Gather()
    g.feed(lockstep(15) + [("pose", k) for k in range(15, 31)])  # the run has 15 samples, the park goes on
    assert g.out == scenes([0, 10])  # sample 20 awaits its elevation: it may still come ...
    g.feed([("end", 15)])  # ... until the wave generator says it published 15
    assert g.out == scenes([0, 10]) + scenes([20, 30], sea=False)
    g.feed([("pose", 40)])
    assert g.out[-1] == (40 * P_NS, 40 * P_NS, None)  # at once


def test_the_elevation_is_that_of_the_pose_s_own_sample_even_when_the_counts_differ():
    """A pose missing (or one more, on the same grid of stamps) does not shift the sea onto another sample."""
    events = [e for e in lockstep(31) if e != ("pose", 5)]
    assert Gather().feed(events) == scenes([0, 10, 20, 30])


def test_an_elevation_far_ahead_of_the_poses_is_not_kept():
    """When the poses stop and the sea goes on (a finished park), the scene holds a bounded number of elevations."""
    g = Gather()
    n = AHEAD_SAMPLES + 31
    g.feed([("wave", k) for k in range(n)])
    assert len(g.gather._early) == AHEAD_SAMPLES // 10  # the due ones up to AHEAD_SAMPLES ahead of no pose (-1)
    g.feed([("pose", k) for k in range(n)])
    kept = [k for k in range(0, n, 10) if k <= AHEAD_SAMPLES - 1]
    assert g.out == scenes(kept) + scenes([k for k in range(0, n, 10) if k not in kept], sea=False)
