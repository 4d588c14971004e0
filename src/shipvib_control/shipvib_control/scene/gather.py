"""Each due /platform/pose with its sample's sea, whatever order they arrive in: the scene's synchronisation (no rclpy).

A scene is built from one sample's messages only, so a lockstep bag holds the same markers whatever the
arrival order. Two streams, serialized CDR as a raw subscription hands them over:

- /platform/pose, the scene's clock: a scene for each pose whose stamp is due. Only the stamp is read
  (``stamp_ns_of_cdr``) unless it is due; the poses come in stamp order (one ordered, reliable stream).
- /waves/elevation (no header): the k-th elevation is the sea at sample k, t_k = k P (the wave generator
  publishes exactly one per sample from sample 0, docs/time.md). A pose at t_k takes the k-th elevation. In
  lockstep it is the k-th pose (every node publishes one message per sample from sample 0), so this is the
  pairing by count; the index comes from the pose's stamp, so a pose the plant publishes on its own (the
  realtime park on lost set-points, whose stamps go on along the same grid) still gets the sea of its own
  time, never another sample's.

The elevations are counted from the first one received, so they can be counted only by a scene that was there
from the run's start. A scene whose first pose is stamped after 0 joined a running graph (started by hand, or
its first samples lost): the elevations it gets are not counted from sample 0, so it draws no sea for the run
(one warning says so) and waits for none. The same holds when the first elevation comes after elevation 0 is
known lost (below).

Whether the sea is drawn is configuration (``waves``), not the graph's state at some instant: with it, a due
pose waits for its elevation while that can still come: fewer than k + 1 elevations have come; the run's end
(/shipvib/run_complete: N samples published, so none at k >= N: a park that outlasts the run) does not rule it
out; and the newest pose is at most :data:`LOST_AFTER` (history + :data:`WINDOW_SAMPLES`) samples past k.
Elevation k is published before pose k, so once pose k + LOST_AFTER is in, elevation k has left the
publisher's history and the scene's own queue: it is lost, and its scene goes without the sea. This also bounds
the due poses held when the elevations stop with no run_complete. A run that ends (run_complete) with no
elevation at all had no sea (a replay given ``waves: true``): its scenes go without it then. Due samples are
handed on in stamp order. An elevation that comes before its pose is kept for it, unless it is more than
:data:`AHEAD_SAMPLES` samples ahead of the newest pose (its pose then goes without the sea): this bounds what
the scene holds when the poses stop and the sea goes on (a finished park).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from shipvib_common.constants import NS_PER_S
from shipvib_control.bag.cdr import stamp_ns_of_cdr
from shipvib_control.scene.config import SceneConfig

#: How far ahead of the newest pose [samples] an elevation is kept for its pose. In lockstep an elevation is at
#: most ``lockstep_window`` (<= 50) samples ahead of the poses back at the wave generator, and the scene's pose
#: history holds 100 (``shipvib_common.qos.DATA_DEPTH``): 200 is never reached without a loss.
AHEAD_SAMPLES = 200

#: The most samples in flight through the graph in lockstep: ``lockstep_window``'s upper bound
#: (``shipvib_waves.timing.RunConfig``, ``shipvib_control.bag.player.PlayerConfig``).
WINDOW_SAMPLES = 50


class SampleGather:
    """Hands on each due /platform/pose with its sample's elevation (or none): ``on_sample(t_ns, platform, eta)``.

    Parameters
    ----------
    config : the scene's rate (which samples are due) and the sample period P
    decode_pose : CDR bytes of a /platform/pose -> its decoded part (run on due poses only)
    decode_eta : CDR bytes of a /waves/elevation -> its decoded part; None: the sea is neither drawn nor awaited
    history : the data topics' history depth (``DATA_QOS.depth``): with :data:`WINDOW_SAMPLES`, how many poses
        past its own sample a due pose waits for its elevation (:attr:`lost_after`)
    on_sample : called with the sample time [ns], its decoded pose and its decoded elevation (or None)
    warn : called once with a sentence when the run's sea cannot be drawn (a late join, no elevation in the run)
    """

    def __init__(self, config: SceneConfig, decode_pose: Callable[[bytes], Any],
                 decode_eta: Callable[[bytes], Any] | None, history: int,
                 on_sample: Callable[[int, Any, Any], None], warn: Callable[[str], None]) -> None:
        self._due = config.due
        self._sample_ns = config.sample_period_ns
        self._decode_pose = decode_pose
        self._decode_eta = decode_eta
        self.lost_after = history + WINDOW_SAMPLES
        self._on_sample = on_sample
        self._warn = warn
        self._sea = decode_eta is not None  # the run's sea is drawn and awaited (until it cannot be counted)
        self._pending: dict[int, list] = {}  # sample index k -> [t_ns, pose, elevation or None], in stamp order
        self._early: dict[int, bytes] = {}  # sample index k -> the due k-th elevation, come before its pose
        self._newest = -1  # sample index of the newest pose (-1: none yet)
        self._waves = 0  # elevations so far: the next one is that of sample self._waves
        self._waves_end: int | None = None  # the number of elevations of the run, once it is over

    @property
    def pending(self) -> int:
        """Due samples waiting for their elevation."""
        return len(self._pending)

    @property
    def sea(self) -> bool:
        """Whether this run's sea is drawn (``waves``, and the elevations can be counted from sample 0)."""
        return self._sea

    def pose(self, raw: bytes) -> None:
        """The next /platform/pose."""
        t_ns = stamp_ns_of_cdr(raw)
        first = self._newest < 0
        k = self._newest = t_ns // self._sample_ns
        if first and t_ns > 0 and self._sea:
            self._no_sea(f"the first /platform/pose is at t = {t_ns / NS_PER_S:g} s, not 0: this scene joined a "
                         "running graph, its /waves/elevation cannot be counted from sample 0; no sea in this run's "
                         "scenes")
        if self._due(t_ns):
            while self._early and next(iter(self._early)) < k:  # theirs went past without being due: never coming
                del self._early[next(iter(self._early))]
            wave = self._early.pop(k, None)
            eta = None if wave is None else self._decode_eta(wave)
            self._pending[k] = [t_ns, self._decode_pose(raw), eta]
            self._flush()
        elif self._pending and k - next(iter(self._pending)) > self.lost_after:  # the oldest's elevation is lost
            self._flush()

    def elevation(self, raw: bytes) -> None:
        """The next /waves/elevation (that of sample ``k``, the number of elevations before it)."""
        if not self._sea:
            return
        k, self._waves = self._waves, self._waves + 1
        if k == 0 and self._newest > self.lost_after:
            self._no_sea(f"the first /waves/elevation came after /platform/pose {self._newest}: elevation 0 was "
                         "lost, the sea cannot be counted from sample 0; no sea in this run's scenes")
        elif k in self._pending:
            self._pending[k][2] = self._decode_eta(raw)
            self._flush()
        elif k > self._newest and k - self._newest <= AHEAD_SAMPLES and self._due(k * self._sample_ns):
            self._early[k] = raw

    def waves_end(self, n_samples: int) -> None:
        """The run is over: the wave generator published ``n_samples`` elevations in all (/shipvib/run_complete)."""
        self._waves_end = n_samples
        if self._sea and self._waves == 0:
            self._no_sea(f"the run is over ({n_samples} samples) and no /waves/elevation came: no sea in this "
                         "run's scenes")
        self._flush()

    def _no_sea(self, reason: str) -> None:
        """The run's sea cannot be drawn: say why, once; nothing waits for it any more."""
        self._sea = False
        self._early.clear()
        self._warn(reason)
        self._flush()

    def _settled(self, k: int, eta: Any) -> bool:
        """Sample k has its elevation, or will not get one."""
        return (eta is not None or not self._sea or self._waves > k
                or (self._waves_end is not None and k >= self._waves_end)
                or self._newest - k > self.lost_after)

    def _flush(self) -> None:
        """Hand on the oldest due samples that are complete, in stamp order."""
        while self._pending:
            k = next(iter(self._pending))
            t_ns, pose, eta = self._pending[k]
            if not self._settled(k, eta):
                return
            del self._pending[k]
            self._on_sample(t_ns, pose, eta)
