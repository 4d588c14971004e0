"""How faithfully the platform reproduced the ship, per axis: amplitude ratio and correlation.

The platform's achieved motion (/platform/pose) is set against (a) the raw ship motion (/ship/pose
at the CG, or /ship/point/pose at the point on board; the orientation is the ship's) and (b) the
conditioned but unlimited motion (the ``unlimited`` row of /platform/conditioning: the ship's
motion after washout and the scale -- paper's fixed scales, auto's adaptive gain -- before the soft
limits and the envelope). For each
axis x, y, z, roll, pitch, yaw (angles unwrapped):

- amplitude ratio = RMS about the mean of the achieved motion / RMS about the mean of the other;
- Pearson correlation of the two.

Against the ship, the ratio is the designed scale times what washout and the limits kept (z: about
``z_scale``); against the unlimited signal it is what the limits and the controller kept (1: all).
An axis whose other signal's RMS is below :data:`MIN_RMS` (1 mm, 0.01 deg) has no figure (None):
there is nothing to reproduce. Over the window the caller selects (after settling, engaged), the
share of samples where the limiter acted on each axis and where the envelope governor acted, and the
mean scale applied to each axis.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from shipvib_common.contract import AXES
from shipvib_control.bag.moments import CoMoments

#: Below this RMS about the mean a signal does not move: 1 mm (x, y, z), 0.01 deg (roll, pitch, yaw).
MIN_RMS = np.array([1e-3] * 3 + [np.deg2rad(0.01)] * 3)
#: Series of each axis in the co-moments.
_ACHIEVED, _SHIP, _UNLIMITED = range(3)


def _per_axis(values: np.ndarray, moving: np.ndarray) -> tuple:
    """A per-axis tuple of floats, None where the other signal does not move."""
    return tuple(float(v) if m and np.isfinite(v) else None for v, m in zip(values, moving, strict=True))


@dataclasses.dataclass(frozen=True)
class Comparison:
    """The achieved motion against one signal, per axis (``contract.AXES``); None: that signal does not move."""

    rms: tuple  # RMS about the mean of the signal [m, rad]; None when it is not recorded
    ratio: tuple  # RMS of the achieved motion / RMS of the signal [-]
    correlation: tuple  # Pearson correlation [-]


@dataclasses.dataclass(frozen=True)
class Fidelity:
    """Fidelity over the window: per axis in ``contract.AXES`` order, lengths m, angles rad."""

    samples: int  # samples in the window
    ship_signal: str  # what "ship" is: "CG" (/ship/pose) or "point" (/ship/point/pose)
    conditioned: bool  # whether the run recorded the conditioner's account (/platform/conditioning)
    achieved_rms: tuple  # RMS about the mean of the platform's motion
    ship: Comparison  # against the raw ship motion
    unlimited: Comparison  # against the conditioned but unlimited motion (all None without /platform/conditioning)
    limited_share: tuple | None  # share of the samples where the soft limiter changed the axis; None: not recorded
    envelope_share: float | None  # share of the samples where the envelope governor acted; None: not recorded
    scale_mean: tuple | None = None  # mean scale the conditioner applied (auto: its gain) [-]; None: not recorded


class FidelityAccumulator:
    """Streaming fidelity: feed the window's samples chunk by chunk, then take :meth:`result`."""

    def __init__(self) -> None:
        self._moments = CoMoments(len(AXES), 3)
        self._limited = np.zeros(len(AXES))
        self._scale = np.zeros(len(AXES))
        self._envelope = 0
        self._conditioned = False

    def update(self, achieved: np.ndarray, ship: np.ndarray, unlimited: np.ndarray | None = None,
               limited: np.ndarray | None = None, envelope: np.ndarray | None = None,
               scale: np.ndarray | None = None) -> None:
        """One chunk of window samples: the motions (n, 6) [m, rad]; the conditioner's account, or None.

        ``limited`` (n, 6) is 1 where the limiter changed the axis; ``envelope`` (n,) > 0 where the
        governor acted; ``scale`` (n, 6) the scale applied. Without an account (a bag recorded before
        /platform/conditioning) pass None.
        """
        n = len(achieved)
        self._conditioned = unlimited is not None
        if n == 0:
            return
        if unlimited is None:
            unlimited = np.full((n, len(AXES)), np.nan)
        self._moments.update(np.stack([achieved, ship, unlimited], axis=-1))
        if limited is not None and envelope is not None:
            self._limited += np.count_nonzero(np.asarray(limited) > 0.5, axis=0)
            self._envelope += int(np.count_nonzero(np.asarray(envelope) > 0.0))
        if scale is not None:
            self._scale += np.asarray(scale).sum(axis=0)

    def result(self, ship_signal: str) -> Fidelity:
        """The fidelity of the samples fed so far (``ship_signal``: "CG" or "point")."""
        n = self._moments.n
        rms = self._moments.rms()
        achieved = rms[:, _ACHIEVED]

        def against(series: int) -> Comparison:
            other = rms[:, series]
            moving = other >= MIN_RMS
            with np.errstate(invalid="ignore", divide="ignore"):
                ratio = achieved / other
            return Comparison(rms=tuple(float(v) if np.isfinite(v) else None for v in other),
                              ratio=_per_axis(ratio, moving),
                              correlation=_per_axis(self._moments.correlation(_ACHIEVED, series), moving))

        conditioned = self._conditioned and n > 0
        return Fidelity(
            samples=n,
            ship_signal=ship_signal,
            conditioned=self._conditioned,
            achieved_rms=tuple(float(v) if np.isfinite(v) else None for v in achieved),
            ship=against(_SHIP),
            unlimited=against(_UNLIMITED),
            limited_share=tuple(float(v) for v in self._limited / n) if conditioned else None,
            envelope_share=self._envelope / n if conditioned else None,
            scale_mean=tuple(float(v) for v in self._scale / n) if conditioned else None,
        )


def _cell(value: float | None, scale: float, digits: int, unit: str = "") -> str:
    """A number of the table, or n/a."""
    return "n/a" if value is None else f"{value * scale:.{digits}f}{' ' + unit if unit else ''}"


def fidelity_lines(fidelity: Fidelity, settle_s: float) -> list[str]:
    """The per-axis table of the summary (RMS in mm and deg, ratios, correlations, limiter shares)."""
    window = f"t >= {settle_s:g} s" + (", fully engaged" if fidelity.conditioned else "")
    if fidelity.samples == 0:
        return [f"fidelity of /platform/pose: no sample with {window}"]
    lines = [f"fidelity of /platform/pose over {fidelity.samples} samples ({window}):",
             f"  {'':<6}{'achieved':>12}   {'vs ship ' + fidelity.ship_signal:^17}   {'vs unlimited':^17}"
             f"   {'limiter':>7}  {'scale':>7}",
             f"  {'axis':<6}{'rms':>12}   {'ratio':>8} {'corr':>8}   {'ratio':>8} {'corr':>8}   {'acted':>7}"
             f"  {'mean':>7}"]
    for i, axis in enumerate(AXES):
        scale, unit, digits = (1e3, "mm", 3) if i < 3 else (np.rad2deg(1.0), "deg", 4)
        share = "--" if fidelity.limited_share is None else f"{fidelity.limited_share[i] * 100:.1f} %"
        mean_scale = "--" if fidelity.scale_mean is None else f"{fidelity.scale_mean[i]:.4f}"
        lines.append(f"  {axis:<6}{_cell(fidelity.achieved_rms[i], scale, digits, unit):>12}"
                     f"   {_cell(fidelity.ship.ratio[i], 1.0, 4):>8} {_cell(fidelity.ship.correlation[i], 1.0, 3):>8}"
                     f"   {_cell(fidelity.unlimited.ratio[i], 1.0, 4):>8}"
                     f" {_cell(fidelity.unlimited.correlation[i], 1.0, 3):>8}   {share:>7}  {mean_scale:>7}")
    if not fidelity.conditioned:
        lines.append("  the bag has no /platform/conditioning: no unlimited signal, limiter or envelope account")
    else:
        lines.append(f"  envelope governor acted on {fidelity.envelope_share * 100:.1f} % of these samples")
    lines.append("  ratio: RMS about the mean, achieved / other; n/a: the other moves less than 1 mm / 0.01 deg; "
                 "scale: the conditioner's (auto: its gain)")
    return lines
