"""The radiation memory of Cummins' equation: the retardation function K(t), A_inf, and a state-space fit of K.

Cummins (1962) writes the radiation force of a body moving with velocity x_dot(t) as

    F_rad(t) = -A_inf x_dd(t) - mu(t),    mu(t) = int_0^t K(t - tau) x_dot(tau) d tau,

and Ogilvie (1964) relates the memory kernel to the frequency-domain coefficients:

    K(t) = (2/pi) int_0^inf B(omega) cos(omega t) d omega,                         (Ogilvie 1964)
    A(omega) = A_inf - (1/omega) int_0^inf K(t) sin(omega t) dt,                   (Ogilvie 1964)
    K(i omega) = int_0^inf K(t) e^{-i omega t} dt = B(omega) + i omega (A(omega) - A_inf).

**K(t)** (``retardation_function``): the tabulated B(omega) is taken piecewise linear between the grid points,
from B(0) = 0 (deep water: a body oscillating infinitely slowly radiates no wave) to the grid's first point, and
the cosine transform of each linear piece is integrated exactly (a Filon-type rule: no aliasing however long t).
The **high-frequency tail** beyond the last grid frequency omega_N is B(omega) = B(omega_N) (omega_N / omega)^2,
the decay of a strictly proper K(s) of relative degree one (Perez & Fossen 2008; K(s) -> K(0+)/s by the
initial-value theorem), integrated in closed form with the sine integral:
int_a^inf cos(w t)/w^2 dw = cos(a t)/a - t (pi/2 - Si(a t)).
Without it, the truncation at omega_N would leave a ripple B(omega_N) sin(omega_N t)/(pi t) in K(t).

**Band** (``valid_band``): only the leading grid frequencies on which B(omega) is physical (the 6 x 6 matrix
positive semi-definite to 1 % of its diagonal peaks), less 10 % in frequency, are used: an under-resolved mesh
or an irregular frequency makes B negative near the top of a grid, and a K(t) built on it would be wrong at
every t. The tail starts at the band's top.

**A_inf** (``recovered_added_mass_inf``): Ogilvie's second relation solved for A_inf at every frequency of the
band, the sine transform of K over [0, t_max] by the trapezoidal rule on a step of 1/40 of the band's shortest
period; the estimate is the median over the band (the 10-90 % spread across frequencies is reported: it
measures how consistent A(omega) and B(omega) are, as causality requires, Kramers-Kronig). The model uses this
recovered A_inf, consistent with the K(t) it is built from; the database's own A_inf is kept for comparison.

**State space** (``fit_kernel``): each coupled K_ij(t), sampled on [0, 60 s] with a step pi/(4 omega_max),
is realised by the Hankel-SVD method (Kung 1978; as WEC-Sim's radiation state space, Kristiansen, Hjulstad &
Egeland 2005, "State-space representation of radiation forces in time-domain vessel models", Ocean Eng. 32):
the sampled kernel is the impulse response of a discrete system, K(k dt) = c A_d^k b; the Hankel matrix
H_ij = K((i + j) dt) is factored by SVD and truncated (a balanced realisation), the continuous poles are
log(eig A_d)/dt. Modes at the Nyquist frequency are dropped and unstable poles reflected into the left
half-plane: stable by construction. The order is the smallest <= ``MAX_ORDER`` whose normalised RMS error
||K_fit(t) - K(t)|| / ||K(t)|| is below ``FIT_TOLERANCE``. Its frequency-domain error against
K(i omega) = B + i omega (A - A_inf) on the band is reported too: it adds the data's own inconsistency
(the A_inf scatter) to the fit's. Passivity (Re K(i omega) positive semi-definite) is checked on a dense grid
and reported, not enforced. The realisation is the real modal form, one 2 x 2 block per complex pair. Each
unordered pair (i, j) is fitted once, on (K_ij + K_ji)/2, and used for both (the radiation matrices are
symmetric); pairs the database does not couple (|K_ij| below ``COUPLING_THRESHOLD`` of sqrt(|K_ii| |K_jj|),
e.g. heave-roll of a hull symmetric about its centre plane) have no states.

Left out: forward speed (no encounter-frequency shift, no speed-dependent A_inf), finite-depth K(0) != 0 terms
(B(0) = 0 is assumed, right in deep water; in finite depth B(0) is small but not zero).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import ArrayLike
from scipy.special import sici

from shipvib_common.errors import ConfigError

#: Highest fit order (number of states) per DOF pair.
MAX_ORDER = 12
#: Normalised RMS error of K(t) at which the order search stops.
FIT_TOLERANCE = 0.01
#: Length of K(t) fitted [s] (radiation kernels of ships have decayed well before).
KERNEL_FIT_DURATION_S = 60.0
#: A pair (i, j) is coupled when max |K_ij| > this fraction of sqrt(max |K_ii| max |K_jj|).
COUPLING_THRESHOLD = 1e-6


# ------------------------------------------------------------------------------------------ K(t) and A_inf


def retardation_function(omega_rad_s: ArrayLike, damping: ArrayLike, t_s: ArrayLike, tail: bool = True) -> np.ndarray:
    """K(t) = (2/pi) int_0^inf B(omega) cos(omega t) d omega for tabulated B: shape (T, ...) for B (W, ...).

    B is piecewise linear from B(0) = 0 through the grid, each piece's cosine transform exact; beyond the grid
    (``tail``) B(omega_N) (omega_N/omega)^2 in closed form (module docstring).
    """
    w = np.concatenate([[0.0], np.asarray(omega_rad_s, float)])
    b = np.asarray(damping, float)
    b = np.concatenate([np.zeros((1,) + b.shape[1:]), b], axis=0)  # (W + 1, ...)
    t = np.asarray(t_s, float).reshape(-1)
    slope = np.diff(b, axis=0) / np.diff(w).reshape((-1,) + (1,) * (b.ndim - 1))  # (W, ...)
    out = np.empty((t.size,) + b.shape[1:])
    small = np.abs(t) * w[-1] < 1e-6
    if np.any(small):  # trapezoid: exact for piecewise linear B at t = 0
        out[small] = np.tensordot(np.diff(w), 0.5 * (b[1:] + b[:-1]), axes=(0, 0))
    tt = t[~small]
    if tt.size:
        # int_piece (b_k + s (w - w_k)) cos(w t) dw = [b sin(w t)/t]_k^{k+1} + s [cos(w t)/t^2]_k^{k+1};
        # the first terms telescope to b_N sin(w_N t)/t; cos differences as products of sines (no cancellation).
        mid = 0.5 * (w[1:] + w[:-1])
        half = 0.5 * np.diff(w)
        dcos = -2.0 * np.sin(np.outer(tt, mid)) * np.sin(np.outer(tt, half)) / (tt * tt)[:, None]  # (T', W)
        out[~small] = (np.multiply.outer(np.sin(w[-1] * tt) / tt, b[-1]) + np.tensordot(dcos, slope, axes=(1, 0)))
    if tail:
        a = w[-1]
        si = sici(a * t)[0]
        shape = np.cos(a * t) - a * t * (0.5 * math.pi - si)  # a [cos(a t)/a - t (pi/2 - Si(a t))]
        out += np.multiply.outer(a * shape, b[-1])
    return (2.0 / math.pi) * out


def kernel_time_grid(omega_rad_s: ArrayLike, t_max_s: float | None = None) -> np.ndarray:
    """Times [s] on which K(t) is sampled: step 1/40 of the shortest grid period, up to ``t_max_s``.

    Default t_max: 2 pi / (smallest grid step), the time over which the grid resolves K (at least 60 s).
    """
    w = np.asarray(omega_rad_s, float)
    dt = 2.0 * math.pi / w[-1] / 40.0
    if t_max_s is None:
        steps = np.diff(w)
        t_max_s = max(60.0, 2.0 * math.pi / (steps.min() if steps.size else w[0]))
    return np.arange(0.0, t_max_s + 0.5 * dt, dt)


def recovered_added_mass_inf(omega_rad_s: ArrayLike, added_mass: ArrayLike, damping: ArrayLike,
                             t_max_s: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """A_inf from Ogilvie's relation at every grid frequency: (median over the grid (6, 6), estimates (W, 6, 6)).

    A_inf(omega) = A(omega) + (1/omega) int_0^t_max K(t) sin(omega t) dt (Ogilvie 1964).
    """
    w = np.asarray(omega_rad_s, float)
    t = kernel_time_grid(w, t_max_s)
    k = retardation_function(w, damping, t)  # (T, 6, 6)
    weights = np.full(t.size, t[1] - t[0])
    weights[[0, -1]] *= 0.5  # trapezoid
    sin_wt = np.sin(np.outer(w, t)) * weights  # (W, T)
    estimates = np.asarray(added_mass, float) + np.tensordot(sin_wt, k, axes=(1, 0)) / w[:, None, None]
    return np.median(estimates, axis=0), estimates


# ------------------------------------------------------------------------------------------ state-space fit


@dataclass(frozen=True)
class KernelFit:
    """K_ij(s) ~ sum_m r_m / (s - p_m): poles in the left half-plane, complex ones with their conjugates.

    ``poles`` and ``residues`` list one member of each conjugate pair (Im p > 0) and each real pole, so the
    order (number of states) is 2 n_pairs + n_real.
    """

    i: int
    j: int
    poles: np.ndarray
    residues: np.ndarray
    error_frequency: float  # normalised RMS error of K(i omega) on the band, against B + i omega (A - A_inf)
    error_time: float = math.nan  # normalised RMS error of K(t) on the kernel time grid
    min_real_part: float = math.nan  # min over a dense grid of Re K_fit(i omega) / max |K_data| (< 0: not passive)

    @property
    def order(self) -> int:
        """Number of states."""
        return int(sum(2 if p.imag > 0 else 1 for p in self.poles))

    def transfer(self, omega_rad_s: ArrayLike) -> np.ndarray:
        """K_fit(i omega), complex, shape of omega."""
        s = 1j * np.asarray(omega_rad_s, float)[..., None]
        return np.sum(_pole_terms(s, self.poles, self.residues), axis=-1)

    def impulse(self, t_s: ArrayLike) -> np.ndarray:
        """K_fit(t), the impulse response (t >= 0), shape of t."""
        t = np.asarray(t_s, float)[..., None]
        terms = self.residues * np.exp(self.poles * t)
        return np.sum(np.where(self.poles.imag > 0, 2.0 * terms.real, terms.real), axis=-1)

    def realisation(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Real modal state space (A (n, n), b (n,), c (n,)): z_dot = A z + b u, y = c z, with y = K * u."""
        n = self.order
        a, b, c = np.zeros((n, n)), np.zeros(n), np.zeros(n)
        k = 0
        for p, r in zip(self.poles, self.residues, strict=True):
            if p.imag > 0:  # complex state x1 + i x2 with x_dot = p x + u, y = 2 Re(r x)
                a[k:k + 2, k:k + 2] = [[p.real, -p.imag], [p.imag, p.real]]
                b[k] = 1.0
                c[k:k + 2] = [2.0 * r.real, -2.0 * r.imag]
                k += 2
            else:
                a[k, k], b[k], c[k] = p.real, 1.0, r.real
                k += 1
        return a, b, c


def _pole_terms(s: np.ndarray, poles: np.ndarray, residues: np.ndarray) -> np.ndarray:
    """Each pole's contribution r/(s - p) (+ its conjugate for a complex pole), shape (..., n)."""
    direct = residues / (s - poles)
    mirror = np.conj(residues) / (s - np.conj(poles))
    return np.where(poles.imag > 0, direct + mirror, direct)


def hankel_svd(k_t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The Hankel matrix of K samples (n + 1 rows K[i : i + n], n = len/2) and the SVD of its first n rows."""
    n = k_t.size // 2
    hankel = np.lib.stride_tricks.sliding_window_view(k_t, n)[:n + 1]
    u, sv, vt = np.linalg.svd(hankel[:n], full_matrices=False)
    return hankel, u, sv, vt


def hankel_realisation(t_s: np.ndarray, k_t: np.ndarray, order: int,
                       svd: tuple | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Poles and residues of an ``order``-state realisation of K(t) sampled on a uniform grid (Kung 1978).

    K(k dt) = c A_d^k b are the Markov parameters of the sampled system: the Hankel matrix H_ij = K((i + j) dt)
    is factored by SVD, truncated to ``order`` singular values (a balanced realisation), A_d from the shifted
    Hankel matrix (S. Y. Kung, "A new identification and model reduction algorithm via singular value
    decomposition", 12th Asilomar Conf., 1978; WEC-Sim's radiation state space, Kristiansen et al. 2005).
    Continuous poles p = log(lambda)/dt; modes at the Nyquist frequency are dropped and unstable ones
    reflected into the left half-plane. Returns one pole of each conjugate pair (Im p > 0) and the real poles.
    """
    dt = float(t_s[1] - t_s[0])
    hankel, u, sv, vt = hankel_svd(k_t) if svd is None else svd
    n = u.shape[0]
    r = min(order, int(np.sum(sv > sv[0] * 1e-12)))
    root = np.sqrt(sv[:r])
    a_d = (u[:, :r] / root).T @ hankel[1:n + 1] @ (vt[:r].T / root)
    b, c = root * vt[:r, 0], u[0, :r] * root
    lam, vec = np.linalg.eig(a_d)
    residues = (c @ vec) * np.linalg.solve(vec, b.astype(complex))
    poles = np.log(lam.astype(complex)) / dt
    keep = (np.abs(np.angle(lam)) < 0.95 * math.pi) & ((poles.imag > 1e-12 / dt) | (np.abs(lam.imag) == 0.0))
    poles = np.where(poles.real > 0, -np.conj(poles), poles)  # |lambda| > 1: reflect
    poles, residues = poles[keep], residues[keep]
    real = poles.imag <= 1e-12 / dt
    return np.where(real, poles.real + 0j, poles), np.where(real, residues.real + 0j, residues)


def fit_kernel(t_s: ArrayLike, k_t: ArrayLike, i: int = 0, j: int = 0, tolerance: float = FIT_TOLERANCE,
               max_order: int = MAX_ORDER, order: int | None = None) -> KernelFit:
    """State-space fit of one K_ij(t) sampled on a uniform time grid (``hankel_realisation``).

    ``order`` fixes the number of singular values kept; otherwise the smallest order <= ``max_order`` whose
    normalised RMS error ||K_fit(t) - K(t)|| / ||K(t)|| on the grid is below ``tolerance`` (else the best).
    ``error_frequency`` is left to the caller (it needs A(omega) and A_inf).
    """
    t = np.asarray(t_s, float)
    k = np.asarray(k_t, float)
    norm = float(np.linalg.norm(k))
    if norm == 0.0:
        raise ValueError(f"K_{i}{j}(t) is zero: nothing to fit")
    best: KernelFit | None = None
    svd = hankel_svd(k)
    for n in [order] if order is not None else range(2, max_order + 1):
        poles, residues = hankel_realisation(t, k, n, svd)
        fit = KernelFit(i, j, poles, residues, math.nan)
        error = float(np.linalg.norm(fit.impulse(t) - k) / norm)
        if best is None or error < best.error_time:
            best = replace(fit, error_time=error)
        if error < tolerance:
            break
    return best


# ------------------------------------------------------------------------------------------ the whole memory


@dataclass(frozen=True)
class RadiationMemory:
    """The 6 x 6 radiation memory of one database: A_inf, the fitted pairs and their joint state space.

    mu = C z, z_dot = A z + B x_dot (``state_matrices``), with mu(s) ~ K_fit(s) x_dot(s).
    """

    a_inf: np.ndarray  # (6, 6) used by the model
    a_inf_database: np.ndarray | None  # (6, 6) the database's own, when it has one
    a_inf_recovered: np.ndarray  # (6, 6) from Ogilvie's relation
    a_inf_scatter: np.ndarray  # (6, 6) half the 10-90 % spread of the per-frequency estimates
    fits: dict = field(default_factory=dict)  # (i, j) with i <= j -> KernelFit
    omega_max_rad_s: float = math.inf  # top of the grid's band used (``valid_band``)

    @property
    def n_states(self) -> int:
        """Number of radiation states (a fitted off-diagonal pair counts twice: K_ij and K_ji)."""
        return sum(f.order * (1 if i == j else 2) for (i, j), f in self.fits.items())

    @property
    def fastest_pole_rad_s(self) -> float:
        """Largest |p| over all fitted poles [rad/s] (0 with no fits)."""
        return max((float(np.max(np.abs(f.poles))) for f in self.fits.values()), default=0.0)

    def state_matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """A (n, n), B (n, 6), C (6, n) of the whole memory: block diagonal, one block per K_ij."""
        blocks = []
        for (i, j), fit in sorted(self.fits.items()):
            a, b, c = fit.realisation()
            blocks.append((i, j, a, b, c))
            if i != j:
                blocks.append((j, i, a, b, c))
        n = sum(blk[2].shape[0] for blk in blocks)
        a_all, b_all, c_all = np.zeros((n, n)), np.zeros((n, 6)), np.zeros((6, n))
        k = 0
        for i, j, a, b, c in blocks:  # force i from the velocity of DOF j
            m = a.shape[0]
            a_all[k:k + m, k:k + m] = a
            b_all[k:k + m, j] = b
            c_all[i, k:k + m] = c
            k += m
        return a_all, b_all, c_all

    def transfer(self, omega_rad_s: ArrayLike) -> np.ndarray:
        """K_fit(i omega) as a (W, 6, 6) complex matrix (zero for uncoupled pairs)."""
        w = np.asarray(omega_rad_s, float).reshape(-1)
        out = np.zeros((w.size, 6, 6), complex)
        for (i, j), fit in self.fits.items():
            out[:, i, j] = out[:, j, i] = fit.transfer(w)
        return out

    def impulse(self, t_s: ArrayLike) -> np.ndarray:
        """K_fit(t) as a (T, 6, 6) matrix."""
        t = np.asarray(t_s, float).reshape(-1)
        out = np.zeros((t.size, 6, 6))
        for (i, j), fit in self.fits.items():
            out[:, i, j] = out[:, j, i] = fit.impulse(t)
        return out

    def table(self) -> str:
        """Markdown table of every fitted pair: order, frequency- and time-domain error, passivity margin."""
        lines = ["| pair | order | error K(i omega) | error K(t) | min Re K / max abs K |", "|---|---|---|---|---|"]
        for (i, j), f in sorted(self.fits.items()):
            lines.append(f"| {i + 1}{j + 1} | {f.order} | {100 * f.error_frequency:.2f} % | "
                         f"{100 * f.error_time:.2f} % | {f.min_real_part:+.1e} |")
        return "\n".join(lines)


def coupled_pairs(k: np.ndarray, threshold: float = COUPLING_THRESHOLD) -> list[tuple[int, int]]:
    """The pairs (i <= j) with max |K_ij| above ``threshold`` of sqrt(max |K_ii| max |K_jj|): k (W, 6, 6)."""
    peak = np.max(np.abs(k), axis=0)
    diag = np.diag(peak)
    return [(i, j) for i in range(6) for j in range(i, 6)
            if diag[i] * diag[j] > 0 and 0.5 * (peak[i, j] + peak[j, i]) > threshold * math.sqrt(diag[i] * diag[j])]


def valid_band(omega_rad_s: ArrayLike, damping: ArrayLike, tolerance: float = 0.01) -> int:
    """Number of leading grid frequencies on which B(omega) is physical (positive semi-definite).

    B scaled to a unit peak on its diagonal; the band ends before the first frequency with an eigenvalue below
    -``tolerance`` (an irregular frequency or an under-resolved mesh), less a margin of 10 % in frequency (the
    irregular frequency's resonance spreads below where the damping turns negative).
    """
    w = np.asarray(omega_rad_s, float)
    b = np.asarray(damping, float)
    b = 0.5 * (b + np.swapaxes(b, 1, 2))
    peak = np.max(np.abs(np.diagonal(b, axis1=1, axis2=2)), axis=0)
    scale = np.sqrt(np.where(peak > 0, peak, 1.0))
    eig = np.linalg.eigvalsh(b / np.outer(scale, scale))[:, 0]
    bad = np.nonzero(eig < -tolerance)[0]
    if bad.size == 0:
        return w.size
    return int(np.searchsorted(w, 0.9 * w[bad[0]], side="right"))


def radiation_memory(database, tolerance: float = FIT_TOLERANCE, max_order: int = MAX_ORDER,
                     use_database_a_inf: bool = False) -> RadiationMemory:
    """A_inf and the fitted K_ij of a database with added mass and damping (``HydroDatabase``).

    Only the ``valid_band`` of the grid is used. A_inf is Ogilvie's recovery (``use_database_a_inf``: the
    database's own instead, when it has one); K(t) from B(omega) is realised per coupled pair and its
    frequency-domain error measured against B + i omega (A - A_inf). The data are symmetrised, (X_ij + X_ji)/2.
    """
    if database.added_mass is None or database.radiation_damping is None:
        raise ConfigError(f"{database.name}: the radiation memory needs added_mass and radiation_damping")
    w_all = np.asarray(database.omega_rad_s, float)
    n = valid_band(w_all, database.radiation_damping)
    if n < 6:
        raise ConfigError(f"{database.name}: the radiation fit needs at least 6 frequencies with physical damping "
                          f"(B positive semi-definite), got {n}")
    w = w_all[:n]
    a = np.asarray(database.added_mass, float)[:n]
    b = np.asarray(database.radiation_damping, float)[:n]
    a, b = 0.5 * (a + np.swapaxes(a, 1, 2)), 0.5 * (b + np.swapaxes(b, 1, 2))
    recovered, estimates = recovered_added_mass_inf(w, a, b)
    lo, hi = np.percentile(estimates, [10, 90], axis=0)
    a_db = None if database.added_mass_inf is None else np.asarray(database.added_mass_inf, float)
    a_inf = (recovered if (a_db is None or not use_database_a_inf) else 0.5 * (a_db + a_db.T)).copy()
    k = b + 1j * w[:, None, None] * (a - a_inf)
    t = np.arange(0.0, KERNEL_FIT_DURATION_S, math.pi / (4.0 * w[-1]))  # Nyquist 4 omega_max
    k_t = retardation_function(w, b, t)
    dense = np.linspace(0.0, 3.0 * w[-1], 600)
    fits = {}
    for i, j in coupled_pairs(k):
        fit = fit_kernel(t, k_t[:, i, j], i, j, tolerance=tolerance, max_order=max_order)
        err_w = float(np.linalg.norm(fit.transfer(w) - k[:, i, j]) / np.linalg.norm(k[:, i, j]))
        margin = float(np.min(fit.transfer(dense).real) / np.max(np.abs(k[:, i, j])))
        fits[(i, j)] = replace(fit, error_frequency=err_w, min_real_part=margin)
    return RadiationMemory(a_inf, a_db, recovered, 0.5 * (hi - lo), fits, float(w[-1]))


def passivity_margin(memory: RadiationMemory, omega_rad_s: ArrayLike) -> float:
    """Smallest eigenvalue of Re K_fit(i omega) over omega, relative to the largest diagonal |K| (< 0: not passive)."""
    k = memory.transfer(omega_rad_s).real
    k = 0.5 * (k + np.swapaxes(k, 1, 2))
    scale = np.sqrt(np.maximum(np.max(np.abs(np.diagonal(k, axis1=1, axis2=2)), axis=0), 1e-300))
    eig = np.linalg.eigvalsh(k / np.outer(scale, scale))  # scaled to unit diagonal peaks
    return float(np.min(eig))
