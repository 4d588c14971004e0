"""The committed Foxglove layout: well formed, the generated one, and everything it names is in a fresh bag.

Every message path it plots is resolved on a message of a bag recorded here (rosbags' typestore)
by a small resolver of Foxglove's path syntax: fields, ``[i]`` within range, ``.@rpy.roll|pitch|yaw``
on a quaternion (ZYX roll-pitch-yaw, computed with scipy). The resolver is tested to refuse what
Foxglove could not plot.
"""

from __future__ import annotations

import dataclasses
import json
import math
import numbers
import re

import numpy as np
import pytest
from harness import ROOT
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_typestore
from scipy.spatial.transform import Rotation

from shipvib_common import contract
from shipvib_common.rotation import quaternion_from_euler
from shipvib_control.view import layout as generated
from shipvib_platform.geometry import emotion_1500

LAYOUT_FILE = ROOT / "foxglove" / "shipvib-layout.json"
TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
_TOKEN = re.compile(r"\.(@?[A-Za-z_]\w*)|\[(\d+)\]")


class PathError(LookupError):
    """A message path that names nothing Foxglove could plot."""


# --- the resolver -------------------------------------------------------------------------------------------

def split_path(path: str) -> tuple[str, list[str]]:
    """The topic of a message path (up to the first dot) and its tokens: ``name``, ``@modifier``, ``[i]``."""
    topic, dot, rest = path.partition(".")
    tokens, at = [], 0
    rest = dot + rest
    while at < len(rest):
        match = _TOKEN.match(rest, at)
        if match is None:
            raise PathError(f"{path}: cannot parse {rest[at:]!r}")
        tokens.append(match.group(1) if match.group(1) is not None else f"[{match.group(2)}]")
        at = match.end()
    return topic, tokens


def _fields(value: object) -> dict:
    """The fields of a message (rosbags dataclass) or of a modifier's result (a dict)."""
    if isinstance(value, dict):
        return value
    if dataclasses.is_dataclass(value):
        return {f.name: getattr(value, f.name) for f in dataclasses.fields(value) if not f.name.startswith("__")}
    raise PathError(f"{type(value).__name__} has no fields")


def _rpy(value: object) -> dict:
    """Foxglove's ``@rpy`` of a quaternion struct: ZYX roll, pitch, yaw [rad]."""
    fields = _fields(value)
    if set(fields) != {"x", "y", "z", "w"}:
        raise PathError(f"@rpy needs a quaternion (x, y, z, w), got the fields {sorted(fields)}")
    yaw, pitch, roll = Rotation.from_quat([fields[k] for k in "xyzw"]).as_euler("ZYX")
    return {"roll": roll, "pitch": pitch, "yaw": yaw}


MODIFIERS = {"@rpy": _rpy}


def resolve(message: object, tokens: list[str]) -> object:
    """The value a path's tokens name in ``message``; PathError if a field, an index or a modifier is wrong."""
    value = message
    for token in tokens:
        if token.startswith("["):
            index = int(token[1:-1])
            if isinstance(value, (str, bytes)) or not hasattr(value, "__len__"):
                raise PathError(f"{token}: {type(value).__name__} is not an array")
            if not 0 <= index < len(value):
                raise PathError(f"{token}: out of range for {len(value)} elements")
            value = value[index]
        elif token.startswith("@"):
            if token not in MODIFIERS:
                raise PathError(f"{token}: not a modifier the resolver knows")
            value = MODIFIERS[token](value)
        else:
            fields = _fields(value)
            if token not in fields:
                raise PathError(f".{token}: no such field (fields: {', '.join(fields)})")
            value = fields[token]
    return value


def plotted(messages: dict[str, object], path: str) -> float:
    """The number ``path`` plots, from the first message of its topic; PathError if it is not one."""
    topic, tokens = split_path(path)
    if topic not in messages:
        raise PathError(f"{path}: no topic {topic} in the bag")
    value = resolve(messages[topic], tokens)
    if not isinstance(value, numbers.Real) or isinstance(value, bool):
        raise PathError(f"{path}: a {type(value).__name__}, not a number")
    return float(value)


# --- the layout's structure ---------------------------------------------------------------------------------

def load() -> dict:
    return json.loads(LAYOUT_FILE.read_text())


def tree_ids(node: object) -> list[str]:
    """The panel ids of a layout tree, in order; AssertionError on a node that is neither a leaf nor a split."""
    if isinstance(node, str):
        return [node]
    assert isinstance(node, dict) and set(node) <= {"first", "second", "direction", "splitPercentage"}, node
    assert node["direction"] in ("row", "column") and 0 < node.get("splitPercentage", 50) < 100, node
    return tree_ids(node["first"]) + tree_ids(node["second"])


def all_panel_ids(doc: dict) -> list[str]:
    """Every panel id placed in the layout, the panels inside Tab panels included."""
    ids = []
    pending = tree_ids(doc["layout"])
    while pending:
        panel = pending.pop(0)
        ids.append(panel)
        if panel.startswith("Tab!"):
            for tab in doc["configById"][panel]["tabs"]:
                pending += tree_ids(tab["layout"])
    return ids


def plot_series(doc: dict) -> list[dict]:
    return [series for panel, config in doc["configById"].items() if panel.startswith("Plot!")
            for series in config["paths"]]


def test_the_layout_is_foxglove_s_format_and_every_placed_panel_has_a_configuration():
    doc = load()
    assert set(doc) == {"configById", "layout", "globalVariables", "userNodes", "playbackConfig"}
    ids = all_panel_ids(doc)
    assert len(ids) == len(set(ids)), "a panel is placed twice"
    assert set(ids) == set(doc["configById"]), "a placed panel without a configuration, or the reverse"
    assert {panel.partition("!")[0] for panel in ids} == {"3D", "Tab", "Plot"}
    assert all(panel.partition("!")[2] for panel in ids)


def test_the_committed_layout_is_the_generated_one():
    assert LAYOUT_FILE.read_text() == generated.render(), \
        "foxglove/shipvib-layout.json is out of date: run `make docs`"


def test_the_plots_cover_six_axes_the_legs_within_their_stroke_the_ship_and_the_sea():
    doc = load()
    values = {s["value"] for s in plot_series(doc)}
    for axis in ("x", "y", "z"):
        assert {f"/platform/reference.pose.position.{axis}", f"/platform/pose.pose.position.{axis}"} <= values
    for angle in ("roll", "pitch", "yaw"):
        assert {f"/platform/reference.pose.orientation.@rpy.{angle}",
                f"/platform/pose.pose.orientation.@rpy.{angle}", f"/ship/pose.pose.orientation.@rpy.{angle}"} <= values
    assert {f"/platform/tracking_error.data[{i}]" for i in (0, 1, 2, 6, 7, 8)} <= values  # position_m, euler_rad
    lengths = doc["configById"]["Plot!leg_lengths"]
    assert [s["label"] for s in lengths["paths"]] == list(contract.JOINT_NAMES)
    assert [s["value"] for s in lengths["paths"]] == [f"/platform/joint_states.position[{i}]" for i in range(6)]
    geometry = emotion_1500().geometry
    assert (lengths["minYValue"], lengths["maxYValue"]) == (geometry.min_leg_length_m, geometry.max_leg_length_m)
    forces = doc["configById"]["Plot!leg_forces"]["paths"]
    assert [s["value"] for s in forces] == [f"/platform/joint_states.effort[{i}]" for i in range(6)]
    assert f"/waves/elevation.data[{generated.MIDSHIP_POINT}]" in values
    for series in plot_series(doc):  # a stamped message at its header stamp
        topic = series["value"].partition(".")[0]
        stamped = contract.TOPIC_TYPES[topic] in ("geometry_msgs/msg/PoseStamped", "sensor_msgs/msg/JointState")
        assert series["timestampMethod"] == ("headerStamp" if stamped else "receiveTime"), series
    scene = doc["configById"]["3D!scene"]
    assert scene["followTf"] == contract.LAB_FRAME and scene["topics"] == {contract.SCENE_MARKERS: {"visible": True}}


def test_the_resolver_refuses_what_foxglove_could_not_plot():
    q = quaternion_from_euler(0.1, -0.2, 0.3)
    pose = TYPESTORE.types["geometry_msgs/msg/PoseStamped"](
        header=TYPESTORE.types["std_msgs/msg/Header"](
            stamp=TYPESTORE.types["builtin_interfaces/msg/Time"](sec=1, nanosec=0), frame_id="world"),
        pose=TYPESTORE.types["geometry_msgs/msg/Pose"](
            position=TYPESTORE.types["geometry_msgs/msg/Point"](x=1.0, y=2.0, z=3.0),
            orientation=TYPESTORE.types["geometry_msgs/msg/Quaternion"](x=q[0], y=q[1], z=q[2], w=q[3])))
    array = TYPESTORE.types["std_msgs/msg/Float64MultiArray"](
        layout=TYPESTORE.types["std_msgs/msg/MultiArrayLayout"](dim=[], data_offset=0), data=np.arange(9.0))
    messages = {"/p": pose, "/a": array}
    assert plotted(messages, "/p.pose.position.y") == 2.0
    assert plotted(messages, "/a.data[8]") == 8.0
    for angle, expected in (("roll", 0.1), ("pitch", -0.2), ("yaw", 0.3)):
        assert math.isclose(plotted(messages, f"/p.pose.orientation.@rpy.{angle}"), expected, abs_tol=1e-12)
    for bad in ("/p.pose.positon.x", "/a.data[9]", "/p.pose.position.@rpy.roll", "/p.pose.orientation.@rpy.heading",
                "/p.pose.orientation.@quat.x", "/p.pose.position", "/p.header.frame_id", "/missing.data[0]",
                "/p.pose.position.x[0]", "/p.pose..x"):
        with pytest.raises(PathError):
            plotted(messages, bad)


# --- against a fresh bag --------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def fresh_bag(recorded_run):
    """The shared 2 s lockstep run of the whole graph (conftest.py): the first message of each topic, all TF."""
    first, frames = {}, []
    with Reader(recorded_run) as reader:
        for connection, _, data in reader.messages():
            if connection.topic not in first or connection.topic in (contract.TF, contract.TF_STATIC):
                message = TYPESTORE.deserialize_cdr(data, connection.msgtype)
                first.setdefault(connection.topic, message)
                if connection.topic in (contract.TF, contract.TF_STATIC):
                    frames += [(t.header.frame_id, t.child_frame_id) for t in message.transforms]
    return first, dict((child, parent) for parent, child in frames)


def root_of(parents: dict[str, str], frame: str) -> str:
    seen = set()
    while frame in parents:
        assert frame not in seen, f"a cycle in TF at {frame}"
        seen.add(frame)
        frame = parents[frame]
    return frame


@pytest.mark.integration
def test_every_path_the_layout_plots_resolves_to_a_number_in_a_fresh_bag(fresh_bag):
    messages, _ = fresh_bag
    for series in plot_series(load()):
        value = plotted(messages, series["value"])
        assert math.isfinite(value), series["value"]
        if series["timestampMethod"] == "headerStamp":
            topic = series["value"].partition(".")[0]
            assert isinstance(resolve(messages[topic], ["header", "stamp", "sec"]), int), series["value"]


@pytest.mark.integration
def test_the_scene_s_topic_and_frames_are_in_the_bag_and_join_the_display_frame(fresh_bag):
    messages, parents = fresh_bag
    scene = load()["configById"]["3D!scene"]
    for topic in scene["topics"]:
        assert topic in messages, topic
    display = scene["followTf"]
    assert display in parents and scene["layers"]["grid"]["frameId"] == display
    root = root_of(parents, display)
    markers = messages[contract.SCENE_MARKERS].markers
    assert markers, "an empty first scene"
    for marker in markers:  # every marker is drawn in a frame the TF tree joins to the display frame
        assert root_of(parents, marker.header.frame_id) == root, marker.header.frame_id


@pytest.mark.integration
def test_the_plotted_hull_point_is_near_midship_on_the_centre_line(fresh_bag):
    messages, _ = fresh_bag
    points = messages[contract.HULL_POINTS]
    n = points.layout.dim[1].size
    assert n == generated.GRID_NX * generated.GRID_NY  # the default grid the index assumes
    x, y = points.data[generated.MIDSHIP_POINT], points.data[n + generated.MIDSHIP_POINT]
    length = messages[contract.HULL_BOX].data[contract.HULL_BOX_FIELDS.index("length_m")]
    assert abs(x) <= length / generated.GRID_NX and y == 0.0
