"""Box hull: hydrostatics, mass properties and the waterplane sample grid.

The seed (section 3.2) gives only main dimensions, mass and KG, so the hull is
modelled as a rectangular box (block coefficient 1) of length L, beam B and
depth H. For a box every hydrostatic quantity has a closed form (Tupper,
*Introduction to Naval Architecture*, 4th ed., ch. 3-4; Biran & Lopez-Pulido,
*Ship Hydrostatics and Stability*, 2nd ed., ch. 2-3):

- draft                   T = m / (rho L B)          (Archimedes)
- displaced volume        V = m / rho = L B T
- waterplane area         A_wp = L B
- centre of buoyancy      KB = T / 2
- metacentric radii       BM_T = I_T / V = B^2 / (12 T),  BM_L = I_L / V = L^2 / (12 T)
                          with I_T = L B^3 / 12, I_L = B L^3 / 12
- metacentric heights     GM_T = KB + BM_T - KG,  GM_L = KB + BM_L - KG
- hydrostatic stiffness   C33 = rho g A_wp,  C44 = rho g V GM_T,  C55 = rho g V GM_L

Radii of gyration follow common naval-architecture practice (e.g. Fossen 2011,
*Handbook of Marine Craft Hydrodynamics and Motion Control*, and Peach & Brook
1987, "The radii of gyration of merchant ships"): kxx = 0.35-0.40 B,
kyy = kzz = 0.25 L. Undamped natural periods, added mass optional (seed: ignored):
T_i = 2 pi sqrt((1 + a) M_i / C_i) (Tupper ch. 6: T_roll = 2 pi kxx / sqrt(g GM_T)).

Body frame: origin at the centre of gravity, FLU (x forward, y port, z up).
"""

from __future__ import annotations

import math

import numpy as np

from shipvib_common.errors import ConfigError
from shipvib_ship.config import ShipConfig


class BoxHull:
    """Derived quantities of a box hull floating at its equilibrium draft.

    Parameters
    ----------
    config : ShipConfig
        Ship parameters. Raises ValueError if the hull is initially unstable
        (GM_T <= 0 or GM_L <= 0: ``kg_m`` too high).

    Attributes (all SI)
    -------------------
    draft_m, displacement_m3, waterplane_area_m2, kb_m, bm_t_m, bm_l_m, gm_t_m, gm_l_m
        Hydrostatics (see module docstring).
    z_waterplane_m, z_buoyancy_m : m
        Heights of the still-water plane (T - KG) and of the centre of buoyancy
        (KB - KG) in the body frame, i.e. relative to the centre of gravity.
    kxx_m, kyy_m, kzz_m : m
        Radii of gyration about the body axes through the CG.
    mass_matrix_diag : ndarray (6,)
        Diagonal of the (rigid-body + added) mass matrix [kg, kg, kg, kg m^2, kg m^2, kg m^2].
    ixx_kg_m2, iyy_kg_m2, izz_kg_m2 : kg m^2
        Rigid-body moments of inertia (principal axes = body axes).
    c33_n_m, c44_n_m_rad, c55_n_m_rad
        Hydrostatic stiffness in heave [N/m], roll and pitch [N m/rad].
    inertia_t_m4, inertia_l_m4 : m^4
        Transverse and longitudinal second moments of the waterplane area.
    """

    def __init__(self, config: ShipConfig | None = None) -> None:
        cfg = ShipConfig() if config is None else config
        self.config = cfg
        length, beam, rho, g = cfg.length_m, cfg.beam_m, cfg.rho_kg_m3, cfg.gravity_m_s2
        m = cfg.mass_kg

        self.displacement_m3 = m / rho  # Archimedes: rho V = m
        self.draft_m = self.displacement_m3 / (length * beam)  # box: V = L B T
        self.waterplane_area_m2 = length * beam
        self.inertia_t_m4 = length * beam**3 / 12.0  # Tupper ch. 4, rectangle about its centreline
        self.inertia_l_m4 = beam * length**3 / 12.0
        self.kb_m = 0.5 * self.draft_m  # box: centroid of the immersed rectangle
        self.bm_t_m = self.inertia_t_m4 / self.displacement_m3  # Tupper ch. 4: BM = I / V = B^2 / (12 T)
        self.bm_l_m = self.inertia_l_m4 / self.displacement_m3  # = L^2 / (12 T)
        self.gm_t_m = self.kb_m + self.bm_t_m - cfg.kg_m  # Tupper ch. 4: GM = KB + BM - KG
        self.gm_l_m = self.kb_m + self.bm_l_m - cfg.kg_m
        if self.gm_t_m <= 0.0 or self.gm_l_m <= 0.0:
            limit = self.kb_m + min(self.bm_t_m, self.bm_l_m)
            raise ConfigError(
                f"kg_m must be < KB + BM_T = {limit:.4g} m for a stable hull (GM_T > 0), got {cfg.kg_m!r}"
            )
        self.z_waterplane_m = self.draft_m - cfg.kg_m
        self.z_buoyancy_m = self.kb_m - cfg.kg_m

        self.kxx_m = cfg.roll_gyration_ratio * beam
        self.kyy_m = cfg.pitch_gyration_ratio * length
        self.kzz_m = cfg.yaw_gyration_ratio * length
        self.ixx_kg_m2 = m * self.kxx_m**2  # I = m k^2
        self.iyy_kg_m2 = m * self.kyy_m**2
        self.izz_kg_m2 = m * self.kzz_m**2
        scale = 1.0 + cfg.added_mass_ratio
        self.mass_matrix_diag = scale * np.array([m, m, m, self.ixx_kg_m2, self.iyy_kg_m2, self.izz_kg_m2])

        self.c33_n_m = rho * g * self.waterplane_area_m2
        self.c44_n_m_rad = rho * g * self.displacement_m3 * self.gm_t_m
        self.c55_n_m_rad = rho * g * self.displacement_m3 * self.gm_l_m

        dx, dy = length / cfg.nx, beam / cfg.ny
        self.cell_size_m = (dx, dy)
        self.cell_area_m2 = dx * dy
        # Cell centres, built from exact integers so the grid is exactly symmetric about the CG.
        ix = np.arange(cfg.nx, dtype=float)
        iy = np.arange(cfg.ny, dtype=float)
        xc = (2.0 * ix - (cfg.nx - 1)) * (0.5 * dx)
        yc = (2.0 * iy - (cfg.ny - 1)) * (0.5 * dy)
        x_grid, y_grid = np.meshgrid(xc, yc, indexing="ij")  # point j = ix * ny + iy
        self._x_m = x_grid.ravel()
        self._y_m = y_grid.ravel()
        self._area_m2 = np.full(self._x_m.size, self.cell_area_m2)

    @property
    def n_points(self) -> int:
        """Number of waterplane sample points, nx * ny."""
        return self._x_m.size

    def sample_points(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Waterplane sample grid: cell centres and cell areas.

        Returns
        -------
        x_m, y_m : ndarray (N,), m
            Cell centres in the body frame relative to the CG (x forward, y port),
            ordered along the length first: point ``j = ix * ny + iy``. At the
            ship's mean position (CG at the world origin, heading +x) these are
            also the world ENU x, y where the wave field must be sampled.
        area_m2 : ndarray (N,), m^2
            Cell areas (all equal, L B / (nx ny)); they sum to the waterplane area.
        """
        return self._x_m.copy(), self._y_m.copy(), self._area_m2.copy()

    def natural_periods_s(self) -> dict[str, float]:
        """Undamped natural periods [s] in heave, roll and pitch: 2 pi sqrt(M / C)."""
        md = self.mass_matrix_diag
        return {
            "heave_period_s": 2.0 * math.pi * math.sqrt(md[2] / self.c33_n_m),
            "roll_period_s": 2.0 * math.pi * math.sqrt(md[3] / self.c44_n_m_rad),
            "pitch_period_s": 2.0 * math.pi * math.sqrt(md[4] / self.c55_n_m_rad),
        }

    def derived(self) -> dict[str, float]:
        """All derived quantities by name (units in the key), e.g. for the README."""
        out = {
            "draft_m": self.draft_m,
            "displacement_m3": self.displacement_m3,
            "waterplane_area_m2": self.waterplane_area_m2,
            "kb_m": self.kb_m,
            "bm_t_m": self.bm_t_m,
            "bm_l_m": self.bm_l_m,
            "kg_m": self.config.kg_m,
            "gm_t_m": self.gm_t_m,
            "gm_l_m": self.gm_l_m,
            "kxx_m": self.kxx_m,
            "kyy_m": self.kyy_m,
            "kzz_m": self.kzz_m,
            "ixx_kg_m2": self.ixx_kg_m2,
            "iyy_kg_m2": self.iyy_kg_m2,
            "izz_kg_m2": self.izz_kg_m2,
            "c33_n_m": self.c33_n_m,
            "c44_n_m_rad": self.c44_n_m_rad,
            "c55_n_m_rad": self.c55_n_m_rad,
        }
        out.update(self.natural_periods_s())
        return out
