"""The core of shipvib-motion import: conventions and sign rules, heading, resampling, lever arm, parsing."""

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from shipvib_common.rotation import euler_from_matrix, rotation_angle, rotation_matrix
from shipvib_control.motion.record import (
    FRAME_CHANGE,
    RecordError,
    import_record,
    parse_columns,
    read_record,
    relative_yaw,
    resample,
    source_rotation,
    to_contract,
)

DEG = math.pi / 180.0
L, B = 100.0, 16.0  # a ship's length and beam [m]: bow at x = +L/2, starboard side at y = -B/2 (FLU)
HEADER = "t,roll,pitch,yaw,surge,sway,heave"


def csv(rows, header=HEADER, comment="# test record"):
    lines = [comment, header] + [",".join(repr(float(v)) for v in row) for row in rows]
    return "\n".join(line for line in lines if line is not None) + "\n"


def converted(roll=0.0, pitch=0.0, yaw=0.0, translation=(0.0, 0.0, 0.0), convention="ned-frd"):
    """A single pose (angles in deg) in the record's convention -> (R, p, rpy in deg) in the contract's."""
    rot, p = to_contract(source_rotation(np.array([roll, pitch, yaw]) * DEG), np.array(translation), convention)
    return rot, p, np.degrees(euler_from_matrix(rot))


# --- sign rules, hand-worked (docs/motion_records.md, the sign table) ---

def test_ned_frd_pitch_bow_up_stays_bow_up():
    rot, _, rpy = converted(pitch=2.0)
    assert rpy == pytest.approx([0.0, -2.0, 0.0], abs=1e-12)  # FLU/ZYX: bow up is negative pitch about +y (port)
    bow = rot @ [L / 2, 0.0, 0.0]
    assert bow[2] == pytest.approx(L / 2 * math.sin(2 * DEG), rel=1e-12) and bow[2] > 0


def test_ned_frd_roll_starboard_down_stays_starboard_down():
    rot, _, rpy = converted(roll=5.0)
    assert rpy == pytest.approx([5.0, 0.0, 0.0], abs=1e-12)
    starboard = rot @ [0.0, -B / 2, 0.0]  # FLU: starboard is y < 0
    assert starboard[2] == pytest.approx(-B / 2 * math.sin(5 * DEG), rel=1e-12) and starboard[2] < 0


def test_ned_frd_yaw_clockwise_becomes_negative_yaw():
    rot, _, rpy = converted(yaw=10.0)
    assert rpy == pytest.approx([0.0, 0.0, -10.0], abs=1e-12)
    bow = rot @ [L / 2, 0.0, 0.0]
    assert bow[1] < 0  # clockwise seen from above: the bow swings to starboard (ENU y < 0)


@pytest.mark.parametrize(("translation", "expected"), [
    ((1.0, 0.0, 0.0), (1.0, 0.0, 0.0)),  # surge forward stays forward
    ((0.0, 1.0, 0.0), (0.0, -1.0, 0.0)),  # sway to starboard: y = -1 (y is port)
    ((0.0, 0.0, 1.0), (0.0, 0.0, -1.0)),  # heave down: z = -1 (z is up)
])
def test_ned_frd_translations(translation, expected):
    assert converted(translation=translation)[1] == pytest.approx(expected, abs=0.0)


def test_enu_flu_is_the_contract_itself():
    rot, p, rpy = converted(roll=5.0, pitch=-2.0, yaw=10.0, translation=(1.0, 2.0, 3.0), convention="enu-flu")
    assert rpy == pytest.approx([5.0, -2.0, 10.0], abs=1e-12)
    assert p == pytest.approx([1.0, 2.0, 3.0], abs=0.0)
    # the project's own rule (docs/topics.md): positive roll lowers starboard, positive pitch lowers the bow
    assert (rotation_matrix(0.1, 0.0, 0.0) @ [0, -1, 0])[2] < 0
    assert (rotation_matrix(0.0, 0.1, 0.0) @ [1, 0, 0])[2] < 0


# --- the conversion as rotation matrices: random rotations ---

def test_random_rotations_round_trip_and_agree_with_the_body_vectors():
    rng = np.random.default_rng(7)
    rot_src = Rotation.random(500, random_state=11).as_matrix()
    p_src = rng.normal(size=(500, 3))
    rot, p = to_contract(rot_src, p_src, "ned-frd")
    back, p_back = to_contract(rot, p, "ned-frd")
    assert np.max(np.abs(back - rot_src)) < 1e-15 and np.max(np.abs(p_back - p_src)) == 0.0
    assert np.allclose(np.linalg.det(rot), 1.0, atol=1e-12)
    assert np.allclose(np.swapaxes(rot, 1, 2) @ rot, np.eye(3), atol=1e-12)
    # physically the same rotation: a body vector given in FRD, rotated and expressed in ENU
    t = FRAME_CHANGE["ned-frd"]
    v_frd = rng.normal(size=(500, 3))
    world_ned = np.einsum("nij,nj->ni", rot_src, v_frd)
    assert np.allclose(np.einsum("nij,nj->ni", rot, v_frd @ t), world_ned @ t, atol=1e-12)
    # the sign rule that follows from T R T: (roll, pitch, yaw) -> (roll, -pitch, -yaw)
    rpy_src = euler_from_matrix(rot_src)
    rpy = euler_from_matrix(rot)
    assert np.allclose(rpy, rpy_src * [1, -1, -1], atol=1e-9)


def test_heading_relative_route_equals_the_geographic_ned_to_enu_route():
    # geographic: world NED (x north) -> ENU (x east) by the axis permutation, body FRD -> FLU; then the mean
    # heading (ENU yaw 90 deg - compass) is taken off about the vertical: the same as T Rz(yaw - mean) ... T
    ned_to_enu = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
    frd_to_flu = FRAME_CHANGE["ned-frd"]
    rng = np.random.default_rng(3)
    rpy = rng.uniform([-0.3, -0.2, 0.0], [0.3, 0.2, 2 * math.pi], size=(200, 3))
    mean = 1.234
    geographic = ned_to_enu @ source_rotation(rpy) @ frd_to_flu.T
    relative = rotation_matrix(0.0, 0.0, -(math.pi / 2 - mean)) @ geographic
    ours, _ = to_contract(source_rotation(rpy - [0.0, 0.0, mean]), np.zeros((200, 3)), "ned-frd")
    assert np.max(np.abs(relative - ours)) < 1e-12


# --- heading ---

def test_a_compass_heading_through_north_is_a_yaw_of_plus_minus_ten_deg():
    yaw = np.deg2rad([350.0, 355.0, 0.0, 5.0, 10.0])
    relative, mean, spread = relative_yaw(yaw)
    assert min(mean, 2 * math.pi - mean) < 1e-12
    assert np.degrees(relative) == pytest.approx([-10, -5, 0, 5, 10], abs=1e-9)
    assert math.degrees(spread) == pytest.approx(10.0)


def test_yaw_relative_to_a_heading_written_in_minus_180_to_180_has_no_jump():
    compass = np.arange(170.0, 190.5, 1.0)  # 170 .. 190 deg
    written = (compass + 180.0) % 360.0 - 180.0  # 170 .. 180, -179 .. -170 as some MRUs write it
    relative, mean, _ = relative_yaw(np.deg2rad(written))
    assert math.degrees(mean) == pytest.approx(180.0, abs=1e-9)
    assert np.degrees(relative) == pytest.approx(compass - 180.0, abs=1e-9)


def test_import_removes_the_mean_heading_and_applies_the_yaw_sign():
    # ned-frd compass 350, 0, 10 deg: mean 0; clockwise-positive -> counter-clockwise-positive
    text = csv([[0, 0, 0, 350, 0, 0, 0], [1, 0, 0, 0, 0, 0, 0], [2, 0, 0, 10, 0, 0, 0]])
    motion = import_record(text, sample_rate_hz=1.0)
    assert motion.t_ns.tolist() == [0, 1_000_000_000, 2_000_000_000]
    assert np.degrees(motion.rpy_rad[:, 2]) == pytest.approx([10.0, 0.0, -10.0], abs=1e-9)


# --- resampling ---

def test_constant_rate_yaw_through_180_deg_is_slerped_without_a_jump():
    # no mean removal here: the rotations themselves cross +-180 deg (ENU yaw 170 -> 190 deg in 2 s)
    t_ns = np.arange(21, dtype=np.int64) * 100_000_000  # 10 Hz
    yaw = np.deg2rad(170.0 + 10.0 * t_ns / 1e9)
    out_ns, rot, _ = resample(t_ns, rotation_matrix(0 * yaw, 0 * yaw, yaw), np.zeros((21, 3)), 10_000_000)
    assert len(out_ns) == 201
    decoded = np.unwrap(euler_from_matrix(rot)[:, 2])
    assert np.degrees(decoded) == pytest.approx(170.0 + 10.0 * out_ns / 1e9, abs=1e-9)  # a geodesic: exact
    assert np.max(np.abs(np.diff(np.degrees(decoded)))) == pytest.approx(0.1, abs=1e-9)


def test_heading_170_to_190_compass_imports_without_a_jump():
    t = np.arange(0.0, 2.01, 0.1)
    written = (170.0 + 10.0 * t + 180.0) % 360.0 - 180.0
    rows = [[ti, 0, 0, yi, 0, 0, 0] for ti, yi in zip(t, written, strict=True)]
    motion = import_record(csv(rows))
    yaw = np.degrees(motion.rpy_rad[:, 2])
    assert yaw == pytest.approx(-(10.0 * motion.t_ns / 1e9 - 10.0), abs=1e-9)  # clockwise-positive: sign reversed
    assert np.max(np.abs(np.diff(yaw))) < 0.1 + 1e-9


def analytic(t_s):
    """A smooth attitude and translation: sines of 8, 6 and 10 s periods, 5, 3, 4 deg; 0.5, 0.2, 1 m."""
    amp = np.deg2rad([5.0, 3.0, 4.0])
    omega = 2 * np.pi / np.array([8.0, 6.0, 10.0])
    rot = rotation_matrix(*(amp[i] * np.sin(omega[i] * t_s + i) for i in range(3)))
    pos = np.column_stack([0.5 * np.sin(omega[0] * t_s), 0.2 * np.cos(omega[1] * t_s), np.sin(omega[2] * t_s)])
    accel_bound = float(np.sqrt(np.sum((amp * omega**2) ** 2)))  # |angular acceleration| for small angles
    return rot, pos, accel_bound, np.array([0.5, 0.2, 1.0]) * omega[[0, 1, 2]] ** 2


def test_10_hz_record_resampled_to_100_hz_is_within_the_interpolation_error():
    h = 0.1
    t_rec = np.arange(200, dtype=np.int64) * 100_000_000
    rot, pos, accel_bound, pos_curvature = analytic(t_rec / 1e9)
    out_ns, rot_k, pos_k = resample(t_rec, rot, pos, 10_000_000)
    assert out_ns[-1] == t_rec[-1] and len(out_ns) == 1991
    true_rot, true_pos, _, _ = analytic(out_ns / 1e9)
    err = rotation_angle(true_rot, rot_k)
    bound = h * h / 8 * accel_bound  # slerp: first order on SO(3), error <= h^2/8 max|alpha|
    assert 0.5 * bound < err.max() <= 1.05 * bound
    assert err[::10].max() < 1e-12  # at the record's own times: the record itself
    pos_err = np.abs(true_pos - pos_k).max(axis=0)
    assert np.all(pos_err <= h * h / 8 * pos_curvature * (1 + 1e-9))
    assert np.abs(true_pos - pos_k)[::10].max() < 1e-12


def test_samples_are_whole_periods_up_to_the_last_time():
    text = csv([[1718000000.0, 0, 0, 0, 0, 0, 0], [1718000000.4, 0, 0, 0, 0, 0, 0],
                [1718000000.457, 0, 0, 0, 0, 0, 0]])
    motion = import_record(text)
    assert motion.t_ns.dtype == np.int64
    assert motion.t_ns.tolist() == [k * 10_000_000 for k in range(46)]  # 0 .. 0.45 s; 0.457 s has no sample
    assert motion.record.start_text == "1718000000.0"
    # exact relative time from the text, no float round-off at Unix-epoch magnitudes
    assert motion.record.t_ns.tolist() == [0, 400_000_000, 457_000_000]


def test_irregular_record_keeps_its_values_where_a_sample_falls_on_a_row():
    rows = [[0.0, 1, -2, 5, 0.1, 0.2, 0.3], [0.013, 1.5, -1.5, 5, 0.1, 0.2, 0.3], [0.03, 2, -1, 5, 0.4, 0.5, 0.6],
            [0.05, 1, 0, 5, 0.2, 0.2, 0.2]]
    motion = import_record(csv(rows), convention="enu-flu")
    assert motion.t_ns.tolist() == [0, 10_000_000, 20_000_000, 30_000_000, 40_000_000, 50_000_000]
    k = 3  # t = 0.03 s is row 3
    assert np.degrees(motion.rpy_rad[k]) == pytest.approx([2.0, -1.0, 0.0], abs=1e-9)  # yaw minus its mean
    assert motion.position_m[k] == pytest.approx([0.4, 0.5, 0.6], abs=1e-12)


# --- the lever arm, and the whole chain backwards ---

def test_cg_motion_is_recovered_from_an_mru_placed_elsewhere():
    """Contract-frame CG motion -> the MRU's ned-frd record (by hand, via T) -> import -> the CG motion again."""
    point = np.array([30.0, -4.0, 12.0])  # FLU: forward, starboard, up of the CG
    n = 400  # 4 s at 100 Hz: whole periods of 2 s, so the mean heading is exactly the offset
    t_s = np.arange(n) * 0.01
    rpy = np.column_stack([0.08 * np.sin(np.pi * t_s), 0.03 * np.cos(np.pi * t_s), 0.05 * np.sin(np.pi * t_s)])
    cg = np.column_stack([0.3 * np.sin(np.pi * t_s), -0.2 * np.cos(np.pi * t_s), 1.5 * np.sin(np.pi * t_s)])
    rot = rotation_matrix(rpy[:, 0], rpy[:, 1], rpy[:, 2])
    mru = cg + np.einsum("nij,j->ni", rot, point)
    t = FRAME_CHANGE["ned-frd"]
    rpy_ned = euler_from_matrix(t @ rot @ t)
    heading = np.degrees(rpy_ned[:, 2]) + 123.0  # compass heading: the mean 123 deg is removed on import
    rows = np.column_stack([t_s + 50.0, np.degrees(rpy_ned[:, :2]), heading, mru @ t])
    motion = import_record(csv(rows), point_m=point)
    assert math.degrees(motion.mean_heading_rad) == pytest.approx(123.0, abs=1e-9)
    assert motion.samples == n
    assert np.max(np.abs(motion.rpy_rad - rpy)) < 1e-9
    assert np.max(np.abs(motion.position_m - cg)) < 1e-9
    without = import_record(csv(rows))
    assert np.max(np.abs(without.position_m - mru)) < 1e-9  # no --point: the MRU's own motion


# --- parsing ---

def test_columns_in_any_order_with_skipped_ones_and_a_header_to_skip():
    text = "# x\nheave,junk,t,yaw,pitch,roll\n0.5,9,0,1,2,3\n0.6,9,1,1,2,3\n"
    record = read_record(text, columns=parse_columns("heave,-,t,yaw,pitch,roll"))
    assert record.columns == ("heave", "-", "t", "yaw", "pitch", "roll")
    assert record.names_from == "--columns"
    assert np.degrees(record.rpy_rad[0]) == pytest.approx([3.0, 2.0, 1.0])
    assert record.translation_m[:, 2].tolist() == [0.5, 0.6]
    assert record.missing == ("surge", "sway")
    assert record.lines.tolist() == [3, 4]
    assert "no surge, sway column: taken as zero" in record.warnings()[0]


def test_header_names_are_case_insensitive_and_other_columns_are_skipped_with_a_warning():
    record = read_record("T, Roll,Pitch,YAW,status\n0,1,2,3,ok\n1,1,2,3,ok\n")
    assert record.columns == ("t", "roll", "pitch", "yaw", "-")
    assert record.ignored == ("status",)
    assert any("status" in note for note in record.warnings())


def test_columns_without_a_header_and_in_radians():
    record = read_record("0,0.1,0.2,3.0\n\n# pause\n1,0.1,0.2,3.1\n", columns=("t", "roll", "pitch", "yaw"),
                         angles="rad")
    assert record.rpy_rad[1].tolist() == [0.1, 0.2, 3.1]
    assert record.lines.tolist() == [1, 4]


@pytest.mark.parametrize(("text", "kwargs", "line", "column", "words"), [
    ("t,roll,yaw\n0,1,2\n1,1,2\n", {}, 1, None, "missing column 'pitch'"),
    ("0,1,2,3\n1,1,2,3\n", {}, 1, None, "no header row"),
    (HEADER + "\n0,0,0,0,0,0,0\n1,0,0,0,0,0\n", {}, 3, None, "6 fields, expected 7"),
    (HEADER + "\n0,0,0,0,0,0,0\n1,0,abc,0,0,0,0\n", {}, 3, "pitch", "not a number: 'abc'"),
    (HEADER + "\n0,0,0,0,0,0,0\n1,0,0,0,,0,0\n", {}, 3, "surge", "empty"),
    (HEADER + "\n0,0,0,0,0,0,0\n1,nan,0,0,0,0,0\n", {}, 3, "roll", "NaN"),
    (HEADER + "\n0,0,0,0,0,0,0\n1,0,0,0,0,0,inf\n", {}, 3, "heave", "not finite"),
    (HEADER + "\n0,0,0,0,0,0,0\n2,0,0,0,0,0,0\n1,0,0,0,0,0,0\n", {}, 4, "t", "not after"),
    (HEADER + "\n0,0,0,0,0,0,0\n0,0,0,0,0,0,0\n", {}, 3, "t", "not after"),
    (HEADER + "\n0,0,0,0,0,0,0\n0.5,0,0,0,0,0,0\n2,0,0,0,0,0,0\n", {}, 4, "t", "a gap of 1.5 s after line 3"),
    (HEADER + "\n0,0,0,0,0,0,0\n1,12,0,0,0,0,0\n", {"angles": "rad"}, 3, "roll", "degrees?"),
    (HEADER + "\n0,0,0,0,0,0,0\n1,0,-2,0,0,0,0\n", {"angles": "rad"}, 3, "pitch", "degrees?"),
    (HEADER + "\n0,0,0,350,0,0,0\n1,0,0,0,0,0,0\n", {"angles": "rad"}, 2, "yaw", "degrees?"),
    (HEADER + "\n0,0,0,0,0,0,0\n1,0,95,0,0,0,0\n", {}, 3, "pitch", "beyond +-90 deg"),
    (HEADER + "\n0,0,0,0,0,0,0\n", {}, None, None, "1 data row (line 2): at least 2"),
    ("t,roll,pitch,roll\n", {}, 1, None, "names column 'roll' twice"),
])
def test_bad_records_name_the_line_and_the_column(text, kwargs, line, column, words):
    with pytest.raises(RecordError) as caught:
        read_record(text, **kwargs)
    err = caught.value
    assert (err.line, err.column) == (line, column)
    assert words in str(err)
    assert "\n" not in str(err)


def test_a_record_shorter_than_one_sample_period_is_refused():
    with pytest.raises(RecordError, match="less than one sample period at 100 Hz"):
        import_record(csv([[0, 0, 0, 0, 0, 0, 0], [0.005, 0, 0, 0, 0, 0, 0]]))


def test_unknown_column_names_are_refused():
    with pytest.raises(RecordError, match="unknown column 'rol'"):
        parse_columns("t,rol,pitch,yaw")
    with pytest.raises(RecordError, match="twice"):
        parse_columns("t,roll,roll,yaw")


def test_a_sample_rate_must_divide_a_second_into_whole_ns():
    with pytest.raises(RecordError, match="whole nanoseconds"):
        import_record(csv([[0, 0, 0, 0, 0, 0, 0], [1, 0, 0, 0, 0, 0, 0]]), sample_rate_hz=3.0)
