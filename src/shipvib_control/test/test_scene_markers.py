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
from shipvib_ship.config import ShipConfig
from shipvib_ship.hull import BoxHull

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


@pytest.mark.parametrize("ship", [ShipConfig(), ShipConfig(length_m=120.0, beam_m=18.0, height_m=11.0, kg_m=4.5,
                                                           mass_kg=4.0e6)], ids=["seed", "other"])
def test_the_hull_box_goes_from_keel_to_deck_around_the_cg(ship):
    """At rest in still water (the CG at world z = KG - T, T the draft), the keel is T under the surface."""
    draft = BoxHull(ship).draft_m  # T = m / (rho L B)
    hull = hull_shape(ship.length_m, ship.beam_m, ship.height_m, ship.kg_m)
    assert (hull.ns, hull.id, hull.kind, hull.frame) == (NS_HULL, 0, "cube", contract.SHIP_FRAME)
    np.testing.assert_array_equal(hull.scale_m, [ship.length_m, ship.beam_m, ship.height_m])
    np.testing.assert_array_equal(hull.position_m[:2], [0.0, 0.0])
    np.testing.assert_array_equal(hull.orientation, [0, 0, 0, 1])
    centre_z = ship.kg_m - draft + hull.position_m[2]  # world z of the box's centre: the rest pose, no rotation
    assert centre_z - ship.height_m / 2 == pytest.approx(-draft, abs=1e-12)  # the keel
    assert centre_z + ship.height_m / 2 == pytest.approx(ship.height_m - draft, abs=1e-12)  # the deck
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


HISTORY = 100  # DATA_QOS.depth: a due pose waits for its elevation until 150 poses past it


class Gather:
    """A gather at 10 Hz of 100 Hz with what it hands on: (time [ns], pose stamp [ns], elevation tag or None), the
    warnings it gave and the most due samples it held at once."""

    def __init__(self, waves=True, rate_hz=10.0):
        self.out, self.warnings, self.most_pending = [], [], 0
        self.gather = SampleGather(SceneConfig(rate_hz=rate_hz), stamp_ns_of_cdr, (lambda raw: raw) if waves else None,
                                   HISTORY, lambda t, pose, eta: self.out.append((t, pose, eta)), self.warnings.append)

    def feed(self, events):
        for kind, k in events:
            if kind == "pose":
                self.gather.pose(pose_cdr(k))
            elif kind == "wave":
                self.gather.elevation(wave(k))
            else:
                self.gather.waves_end(k)
            self.most_pending = max(self.most_pending, self.gather.pending)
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


def test_without_waves_the_sea_is_neither_drawn_nor_awaited():
    g = Gather(waves=False)
    assert g.feed([("pose", k) for k in range(21)]) == scenes([0, 10, 20], sea=False)  # a replay: no elevations
    assert g.feed(lockstep(31)[-2:]) == scenes([0, 10, 20, 30], sea=False)  # the sea not drawn when it comes
    assert g.warnings == [] and not g.gather.sea


def test_a_pose_before_any_elevation_waits_for_it_whoever_is_on_the_graph():
    """Pose 0 before the scene discovered the wave generator's writer: scene 0 still gets elevation 0."""
    g = Gather()
    assert g.feed([("pose", k) for k in range(12)]) == []
    assert g.feed([("wave", 0)]) == scenes([0])
    assert g.feed([("wave", k) for k in range(1, 12)]) == scenes([0, 10])
    assert g.warnings == [] and g.gather.sea


def test_a_scene_that_joins_a_running_graph_draws_no_sea_and_waits_for_none():
    """Its first pose is sample 150: the first elevation it gets (150 too, from the history) is not sample 0's."""
    g = Gather()
    late = [("wave", k) for k in range(150, 200)] + [("pose", k) for k in range(150, 200)]  # the histories
    late += [e for k in range(200, 231) for e in (("wave", k), ("pose", k))]
    assert g.feed(late) == scenes(range(150, 231, 10), sea=False)  # no other sample's sea, none stalled
    assert len(g.warnings) == 1 and "t = 1.5 s" in g.warnings[0] and "no sea" in g.warnings[0]
    assert not g.gather.sea and g.gather.pending == 0 and g.gather._early == {}


def test_a_due_pose_whose_elevation_never_comes_goes_without_it_150_poses_later():
    """The elevations stop after sample 9 with their publisher still there and no run_complete."""
    g = Gather()
    assert g.gather.lost_after == 150  # DATA_QOS.depth + the largest lockstep window
    g.feed(lockstep(10) + [("pose", k) for k in range(10, 161)])
    assert g.out == scenes([0])  # pose 160 is 150 past pose 10: elevation 10 may still be in flight
    g.feed([("pose", 161)])
    assert g.out == scenes([0]) + scenes([10], sea=False)
    g.feed([("pose", k) for k in range(162, 10_000)])
    assert g.out == scenes([0]) + scenes(range(10, 10_000 - 150, 10), sea=False)
    assert g.most_pending == 16 and g.gather.pending == 15  # bounded: the due poses of the last 150 samples
    assert g.warnings == []


def test_an_elevation_first_come_after_elevation_0_was_lost_is_not_counted_as_0():
    g = Gather()
    g.feed([("pose", k) for k in range(152)])
    assert g.out == scenes([0], sea=False)  # 151 poses past it: elevation 0 is lost
    g.feed([("wave", k) for k in range(100, 160)])  # what the wave generator's history still holds
    assert g.out == scenes(range(0, 151, 10), sea=False) and len(g.warnings) == 1
    assert "elevation 0 was lost" in g.warnings[0]


def test_a_run_with_waves_that_ends_with_no_elevation_at_all_hands_on_its_scenes_then():
    """A replay given waves: true (the player has no sea): the player's run_complete ends the wait."""
    g = Gather()
    assert g.feed([("pose", k) for k in range(31)]) == []
    assert g.feed([("end", 31)]) == scenes([0, 10, 20, 30], sea=False)
    assert len(g.warnings) == 1 and "no /waves/elevation came" in g.warnings[0]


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
