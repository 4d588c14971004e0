"""The vessel catalogue: each vessel's main data, its hull mesh and its packaged hydrodynamic database.

Two vessels (docs/hydrodynamics.md "Vessels" tabulates every derived quantity):

- ``seed``: the seed's box (ShipConfig defaults: L 137 m, B 15 m, H 16 m, 2.5e6 kg, KG 2.5 m, radii of
  gyration 0.35 B, 0.25 L, 0.25 L), draft T = m / (rho L B) = 1.187 m (``hull.BoxHull``), meshed as the box itself.
- ``cargo120``: a 120 m multipurpose cargo ship, fully loaded: Lpp 120 m, B 20 m, T 7 m, depth 10 m,
  C_B 0.70 (the parametric hull of meshes.py: parallel midbody 25 % of L, bilge radius 2 m). Its main
  ratios are those of general cargo ships of this size (L/B 6.0, B/T 2.86, C_B 0.65-0.75: Watson 1998,
  *Practical Ship Design*, ch. 3 and fig. 3.3; Schneekluth & Bertram 1998, *Ship Design for Efficiency
  and Economy*, ch. 2). Its mass is rho times the displaced volume of its mesh at the committed
  resolution (so the hull floats at T without trim); KG 5.67 m (0.567 D, a loaded general cargo
  condition) gives GM_T = KB + BM_T - KG = 1.50 m, within the 1.0-2.0 m usual for loaded general cargo
  ships (Barrass & Derrett 2012, *Ship Stability for Masters and Mates*, 7th ed., ch. 12). Radii of
  gyration kxx = 0.38 B (0.35-0.40 B for loaded cargo ships), kyy = kzz = 0.25 L (Fossen 2011,
  *Handbook of Marine Craft Hydrodynamics and Motion Control*, sec. 7.1; ITTC 7.5-02-07-04.1). With
  its added mass the roll period is about 13 s (docs/hydrodynamics.md), the 8-15 s of such ships.

A vessel's ``config`` holds the ShipConfig fields that describe it (length_m, beam_m, height_m,
mass_kg, kg_m, radii ratios): the waterplane model uses the box of the same main dimensions and
mass; the bem and rao models use its database.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from shipvib_common.errors import ConfigError
from shipvib_ship.config import ShipConfig
from shipvib_ship.hull import BoxHull

#: Where the packaged databases live (package data, setup.py).
DATA_DIR = Path(__file__).resolve().parent / "data"


@dataclass(frozen=True)
class Vessel:
    """One vessel of the catalogue (SI units).

    Attributes
    ----------
    name, description : str
        Its key and one line about it.
    config : dict
        ShipConfig overrides: length_m, beam_m, height_m, mass_kg, kg_m, roll/pitch/yaw_gyration_ratio.
    draft_m : float
        Design draft T [m] (waterline at z = 0 of its mesh, keel at -T).
    hull : dict
        Keyword arguments of the mesh builder besides length, beam, draft (block coefficient, ...).
    builder : str
        ``box`` (meshes.box_hull_mesh) or ``vessel`` (meshes.vessel_hull_mesh).
    resolution : int
        Panels along the length of the committed database's mesh.
    database : str
        Its packaged database's file name (``data/``).
    """

    name: str
    description: str
    config: dict
    draft_m: float
    builder: str
    resolution: int
    database: str
    hull: dict = field(default_factory=dict)

    def parameters(self) -> dict:
        """ship_motion's parameters for this vessel: its ShipConfig fields and its packaged database."""
        return {**self.config, "hydro_database": str(database_path(self.name))}

    def ship_config(self, **overrides) -> ShipConfig:
        """The ShipConfig of this vessel (plus any other fields given)."""
        return ShipConfig(**{**self.config, **overrides})

    @property
    def kg_m(self) -> float:
        """KG, the centre of gravity above the keel [m]."""
        return float(self.ship_config().kg_m)

    @property
    def cog_m(self) -> tuple[float, float, float]:
        """The centre of gravity in the mesh frame: (0, 0, KG - T) [m]."""
        return (0.0, 0.0, self.kg_m - self.draft_m)

    @property
    def radii_of_gyration_m(self) -> tuple[float, float, float]:
        """(kxx, kyy, kzz) [m]."""
        c = self.ship_config()
        return (c.roll_gyration_ratio * c.beam_m, c.pitch_gyration_ratio * c.length_m,
                c.yaw_gyration_ratio * c.length_m)

    def mesh(self, resolution: int | None = None, *, lid: bool = True):
        """Its hull mesh and lid (Capytaine meshes) at ``resolution`` (default: the committed one)."""
        from shipvib_ship.hydro import meshes

        c = self.ship_config()
        build: Callable = meshes.box_hull_mesh if self.builder == "box" else meshes.vessel_hull_mesh
        return build(c.length_m, c.beam_m, self.draft_m, resolution=resolution or self.resolution, lid=lid,
                     name=self.name, **self.hull)


def _seed() -> Vessel:
    c = ShipConfig()
    return Vessel(
        name="seed", description="the seed's box hull (L 137 m, B 15 m, H 16 m, 2.5e6 kg, KG 2.5 m)",
        config=dict(length_m=c.length_m, beam_m=c.beam_m, height_m=c.height_m, mass_kg=c.mass_kg, kg_m=c.kg_m,
                    roll_gyration_ratio=c.roll_gyration_ratio, pitch_gyration_ratio=c.pitch_gyration_ratio,
                    yaw_gyration_ratio=c.yaw_gyration_ratio),
        draft_m=BoxHull(c).draft_m, builder="box", resolution=60,
        database="seed_box.nc")


#: cargo120's viscous roll damping, all of it as an equivalent linear 5 % of critical at its roll period (a
#: round-bilge hull with bilge keels: the eddy damping of the seed's sharp-cornered box does not apply; a
#: design's own figure comes from the estimation method of ITTC procedure 7.5-02-07-04.5).
CARGO120_ROLL_DAMPING_RATIO = 0.05

#: rho (1025 kg/m^3) times the displaced volume of cargo120's mesh at resolution 60 (11 731.8 m^3) [kg].
CARGO120_MASS_KG = 1.20251e7

VESSELS: dict[str, Vessel] = {
    "seed": _seed(),
    "cargo120": Vessel(
        name="cargo120",
        description="120 m multipurpose cargo ship, loaded (Lpp 120 m, B 20 m, T 7 m, D 10 m, C_B 0.70, GM_T 1.5 m)",
        config=dict(length_m=120.0, beam_m=20.0, height_m=10.0, mass_kg=CARGO120_MASS_KG, kg_m=5.67,
                    roll_gyration_ratio=0.38, pitch_gyration_ratio=0.25, yaw_gyration_ratio=0.25,
                    viscous_roll_damping_ratio=CARGO120_ROLL_DAMPING_RATIO, quadratic_roll_damping=0.0),
        draft_m=7.0, builder="vessel", resolution=60, database="cargo120.nc",
        hull=dict(block_coefficient=0.70, bilge_radius=2.0, parallel_midbody=0.25)),
}


def vessel(name: str) -> Vessel:
    """The catalogue's vessel of that name; a ConfigError naming the allowed names otherwise."""
    try:
        return VESSELS[name]
    except KeyError:
        raise ConfigError(f"vessel must be one of {sorted(VESSELS)}, got {name!r}") from None


def database_path(name: str) -> Path:
    """The packaged hydrodynamic database (Capytaine netCDF) of a catalogue vessel."""
    return DATA_DIR / vessel(name).database
