"""Box-hull hydrostatics against hand formulas, and parameter validation.

Reference formulas for a rectangular box (block coefficient 1): Tupper,
*Introduction to Naval Architecture*, 4th ed., ch. 4 (BM = I / V,
GM = KB + BM - KG) and Biran & Lopez-Pulido, *Ship Hydrostatics and
Stability*, 2nd ed., ch. 2 (box: KB = T/2, BM_T = B^2 / (12 T)).
"""

import math

import numpy as np
import pytest

from shipvib_ship.config import ShipConfig
from shipvib_ship.hull import BoxHull

# Seed section 3.2 ship, mass read as 2.5e6 kg (an erratum of the seed, docs/models.md), KG = 2.5 m.
L, B, H, M, KG, RHO, G = 137.0, 15.0, 16.0, 2.5e6, 2.5, 1025.0, 9.80665  # standard gravity (CGPM 1901)


def test_seed_hull_hydrostatics_match_box_formulas():
    hull = BoxHull(ShipConfig())
    # Hand calculation (Archimedes, box): T = m / (rho L B) = 2.5e6 / (1025 * 137 * 15) = 1.18687 m.
    draft = M / (RHO * L * B)
    assert draft == pytest.approx(1.18687, abs=5e-6)
    assert hull.draft_m == pytest.approx(draft, rel=1e-12)
    assert hull.displacement_m3 == pytest.approx(M / RHO, rel=1e-12)
    assert hull.waterplane_area_m2 == pytest.approx(L * B, rel=1e-12)
    # Biran ch. 2: box KB = T/2, BM_T = B^2 / (12 T), BM_L = L^2 / (12 T).
    kb = draft / 2.0
    bm_t = B**2 / (12.0 * draft)
    bm_l = L**2 / (12.0 * draft)
    assert hull.kb_m == pytest.approx(kb, rel=1e-12)
    assert hull.bm_t_m == pytest.approx(bm_t, rel=1e-12)
    assert hull.bm_l_m == pytest.approx(bm_l, rel=1e-12)
    # Tupper ch. 4: GM = KB + BM - KG. Hand numbers: 0.5934 + 15.798 - 2.5 = 13.891 m; GM_L = 1315.9 m.
    assert hull.gm_t_m == pytest.approx(kb + bm_t - KG, rel=1e-12)
    assert hull.gm_t_m == pytest.approx(13.891, abs=1e-3)
    assert hull.gm_l_m == pytest.approx(1315.9, abs=0.1)
    # Stiffness: C33 = rho g A_wp, C44 = rho g V GM_T = m g GM_T, C55 = m g GM_L.
    assert hull.c33_n_m == pytest.approx(RHO * G * L * B, rel=1e-12)
    assert hull.c44_n_m_rad == pytest.approx(M * G * (kb + bm_t - KG), rel=1e-12)
    assert hull.c55_n_m_rad == pytest.approx(M * G * (kb + bm_l - KG), rel=1e-12)


def test_inertia_and_natural_periods():
    hull = BoxHull(ShipConfig())
    # Radii of gyration kxx = 0.35 B, kyy = kzz = 0.25 L (common practice, e.g. Fossen 2011).
    assert hull.ixx_kg_m2 == pytest.approx(M * (0.35 * B) ** 2, rel=1e-12)
    assert hull.iyy_kg_m2 == pytest.approx(M * (0.25 * L) ** 2, rel=1e-12)
    assert hull.izz_kg_m2 == pytest.approx(M * (0.25 * L) ** 2, rel=1e-12)
    periods = hull.natural_periods_s()
    draft = M / (RHO * L * B)
    gm_t = draft / 2 + B**2 / (12 * draft) - KG
    # Heave: T = 2 pi sqrt(m / (rho g A_wp)) = 2 pi sqrt(T_draft / g) for a box.
    assert periods["heave_period_s"] == pytest.approx(2 * math.pi * math.sqrt(draft / G), rel=1e-12)
    # Tupper ch. 6: roll period T = 2 pi kxx / sqrt(g GM_T).
    assert periods["roll_period_s"] == pytest.approx(2 * math.pi * 0.35 * B / math.sqrt(G * gm_t), rel=1e-12)
    derived = hull.derived()
    for key in ("draft_m", "gm_t_m", "gm_l_m", "c44_n_m_rad", "roll_period_s", "pitch_period_s"):
        assert math.isfinite(derived[key]) and derived[key] > 0


def test_added_mass_ratio_scales_periods():
    base = BoxHull(ShipConfig()).natural_periods_s()
    heavy = BoxHull(ShipConfig(added_mass_ratio=1.0)).natural_periods_s()
    for key, value in base.items():
        # T = 2 pi sqrt((1 + a) M / C): doubling the mass multiplies the period by sqrt(2).
        assert heavy[key] == pytest.approx(math.sqrt(2.0) * value, rel=1e-12)


def test_sample_points_cover_the_waterplane_exactly():
    cfg = ShipConfig()
    hull = BoxHull(cfg)
    x, y, area = hull.sample_points()
    assert x.shape == y.shape == area.shape == (cfg.nx * cfg.ny,)
    assert area.sum() == pytest.approx(L * B, rel=1e-12)
    # Cell-centred grid symmetric about the CG: first moments vanish.
    assert abs(np.sum(area * x)) < 1e-9 * L**2 * B
    assert abs(np.sum(area * y)) < 1e-9 * L * B**2
    assert np.all(np.abs(x) < L / 2) and np.all(np.abs(y) < B / 2)
    assert sorted(set(np.round(np.abs(y), 12))) == pytest.approx([0.0, 3.0, 6.0])  # B = 15, ny = 5
    # Midpoint second moments plus each cell's own inertia A d^2 / 12 = rectangle inertia (Tupper ch. 4).
    dx, dy = hull.cell_size_m
    i_t = np.sum(area * y**2) + area.sum() * dy**2 / 12
    i_l = np.sum(area * x**2) + area.sum() * dx**2 / 12
    assert i_t == pytest.approx(L * B**3 / 12, rel=1e-12)
    assert i_l == pytest.approx(B * L**3 / 12, rel=1e-12)


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("length_m", -1.0),
        ("beam_m", 0.0),
        ("mass_kg", 1e12),
        ("kg_m", 20.0),
        ("rho_kg_m3", 10.0),
        ("nx", 0),
        ("ny", 2.5),
        ("roll_damping_ratio", -0.1),
        ("mooring_period_s", float("nan")),
        ("added_mass_ratio", True),
    ],
)
def test_config_rejects_out_of_range_values(field, value):
    with pytest.raises(ValueError, match=field):
        ShipConfig(**{field: value})


def test_unstable_hull_is_rejected():
    # Narrow box: T = 2.5e6 / (1025 * 137 * 5) = 3.56 m, KB + BM_T = 1.78 + 0.585 = 2.37 m < KG = 3 m.
    with pytest.raises(ValueError, match="kg_m"):
        BoxHull(ShipConfig(beam_m=5.0, kg_m=3.0))
