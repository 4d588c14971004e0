"""A bag's rosbag2 metadata: read without rosbags or ROS (the launcher reads it before anything runs), and finished.

rosbags writes its own name as the bag's ``ros_distro``; :func:`set_ros_distro` makes it the
distribution the bag's messages are of (their types come from rosbags' ROS 2 Jazzy typestore).
"""

from __future__ import annotations

import re
import struct
from importlib.metadata import version
from pathlib import Path

import yaml
from mcap.reader import make_reader

from shipvib_common.errors import ConfigError

#: The ROS 2 distribution of the bags' message types (``Stores.ROS2_JAZZY``, ``cdr.TYPESTORE``).
ROS_DISTRO = "jazzy"
#: The ros_distro rosbags writes (its own name).
WRITER_DISTRO = "rosbags"
#: custom_data keys: the tool that wrote the bag, and the topics it wrote itself (no node published them).
RECORDER_KEY = "shipvib.recorder"
SYNTHESISED_KEY = "shipvib.synthesised_topics"
#: The name of the rosbag2 metadata record inside an MCAP file, and its one key.
_MCAP_RECORD, _MCAP_KEY = "rosbag2", "serialized_metadata"


def _information(bag: Path) -> dict:
    """The ``rosbag2_bagfile_information`` of the bag's metadata.yaml; ConfigError if it is not readable."""
    try:
        return yaml.safe_load((Path(bag) / "metadata.yaml").read_text(encoding="utf-8"))["rosbag2_bagfile_information"]
    except (OSError, UnicodeError, yaml.YAMLError, KeyError, TypeError) as err:
        raise ConfigError(f"{bag}: not a rosbag2 bag with readable metadata: {err}") from None


def custom_data(bag: Path) -> dict[str, str]:
    """The bag's ``custom_data`` (rosbag2 metadata, version 9); ConfigError if it has no readable metadata."""
    return _information(bag).get("custom_data") or {}


def tool_description(tool: str) -> str:
    """``"shipvib <tool> <version> (rosbags <version>)"``, from the installed shipvib_control and rosbags."""
    return f"shipvib {tool} {version('shipvib_control')} (rosbags {version('rosbags')})"


def _with_distro(text: str, indent: str, distro: str, same_length: bool) -> str:
    """Metadata YAML ``text`` whose ros_distro line (key at ``indent``) names ``distro``, every other field unchanged.

    ``same_length``: the new text has as many bytes as ``text`` (the value quoted and padded with
    spaces, which YAML ignores). ValueError if the line is not there once, or anything else changed.
    """
    value = f"'{distro}'".ljust(len(WRITER_DISTRO)) if same_length else distro
    if same_length and len(value) != len(WRITER_DISTRO):
        raise ValueError(f"ros_distro {distro!r} is too long to replace {WRITER_DISTRO!r} in place")
    new, count = re.subn(rf"^{re.escape(indent)}ros_distro: {WRITER_DISTRO}$", f"{indent}ros_distro: {value}",
                         text, flags=re.MULTILINE)
    if count != 1:
        raise ValueError(f"the metadata has {count} lines 'ros_distro: {WRITER_DISTRO}' to rewrite, not one")
    before, after = yaml.safe_load(text), yaml.safe_load(new)
    distros = [doc.get("rosbag2_bagfile_information", doc).pop("ros_distro", None) for doc in (before, after)]
    if distros != [WRITER_DISTRO, distro] or before != after:
        raise ValueError("rewriting the metadata's ros_distro line would change more than ros_distro")
    return new


def set_ros_distro(bag: Path, distro: str = ROS_DISTRO) -> None:
    """Name ``distro`` as the ``ros_distro`` of a bag rosbags has just closed, keeping every other field as written.

    Both copies: metadata.yaml (what ``ros2 bag info`` and rosbags read) and the rosbag2 metadata
    record inside each MCAP file (what Foxglove shows), rewritten in place with the same length,
    so the MCAP's offsets and indexes stay valid: rosbags writes the data section's CRC as 0 (none),
    which is checked first. Nothing is written unless every copy can be rewritten (ValueError).
    """
    meta = Path(bag) / "metadata.yaml"
    text = meta.read_text(encoding="utf-8")
    new_text = _with_distro(text, "  ", distro, same_length=False)
    files = [Path(bag) / name for name in yaml.safe_load(text)["rosbag2_bagfile_information"]["relative_file_paths"]]
    patches = [(path, *_mcap_patch(path, distro)) for path in files if path.suffix == ".mcap"]
    tmp = meta.with_suffix(".yaml.tmp")
    tmp.write_text(new_text, encoding="utf-8")
    tmp.replace(meta)
    for path, offset, data in patches:
        with open(path, "r+b") as f:
            f.seek(offset)
            f.write(data)


#: MCAP's footer record (opcode 0x02, length 20: summary start, summary offset start, summary CRC) and the
#: DataEnd record (opcode 0x0F, length 4: the data section's CRC) that ends the data section
#: (MCAP specification, "Footer" and "Data End").
_FOOTER = struct.Struct("<BQQQI")
_DATA_END = struct.Struct("<BQI")
_MAGIC_BYTES = 8


def data_section_crc(path: Path) -> int:
    """The CRC of the MCAP file's data section, as its DataEnd record states it (0: none was computed)."""
    with open(path, "rb") as f:
        f.seek(-(_MAGIC_BYTES + _FOOTER.size), 2)
        opcode, length, summary_start, _, _ = _FOOTER.unpack(f.read(_FOOTER.size))
        if (opcode, length) != (0x02, 20) or summary_start < _DATA_END.size:
            raise ValueError(f"{path}: no MCAP footer with a summary")
        f.seek(summary_start - _DATA_END.size)
        opcode, length, crc = _DATA_END.unpack(f.read(_DATA_END.size))
    if (opcode, length) != (0x0F, 4):
        raise ValueError(f"{path}: no DataEnd record before the summary")
    return crc


def _mcap_patch(path: Path, distro: str) -> tuple[int, bytes]:
    """Offset of the rosbag2 metadata text in the MCAP file ``path``, and that text naming ``distro`` (same length)."""
    if data_section_crc(path) != 0:  # the patch would invalidate it
        raise ValueError(f"{path}: its data section has a CRC; the metadata record cannot be rewritten in place")
    with open(path, "rb") as f:
        reader = make_reader(f)
        (index,) = [i for i in reader.get_summary().metadata_indexes if i.name == _MCAP_RECORD]
        (record,) = [r for r in reader.iter_metadata() if r.name == _MCAP_RECORD]
        f.seek(index.offset)
        raw = f.read(index.length)
    text = record.metadata[_MCAP_KEY]
    old = text.encode()
    if raw.count(old) != 1:
        raise ValueError(f"{path}: the rosbag2 metadata record does not hold its text once")
    return index.offset + raw.index(old), _with_distro(text, "", distro, same_length=True).encode()
