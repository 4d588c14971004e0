"""A bag's metadata once closed: ros_distro jazzy in metadata.yaml and in the MCAP's own copy, nothing else changed."""

import re
from importlib.metadata import version

import pytest
import yaml
from mcap.reader import make_reader
from rosbags.rosbag2 import Reader, StoragePlugin, Writer

from shipvib_common import contract
from shipvib_control.bag.cdr import TYPESTORE, pose_message
from shipvib_control.bag.metadata import ROS_DISTRO, WRITER_DISTRO, data_section_crc, set_ros_distro, tool_description
from shipvib_control.bag.sink import BagSink, bag_qos

#: A custom_data value with a line that looks like the one to rewrite, and one long enough to be folded.
TRICKY = {"shipvib.parameters": "a: 1\nros_distro: rosbags\n  b: [1, 2]\n", "shipvib.sea": "x " * 200}


def write_plain_bag(path):
    """A bag closed by rosbags alone (no sink): what set_ros_distro starts from."""
    with Writer(path, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        conn = writer.add_connection(contract.SHIP_POSE, contract.TOPIC_TYPES[contract.SHIP_POSE], typestore=TYPESTORE,
                                     offered_qos_profiles=[bag_qos(100, reliable=True, transient_local=True)])
        for k in range(3):
            writer.write(conn, k * 10_000_000, pose_message(k * 10_000_000, "world", (k, 0.0, 1.0), (0, 0, 0, 1.0)))
        for key, value in TRICKY.items():
            writer.set_custom_data(key, value)
    return path


def mcap_metadata_text(bag) -> str:
    (path,) = bag.glob("*.mcap")
    with open(path, "rb") as f:
        (record,) = [m for m in make_reader(f).iter_metadata() if m.name == "rosbag2"]
    return record.metadata["serialized_metadata"]


def test_set_ros_distro_changes_that_field_only_in_both_copies(tmp_path):
    bag = write_plain_bag(tmp_path / "bag")
    before_yaml, before_mcap = (bag / "metadata.yaml").read_text(), mcap_metadata_text(bag)
    (mcap_file,) = bag.glob("*.mcap")
    size = mcap_file.stat().st_size
    assert yaml.safe_load(before_mcap)["ros_distro"] == WRITER_DISTRO
    set_ros_distro(bag)
    after_yaml, after_mcap = (bag / "metadata.yaml").read_text(), mcap_metadata_text(bag)
    for before, after in ((before_yaml, after_yaml), (before_mcap, after_mcap)):
        changed = [(a, b) for a, b in zip(before.splitlines(), after.splitlines(), strict=True) if a != b]
        assert len(changed) == 1 and "ros_distro" in changed[0][0]
        old, new = yaml.safe_load(before), yaml.safe_load(after)
        old_info, new_info = (doc.get("rosbag2_bagfile_information", doc) for doc in (old, new))
        assert new_info.pop("ros_distro") == ROS_DISTRO and old_info.pop("ros_distro") == WRITER_DISTRO
        assert old == new
    assert re.search(r"^  ros_distro: jazzy$", after_yaml, re.MULTILINE)
    assert mcap_file.stat().st_size == size  # rewritten in place
    assert yaml.safe_load(after_yaml)["rosbag2_bagfile_information"]["custom_data"] == TRICKY


def test_a_bag_with_its_distro_set_still_reads_with_rosbags_and_mcap(tmp_path):
    bag = write_plain_bag(tmp_path / "bag")
    set_ros_distro(bag)
    with Reader(bag) as reader:
        assert reader.ros_distro == "jazzy"
        poses = [TYPESTORE.deserialize_cdr(raw, c.msgtype) for c, _, raw in reader.messages()]
    assert [p.pose.position.x for p in poses] == [0.0, 1.0, 2.0]
    (path,) = bag.glob("*.mcap")
    with open(path, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        assert len(list(reader.iter_messages())) == 3 == reader.get_summary().statistics.message_count


def test_set_ros_distro_refuses_what_it_cannot_rewrite(tmp_path):
    bag = write_plain_bag(tmp_path / "bag")
    set_ros_distro(bag)
    with pytest.raises(ValueError, match="0 lines 'ros_distro: rosbags'"):
        set_ros_distro(bag)  # already rewritten
    other = write_plain_bag(tmp_path / "other")
    before = (other / "metadata.yaml").read_text()
    with pytest.raises(ValueError, match="too long to replace"):
        set_ros_distro(other, "rolling")  # no room in the MCAP's record: 'rolling' quoted is 9 bytes
    assert (other / "metadata.yaml").read_text() == before  # nothing written


def test_the_sink_closes_every_bag_as_jazzy_and_names_no_tool_unless_asked(tmp_path):
    sink = BagSink(tmp_path / "bag", {contract.SHIP_POSE: bag_qos(100, reliable=True, transient_local=True)})
    sink.write(contract.SHIP_POSE, pose_message(0, "world", (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0)))
    sink.close()
    info = yaml.safe_load((tmp_path / "bag" / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert info["ros_distro"] == "jazzy" and not info["custom_data"]
    assert yaml.safe_load(mcap_metadata_text(tmp_path / "bag"))["ros_distro"] == "jazzy"


def test_the_tool_is_named_with_the_installed_versions():
    text = tool_description("recorder")
    assert re.fullmatch(r"shipvib recorder \S+ \(rosbags \S+\)", text)
    assert text.split()[2] == version("shipvib_control") and text.endswith(f"(rosbags {version('rosbags')})")


def test_a_non_ascii_value_survives_the_rewrite(tmp_path):
    bag = write_plain_bag(tmp_path / "bag")
    text = (bag / "metadata.yaml").read_text(encoding="utf-8")
    (bag / "metadata.yaml").write_text(text.replace("x x", "Jos\u00e9 \u00b0 x", 1), encoding="utf-8")
    set_ros_distro(bag)
    info = yaml.safe_load((bag / "metadata.yaml").read_text(encoding="utf-8"))["rosbag2_bagfile_information"]
    assert info["ros_distro"] == ROS_DISTRO and "Jos\u00e9 \u00b0" in info["custom_data"]["shipvib.sea"]


def test_a_data_section_with_a_crc_is_not_patched_and_the_sink_still_closes(tmp_path, monkeypatch):
    """rosbags writes the data section's CRC as 0; were it ever set, the in-place patch would break it."""
    bag = write_plain_bag(tmp_path / "bag")
    (mcap_file,) = bag.glob("*.mcap")
    assert data_section_crc(mcap_file) == 0
    with open(mcap_file, "rb") as f:  # the DataEnd record's CRC is what the mcap library reads too
        reader = make_reader(f)
        assert reader.get_summary() is not None
    data = bytearray(mcap_file.read_bytes())
    summary_start = int.from_bytes(data[-37 + 9:-37 + 17], "little")  # the footer's summary_start
    data[summary_start - 4:summary_start] = (1234).to_bytes(4, "little")
    mcap_file.write_bytes(bytes(data))
    assert data_section_crc(mcap_file) == 1234
    before = mcap_file.read_bytes(), (bag / "metadata.yaml").read_text()
    with pytest.raises(ValueError, match="has a CRC"):
        set_ros_distro(bag)
    assert (mcap_file.read_bytes(), (bag / "metadata.yaml").read_text()) == before  # nothing written

    def refuse(path):
        raise ValueError("refused")

    monkeypatch.setattr("shipvib_control.bag.sink.set_ros_distro", refuse)
    sink = BagSink(tmp_path / "sunk", {contract.SHIP_POSE: bag_qos(100, reliable=True, transient_local=True)})
    sink.close()
    sink.close()  # twice: nothing more
    assert sink.warnings == ["the bag's ros_distro is left as written: refused"]
    with Reader(tmp_path / "sunk") as reader:
        assert reader.message_count == 0
