"""Discretise a directional spectrum S(omega) D(theta) into harmonic components.

Frequencies are drawn at random inside their bins (one independent draw per component, also
across directions), so no two components share a frequency and the record does not repeat
(an equally spaced grid d_omega would repeat after 2 pi / d_omega) nor lock phases between
directions (Jefferys 1987, Appl. Ocean Res. 9(2), on the double-summation model).

- 'random-in-bin': equal-width bins, a_i = sqrt(2 S(omega_i) d_omega w_j) (seed eq. (1) with
  the amplitude fixed; sum a^2/2 -> m0).
- 'equal-energy': bins of equal energy m0_band / n, a = sqrt(2 m0_band w_j / n) exactly.

w_j is the energy fraction of direction j (``spreading.equal_energy_directions``).
"""

from __future__ import annotations

import math

import numpy as np

from shipvib_common.dispersion import wavenumber
from shipvib_waves.components import WaveComponents
from shipvib_waves.constants import GRAVITY_M_S2
from shipvib_waves.moments import Density, energy_quantiles

FREQUENCY_SAMPLINGS = ("random-in-bin", "equal-energy")


def discretise(density: Density, omega_lo_rad_s: float, omega_hi_rad_s: float, n_frequencies: int,
               rng: np.random.Generator, *, theta_rel_rad=(0.0,), direction_weight=(1.0,),
               mean_direction_rad: float = math.pi, depth_m: float = math.inf,
               sampling: str = "random-in-bin", ramp_s: float = 0.0,
               g_m_s2: float = GRAVITY_M_S2) -> WaveComponents:
    """Components of S(omega) D(theta) over [omega_lo, omega_hi] [rad/s].

    Parameters
    ----------
    density : callable
        omega [rad/s] -> S [m^2 s/rad].
    omega_lo_rad_s, omega_hi_rad_s : float
        Frequency band [rad/s], 0 < lo < hi.
    n_frequencies : int
        Number of frequency bins per direction.
    rng : numpy.random.Generator
        Source of the in-bin frequency draws (first, shape (n_dir, n_freq)) and of the
        phases (second, uniform on [0, 2 pi), same shape).
    theta_rel_rad, direction_weight : array_like
        Directions relative to the mean [rad] and their energy fractions [-] (sum 1).
    mean_direction_rad : float
        Mean propagation direction in the world frame [rad], CCW from world +x.
    depth_m : float
        Water depth [m] for the dispersion relation (inf = deep water).
    sampling : str
        'random-in-bin' or 'equal-energy'.
    ramp_s : float
        Start-up ramp [s] stored with the components.
    g_m_s2 : float
        Gravitational acceleration [m/s^2].

    Returns
    -------
    WaveComponents
        K = n_dir * n_freq components, direction-major order.
    """
    theta = np.atleast_1d(np.asarray(theta_rel_rad, dtype=float))
    wdir = np.atleast_1d(np.asarray(direction_weight, dtype=float))
    n_dir, n_freq = theta.size, int(n_frequencies)
    u = rng.random((n_dir, n_freq))
    eps = rng.uniform(0.0, 2.0 * math.pi, (n_dir, n_freq))
    if sampling == "random-in-bin":
        edges = np.linspace(omega_lo_rad_s, omega_hi_rad_s, n_freq + 1)
        width = np.diff(edges)
        omega = edges[:-1] + u * width
        # a = sqrt(2 S(omega) d_omega D d_theta): seed eq. (1) amplitude, typo fixed
        amp = np.sqrt(2.0 * density(omega.reshape(-1)).reshape(omega.shape) * width * wdir[:, None])
    elif sampling == "equal-energy":
        edges, m0_band = energy_quantiles(density, omega_lo_rad_s, omega_hi_rad_s, n_freq)
        omega = edges[:-1] + u * np.diff(edges)
        amp = np.sqrt(2.0 * m0_band / n_freq * wdir[:, None]) * np.ones_like(omega)
    else:
        raise ValueError(f"frequency_sampling must be one of {', '.join(FREQUENCY_SAMPLINGS)}, "
                         f"got {sampling!r}")
    omega = omega.reshape(-1)
    direction = np.repeat(mean_direction_rad + theta, n_freq)
    return WaveComponents(
        omega_rad_s=omega,
        k_rad_m=wavenumber(omega, depth_m, g_m_s2),
        amplitude_m=amp.reshape(-1),
        direction_rad=direction,
        phase_rad=eps.reshape(-1),
        ramp_s=float(ramp_s),
    )
