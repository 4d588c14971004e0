"""What the report needs to know of a run besides its samples: its name, sea, settings and limits.

A bag keeps every node's parameters as the run resolved them (a ROS 2 parameter file, the text
of /shipvib/run_parameters); the offline runner has the same values in its node configurations
(``graph.configuration.resolved_sections``). Both give the sections read here. A parameter the
run did not store (a replay has no wave generator; an older bag lacks a newer parameter) takes
the default stated on :class:`RunInfo`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import yaml

from shipvib_platform.actuator import ActuatorLimits
from shipvib_platform.envelope import EnvelopeConfig

_LIMITS = ActuatorLimits()
_ENVELOPE = EnvelopeConfig()


def stored_sections(parameters: str) -> dict[str, dict[str, Any]]:
    """The parameters of each node in a stored parameter file (node -> name -> value; "" gives none)."""
    doc = yaml.safe_load(parameters) if parameters else None
    if not isinstance(doc, dict):
        return {}
    return {str(node).lstrip("/"): dict((section or {}).get("ros__parameters", {}) or {})
            for node, section in doc.items() if isinstance(section, dict)}


def conditioner_point(sections: Mapping[str, Mapping[str, Any]]) -> tuple:
    """The conditioner's ``point_m`` (0 0 0, the CG, when the run has none)."""
    return tuple(float(v) for v in sections.get("signal_conditioner", {}).get("point_m", (0.0, 0.0, 0.0)))


def nearest_point(hull_points_m: np.ndarray | None) -> int | None:
    """Index of the hull point nearest x = y = 0 (the CG's mean position), of rows x_m, y_m; None without points."""
    if hull_points_m is None or np.size(hull_points_m) == 0:
        return None
    return int(np.argmin(np.hypot(hull_points_m[0], hull_points_m[1])))


@dataclasses.dataclass(frozen=True)
class RunInfo:
    """A run's description for the report (lengths m, angles rad, forces N)."""

    name: str = ""  # the run: the bag directory's name, "offline", ...
    sea: str = ""  # the sea in one line ("" unknown)
    point_m: tuple = (0.0, 0.0, 0.0)  # signal_conditioner point_m: the point on board reproduced (body FLU)
    ramp_s: float = 0.0  # wave_generator ramp_s, the sea's start-up ramp (0: none or unknown)
    heading_rad: float | None = None  # wave_generator direction_rad; None: no wave generator (a replay)
    controller: str = "pid"  # hexapod_plant controller
    conditioning: str = "paper"  # signal_conditioner conditioning
    leg_margin_m: float = _ENVELOPE.leg_margin_m  # signal_conditioner leg_margin_m: its margin inside the stroke
    max_velocity_m_s: float = _LIMITS.max_velocity_m_s  # hexapod_plant max_velocity_m_s
    max_force_n: float = _LIMITS.max_force_n  # hexapod_plant max_force_n
    wave_point: int | None = None  # column of /waves/elevation nearest the CG; None: no sea or no hull points
    wave_point_m: tuple = ()  # that hull point's x, y [m]

    @classmethod
    def from_sections(cls, sections: Mapping[str, Mapping[str, Any]], name: str = "", sea: str = "",
                      hull_points_m: np.ndarray | None = None) -> RunInfo:
        """From every node's parameters (``stored_sections`` or ``resolved_sections``) and the hull points (2, P)."""
        waves = sections.get("wave_generator", {})
        plant = sections.get("hexapod_plant", {})
        conditioner = sections.get("signal_conditioner", {})
        default = cls()
        point = nearest_point(hull_points_m)
        heading = waves.get("direction_rad")
        return cls(
            name=name,
            sea=sea,
            point_m=conditioner_point(sections),
            ramp_s=float(waves.get("ramp_s", default.ramp_s)),
            heading_rad=None if heading is None else float(heading),
            controller=str(plant.get("controller", default.controller)),
            conditioning=str(conditioner.get("conditioning", default.conditioning)),
            leg_margin_m=float(conditioner.get("leg_margin_m", default.leg_margin_m)),
            max_velocity_m_s=float(plant.get("max_velocity_m_s", default.max_velocity_m_s)),
            max_force_n=float(plant.get("max_force_n", default.max_force_n)),
            wave_point=point,
            wave_point_m=() if point is None else (float(hull_points_m[0, point]), float(hull_points_m[1, point])),
        )

    @classmethod
    def from_parameters(cls, parameters: str, name: str = "", sea: str = "",
                        hull_points_m: np.ndarray | None = None) -> RunInfo:
        """From a bag's stored parameter file (the text of /shipvib/run_parameters)."""
        return cls.from_sections(stored_sections(parameters), name, sea, hull_points_m)

    def heading_text(self) -> str:
        """The wave heading in degrees, or "replay" when the run had no wave generator."""
        return "replay" if self.heading_rad is None else f"{math.degrees(self.heading_rad):g} deg"
