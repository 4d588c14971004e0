"""The tracking error and the SO(3) log map, against scipy's rotations and the report's orientation error."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from shipvib_common.rotation import rotation_angle, rotation_matrix, rotation_vector, wrapped_angle
from shipvib_platform.tracking_error import tracking_error

RNG_SEED = 20240611


def scipy_rotation(rpy: np.ndarray) -> Rotation:
    """The ZYX roll-pitch-yaw rotation Rz(yaw) Ry(pitch) Rx(roll), as scipy builds it (intrinsic z, y', x'')."""
    return Rotation.from_euler("ZYX", [rpy[2], rpy[1], rpy[0]])


def scipy_rpy(rotation: Rotation) -> np.ndarray:
    return rotation.as_euler("ZYX")[::-1]


def reference_wrap(angle: np.ndarray) -> np.ndarray:
    """Into (-pi, pi]: subtract the whole turns above pi."""
    return angle - 2.0 * np.pi * np.ceil((angle - np.pi) / (2.0 * np.pi))


def random_axes(rng: np.random.Generator, n: int) -> np.ndarray:
    axes = rng.normal(size=(n, 3))
    return axes / np.linalg.norm(axes, axis=1, keepdims=True)


def random_poses(rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Positions [m] about the platform's height and ZYX angles over their whole range (pitch inside +-pi/2)."""
    position = rng.normal([0.0, 0.0, 1.3], 0.3, size=(n, 3))
    rpy = rng.uniform([-np.pi, -np.pi / 2, -np.pi], [np.pi, np.pi / 2, np.pi], size=(n, 3))
    return position, rpy


# --- the log map -------------------------------------------------------------------------------------------------

def test_the_rotation_vector_of_random_rotations_is_scipy_s():
    rotations = Rotation.random(500, random_state=RNG_SEED)
    got = np.array([rotation_vector(m) for m in rotations.as_matrix()])
    np.testing.assert_allclose(got, rotations.as_rotvec(), rtol=0.0, atol=1e-14)


def test_the_rotation_vector_of_the_identity_is_exactly_zero():
    np.testing.assert_array_equal(rotation_vector(np.eye(3)), np.zeros(3))


@pytest.mark.parametrize("angle", [1e-15, 1e-12, 1e-9, 1e-6, 1e-3])
def test_small_rotations_keep_their_relative_accuracy(angle):
    expected = angle * random_axes(np.random.default_rng(RNG_SEED), 50)
    got = np.array([rotation_vector(m) for m in Rotation.from_rotvec(expected).as_matrix()])
    np.testing.assert_allclose(got, expected, rtol=1e-12, atol=0.0)


@pytest.mark.parametrize("below_pi", [1e-3, 1e-6, 1e-9, 1e-12])
def test_rotations_near_a_half_turn_keep_their_axis(below_pi):
    expected = (np.pi - below_pi) * random_axes(np.random.default_rng(RNG_SEED), 50)
    matrices = Rotation.from_rotvec(expected).as_matrix()
    got = np.array([rotation_vector(m) for m in matrices])
    np.testing.assert_allclose(got, expected, rtol=0.0, atol=1e-12)
    np.testing.assert_allclose(got, Rotation.from_matrix(matrices).as_rotvec(), rtol=0.0, atol=1e-12)


def test_a_half_turn_gives_its_axis_up_to_sign_and_the_angle_pi():
    axes = np.vstack([np.eye(3), random_axes(np.random.default_rng(RNG_SEED), 50)])
    for axis in axes:
        got = rotation_vector(Rotation.from_rotvec(np.pi * axis).as_matrix())
        assert math.isclose(np.linalg.norm(got), np.pi, rel_tol=1e-15)
        sign = np.sign(got @ axis)  # axis and -axis: the same half turn
        np.testing.assert_allclose(got, sign * np.pi * axis, rtol=0.0, atol=1e-12)


# --- the wrap --------------------------------------------------------------------------------------------------

@pytest.mark.parametrize(("angle", "expected"), [
    (0.0, 0.0), (math.pi, math.pi), (-math.pi, math.pi), (3 * math.pi, math.pi), (-3 * math.pi, math.pi),
    (1.5 * math.pi, -0.5 * math.pi), (-1.5 * math.pi, 0.5 * math.pi), (2 * math.pi, 0.0), (1e-300, 1e-300),
])
def test_angles_wrap_into_minus_pi_exclusive_to_pi_inclusive(angle, expected):
    assert math.isclose(wrapped_angle(angle), expected, rel_tol=1e-15, abs_tol=1e-15)


@given(st.floats(min_value=-1e6, max_value=1e6))
def test_a_wrapped_angle_is_in_the_interval_and_a_whole_number_of_turns_away(angle):
    got = wrapped_angle(angle)
    assert -math.pi < got <= math.pi
    turns = (angle - got) / (2 * math.pi)
    assert abs(turns - round(turns)) < 1e-9


@given(st.floats(min_value=-math.pi, max_value=math.pi, exclude_min=True))
def test_an_angle_inside_the_interval_is_unchanged_exactly(angle):
    assert wrapped_angle(angle) == angle


# --- the tracking error ------------------------------------------------------------------------------------------

def independent_tracking_error(position, rpy, reference_position, reference_rpy) -> np.ndarray:
    """The three rows from scipy: position difference, rotvec of Ra Rr^-1, wrapped Euler differences."""
    rotation = scipy_rotation(rpy) * scipy_rotation(reference_rpy).inv()
    return np.array([position - reference_position, rotation.as_rotvec(), reference_wrap(rpy - reference_rpy)])


def test_the_tracking_error_of_random_poses_is_the_independent_one():
    rng = np.random.default_rng(RNG_SEED)
    positions, rpys = random_poses(rng, 400)
    reference_positions, reference_rpys = random_poses(rng, 400)
    for args in zip(positions, rpys, reference_positions, reference_rpys, strict=True):
        got = tracking_error(*args)
        assert got.shape == (3, 3) and got.dtype == np.float64
        np.testing.assert_allclose(got, independent_tracking_error(*args), rtol=0.0, atol=1e-12)
        np.testing.assert_array_equal(got[0], args[0] - args[2])  # the position error: the plain difference


def test_the_rotation_norm_is_the_report_s_orientation_error():
    rng = np.random.default_rng(RNG_SEED)
    _, rpys = random_poses(rng, 300)
    _, reference_rpys = random_poses(rng, 300)
    small = reference_rpys[:100] + rng.normal(0.0, 1e-4, size=(100, 3))  # a tracking platform: small errors
    for rpy, reference_rpy in zip(np.vstack([rpys, small]), reference_rpys, strict=False):
        rotation = tracking_error(np.zeros(3), rpy, np.zeros(3), reference_rpy)[1]
        # as shipvib_control.bag.report computes it: rotation_angle(R_reference, R_actual)
        angle = rotation_angle(rotation_matrix(*reference_rpy), rotation_matrix(*rpy))
        assert math.isclose(np.linalg.norm(rotation), angle, rel_tol=1e-9, abs_tol=1e-13)


@pytest.mark.parametrize("angle", [0.0, 1e-12, 1e-7, np.pi - 1e-3, np.pi - 1e-7])
def test_the_tracking_error_near_no_rotation_and_near_a_half_turn(angle):
    rng = np.random.default_rng(RNG_SEED)
    _, reference_rpys = random_poses(rng, 40)
    for reference_rpy, axis in zip(reference_rpys, random_axes(rng, 40), strict=True):
        # the actual orientation: the reference turned by ``angle`` about ``axis`` in the base frame
        rpy = scipy_rpy(Rotation.from_rotvec(angle * axis) * scipy_rotation(reference_rpy))
        got = tracking_error(np.zeros(3), rpy, np.zeros(3), reference_rpy)
        np.testing.assert_allclose(got, independent_tracking_error(np.zeros(3), rpy, np.zeros(3), reference_rpy),
                                   rtol=0.0, atol=1e-12)
        np.testing.assert_allclose(got[1], angle * axis, rtol=0.0, atol=1e-12)  # what was put in


def test_the_euler_row_wraps_across_plus_minus_pi():
    got = tracking_error(np.zeros(3), [math.pi - 0.01, 0.0, -math.pi + 0.02], np.zeros(3),
                         [-math.pi + 0.01, 0.0, math.pi - 0.01])
    np.testing.assert_allclose(got[2], [-0.02, 0.0, 0.03], rtol=0.0, atol=1e-14)
    # the same small rotation, however the angles are written
    np.testing.assert_allclose(got[1], independent_tracking_error(
        np.zeros(3), np.array([math.pi - 0.01, 0.0, -math.pi + 0.02]), np.zeros(3),
        np.array([-math.pi + 0.01, 0.0, math.pi - 0.01]))[1], rtol=0.0, atol=1e-14)
    assert np.linalg.norm(got[1]) < 0.04
