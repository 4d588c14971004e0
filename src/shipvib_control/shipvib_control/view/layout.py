"""The Foxglove layout of a run (``foxglove/shipvib-layout.json``), generated from the contract.

``python -m shipvib_control.view.layout > foxglove/shipvib-layout.json`` (``make docs``); a test fails
when the committed file differs from what this prints, or when a path it plots is not in a fresh bag.

The file is a layout as Foxglove exports and imports it (Layouts -> Import from file): ``configById``
(each panel's configuration, by panel id ``Type!name``), ``layout`` (the tree of splits: ``first``,
``second``, ``direction``, ``splitPercentage``; a leaf is a panel id), ``globalVariables``,
``userNodes`` and ``playbackConfig``. Each panel's configuration is built with the configuration
classes of the Foxglove SDK (``foxglove.layouts``), so its keys are the app's.

The layout: a 3D panel (the /scene/markers and the frames, displayed in ``lab``) beside three tabs
of plots: the platform's six axes (reference and actual pose, and the tracking error on a second
axis), the legs (lengths within the stroke, forces) and the ship and the sea (the ship's pose, the
wave elevation near midship). Angles come from the quaternions with Foxglove's ``.@rpy`` (ZYX roll,
pitch, yaw [rad], as in docs/topics.md); a stamped message is plotted at its header stamp, a
header-less one at its log time, which in a bag and in the live view is its partner's stamp (the
same sample time).
"""

from __future__ import annotations

import json
from typing import Any

import foxglove.layouts as fl

from shipvib_common import contract
from shipvib_control.bag.cdr import TYPESTORE
from shipvib_platform.geometry import emotion_1500
from shipvib_ship.config import ShipConfig

#: The frame the 3D panel displays in: the laboratory floor (the platform at its origin, the ship beside it).
DISPLAY_FRAME = contract.LAB_FRAME
#: The hull point whose wave elevation is plotted: cell (ix, iy) of ship_motion's default waterplane grid
#: (``ShipConfig``'s nx x ny, 28 x 5), point j = ix * ny + iy (docs/topics.md): ix = nx // 2 = 14 is the first
#: cell forward of midship (x = +2.45 m for the 137 m hull), iy = ny // 2 = 2 the centre line (y = 0).
GRID_NX, GRID_NY = ShipConfig().nx, ShipConfig().ny
MIDSHIP_CELL = (GRID_NX // 2, GRID_NY // 2)
MIDSHIP_POINT = MIDSHIP_CELL[0] * GRID_NY + MIDSHIP_CELL[1]
ERROR_AXIS = "error"  # the id of the plots' second y axis

_XYZ = ("x", "y", "z")
_RPY = ("roll", "pitch", "yaw")


def _config(model: Any, title: str) -> dict:
    """A panel configuration (an SDK configuration class) as the layout stores it, with its title."""
    return {**json.loads(model.to_json()), "foxglovePanelTitle": title}


def _stamped(topic: str) -> bool:
    """Whether messages of ``topic`` have a ``header`` (plotted at ``header.stamp``)."""
    _, fields = TYPESTORE.fielddefs[contract.TOPIC_TYPES[topic]]
    return any(name == "header" for name, _ in fields)


def _series(topic: str, path: str, label: str, axis: str | None = None) -> fl.PlotSeries:
    """One plotted message path ``topic`` + ``path``, timed by the header stamp where the message has one."""
    return fl.PlotSeries(value=f"{topic}{path}", label=label, enabled=True, y_axis_id=axis,
                         timestamp_method="headerStamp" if _stamped(topic) else "receiveTime")


def _plot(title: str, series: list[fl.PlotSeries], y_label: str, error_label: str | None = None,
          y_range: tuple[float, float] | None = None) -> dict:
    """A time plot; ``error_label`` adds the second y axis the error series use; ``y_range`` fixes the first."""
    low, high = y_range if y_range is not None else (None, None)
    axes = [fl.PlotSecondaryAxis(id=ERROR_AXIS, label=error_label)] if error_label else None
    return _config(fl.PlotConfig(paths=series, y_axis_label=y_label, min_y_value=low, max_y_value=high,
                                 secondary_axes=axes, show_legend=True, legend_display="floating",
                                 x_axis_val="timestamp", is_synced=True), title)


def axis_plots() -> dict[str, dict]:
    """Per axis of the platform: reference and actual (pose topics), the tracking error on the second axis."""
    plots = {}
    # positions from the pose's position, angles from its quaternion (Foxglove's .@rpy); errors from their row
    for names, path, row, unit in ((_XYZ, ".pose.position.", "position_m", "m"),
                                   (_RPY, ".pose.orientation.@rpy.", "euler_rad", "rad")):
        first = 3 * contract.TRACKING_ERROR_FIELDS.index(row)
        for i, name in enumerate(names):
            plots[f"Plot!platform_{name}"] = _plot(f"platform {name}", [
                _series(contract.PLATFORM_REFERENCE, path + name, f"reference {name} [{unit}]"),
                _series(contract.PLATFORM_POSE, path + name, f"actual {name} [{unit}]"),
                _series(contract.TRACKING_ERROR, f".data[{first + i}]", f"error {name} [{unit}]", ERROR_AXIS),
            ], f"{name} [{unit}]", f"error [{unit}]")
    return plots


def leg_plots() -> dict[str, dict]:
    """Leg lengths between the stroke's ends (the y axis: min and max leg length of the eMotion-1500), forces."""
    geometry = emotion_1500().geometry
    stroke = (geometry.min_leg_length_m, geometry.max_leg_length_m)
    names = contract.JOINT_NAMES
    return {
        "Plot!leg_lengths": _plot("leg lengths (axis: the stroke)", [
            _series(contract.JOINT_STATES, f".position[{i}]", name) for i, name in enumerate(names)
        ], "length [m]", y_range=stroke),
        "Plot!leg_forces": _plot("leg forces (delivered by the drives)", [
            _series(contract.JOINT_STATES, f".effort[{i}]", name) for i, name in enumerate(names)
        ], "force [N]"),
    }


def ship_plots() -> dict[str, dict]:
    """The ship's position and angles, and the wave elevation at :data:`MIDSHIP_POINT`."""
    ix, iy = MIDSHIP_CELL
    return {
        "Plot!ship_position": _plot("ship CG position (world)", [
            _series(contract.SHIP_POSE, f".pose.position.{axis}", f"{axis} [m]") for axis in _XYZ
        ], "position [m]"),
        "Plot!ship_angles": _plot("ship angles", [
            _series(contract.SHIP_POSE, f".pose.orientation.@rpy.{angle}", f"{angle} [rad]") for angle in _RPY
        ], "angle [rad]"),
        "Plot!wave_elevation": _plot(f"wave elevation at hull point {MIDSHIP_POINT} (cell {ix}, {iy}: near midship, "
                                     "centre line)", [
            _series(contract.WAVE_ELEVATION, f".data[{MIDSHIP_POINT}]", "eta [m]"),
        ], "elevation [m]"),
    }


def scene_config() -> dict:
    """The 3D panel: /scene/markers and the frames (TF), displayed in :data:`DISPLAY_FRAME`."""
    return _config(fl.ThreeDeeConfig(
        follow_tf=DISPLAY_FRAME, follow_mode="follow-pose",
        camera_state=fl.ThreeDeeCameraState(distance=14.0, perspective=True, phi=60.0, theta_offset=-60.0,
                                            target_offset=(0.0, 0.0, 1.0), fovy=45.0, near=0.1, far=5000.0),
        scene=fl.BaseRendererSceneSettings(transforms=fl.BaseRendererTransforms(show_label=True, axis_size=0.5)),
        topics={contract.SCENE_MARKERS: fl.BaseRendererRosMarkerTopicSettings(visible=True)},
        layers={"grid": fl.BaseRendererGridLayerSettings(instance_id="grid", visible=True, frame_id=DISPLAY_FRAME,
                                                         size=10.0, divisions=10, line_width=1.0)},
    ), f"scene (displayed in {DISPLAY_FRAME})")


def _split(direction: str, items: list) -> Any:
    """Items side by side (``row``) or one above the other (``column``), in equal shares, as a tree of splits."""
    if len(items) == 1:
        return items[0]
    return {"first": items[0], "second": _split(direction, items[1:]), "direction": direction,
            "splitPercentage": round(100.0 / len(items), 2)}


def layout() -> dict:
    """The whole layout, as Foxglove imports it."""
    axes, legs, ship = axis_plots(), leg_plots(), ship_plots()
    ids = list(axes)
    tabs = {"activeTabIdx": 0, "tabs": [
        {"title": "platform: reference, actual, error",
         "layout": _split("row", [_split("column", ids[:3]), _split("column", ids[3:])])},
        {"title": "legs", "layout": _split("column", list(legs))},
        {"title": "ship and sea", "layout": _split("column", list(ship))},
    ]}
    configs = {"3D!scene": scene_config(), "Tab!plots": tabs, **axes, **legs, **ship}
    return {"configById": configs, "globalVariables": {}, "userNodes": {}, "playbackConfig": {"speed": 1.0},
            "layout": {"first": "3D!scene", "second": "Tab!plots", "direction": "row", "splitPercentage": 40}}


def render() -> str:
    """The layout file's text."""
    return json.dumps(layout(), indent=2) + "\n"


if __name__ == "__main__":
    print(render(), end="")
