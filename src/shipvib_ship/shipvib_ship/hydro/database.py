"""One vessel's linear hydrodynamics in one loading condition: the form every model and reader shares.

Conventions (every reader converts to these; docs/hydrodynamics.md):

- **Frame**: the ship's body axes at its mean position, x forward, y to port, z up (REP 103 FLU).
  Forces and moments act at ``reference_point_m``, the centre of gravity, given in the hull's mesh
  frame (x, y from the mesh origin, z from the still waterline, up). Degrees of freedom in the order
  surge, sway, heave, roll, pitch, yaw [m, m, m, rad, rad, rad].
- **Headings**: ``heading_rad`` is the direction the waves travel, relative to the bow, CCW
  (0 = following seas, pi/2 = beam seas travelling to port, pi = head seas), as the project's
  ``direction_rad`` and Capytaine's ``wave_direction``.
- **Time and phase**: e^{+i omega t}. For an incident wave whose crest passes the reference point's
  (x, y) as eta(t) = a cos(omega t + eps), a complex amplitude Z per metre of wave amplitude means
  z(t) = Re(Z a e^{i (omega t + eps)}): the phase of Z is a lead over the wave crest at the CG.
  (Capytaine's own outputs use e^{-i omega t}: its complex values are conjugated on reading; WAMIT's
  use e^{+i omega t}, as here, and are not.)
- **Matrices**: A[i, j], B[i, j], C[i, j] and M[i, j] are the force or moment i due to the motion j.
- **Normalisation**: per metre of wave amplitude; forces [N/m], moments [N m/m], responses [m/m]
  and [rad/m]. Added mass and damping dimensional: A [kg, kg m, kg m^2], B [kg/s, kg m/s, kg m^2/s].
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from shipvib_common.constants import STANDARD_GRAVITY_M_S2
from shipvib_common.errors import ConfigError

#: Degrees of freedom, in the order of every 6-vector and 6 x 6 matrix here.
DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")
#: Degrees of freedom that change sign under the port-starboard mirror y -> -y.
ANTISYMMETRIC_DOFS = (1, 3, 5)


@dataclass(frozen=True)
class HydroDatabase:
    """Frequency-domain coefficients of one rigid hull (all SI; conventions in the module docstring).

    Attributes
    ----------
    name : str
        The vessel or file it describes.
    omega_rad_s : ndarray (W,)
        Wave frequencies, strictly increasing, > 0.
    heading_rad : ndarray (H,)
        Wave headings, strictly increasing, within [-pi, 2 pi).
    added_mass, radiation_damping : ndarray (W, 6, 6) or None
        A(omega) and B(omega) (None for a plain RAO table).
    added_mass_inf : ndarray (6, 6) or None
        A at infinite frequency, when the source gives it.
    excitation : ndarray (W, H, 6) complex or None
        Froude-Krylov + diffraction force per metre of wave amplitude.
    froude_krylov : ndarray (W, H, 6) complex or None
        Its Froude-Krylov part alone, when the source gives it.
    rao : ndarray (W, H, 6) complex or None
        Motion response per metre of wave amplitude, when the source gives it (an RAO table).
    hydrostatic_stiffness, mass_matrix : ndarray (6, 6) or None
        C and the rigid-body inertia M at the reference point.
    reference_point_m : ndarray (3,)
        The centre of gravity in the mesh frame [m] (z from the still waterline).
    displacement_m3 : float
        Displaced volume [m^3] (nan when unknown).
    rho_kg_m3, gravity_m_s2, depth_m : float
        Water density, gravity and depth (inf: deep water) of the computation.
    source : str
        What produced it (solver and version, mesh and panel count, or the file read).
    """

    name: str
    omega_rad_s: np.ndarray
    heading_rad: np.ndarray
    added_mass: np.ndarray | None = None
    radiation_damping: np.ndarray | None = None
    added_mass_inf: np.ndarray | None = None
    excitation: np.ndarray | None = None
    froude_krylov: np.ndarray | None = None
    rao: np.ndarray | None = None
    hydrostatic_stiffness: np.ndarray | None = None
    mass_matrix: np.ndarray | None = None
    reference_point_m: np.ndarray = field(default_factory=lambda: np.zeros(3))
    displacement_m3: float = math.nan
    rho_kg_m3: float = 1025.0
    gravity_m_s2: float = STANDARD_GRAVITY_M_S2
    depth_m: float = math.inf
    source: str = ""

    def __post_init__(self) -> None:
        """Check shapes, finiteness and the grids; a bad database is a ConfigError naming the array."""
        w, h = np.asarray(self.omega_rad_s, float), np.asarray(self.heading_rad, float)
        if w.ndim != 1 or w.size < 1 or not np.all(np.isfinite(w)) or np.any(w <= 0) or np.any(np.diff(w) <= 0):
            raise ConfigError(f"{self.name}: omega_rad_s must be finite, > 0 and strictly increasing, got {w}")
        if h.ndim != 1 or h.size < 1 or np.any(np.diff(h) <= 0) or np.any(h < -math.pi) or np.any(h >= 2 * math.pi):
            raise ConfigError(f"{self.name}: heading_rad must be strictly increasing within [-pi, 2 pi), got {h}")
        shapes = {"added_mass": (w.size, 6, 6), "radiation_damping": (w.size, 6, 6), "added_mass_inf": (6, 6),
                  "excitation": (w.size, h.size, 6), "froude_krylov": (w.size, h.size, 6),
                  "rao": (w.size, h.size, 6), "hydrostatic_stiffness": (6, 6), "mass_matrix": (6, 6)}
        for name, shape in shapes.items():
            value = getattr(self, name)
            if value is None:
                continue
            if np.shape(value) != shape or not np.all(np.isfinite(value)):
                raise ConfigError(f"{self.name}: {name} must be {shape} finite values, got shape {np.shape(value)}")
        if (self.added_mass is None) != (self.radiation_damping is None):
            raise ConfigError(f"{self.name}: added_mass and radiation_damping come together")
        if self.excitation is None and self.rao is None:
            raise ConfigError(f"{self.name}: needs an excitation force or an RAO")

    @property
    def has_coefficients(self) -> bool:
        """Whether it holds what Cummins' equation needs (A, B, X, C and M)."""
        return all(v is not None for v in (self.added_mass, self.radiation_damping, self.excitation,
                                            self.hydrostatic_stiffness, self.mass_matrix))

    def covers_all_headings(self) -> bool:
        """Whether the heading grid spans a full turn (then it is interpolated periodically).

        Three headings or more, the wrap-around gap no wider than the largest step inside the grid (so that no
        heading is further than one step from the grid).
        """
        h = np.asarray(self.heading_rad, float)
        if h.size < 3:
            return False
        wrap = h[0] + 2 * math.pi - h[-1]
        return wrap <= np.diff(h).max() * (1 + 1e-9)

    def mirrored_port_starboard(self) -> HydroDatabase:
        """A hull symmetric about its centre plane computed on headings in [0, pi]: add -beta for each beta.

        Under y -> -y the heading beta becomes -beta (2 pi - beta here); sway, roll and yaw change sign
        (``ANTISYMMETRIC_DOFS``); surge, heave and pitch do not. Radiation coefficients are unchanged.
        """
        h = np.asarray(self.heading_rad, float)
        if h[0] < 0 or h[-1] > math.pi + 1e-12:
            raise ConfigError(f"{self.name}: mirroring needs headings within [0, pi], got {h}")
        sign = np.ones(6)
        sign[list(ANTISYMMETRIC_DOFS)] = -1.0
        new = [i for i in range(h.size) if 1e-9 < h[i] < math.pi - 1e-9]  # 0 and pi are their own mirror
        headings = np.concatenate([h, 2 * math.pi - h[new][::-1]])

        def mirror(values: np.ndarray | None) -> np.ndarray | None:
            if values is None:
                return None
            return np.concatenate([values, values[:, new[::-1], :] * sign], axis=1)

        from dataclasses import replace
        return replace(self, heading_rad=headings, excitation=mirror(self.excitation),
                       froude_krylov=mirror(self.froude_krylov), rao=mirror(self.rao))

    def heading_tolerance_rad(self) -> float:
        """How far outside a grid that is not a full turn a heading may lie and take the nearest end's values.

        Half the grid's largest step (7.5 degrees for a single heading), the distance to the nearest grid
        heading inside the grid: a wave further from every heading the database knows is refused
        (``at_headings``), not loaded as the nearest one.
        """
        steps = np.diff(np.asarray(self.heading_rad, float))
        return 0.5 * float(steps.max()) if steps.size else math.radians(7.5)

    def at_headings(self, values: np.ndarray, omega_rad_s: np.ndarray, heading_rad: np.ndarray) -> np.ndarray:
        """Interpolate a (W, H, 6) complex table at each (omega_j, heading_j) pair: (K, 6) complex.

        Linear in omega (real and imaginary parts) and in heading: periodic over a full turn
        (``covers_all_headings``); otherwise each heading is first wrapped into the turn that starts at the
        grid's first heading, and one within ``heading_tolerance_rad`` of the grid's ends takes the nearest
        end's values, one further is a ConfigError naming it. Frequencies below the grid take its lowest row,
        above it zero (the caller reports the wave energy outside the grid).
        """
        w_grid = np.asarray(self.omega_rad_s, float)
        h_grid = np.asarray(self.heading_rad, float)
        w = np.asarray(omega_rad_s, float).reshape(-1)
        beta = np.asarray(heading_rad, float).reshape(-1)
        if w.shape != beta.shape:
            raise ValueError("omega_rad_s and heading_rad must have the same length")
        table = np.asarray(values)
        b = h_grid[0] + np.mod(beta - h_grid[0], 2 * math.pi)  # in [h0, h0 + 2 pi)
        if self.covers_all_headings():
            grid = np.concatenate([h_grid, [h_grid[0] + 2 * math.pi]])
            table = np.concatenate([table, table[:, :1, :]], axis=1)
        else:
            grid = h_grid
            tol = self.heading_tolerance_rad()
            below = h_grid[0] + 2 * math.pi - b  # how far below the first heading (going round)
            b = np.where(b > h_grid[-1] + tol, np.where(below <= tol, h_grid[0], b), np.minimum(b, h_grid[-1]))
            outside = b > h_grid[-1] + tol
            if np.any(outside):
                bad = math.degrees(float(beta[outside][0]))
                covered = f"{math.degrees(h_grid[0]):g}..{math.degrees(h_grid[-1]):g} deg"
                raise ConfigError(f"{self.name}: a wave component travels at {bad:g} deg from the bow, more than "
                                  f"{math.degrees(tol):g} deg outside the database's headings {covered}")
        # each component's own heading, then its own frequency (clamped to the grid)
        by_heading = interpolate(grid, table, b, axis=1)  # (W, K, 6): each component's own heading
        lo, hi, f = bracket(w_grid, w)  # then each its own frequency
        columns = np.arange(w.size)
        out = (1 - f)[:, None] * by_heading[lo, columns, :] + f[:, None] * by_heading[hi, columns, :]
        out[w > w_grid[-1] * (1 + 1e-12)] = 0.0
        return out


def bracket(grid: np.ndarray, x: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Linear interpolation on an increasing ``grid`` at each x, clamped to its ends: indices lo, hi and weight f.

    The value at x is (1 - f) table[lo] + f table[hi]; a one-point grid gives lo = hi = 0.
    """
    g = np.asarray(grid, float)
    xc = np.clip(np.asarray(x, float).reshape(-1), g[0], g[-1])
    if g.size == 1:
        zero = np.zeros(xc.size, int)
        return zero, zero, np.zeros(xc.size)
    lo = np.clip(np.searchsorted(g, xc) - 1, 0, g.size - 2)
    return lo, lo + 1, (xc - g[lo]) / (g[lo + 1] - g[lo])


def interpolate(grid: np.ndarray, table: np.ndarray, x: ArrayLike, axis: int = 0) -> np.ndarray:
    """``table`` interpolated linearly along ``axis`` (on ``grid``, clamped) at each x: that axis becomes len(x)."""
    lo, hi, f = bracket(grid, x)
    moved = np.moveaxis(np.asarray(table), axis, 0)
    f = f.reshape((-1,) + (1,) * (moved.ndim - 1))
    return np.moveaxis((1 - f) * moved[lo] + f * moved[hi], 0, axis)
