"""All parameters of the ship-motion core in one validated dataclass.

Defaults are the seed ship (seed section 3.2): L = 137 m, B = 15 m, H = 16 m,
"D = 25e5 N" read as a mass of 2.5e6 kg (an erratum of the seed, docs/models.md), Zg = 2.5 m read as
KG (height of the centre of gravity above the keel), at anchor in sea water.
The ROS node ``ship_motion`` maps its parameters 1:1 onto these field names.
"""

from __future__ import annotations

from dataclasses import dataclass

from shipvib_common.constants import STANDARD_GRAVITY_M_S2
from shipvib_common.errors import ConfigError
from shipvib_common.lever_arm import check_point, point_param
from shipvib_common.schema import Config, param

#: Most waterplane cells (hull points): the wave evaluator holds 8 doubles per component and point.
MAX_HULL_POINTS = 10_000

@dataclass(frozen=True)
class ShipConfig(Config):
    """Ship, water and model parameters (SI units; names carry the unit).

    Each field's meaning, unit and allowed values are in its declaration (and in docs/parameters.md).
    """

    length_m: float = param(137.0, "box-hull length L [m] (seed: 137)", "m", low=0.0, high=1000.0, low_open=True)
    beam_m: float = param(15.0, "beam B [m] (seed: 15)", "m", low=0.0, high=200.0, low_open=True)
    height_m: float = param(16.0, "depth H, keel to deck [m] (seed: 16)", "m", low=0.0, high=100.0, low_open=True)
    mass_kg: float = param(2.5e6, 'ship mass [kg] (seed "D = 25e5 N" read as 2.5e6 kg)', "kg", low=0.0,
                           low_open=True,
                           rule="at most rho_kg_m3 * length_m * beam_m * height_m (draft within the depth)")
    kg_m: float = param(2.5, "CG height above the keel KG [m] (seed Zg = 2.5)", "m", low=0.0, low_open=True,
                        rule="at most height_m, with GM > 0")
    rho_kg_m3: float = param(1025.0, "water density [kg/m^3]", "kg/m^3", low=900.0, high=1100.0)
    gravity_m_s2: float = param(STANDARD_GRAVITY_M_S2, "gravitational acceleration [m/s^2]", "m/s^2", low=9.0,
                                high=10.5)
    roll_gyration_ratio: float = param(0.35, "roll radius of gyration / beam [-]", low=0.0, high=1.0, low_open=True)
    pitch_gyration_ratio: float = param(0.25, "pitch radius of gyration / length [-]", low=0.0, high=1.0,
                                        low_open=True)
    yaw_gyration_ratio: float = param(0.25, "yaw radius of gyration / length [-]", low=0.0, high=1.0, low_open=True)
    added_mass_ratio: float = param(0.0, "added mass / rigid-body mass, all DOF [-] (seed: 0)", low=0.0, high=5.0)
    nx: int = param(28, "waterplane cells along the length [-]", low=1, high=1000, rule="nx * ny at most 10000")
    ny: int = param(5, "waterplane cells across the beam [-]", low=1, high=1000, rule="nx * ny at most 10000")
    heave_damping_ratio: float = param(0.2, "heave damping, fraction of critical [-]", low=0.0, high=2.0)
    roll_damping_ratio: float = param(0.1, "roll damping, fraction of critical [-]", low=0.0, high=2.0)
    pitch_damping_ratio: float = param(0.2, "pitch damping, fraction of critical [-]", low=0.0, high=2.0)
    mooring_period_s: float = param(100.0, "natural period of the anchor spring in surge, sway, yaw [s]", "s",
                                    low=1.0, high=1.0e5)
    mooring_damping_ratio: float = param(0.5, "surge, sway, yaw damping, fraction of the mooring critical [-]",
                                         low=0.0, high=2.0)
    model: str = param("waterplane", "ship model: waterplane (box hull, Froude-Krylov on the waterplane), bem "
                       "(Cummins' equation on a hydrodynamic database) or rao (RAOs of a database times the wave "
                       "components)", choices=("waterplane", "bem", "rao"))
    hydro_database: str = param("", "bem and rao: the hydrodynamic database (Capytaine netCDF .nc, WAMIT .1/.3/.hst "
                                "or an RAO table .csv; docs/hydrodynamics.md); empty: the seed box hull's packaged "
                                "database")
    viscous_roll_damping_ratio: float = param(0.02, "bem and rao: linear viscous roll damping added to the "
                                              "radiation damping, fraction of critical [-]", low=0.0, high=2.0)
    quadratic_roll_damping: float = param(0.69, "bem: quadratic roll damping B44q / (rho V B^2) [-], moment "
                                          "-B44q |p| p (seed: the sharp-cornered box's eddy damping, Ikeda et al. "
                                          "1993; docs/hydrodynamics.md)", low=0.0, high=10.0)
    point_m: tuple = point_param()

    def check(self) -> None:
        """The rules across fields: a draft within the depth, the CG inside the hull, a bounded grid; point_m."""
        max_mass_kg = self.rho_kg_m3 * self.length_m * self.beam_m * self.height_m
        if self.mass_kg > max_mass_kg:
            raise ConfigError(f"mass_kg must be at most rho_kg_m3 * length_m * beam_m * height_m = {max_mass_kg:g} kg "
                              f"(draft within the depth), got {self.mass_kg!r}")
        if self.kg_m > self.height_m:
            raise ConfigError(f"kg_m must be at most height_m = {self.height_m:g} m, got {self.kg_m!r}")
        if self.nx * self.ny > MAX_HULL_POINTS:
            raise ConfigError(f"nx * ny must be at most {MAX_HULL_POINTS} hull points (memory of the wave evaluator), "
                              f"got {self.nx} * {self.ny} = {self.nx * self.ny}")
        check_point(self.point_m)
