"""Moving hydrodynamic quantities from a source's reference point O to the CG: rigid-body kinematics and wave phase.

Every reader of an external database (Capytaine, WAMIT, an RAO table) meets the same two laws when its
reference point O is not the CG G; ``o`` is O relative to G in body axes (x forward, y port, z up).

**Linear rigid-body kinematics.** For small motions xi = [translation, rotation theta] of a rigid body, the
point O moves by x_O = x_G + theta x o, and the rotation is the same at every point. With S(o) theta =
o x theta (``rotation.skew``), theta x o = -S(o) theta, so

    xi_O = T xi_G,    T = [[I, -S(o)], [0, I]]                                  (:func:`rigid_transfer_matrix`)

and motions move back as xi_G = T^-1 xi_O (T^-1 = [[I, S(o)], [0, I]]). By virtual work (the same
power f_O . xi_O_d = f_G . xi_G_d) generalised forces move as f_G = T^T f_O, i.e. the moment picks up
M_G = M_O + o x F, and a matrix K of force per motion (added mass, damping, stiffness) as K_G = T^T K_O T.
This is the system transformation matrix H(r) of Fossen 2011, *Handbook of Marine Craft Hydrodynamics and
Motion Control*, ch. 3 (M_CO = H^T M_CG H; for a point mass, the parallel-axis theorem). For the
hydrostatic stiffness it holds to first order because the body floats in equilibrium (the restoring
potential's gradient vanishes at rest, so its Hessian transforms as T^T C T).

**Phase of the wave crest.** A regular wave travelling in direction beta (the database's heading, relative
to the bow, counter-clockwise) has, with the crest passing the CG as eta = a cos(omega t), the elevation
eta(x, y, t) = a cos(omega t - k (x cos beta + y sin beta)) about the CG (DNV-RP-C205 sec. 3.2; Newman 1977,
*Marine Hydrodynamics*, ch. 6), k solving the dispersion relation omega^2 = g k tanh(k h). The crest
thus reaches O a phase k (o_x cos beta + o_y sin beta) after the CG, and a complex amplitude Z_O whose phase
refers to the crest at O (e^{+i omega t}, the database's convention) refers to the crest at the CG as

    Z_CG = Z_O exp(-i k (o_x cos beta + o_y sin beta))                          (:func:`crest_phase_to_cg`)

(the height o_z does not enter: linear theory puts the incident wave's phase on the horizontal plane).

Left out: large rotations (the transfer is linear), forward speed (the encounter frequency would replace
omega in the phase), and points whose axes are not parallel to the body's.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from shipvib_common.constants import STANDARD_GRAVITY_M_S2
from shipvib_common.dispersion import wavenumber
from shipvib_common.errors import ConfigError
from shipvib_common.rotation import skew


def rigid_transfer_matrix(origin_m: ArrayLike) -> np.ndarray:
    """T (6, 6) with xi_O = T xi_G for a point O at ``origin_m`` from the CG (linear rigid-body kinematics)."""
    t = np.eye(6)
    t[:3, 3:] = -skew(np.asarray(origin_m, float))
    return t


def crest_phase_to_cg(omega_rad_s: ArrayLike, heading_rad: ArrayLike, origin_m: ArrayLike, *,
                      gravity_m_s2: float = STANDARD_GRAVITY_M_S2, depth_m: float = math.inf) -> np.ndarray:
    """(W, H) complex factors moving a phase referred to the wave crest at ``origin_m`` to the crest at the CG.

    The incident wave is a cos(omega t - k (x cos beta + y sin beta)) about the CG, so at O it lags by
    k o.e_beta: Z_CG = Z_O exp(-i k (o_x cos beta + o_y sin beta)) (module docstring).
    """
    if not (math.isinf(depth_m) or depth_m > 0):
        raise ConfigError(f"depth_m must be > 0 m or inf, got {depth_m!r}")
    o = np.asarray(origin_m, float).reshape(-1)
    k = wavenumber(np.atleast_1d(np.asarray(omega_rad_s, float)), depth_m, gravity_m_s2)
    beta = np.atleast_1d(np.asarray(heading_rad, float))
    along = o[0] * np.cos(beta) + o[1] * np.sin(beta)
    return np.exp(-1j * k[:, None] * along[None, :])
