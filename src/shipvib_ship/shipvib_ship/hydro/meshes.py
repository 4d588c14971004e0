"""Hull meshes for the BEM solver: the seed's wetted box and a parametric displacement hull.

Both meshes are in the project's mesh frame: x forward, y to port, z up, the still waterline at z = 0,
and the origin above the centre of buoyancy on the centre plane (x = y = 0), where the vessels put their
centre of gravity. Only the wetted surface is meshed (z <= 0). Each mesh is built as one quarter
(aft, port) and reflected twice with Capytaine's ``ReflectionSymmetricMesh`` (about the centre plane
xOz and about midships yOz): Capytaine then solves four problems of a quarter of the size, about four
times faster, and the port-starboard symmetry of the coefficients holds to round-off.

Each hull comes with a *lid*: a panelled waterplane inside the hull, which removes the irregular frequencies
of the boundary integral equation (the resonances of the interior problem; Lee & Sclavounos 1989,
*J. Fluid Mech.* 207; Capytaine's ``lid_mesh``). For the seed box the first irregular frequency without it is
sqrt(pi g p / tanh(pi T p)) with p = sqrt(1/L^2 + 1/B^2) (Capytaine's ``first_irregular_frequency_estimate``)
= 2.9 rad/s, inside the frequency grid. A lid at depth d moves it to sqrt(pi g p / tanh(pi p d)).

**Where the lid is** (``lid_depth``): at z = -d with d = 0.9 artanh(pi g p / omega_max^2) / (pi p), the deepest
lid whose first irregular frequency is still above omega_max = 4 rad/s, clear of the grid's top 2.8 rad/s (Capytaine's
``lowest_lid_position``, with its 10 % margin: d = 0.555 m for both vessels, irregular frequency 4.2 rad/s), and
the hull has a row of vertices at z = -d, so the lid meets the hull on panel edges. Measured on the seed box
(radiation at 2.5..4 rad/s, resolution 60 and 80; docs/hydrodynamics.md "Hydrodynamic databases"):

- a lid *at* z = 0 (the previous meshes) leaves a smeared resonance: A33 rises to 1.14 A_inf at 3.1 rad/s and
  B33, B55 turn negative from 2.95 rad/s at resolution 60 (3.1 rad/s at 80);
- a lid just *below* it (z = -0.01 or -0.1 m) does not remove it: its free-surface images are 2 d from it, far
  closer than a panel's size, and Capytaine's panel integration of the wave term (exact only for panels
  on z = 0) is wrong there: B33 -2.5e7 kg/s and A33 = -1.3 A_inf at 3.0 rad/s (resolution 80, z = -0.01 m);
- a lid crossing the hull's panels at their collocation points (z = -0.30 m on the box at resolution 60)
  shifts A_inf by 3 % (surge 15 %): near-singular lid-hull interactions;
- the lid at z = -d on a row of hull vertices gives B positive semi-definite to 3.5 rad/s at resolution 60,
  A_inf unchanged (within 0.3 %), and solves faster (no free-surface panels: half the time per frequency).

**Box** (``box_hull_mesh``): the rectangular box L x B x T of the waterplane model (hull.py), panels
of about L / ``resolution`` on the bottom, at least ``MIN_PANELS_ACROSS_BOX`` across the beam, and down the
draft at least one panel above the lid's row (z = -d) and one below it.

**Displacement hull** (``vessel_hull_mesh``): a hull form of documented offsets, symmetric fore and aft
(so its centre of buoyancy is at midships; a real cargo ship's LCB is 1-2 % of L forward of it, left out).
With xi = 2 x / L in [-1, 1] and the height above the keel z' = z + T:

- sectional shape (midship section): flat bottom of half-width B/2 - r, a circular bilge of radius r,
  vertical sides up to the waterline; its coefficient C_M = 1 - (4 - pi) r^2 / (2 B T)
  (two corners r x r minus two quarter circles);
- waterline and every section scaled in y by the fullness function
  f(xi) = 1 for |xi| <= p (parallel midbody, a fraction p of L), and
  f(xi) = 1 - ((|xi| - p) / (1 - p))^n beyond it (entrance and run, a wedge-like stem of half-angle
  atan(n B / ((1 - p) L)) at the waterline);
  so y(x, z) = f(2 x / L) y_M(z), with y_M the midship half-breadth;
- prismatic coefficient C_P = p + (1 - p) n / (n + 1) (the mean of f), block coefficient
  C_B = C_M C_P: given C_B, r and p, ``fullness_exponent`` solves n = q / (1 - q) with
  q = (C_B / C_M - p) / (1 - p).

The displaced volume is C_B L B T exactly for the continuous form; the panelled one is smaller by the
chords' deficit (0.24 % at the default resolution), and ``vessels.py`` takes the mass from the mesh.
Left out: sheer, flare, bulbous bow, transom stern, skeg and rudder, bilge keels (their viscous roll
damping is the ``viscous_roll_damping_ratio`` of the models).
"""

from __future__ import annotations

import math

import numpy as np

from shipvib_common.constants import STANDARD_GRAVITY_M_S2
from shipvib_common.errors import ConfigError

#: Default panels along the length (the convergence study in docs/hydrodynamics.md).
DEFAULT_BOX_RESOLUTION = 60
DEFAULT_VESSEL_RESOLUTION = 60
#: The frequency the lid must clear [rad/s]: above the grid's top (bem.DEFAULT_OMEGA_RAD_S ends at 2.8 rad/s).
LID_OMEGA_MAX_RAD_S = 4.0
#: Fewest panels across the box's beam: Capytaine integrates the waterplane's second moment (C44) with one
#: point per panel, whose relative error is -1 / N^2 for N panels across (12: -0.7 %).
MIN_PANELS_ACROSS_BOX = 12


def _check_positive(name: str, value: float) -> float:
    value = float(value)
    if not (math.isfinite(value) and value > 0.0):
        raise ConfigError(f"{name} must be finite and > 0, got {value!r}")
    return value


def _check_resolution(resolution: int) -> int:
    if int(resolution) != resolution or not 4 <= resolution <= 400:
        raise ConfigError(f"resolution must be an integer in [4, 400] (panels along the length), got {resolution!r}")
    return int(resolution)


def lid_depth(length: float, beam: float, omega_max: float = LID_OMEGA_MAX_RAD_S,
              g: float = STANDARD_GRAVITY_M_S2) -> float:
    """Depth d [m] of the lid: 0.9 artanh(pi g p / omega_max^2) / (pi p), p = sqrt(1/L^2 + 1/B^2) (module docstring).

    The interior box L x B under a lid at depth d has its first irregular frequency at
    sqrt(pi g p / tanh(pi p d)) (Capytaine's estimate); this d puts it above omega_max with a 10 % margin on d.
    """
    length, beam = _check_positive("length", length), _check_positive("beam", beam)
    omega_max = _check_positive("omega_max", omega_max)
    p = math.hypot(1.0 / length, 1.0 / beam)
    x = math.pi * g * p / omega_max**2
    if x >= 1.0:
        raise ConfigError(f"omega_max must be > sqrt(pi g p) = {math.sqrt(math.pi * g * p):.3g} rad/s for a lid "
                          f"below the waterline (L {length:g} m, B {beam:g} m), got {omega_max!r}")
    return 0.9 * math.atanh(x) / (math.pi * p)


def _rows(bottom: float, top: float, step: float) -> np.ndarray:
    """Evenly spaced z from bottom to top, about ``step`` apart (at least one interval)."""
    return np.linspace(bottom, top, max(1, int(math.ceil((top - bottom) / step - 1e-9))) + 1)


def _even(n: float) -> int:
    """The smallest even integer >= n (and >= 2): a reflected mesh needs an even count across its plane."""
    k = max(2, int(math.ceil(n - 1e-9)))
    return k + (k % 2)


def _mesh_from_grid(points: np.ndarray, name: str):
    """A Capytaine Mesh of the quads of a structured (I, J, 3) grid, merging coincident vertices.

    Quads with two coincident vertices (at a stem or on the keel line) become triangles; faces with fewer
    than three distinct vertices are dropped.
    """
    from capytaine.meshes.meshes import Mesh

    ni, nj, _ = points.shape
    flat = points.reshape(-1, 3)
    key = np.round(flat, 9)
    unique, index = np.unique(key, axis=0, return_inverse=True)
    index = index.reshape(ni, nj)
    faces = []
    for i in range(ni - 1):
        for j in range(nj - 1):
            quad = [index[i, j], index[i + 1, j], index[i + 1, j + 1], index[i, j + 1]]
            distinct = [v for k, v in enumerate(quad) if v not in quad[:k]]
            if len(distinct) == 4:
                faces.append(quad)
            elif len(distinct) == 3:
                faces.append(distinct)
    return Mesh(unique, faces, name=name, auto_clean=False, auto_check=False)


def _symmetric(quarter, name: str):
    """Reflect an aft-port quarter about midships (yOz) and the centre plane (xOz)."""
    from capytaine.meshes.symmetric_meshes import ReflectionSymmetricMesh

    half = ReflectionSymmetricMesh(quarter, plane="yOz", name=f"half_of_{name}")
    return ReflectionSymmetricMesh(half, plane="xOz", name=name)


def box_hull_mesh(length: float, beam: float, draft: float, *, resolution: int = DEFAULT_BOX_RESOLUTION,
                  lid: bool = True, name: str = "box"):
    """The wetted surface of a box L x B x T, waterline at z = 0, centred on x = y = 0.

    Parameters
    ----------
    length, beam, draft : float
        L, B, T [m].
    resolution : int
        Panels along the length (even); panels across the beam and the draft follow at about the same
        size (an even number across, at least two down the draft).
    lid : bool
        Also return a lid at z = -``lid_depth`` (irregular-frequency removal); the sides have a row of
        vertices there.
    name : str
        The mesh's name.

    Returns
    -------
    (mesh, lid_mesh)
        Capytaine meshes (``ReflectionSymmetricMesh``); lid_mesh is None without a lid.
    """
    length, beam, draft = (_check_positive(n, v) for n, v in (("length", length), ("beam", beam), ("draft", draft)))
    n = _check_resolution(resolution)
    d = lid_depth(length, beam)
    if d >= draft:
        raise ConfigError(f"draft must be > the lid's depth {d:.3g} m (meshes.lid_depth), got {draft!r}")
    nx = _even(n)
    dx = length / nx
    ny = max(_even(beam / dx), MIN_PANELS_ACROSS_BOX)
    hx, hy = nx // 2, ny // 2
    x = np.linspace(-length / 2, 0.0, hx + 1)
    y = np.linspace(0.0, beam / 2, hy + 1)
    z = np.concatenate([_rows(-draft, -d, dx), _rows(-d, 0.0, dx)[1:]])
    parts = []
    # bottom (z = -T), port side (y = B/2), aft end (x = -L/2) of the aft-port quarter
    xx, yy = np.meshgrid(x, y, indexing="ij")
    parts.append(np.stack([xx, yy, np.full_like(xx, -draft)], axis=-1))
    xx, zz = np.meshgrid(x, z, indexing="ij")
    parts.append(np.stack([xx, np.full_like(xx, beam / 2), zz], axis=-1))
    yy, zz = np.meshgrid(y, z, indexing="ij")
    parts.append(np.stack([np.full_like(yy, -length / 2), yy, zz], axis=-1))
    quarter = _join([_mesh_from_grid(p, f"{name}_part") for p in parts], f"quarter_of_{name}")
    quarter = _outward_by_face(quarter, np.array([-length / 4, beam / 4, -draft / 2]))
    mesh = _symmetric(quarter, name)
    lid_mesh = None
    if lid:
        xx, yy = np.meshgrid(x, y, indexing="ij")
        # (y, x) grid order: the lid's normals point down, as Capytaine wants them
        lid_grid = np.stack([xx, yy, np.full_like(xx, -d)], axis=-1).transpose(1, 0, 2)
        lid_quarter = _mesh_from_grid(lid_grid, f"quarter_of_lid_{name}")
        lid_mesh = _symmetric(lid_quarter, f"lid_{name}")
    return mesh, lid_mesh


def _join(meshes: list, name: str):
    """One Mesh of several (vertices concatenated, faces re-indexed)."""
    from capytaine.meshes.meshes import Mesh

    vertices, faces, offset = [], [], 0
    for m in meshes:
        vertices.append(m.vertices)
        faces.extend([[v + offset for v in f] for f in m._faces])
        offset += m.vertices.shape[0]
    return Mesh(np.concatenate(vertices), faces, name=name, auto_clean=False, auto_check=False)


def _outward_by_face(mesh, centre: np.ndarray):
    """Flip each face whose normal points towards ``centre`` (inside a convex hull): normals into the fluid."""
    from capytaine.meshes.meshes import Mesh

    outward = np.sum((mesh.faces_centers - centre) * mesh.faces_normals, axis=1)
    faces = [list(f) if o > 0 else list(f)[::-1] for f, o in zip(mesh._faces, outward, strict=True)]
    return Mesh(mesh.vertices, faces, name=mesh.name, auto_clean=False, auto_check=False)


def midship_coefficient(beam: float, draft: float, bilge_radius: float) -> float:
    """C_M of a section with a flat bottom, vertical sides and bilge radius r: 1 - (4 - pi) r^2 / (2 B T)."""
    return 1.0 - (4.0 - math.pi) * bilge_radius**2 / (2.0 * beam * draft)


def fullness_exponent(block_coefficient: float, midship_coefficient_: float, parallel_midbody: float) -> float:
    """The exponent n of f(xi) for a block coefficient: C_P = C_B / C_M = p + (1 - p) n / (n + 1)."""
    cp = block_coefficient / midship_coefficient_
    q = (cp - parallel_midbody) / (1.0 - parallel_midbody)
    if not 0.05 < q < 0.95:
        raise ConfigError(f"block_coefficient must give a prismatic coefficient C_B / C_M in ({parallel_midbody:.3g} + "
                          f"(1 - p) 0.05, 0.95) with parallel_midbody p = {parallel_midbody:.3g}, got C_B = "
                          f"{block_coefficient!r} (C_P = {cp:.3g})")
    return q / (1.0 - q)


def fullness(xi: np.ndarray, parallel_midbody: float, exponent: float) -> np.ndarray:
    """f(xi) = 1 on the parallel midbody |xi| <= p, 1 - ((|xi| - p) / (1 - p))^n beyond it."""
    u = np.clip((np.abs(xi) - parallel_midbody) / (1.0 - parallel_midbody), 0.0, 1.0)
    return 1.0 - u**exponent


def vessel_hull_mesh(length: float, beam: float, draft: float, *, block_coefficient: float = 0.70,
                     bilge_radius: float = 2.0, parallel_midbody: float = 0.25,
                     resolution: int = DEFAULT_VESSEL_RESOLUTION, lid: bool = True, name: str = "vessel"):
    """The wetted surface of the parametric displacement hull (module docstring), waterline at z = 0.

    Parameters
    ----------
    length, beam, draft : float
        Lpp, B, T [m].
    block_coefficient : float
        C_B = V / (L B T) of the continuous form.
    bilge_radius : float
        r [m], in (0, min(B/2, T)).
    parallel_midbody : float
        p, the fraction of L with the midship section, in [0, 0.8].
    resolution : int
        Panels along the length; around the girth at about the same size (at least 3 on the bilge).
    lid : bool
        Also return a lid at z = -``lid_depth`` (irregular-frequency removal; the sides are vertical there);
        the sides have a row of vertices at that depth.
    name : str
        The mesh's name.

    Returns
    -------
    (mesh, lid_mesh)
        Capytaine meshes (``ReflectionSymmetricMesh``); lid_mesh is None without a lid.
    """
    length, beam, draft = (_check_positive(n, v) for n, v in (("length", length), ("beam", beam), ("draft", draft)))
    r = _check_positive("bilge_radius", bilge_radius)
    d = lid_depth(length, beam)
    if draft - r <= d:
        raise ConfigError(f"bilge_radius must be < T - {d:.3g} m (the lid's depth, meshes.lid_depth) = "
                          f"{draft - d:.3g} m, got {bilge_radius!r}")
    if r >= min(beam / 2, draft):
        raise ConfigError(f"bilge_radius must be < min(B/2, T) = {min(beam / 2, draft):g} m, got {bilge_radius!r}")
    if not 0.0 <= parallel_midbody <= 0.8:
        raise ConfigError(f"parallel_midbody must be in [0, 0.8], got {parallel_midbody!r}")
    n = _check_resolution(resolution)
    exponent = fullness_exponent(block_coefficient, midship_coefficient(beam, draft, r), parallel_midbody)

    nx = _even(n)
    dx = length / nx
    # midship section, from the keel on the centre line round the bilge to the waterline
    flat, arc, side = beam / 2 - r, 0.5 * math.pi * r, draft - r
    n_flat = max(1, int(round(flat / dx)))
    n_arc = max(3, int(round(arc / dx)))
    y_sec = [np.linspace(0.0, flat, n_flat + 1)]
    z_sec = [np.full(n_flat + 1, -draft)]
    theta = np.linspace(0.0, 0.5 * math.pi, n_arc + 1)[1:]
    y_sec.append(flat + r * np.sin(theta))
    z_sec.append(-draft + r - r * np.cos(theta))
    z_side = np.concatenate([_rows(-side, -d, dx), _rows(-d, 0.0, dx)[1:]])[1:]  # a row at the lid's depth
    y_sec.append(np.full(z_side.size, beam / 2))
    z_sec.append(z_side)
    y_mid, z_mid = np.concatenate(y_sec), np.concatenate(z_sec)

    # stations: denser towards the stem, where f changes fastest (cosine spacing over the entrance/run)
    hx = nx // 2
    n_body = max(1, int(round(hx * parallel_midbody)))
    n_end = hx - n_body
    s = 0.5 * (1.0 - np.cos(np.linspace(0.0, math.pi, n_end + 1)))  # 0..1
    xi_end = -1.0 + (1.0 - parallel_midbody) * s  # -1 .. -p
    xi_body = np.linspace(-parallel_midbody, 0.0, n_body + 1)[1:]
    xi = np.concatenate([xi_end, xi_body]) if parallel_midbody > 0 else np.linspace(-1.0, 0.0, hx + 1)
    f = fullness(xi, parallel_midbody, exponent)
    x = 0.5 * length * xi
    grid = np.stack([np.broadcast_to(x[:, None], (x.size, y_mid.size)), f[:, None] * y_mid[None, :],
                     np.broadcast_to(z_mid[None, :], (x.size, y_mid.size))], axis=-1)
    quarter = _mesh_from_grid(grid, f"quarter_of_{name}")
    # outward: away from the centre line at the same x, half the draft down (the sections are convex)
    centres = quarter.faces_centers
    inside = np.stack([centres[:, 0], np.zeros(len(centres)), np.full(len(centres), -0.5 * draft)], axis=1)
    outward = np.sum((centres - inside) * quarter.faces_normals, axis=1)
    from capytaine.meshes.meshes import Mesh
    faces = [list(fc) if o > 0 else list(fc)[::-1] for fc, o in zip(quarter._faces, outward, strict=True)]
    quarter = Mesh(quarter.vertices, faces, name=quarter.name, auto_clean=False, auto_check=False)
    mesh = _symmetric(quarter, name)
    lid_mesh = None
    if lid:
        ny = max(2, int(math.ceil(beam / 2 / dx)))
        eta = np.linspace(0.0, 1.0, ny + 1)
        lid_grid = np.stack([np.broadcast_to(x[:, None], (x.size, eta.size)), f[:, None] * (beam / 2) * eta[None, :],
                             np.full((x.size, eta.size), -d)], axis=-1)
        lid_grid = lid_grid.transpose(1, 0, 2)  # normals down
        lid_mesh = _symmetric(_mesh_from_grid(lid_grid, f"quarter_of_lid_{name}"), f"lid_{name}")
    return mesh, lid_mesh
