"""Joint layout, stroke and mass data of a 6-6 Gough-Stewart platform (default: eMotion-1500).

Frames (seed sec. 2.2, REP 103):

- ``platform_base``: origin at the centre of the base plane, z up, x through the midpoint of
  base joints B1 and B6.
- top frame: origin at the centre of the working plane (the top surface), z up, x through the
  midpoint of top joints P1 and P6. The pose of the top is the position [m] of this origin in
  ``platform_base`` plus roll, pitch, yaw [rad] (ZYX, ``shipvib_common.rotation``).

Joint numbering (angles from +x, counter-clockwise about +z; docs/models.md, platform):

- base pairs centred on 0, 120, 240 deg, joints half the base pair angle (8.6 deg) either side:
  B1 +4.3, B2 115.7, B3 124.3, B4 235.7, B5 244.3, B6 355.7 deg;
- top pairs centred on 60, 180, 300 deg (turned 60 deg from the base pairs), half the top pair
  angle (20.6 deg) either side: P1 49.7, P2 70.3, P3 169.7, P4 190.3, P5 289.7, P6 310.3 deg.

Leg i joins B_i and P_i, so the two legs of a base pair go to two different top pairs. The base
joints lie 0.172 m above the base plane, the top joints 0.152 m below the working plane
(our reading of the seed's h, docs/models.md). Seed eq. (10) is garbled on the pairing; this layout
replaces it.

Stroke: at the lowest working-plane height (1.25 m, seed sec. 3.3) every leg is at its minimum
length, which defines ``min_leg_length_m``; ``max_leg_length_m = min + stroke``; the neutral pose
is level, centred, at the height where every leg is at mid-stroke.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from shipvib_common.constants import STANDARD_GRAVITY_M_S2  # noqa: F401 (re-exported)
from shipvib_common.validation import check_range


def _readonly(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)
    return a


@dataclass(frozen=True)
class HexapodGeometry:
    """Kinematic layout of a 6-6 hexapod with pairs of joints 120 deg apart on each ring.

    Parameters
    ----------
    base_radius_m : m
        Radius of the base joint circle (seed sec. 3.3: 1.28).
    base_joint_height_m : m
        Height of the base joint plane above the base plane (0.172).
    base_pair_angle_deg : deg
        Angle between the two joints of a base pair (8.6).
    top_radius_m : m
        Radius of the top joint circle (0.931).
    top_joint_depth_m : m
        Depth of the top joint plane below the working plane (0.152).
    top_pair_angle_deg : deg
        Angle between the two joints of a top pair (20.6).
    stroke_m : m
        Leg stroke l_max - l_min (0.62).
    lowest_height_m : m
        Working-plane height above the base plane with all legs at minimum length (1.25).
    """

    base_radius_m: float = 1.28
    base_joint_height_m: float = 0.172
    base_pair_angle_deg: float = 8.6
    top_radius_m: float = 0.931
    top_joint_depth_m: float = 0.152
    top_pair_angle_deg: float = 20.6
    stroke_m: float = 0.62
    lowest_height_m: float = 1.25

    def __post_init__(self) -> None:
        """Validate every field."""
        set_ = object.__setattr__
        set_(self, "base_radius_m", check_range("base_radius_m", self.base_radius_m, 0.0, 20.0, "m",
                                                   low_open=True))
        set_(self, "top_radius_m", check_range("top_radius_m", self.top_radius_m, 0.0, 20.0, "m",
                                                  low_open=True))
        set_(self, "base_joint_height_m",
             check_range("base_joint_height_m", self.base_joint_height_m, -5.0, 5.0, "m"))
        set_(self, "top_joint_depth_m", check_range("top_joint_depth_m", self.top_joint_depth_m, -5.0, 5.0, "m"))
        for name in ("base_pair_angle_deg", "top_pair_angle_deg"):
            set_(self, name, check_range(name, getattr(self, name), 0.0, 120.0, "deg",
                                          low_open=True, high_open=True))
        set_(self, "stroke_m", check_range("stroke_m", self.stroke_m, 0.0, 20.0, "m", low_open=True))
        # The top joints must lie above the base joints at the lowest pose.
        low = self.base_joint_height_m + self.top_joint_depth_m
        set_(self, "lowest_height_m", check_range("lowest_height_m", self.lowest_height_m, low, 50.0, "m",
                                                     low_open=True))

    # --- joint layout -------------------------------------------------------------------------
    @cached_property
    def base_joint_angles_rad(self) -> np.ndarray:
        """Angles [rad] of B1..B6 from +x: pairs centred on 0, 120, 240 deg."""
        h = 0.5 * self.base_pair_angle_deg
        deg = np.array([h, 120.0 - h, 120.0 + h, 240.0 - h, 240.0 + h, 360.0 - h])
        return _readonly(np.deg2rad(deg))

    @cached_property
    def top_joint_angles_rad(self) -> np.ndarray:
        """Angles [rad] of P1..P6 from the top-frame +x: pairs centred on 60, 180, 300 deg."""
        h = 0.5 * self.top_pair_angle_deg
        deg = np.array([60.0 - h, 60.0 + h, 180.0 - h, 180.0 + h, 300.0 - h, 300.0 + h])
        return _readonly(np.deg2rad(deg))

    @cached_property
    def base_joints_m(self) -> np.ndarray:
        """Base joint centres a_i [m] in ``platform_base``, shape (6, 3) (seed eq. (11), plus height)."""
        t = self.base_joint_angles_rad
        a = np.stack([self.base_radius_m * np.cos(t), self.base_radius_m * np.sin(t),
                      np.full(6, self.base_joint_height_m)], axis=-1)
        return _readonly(a)

    @cached_property
    def top_joints_m(self) -> np.ndarray:
        """Top joint centres b_i [m] in the top frame, shape (6, 3) (seed eq. (11), plus depth)."""
        t = self.top_joint_angles_rad
        b = np.stack([self.top_radius_m * np.cos(t), self.top_radius_m * np.sin(t),
                      np.full(6, -self.top_joint_depth_m)], axis=-1)
        return _readonly(b)

    # --- stroke -------------------------------------------------------------------------------
    @cached_property
    def joint_horizontal_distance_m(self) -> float:
        """Horizontal distance [m] between B_i and P_i at a level, centred pose (same for all legs)."""
        dphi = math.radians(60.0 - 0.5 * self.base_pair_angle_deg - 0.5 * self.top_pair_angle_deg)
        rb, rp = self.base_radius_m, self.top_radius_m
        return math.sqrt(rb * rb + rp * rp - 2.0 * rb * rp * math.cos(dphi))  # law of cosines

    def _level_leg_length_m(self, height_m: float) -> float:
        dz = height_m - self.top_joint_depth_m - self.base_joint_height_m
        return math.hypot(self.joint_horizontal_distance_m, dz)

    def _level_height_m(self, leg_length_m: float) -> float:
        d = self.joint_horizontal_distance_m
        return self.base_joint_height_m + self.top_joint_depth_m + math.sqrt(leg_length_m ** 2 - d * d)

    @cached_property
    def min_leg_length_m(self) -> float:
        """Minimum leg length [m]: every leg at the lowest working-plane height."""
        return self._level_leg_length_m(self.lowest_height_m)

    @cached_property
    def max_leg_length_m(self) -> float:
        """Maximum leg length [m] = minimum + stroke."""
        return self.min_leg_length_m + self.stroke_m

    @cached_property
    def mid_leg_length_m(self) -> float:
        """Mid-stroke leg length [m]."""
        return self.min_leg_length_m + 0.5 * self.stroke_m

    @cached_property
    def neutral_height_m(self) -> float:
        """Working-plane height [m] of the level, centred pose with every leg at mid-stroke."""
        return self._level_height_m(self.mid_leg_length_m)

    @cached_property
    def highest_height_m(self) -> float:
        """Working-plane height [m] of the level, centred pose with every leg at maximum length."""
        return self._level_height_m(self.max_leg_length_m)

    @cached_property
    def neutral_position_m(self) -> np.ndarray:
        """Neutral position [m] of the top-frame origin in ``platform_base``, shape (3,)."""
        return _readonly(np.array([0.0, 0.0, self.neutral_height_m]))

    @cached_property
    def neutral_pose(self) -> np.ndarray:
        """Neutral pose: the neutral position [m] and zero roll, pitch, yaw [rad], shape (6,)."""
        return _readonly(np.concatenate([self.neutral_position_m, np.zeros(3)]))


#: How the legs' mass is modelled (``HexapodMass.leg_model``).
LEG_MODELS = ("cylinder-rod", "lumped")


@dataclass(frozen=True)
class HexapodMass:
    """Mass data of the moving parts (seed sec. 3.3) and the modelling assumptions around them.

    The top is one rigid body made of

    - the moving structure, ``moving_mass_kg`` (1755 kg, seed 3.3), modelled as a uniform thin disc
      of radius ``plate_radius_m`` in the working plane, centred on the top-frame origin (no
      published inertia; assumption: disc of the top-joint radius);
    - the payload, ``payload_kg`` in [0, ``max_payload_kg``] (1500 kg, seed 3.3), a uniform thin
      disc of the same radius centred ``payload_com_height_m`` above the working plane.

    Each leg (``leg_mass_kg``, 140 kg, seed 3.3) moves with its own direction (``multibody``):

    - ``leg_model = "cylinder-rod"`` (default): a cylinder hinged at the base joint and a rod
      sliding in it, ending at the top joint. The seed gives only the leg mass; the split and the
      proportions are assumptions for an electromechanical cylinder of this size (the fixed part
      carries the servo motor, the screw, its bearings and the housing; the moving part the rod
      tube, the nut and the top-joint fork): the cylinder takes ``cylinder_mass_fraction`` (0.7,
      98 kg) and is a slender body ``cylinder_length_m`` (1.2 m: it fits within the 1.30 m
      minimum joint distance) long with its centre ``cylinder_com_m`` (0.45 m, below its middle:
      the motor sits at the base end) from the base joint; the rod (42 kg) is a uniform tube
      ``rod_length_m`` (0.9 m: the 0.62 m stroke plus 0.28 m guided in the cylinder) long, centred
      half its length from the top joint. Transverse moments of inertia: m l^2 / 12 each; the
      spin about the leg axis is neglected;
    - ``leg_model = "lumped"``: the seed-era simplification, ``leg_top_fraction`` (one half) of each
      leg's mass as a point mass at its top joint, the rest taken to sit at the base (not simulated).

    Parameters
    ----------
    moving_mass_kg : kg
    payload_kg : kg
    max_payload_kg : kg
    leg_mass_kg : kg
    leg_model : "cylinder-rod" or "lumped"
    leg_top_fraction : - (lumped model)
    cylinder_mass_fraction : - (cylinder-rod model, and the lengths below)
    cylinder_length_m : m
    cylinder_com_m : m, from the base joint
    rod_length_m : m
    plate_radius_m : m
    payload_com_height_m : m
    """

    moving_mass_kg: float = 1755.0
    payload_kg: float = 0.0
    max_payload_kg: float = 1500.0
    leg_mass_kg: float = 140.0
    leg_model: str = "cylinder-rod"
    leg_top_fraction: float = 0.5
    cylinder_mass_fraction: float = 0.7
    cylinder_length_m: float = 1.2
    cylinder_com_m: float = 0.45
    rod_length_m: float = 0.9
    plate_radius_m: float = 0.931
    payload_com_height_m: float = 0.0

    def __post_init__(self) -> None:
        """Validate every field."""
        set_ = object.__setattr__
        set_(self, "moving_mass_kg", check_range("moving_mass_kg", self.moving_mass_kg, 0.0, 1e6, "kg",
                                                    low_open=True))
        set_(self, "max_payload_kg", check_range("max_payload_kg", self.max_payload_kg, 0.0, 1e6, "kg"))
        set_(self, "payload_kg", check_range("payload_kg", self.payload_kg, 0.0, self.max_payload_kg, "kg"))
        set_(self, "leg_mass_kg", check_range("leg_mass_kg", self.leg_mass_kg, 0.0, 1e5, "kg"))
        set_(self, "leg_top_fraction", check_range("leg_top_fraction", self.leg_top_fraction, 0.0, 1.0, "-"))
        if self.leg_model not in LEG_MODELS:
            raise ValueError(f"leg_model must be one of {', '.join(LEG_MODELS)}, got {self.leg_model!r}")
        set_(self, "cylinder_mass_fraction",
             check_range("cylinder_mass_fraction", self.cylinder_mass_fraction, 0.0, 1.0, "-"))
        for name in ("cylinder_length_m", "rod_length_m"):
            set_(self, name, check_range(name, getattr(self, name), 0.0, 20.0, "m", low_open=True))
        set_(self, "cylinder_com_m",
             check_range("cylinder_com_m", self.cylinder_com_m, 0.0, self.cylinder_length_m, "m"))
        set_(self, "plate_radius_m", check_range("plate_radius_m", self.plate_radius_m, 0.0, 20.0, "m",
                                                    low_open=True))
        set_(self, "payload_com_height_m",
             check_range("payload_com_height_m", self.payload_com_height_m, -5.0, 10.0, "m"))

    @property
    def total_mass_kg(self) -> float:
        """Mass [kg] the legs carry and move: structure + payload + the simulated share of the legs."""
        share = 1.0 if self.leg_model == "cylinder-rod" else self.leg_top_fraction
        return self.moving_mass_kg + self.payload_kg + 6.0 * share * self.leg_mass_kg

    @property
    def leg_bodies(self) -> tuple[float, float, float, float, float, float]:
        """One leg as ``multibody`` takes it: m1 [kg], e1 [m], I1 [kg m^2], m2 [kg], e2 [m], I2 [kg m^2].

        Cylinder (mass m1, centre e1 from the base joint) and rod (m2, centre e2 from the top
        joint), transverse moments of inertia about their centres; the lumped model is a rod that
        is a point mass at the top joint.
        """
        if self.leg_model == "lumped":
            return (0.0, 0.0, 0.0, self.leg_top_fraction * self.leg_mass_kg, 0.0, 0.0)
        m1 = self.cylinder_mass_fraction * self.leg_mass_kg
        m2 = self.leg_mass_kg - m1
        return (m1, self.cylinder_com_m, m1 * self.cylinder_length_m ** 2 / 12.0,
                m2, 0.5 * self.rod_length_m, m2 * self.rod_length_m ** 2 / 12.0)


@dataclass(frozen=True)
class Hexapod:
    """A hexapod: kinematic layout plus mass data."""

    geometry: HexapodGeometry = field(default_factory=HexapodGeometry)
    mass: HexapodMass = field(default_factory=HexapodMass)

    def __post_init__(self) -> None:
        """Check the field types."""
        if not isinstance(self.geometry, HexapodGeometry):
            raise ValueError(f"geometry must be a HexapodGeometry, got {type(self.geometry).__name__}")
        if not isinstance(self.mass, HexapodMass):
            raise ValueError(f"mass must be a HexapodMass, got {type(self.mass).__name__}")


def emotion_1500(payload_kg: float = 0.0, leg_model: str = "cylinder-rod") -> Hexapod:
    """Bosch Rexroth eMotion-1500 as given in seed sec. 3.3 (docs/models.md, platform), with a payload [kg]."""
    return Hexapod(HexapodGeometry(), HexapodMass(payload_kg=payload_kg, leg_model=leg_model))
