"""Linear frequency-domain response of a moored ship: RAOs and undamped natural periods from a hydrodynamic database.

For a wave component of frequency omega and heading beta, the steady complex amplitude per metre of wave
amplitude of the 6 DOF of the CG is (Newman 1977, ch. 6; Faltinsen 1990, ch. 3):

    H(omega, beta) = [-omega^2 (M + A(omega)) + i omega (B(omega) + B_ext) + C + K_moor]^-1 X(omega, beta),

conventions of ``hydro.database`` (e^{+i omega t}, phase on the crest at the CG). The terms the database does not
hold (``external_matrices``, shared with the time-domain model ``cummins``):

- ``K_moor``: surge, sway, yaw springs of natural period ``mooring_period_s`` on M + A_inf (as the waterplane
  model ``motion``): K_ii = (M_ii + A_inf,ii) (2 pi / T_moor)^2, damped by ``mooring_damping_ratio`` of their
  critical 2 sqrt(K_ii (M_ii + A_inf,ii)). A_inf: the database's own, else its highest-frequency added mass.
- linear viscous roll damping ``viscous_roll_damping_ratio`` of the roll critical damping at the roll natural
  frequency: B44v = 2 zeta sqrt(C44 (M44 + A44(omega_n))) (Himeno 1981 for why potential roll damping alone
  is far too small).

A(omega), B(omega) and X are interpolated linearly in omega (X also in heading: ``HydroDatabase.at_headings``);
below the grid they take its lowest row, above it the response is zero (no excitation there).
Natural periods (``natural_periods_s``): omega_n solves omega^2 (M_ii + A_ii(omega)) = C_ii (the fixed point
omega = sqrt(C / (M + A(omega))), found by bracketing on the grid; uncoupled, undamped).
Left out: quadratic roll damping (time domain only), forward speed, second-order (drift) forces.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import brentq

from shipvib_common.errors import ConfigError
from shipvib_ship.config import ShipConfig
from shipvib_ship.hydro.database import interpolate

#: The DOF whose natural periods ``natural_periods_s`` reports (index into surge..yaw).
RESTORED_DOFS = {"heave": 2, "roll": 3, "pitch": 4}
#: Moored DOF (springs of ``mooring_period_s``).
MOORED_DOFS = (0, 1, 5)


def _require_coefficients(database) -> None:
    if not database.has_coefficients:
        raise ConfigError(f"{database.name}: the frequency-domain response needs added_mass, radiation_damping, "
                          f"excitation, hydrostatic_stiffness and mass_matrix (an RAO table has none)")


def interpolate_coefficients(database, omega_rad_s: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """A(omega) and B(omega) interpolated linearly on the grid (clamped at its ends): each (W, 6, 6)."""
    return (interpolate(database.omega_rad_s, np.asarray(database.added_mass, float), omega_rad_s),
            interpolate(database.omega_rad_s, np.asarray(database.radiation_damping, float), omega_rad_s))


def natural_frequency(database, dof: int) -> float:
    """omega_n [rad/s] with omega_n^2 (M_ii + A_ii(omega_n)) = C_ii (clamped to the grid when no root lies on it)."""
    _require_coefficients(database)
    m = float(database.mass_matrix[dof, dof])
    c = float(database.hydrostatic_stiffness[dof, dof])
    if c <= 0:
        raise ConfigError(f"{database.name}: hydrostatic_stiffness[{dof}, {dof}] must be > 0 for a natural period, "
                          f"got {c!r}")
    w_grid = np.asarray(database.omega_rad_s, float)

    def g(w: float) -> float:
        return w * w * (m + float(interpolate_coefficients(database, [w])[0][0, dof, dof])) - c

    values = np.array([g(w) for w in w_grid])
    change = np.nonzero(np.sign(values[:-1]) != np.sign(values[1:]))[0]
    if change.size:
        k = int(change[0])
        return float(brentq(g, w_grid[k], w_grid[k + 1], xtol=1e-12))
    w = math.sqrt(c / (m + float(database.added_mass[0 if values[0] > 0 else -1, dof, dof])))
    for _ in range(100):  # the fixed point, outside the grid A clamped
        w = math.sqrt(c / (m + float(interpolate_coefficients(database, [w])[0][0, dof, dof])))
    return w


def natural_periods_s(database) -> dict:
    """Undamped natural periods 2 pi sqrt((M + A(omega_n)) / C) [s] of heave, roll and pitch."""
    return {name: 2.0 * math.pi / natural_frequency(database, dof) for name, dof in RESTORED_DOFS.items()}


def mooring_added_mass(database) -> np.ndarray:
    """The added mass (6, 6) the mooring springs are tuned on: A_inf of the database, else its last row."""
    if database.added_mass_inf is not None:
        return np.asarray(database.added_mass_inf, float)
    return np.asarray(database.added_mass[-1], float)


def external_matrices(database, config: ShipConfig) -> tuple[np.ndarray, np.ndarray]:
    """B_ext (6, 6) (mooring damping and linear viscous roll damping) and K_moor (6, 6) (module docstring)."""
    _require_coefficients(database)
    m = np.asarray(database.mass_matrix, float) + mooring_added_mass(database)
    omega_m = 2.0 * math.pi / config.mooring_period_s
    b_ext, k_moor = np.zeros((6, 6)), np.zeros((6, 6))
    for i in MOORED_DOFS:
        k_moor[i, i] = m[i, i] * omega_m**2
        b_ext[i, i] = 2.0 * config.mooring_damping_ratio * math.sqrt(k_moor[i, i] * m[i, i])
    if config.viscous_roll_damping_ratio > 0.0:
        w_roll = natural_frequency(database, 3)
        a44 = float(interpolate_coefficients(database, [w_roll])[0][0, 3, 3])
        c44 = float(database.hydrostatic_stiffness[3, 3])
        b_ext[3, 3] = 2.0 * config.viscous_roll_damping_ratio * math.sqrt(c44 * (database.mass_matrix[3, 3] + a44))
    return b_ext, k_moor


def response(database, omega_rad_s: ArrayLike, heading_rad: ArrayLike, config: ShipConfig | None = None,
             paired: bool = False) -> np.ndarray:
    """Motion RAOs H [m/m, rad/m] of the CG (module docstring).

    ``heading_rad`` a scalar: (W, 6); an array: (W, H, 6) on the grid omega x heading, or (W, 6) at the pairs
    (omega_j, heading_j) with ``paired``. ``config``: mooring and viscous roll damping (default ``ShipConfig()``).
    """
    _require_coefficients(database)
    cfg = ShipConfig() if config is None else config
    w = np.asarray(omega_rad_s, float).reshape(-1)
    beta = np.asarray(heading_rad, float)
    scalar = beta.ndim == 0
    if paired:
        beta = beta.reshape(-1)
        if beta.shape != w.shape:
            raise ValueError("paired: omega_rad_s and heading_rad must have the same length")
        x = database.at_headings(database.excitation, w, beta)[:, None, :]  # (W, 1, 6)
    else:
        beta = beta.reshape(-1)
        x = database.at_headings(database.excitation, np.repeat(w, beta.size), np.tile(beta, w.size))
        x = x.reshape(w.size, beta.size, 6)
    a, b = interpolate_coefficients(database, w)
    b_ext, k_moor = external_matrices(database, cfg)
    z = (-(w**2)[:, None, None] * (np.asarray(database.mass_matrix) + a) + 1j * w[:, None, None] * (b + b_ext)
         + np.asarray(database.hydrostatic_stiffness) + k_moor)
    h = np.linalg.solve(z[:, None, :, :], x[..., None])[..., 0]  # (W, H, 6)
    return h[:, 0, :] if (paired or scalar) else h
