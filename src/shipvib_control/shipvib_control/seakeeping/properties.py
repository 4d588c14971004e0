"""Every derived quantity of one ship as its model sees it (``shipvib-ship info``).

- ``waterplane``: the box hull's closed forms (``BoxHull.derived``: draft, displacement, KB, BM, GM, the
  stiffnesses and the natural periods with the ``added_mass_ratio`` the model uses).
- ``bem`` and ``rao`` on a database with coefficients: the draft (a catalogue vessel's), its displaced
  volume and mass, C33, C44, C55, the
  metacentric heights they imply (GM = C / (rho g V) in roll and pitch), the natural frequencies solved
  with the added mass at them (``frequency_domain.natural_frequency``), A33, A44, A55 there and A_inf.
  An RAO table has none of these: its grid and source only.
"""

from __future__ import annotations

import math

from shipvib_ship.config import ShipConfig
from shipvib_ship.frequency_domain import RESTORED_DOFS, interpolate_coefficients, natural_frequency
from shipvib_ship.hull import BoxHull
from shipvib_ship.hydro.load import packaged_draft_m
from shipvib_ship.models import database_file, load_ship_database


def derived_quantities(config: ShipConfig) -> dict[str, float | str]:
    """Name (units in the key) -> value, for ``config.model``."""
    out: dict[str, float | str] = {"model": config.model}
    if config.model == "waterplane":
        out.update(BoxHull(config).derived())
        return out
    db = load_ship_database(config)
    draft = packaged_draft_m(database_file(config))  # a catalogue vessel's design draft; unknown otherwise
    if draft is not None:
        out["draft_m"] = draft
    out.update({"database": db.name, "source": db.source, "omega_min_rad_s": float(db.omega_rad_s[0]),
                "omega_max_rad_s": float(db.omega_rad_s[-1]), "headings": int(db.heading_rad.size)})
    if not db.has_coefficients:
        return out
    rho_g = db.rho_kg_m3 * db.gravity_m_s2
    c = db.hydrostatic_stiffness
    out.update({"displacement_m3": float(db.displacement_m3), "mass_kg": float(db.mass_matrix[0, 0]),
                "cg_above_waterline_m": float(db.reference_point_m[2]),
                "c33_n_m": float(c[2, 2]), "c44_n_m_rad": float(c[3, 3]), "c55_n_m_rad": float(c[4, 4]),
                "gm_t_m": float(c[3, 3] / (rho_g * db.displacement_m3)),
                "gm_l_m": float(c[4, 4] / (rho_g * db.displacement_m3))})
    for name, dof in RESTORED_DOFS.items():
        w_n = natural_frequency(db, dof)
        a_n = float(interpolate_coefficients(db, [w_n])[0][0, dof, dof])
        index = f"{dof + 1}{dof + 1}"
        out[f"{name}_natural_frequency_rad_s"] = w_n
        out[f"{name}_period_s"] = 2.0 * math.pi / w_n
        out[f"a{index}_at_{name}_natural_frequency"] = a_n
        out[f"{name}_added_mass_ratio"] = a_n / float(db.mass_matrix[dof, dof])
        if db.added_mass_inf is not None:
            out[f"a{index}_inf"] = float(db.added_mass_inf[dof, dof])
    return out
