"""shipvib-motion import: the command line, the bag it writes (read back three ways), and its one-line errors."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader
from rosbags.rosbag2 import Reader

from shipvib_common import contract
from shipvib_common.rotation import euler_from_quaternion
from shipvib_control.bag.metadata import custom_data
from shipvib_control.bag.reader import messages
from shipvib_control.motion import cli
from shipvib_control.motion.record import import_record

ROOT = Path(__file__).resolve().parents[3]
EXAMPLE = ROOT / "examples" / "mru_record.csv"
HEADER = "t,roll,pitch,yaw,surge,sway,heave"


def record_text(n=101, rate_hz=10.0, start=1718000000.0):
    """A 10 Hz ned-frd record in degrees: roll, pitch, a compass heading through north, heave."""
    t = np.arange(n) / rate_hz
    rows = np.column_stack([start + t, 3 * np.sin(0.8 * t), 1.5 * np.cos(0.6 * t), (355 + 8 * np.sin(0.3 * t)) % 360,
                            0.2 * np.sin(0.4 * t), -0.1 * np.cos(0.4 * t), 1.2 * np.sin(0.7 * t)])
    return "# record\n" + HEADER + "\n" + "\n".join(",".join(f"{v:.6f}" for v in row) for row in rows) + "\n"


def run(argv, capsys):
    status = cli.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return status, out, err


@pytest.fixture
def imported(tmp_path, capsys):
    src = tmp_path / "rec.csv"
    src.write_text(record_text())
    bag = tmp_path / "bag"
    status, out, err = run(["import", src, "--out", bag, "--point", 20, -3, 8], capsys)
    assert status == 0, err
    expected = import_record(record_text(), point_m=(20, -3, 8))
    return bag, expected, out, err


def test_import_writes_a_bag_and_says_so(imported):
    bag, expected, out, err = imported
    assert err == ""
    assert out.startswith(f"{bag}: 1001 samples at 100 Hz over 10 s from 101 rows of rec.csv (ned-frd, deg)")
    assert expected.samples == 1001


def test_the_bag_opens_with_rosbags_one_message_per_sample_with_equal_stamps(imported):
    bag, expected, _, _ = imported
    with Reader(bag) as reader:
        topics = {c.topic: c.msgtype for c in reader.connections}
        assert topics == {contract.CLOCK: "rosgraph_msgs/msg/Clock",
                          contract.SHIP_POSE: "geometry_msgs/msg/PoseStamped"}
        stamps = {t: [] for t in topics}
        for conn, stamp, _raw in reader.messages():
            stamps[conn.topic].append(stamp)
        qos = {c.topic: c.ext.offered_qos_profiles[0] for c in reader.connections}
    assert stamps[contract.CLOCK] == stamps[contract.SHIP_POSE] == expected.t_ns.tolist()
    assert stamps[contract.CLOCK] == [k * 10_000_000 for k in range(1001)]
    assert qos[contract.CLOCK].depth == 100


def test_the_bag_opens_with_the_mcap_library(imported):
    bag, expected, _, _ = imported
    files = list(bag.glob("*.mcap"))
    assert len(files) == 1
    with files[0].open("rb") as f:
        reader = make_reader(f)
        counts: dict[str, list[int]] = {}
        for _schema, channel, message in reader.iter_messages():
            assert channel.message_encoding == "cdr"
            counts.setdefault(channel.topic, []).append(message.log_time)
    assert counts[contract.CLOCK] == counts[contract.SHIP_POSE] == expected.t_ns.tolist()


def test_the_poses_decode_back_to_the_imported_values(imported):
    bag, expected, _, _ = imported
    msgs = messages(bag)
    clocks, poses = msgs[contract.CLOCK], msgs[contract.SHIP_POSE]
    assert len(clocks) == len(poses) == expected.samples
    assert [c.clock.sec * 10**9 + c.clock.nanosec for c in clocks] == expected.t_ns.tolist()
    assert [p.header.stamp.sec * 10**9 + p.header.stamp.nanosec for p in poses] == expected.t_ns.tolist()
    assert {p.header.frame_id for p in poses} == {contract.WORLD_FRAME}
    pos = np.array([[p.pose.position.x, p.pose.position.y, p.pose.position.z] for p in poses])
    quat = np.array([[p.pose.orientation.x, p.pose.orientation.y, p.pose.orientation.z, p.pose.orientation.w]
                     for p in poses])
    assert np.max(np.abs(pos - expected.position_m)) == 0.0
    assert np.max(np.abs(euler_from_quaternion(quat) - expected.rpy_rad)) < 1e-12


def test_the_metadata_holds_the_import_settings(imported):
    bag, expected, _, _ = imported
    data = custom_data(bag)
    assert data["shipvib.sea"] == "measured motion record rec.csv"
    assert data["shipvib.import.source"] == "rec.csv"
    assert data["shipvib.import.convention"] == "ned-frd"
    assert data["shipvib.import.angles"] == "deg"
    assert data["shipvib.import.columns"] == HEADER
    assert data["shipvib.import.columns_from"] == "header (line 2)"
    assert data["shipvib.import.zero_columns"] == ""
    assert float(data["shipvib.import.sample_rate_hz"]) == 100.0
    assert float(data["shipvib.import.max_gap_s"]) == 1.0
    assert [float(v) for v in data["shipvib.import.point_m"].split()] == [20.0, -3.0, 8.0]
    assert data["shipvib.import.record_start_s"] == "1718000000.000000"
    assert float(data["shipvib.import.mean_heading_removed_deg"]) == pytest.approx(
        math.degrees(expected.mean_heading_rad))
    assert data["shipvib.import.rows"] == "101"
    assert data["shipvib.import.samples"] == "1001"
    assert "slerp" in data["shipvib.import.interpolation"]


def test_the_bag_qos_is_the_data_profile_of_a_run():
    # the importer does not import shipvib_common.qos (rclpy); its constant must equal DATA_QOS all the same
    pytest.importorskip("rclpy")
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, ReliabilityPolicy

    from shipvib_common.qos import DATA_QOS
    from shipvib_control.bag.sink import bag_qos

    assert cli.DATA_QOS_DEPTH == DATA_QOS.depth
    assert (DATA_QOS.history, DATA_QOS.reliability, DATA_QOS.durability) == (
        HistoryPolicy.KEEP_LAST, ReliabilityPolicy.RELIABLE, DurabilityPolicy.TRANSIENT_LOCAL)
    data = bag_qos(DATA_QOS.depth, reliable=True, transient_local=True)  # as recorder.recorded_qos builds it
    assert cli.BAG_QOS == {contract.CLOCK: data, contract.SHIP_POSE: data}


def test_the_example_record_imports_cleanly(tmp_path, capsys):
    status, out, err = run(["import", EXAMPLE, "--out", tmp_path / "bag"], capsys)
    assert (status, err) == (0, "")
    lines = EXAMPLE.read_text().splitlines()
    assert len(lines) == 7 and lines[0].startswith("#") and lines[1] == HEADER
    poses = messages(tmp_path / "bag")[contract.SHIP_POSE]
    assert len(poses) == 41  # 0 .. 0.4 s at 100 Hz
    assert "mean heading 0.02 deg removed" in out
    data = custom_data(tmp_path / "bag")
    assert data["shipvib.import.record_start_s"] == "1718000000.00"


def test_missing_translations_are_zero_with_a_warning(tmp_path, capsys):
    src = tmp_path / "angles.csv"
    src.write_text("t,roll,pitch,yaw\n0,1,2,3\n1,1,2,3\n")
    status, _, err = run(["import", src, "--out", tmp_path / "bag", "--convention", "enu-flu"], capsys)
    assert status == 0
    assert err == f"shipvib-motion: warning: {src}: no surge, sway, heave column: taken as zero [m]\n"
    poses = messages(tmp_path / "bag")[contract.SHIP_POSE]
    assert {(p.pose.position.x, p.pose.position.y, p.pose.position.z) for p in poses} == {(0.0, 0.0, 0.0)}
    assert custom_data(tmp_path / "bag")["shipvib.import.zero_columns"] == "surge,sway,heave"


def test_columns_option_and_radians(tmp_path, capsys):
    src = tmp_path / "raw.csv"
    src.write_text("# no header\n0.0,9,0.01,0.02,0.5,0.3\n0.5,9,0.01,0.02,0.5,0.3\n")
    bag = tmp_path / "bag"
    status, _, err = run(["import", src, "--out", bag, "--columns", "t,-,roll,pitch,yaw,heave", "--angles", "rad",
                          "--sample-rate", "50", "--convention", "enu-flu"], capsys)
    assert status == 0 and "no surge, sway column" in err
    poses = messages(bag)[contract.SHIP_POSE]
    assert len(poses) == 26
    assert poses[0].pose.position.z == 0.3
    rpy = euler_from_quaternion([poses[0].pose.orientation.x, poses[0].pose.orientation.y,
                                 poses[0].pose.orientation.z, poses[0].pose.orientation.w])
    assert rpy == pytest.approx([0.01, 0.02, 0.0], abs=1e-12)
    assert custom_data(bag)["shipvib.import.columns"] == "t,-,roll,pitch,yaw,heave"


GOOD = HEADER + "\n0,0,0,0,0,0,0\n1,0,0,0,0,0,0\n"


@pytest.mark.parametrize(("text", "options", "message"), [
    ("t,roll,yaw\n0,1,2\n1,1,2\n", [], "rec.csv: line 1: missing column 'pitch': the header (line 1) names t, roll, "
     "yaw (give --columns to name the columns)"),
    (HEADER + "\n0,0,0,0,0,0,0\n2,0,0,0,0,0,0\n1,0,0,0,0,0,0\n", [],
     "rec.csv: line 4, column 't': time 1 s is not after the previous row's 2 s (line 3): the time must increase"),
    (HEADER + "\n0,0,0,0,0,0,0\n1,0,0,nan,0,0,0\n", [], "rec.csv: line 3, column 'yaw': NaN"),
    (HEADER + "\n0,0,0,0,0,0,0\n0.5,0,0,0,0,0,0\n3,0,0,0,0,0,0\n", [],
     "rec.csv: line 4, column 't': a gap of 2.5 s after line 3 is longer than the maximum gap, 1 s (--max-gap)"),
    (HEADER + "\n0,0,0,0,0,0,0\n0.5,0,0,0,0,0,0\n3,0,0,0,0,0,0\n", ["--max-gap", "2"],
     "rec.csv: line 4, column 't': a gap of 2.5 s after line 3 is longer than the maximum gap, 2 s (--max-gap)"),
    (HEADER + "\n0,0,0,0,0,0,0\n1,5,0,0,0,0,0\n", ["--angles", "rad"],
     "rec.csv: line 3, column 'roll': 5 is beyond +-pi/2 rad in a record declared in rad: degrees? (--angles deg)"),
    (HEADER + "\n0,0,0,0,0,0,0\n", [], "rec.csv: 1 data row (line 2): at least 2 are needed"),
    (HEADER + "\n", [], "rec.csv: 0 data rows: at least 2 are needed"),
    (HEADER + "\n0,0,0,0,0,0,0\n1,0,x,0,0,0,0\n", [], "rec.csv: line 3, column 'pitch': not a number: 'x'"),
    (HEADER + "\n0,0,0,0,0,0,0\n1,0,0,0,0,0\n", [], "rec.csv: line 3: 6 fields, expected 7"),
    (HEADER + "\n0,0,0,0,0,0,0\n0.001,0,0,0,0,0,0\n", [], "less than one sample period at 100 Hz"),
    (GOOD, ["--columns", "t,rol,pitch,yaw"], "--columns: unknown column 'rol'"),
    (GOOD, ["--sample-rate", "0"], "--sample-rate must be in [1, 10000] Hz, got 0"),
    (GOOD, ["--sample-rate", "3"], "--sample-rate must divide 1 s into whole nanoseconds, got 3"),
    (GOOD, ["--max-gap", "0"], "--max-gap must be in (0, inf] s, got 0"),
    (GOOD, ["--point", "0", "nan", "0"], "--point Y must be in [-1000, 1000] m"),
    (GOOD, ["--convention", "ned"], "argument --convention: invalid choice: 'ned'"),
])
def test_bad_input_is_one_line_exit_2_and_no_bag(tmp_path, capsys, text, options, message):
    src = tmp_path / "rec.csv"
    src.write_text(text)
    bag = tmp_path / "bag"
    status, out, err = run(["import", src, "--out", bag, *options], capsys)
    assert status == 2
    assert out == ""
    assert err.count("\n") == 1 and err.startswith("shipvib-motion: error: "), err
    assert message in err, err
    assert not bag.exists()


def test_an_unreadable_file_is_one_line(tmp_path, capsys):
    status, _, err = run(["import", tmp_path / "none.csv", "--out", tmp_path / "bag"], capsys)
    assert status == 2
    assert err == f"shipvib-motion: error: cannot read {str(tmp_path / 'none.csv')!r}: No such file or directory\n"
    (tmp_path / "bin.csv").write_bytes(b"t,roll\n\xff\xfe\n")
    status, _, err = run(["import", tmp_path / "bin.csv", "--out", tmp_path / "bag"], capsys)
    assert status == 2 and "not UTF-8 text (byte 7)" in err and err.count("\n") == 1


def test_an_existing_out_is_refused_and_left_alone(tmp_path, capsys):
    src = tmp_path / "rec.csv"
    src.write_text(GOOD)
    bag = tmp_path / "bag"
    bag.mkdir()
    (bag / "keep").write_text("x")
    status, _, err = run(["import", src, "--out", bag], capsys)
    assert status == 2
    assert err == (f"shipvib-motion: error: --out: {str(bag)!r} exists; the importer never overwrites, choose a new "
                   "bag directory\n")
    assert (bag / "keep").read_text() == "x"


def test_a_bag_left_half_written_is_removed(tmp_path, capsys, monkeypatch):
    src = tmp_path / "rec.csv"
    src.write_text(GOOD)

    def fail(_motion):
        yield b"", b""
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(cli, "serialized_samples", fail)
    monkeypatch.setattr(cli.BagSink, "write", lambda self, topic, data: None)
    status, _, err = run(["import", src, "--out", tmp_path / "bag"], capsys)
    assert status == 2 and "cannot write the bag" in err and "No space left" in err
    assert not (tmp_path / "bag").exists()


def test_the_program_exits_2_without_a_traceback(tmp_path):
    src = tmp_path / "rec.csv"
    src.write_text(HEADER + "\n0,0,0,0,0,0,0\n1,0,0,0,0,0,nan\n")
    result = subprocess.run([sys.executable, "-m", "shipvib_control.motion.cli", "import", str(src), "--out",
                             str(tmp_path / "bag")], capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    assert result.stderr == f"shipvib-motion: error: {src}: line 3, column 'heave': NaN\n"


def test_help_exits_0(capsys):
    assert cli.main(["import", "--help"]) == 0
    assert "--convention" in capsys.readouterr().out
