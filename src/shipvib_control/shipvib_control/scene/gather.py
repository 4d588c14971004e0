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
  time, never another sample's. The elevations are counted from the first one received, so the scene must
  match the wave generator before sample 100 leaves the data history (the launcher starts it first).

A due pose waits for its elevation while the elevations are expected (one has come, or the graph has a
publisher of them) and can still come: fewer than k + 1 have come, and the run's end (/shipvib/run_complete:
N samples published, so none at k >= N: a park that outlasts the run) does not rule it out. Due samples are
handed on in stamp order. A replay has no /waves/elevation: its scenes go without the sea at once. An
elevation that comes before its pose is kept for it, unless it is more than :data:`AHEAD_SAMPLES` samples
ahead of the newest pose (its pose then goes without the sea): this bounds what the scene holds when the poses
stop and the sea goes on (a finished park).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from shipvib_control.bag.cdr import stamp_ns_of_cdr
from shipvib_control.scene.config import SceneConfig

#: How far ahead of the newest pose [samples] an elevation is kept for its pose. In lockstep an elevation is at
#: most ``lockstep_window`` (<= 50) samples ahead of the poses back at the wave generator, and the scene's pose
#: history holds 100 (``shipvib_common.qos.DATA_DEPTH``): 200 is never reached without a loss.
AHEAD_SAMPLES = 200


class SampleGather:
    """Hands on each due /platform/pose with its sample's elevation (or none): ``on_sample(t_ns, platform, eta)``.

    Parameters
    ----------
    config : the scene's rate (which samples are due) and the sample period P
    decode_pose : CDR bytes of a /platform/pose -> its decoded part (run on due poses only)
    decode_eta : CDR bytes of a /waves/elevation -> its decoded part; None: the sea is neither drawn nor awaited
    waves_published : whether the graph has a publisher of /waves/elevation now
    on_sample : called with the sample time [ns], its decoded pose and its decoded elevation (or None)
    """

    def __init__(self, config: SceneConfig, decode_pose: Callable[[bytes], Any],
                 decode_eta: Callable[[bytes], Any] | None, waves_published: Callable[[], bool],
                 on_sample: Callable[[int, Any, Any], None]) -> None:
        self._due = config.due
        self._sample_ns = config.sample_period_ns
        self._decode_pose = decode_pose
        self._decode_eta = decode_eta
        self._waves_published = waves_published
        self._on_sample = on_sample
        self._pending: dict[int, list] = {}  # sample index k -> [t_ns, pose, elevation or None], in stamp order
        self._early: dict[int, bytes] = {}  # sample index k -> the due k-th elevation, come before its pose
        self._newest = -1  # sample index of the newest pose
        self._waves = 0  # elevations so far: the next one is that of sample self._waves
        self._waves_end: int | None = None  # the number of elevations of the run, once it is over

    @property
    def pending(self) -> int:
        """Due samples waiting for their elevation."""
        return len(self._pending)

    def pose(self, raw: bytes) -> None:
        """The next /platform/pose."""
        t_ns = stamp_ns_of_cdr(raw)
        k = self._newest = t_ns // self._sample_ns
        if not self._due(t_ns):
            return
        while self._early and next(iter(self._early)) < k:  # theirs went past without being due: never coming
            del self._early[next(iter(self._early))]
        wave = self._early.pop(k, None)
        eta = None if wave is None else self._decode_eta(wave)
        self._pending[k] = [t_ns, self._decode_pose(raw), eta]
        self._flush()

    def elevation(self, raw: bytes) -> None:
        """The next /waves/elevation (that of sample ``k``, the number of elevations before it)."""
        if self._decode_eta is None:
            return
        k, self._waves = self._waves, self._waves + 1
        if k in self._pending:
            self._pending[k][2] = self._decode_eta(raw)
            self._flush()
        elif k > self._newest and k - self._newest <= AHEAD_SAMPLES and self._due(k * self._sample_ns):
            self._early[k] = raw

    def waves_end(self, n_samples: int) -> None:
        """The run is over: the wave generator published ``n_samples`` elevations in all (/shipvib/run_complete)."""
        self._waves_end = n_samples
        self._flush()

    def _settled(self, k: int, eta: Any) -> bool:
        """Sample k has its elevation, or will not get one."""
        return (eta is not None or self._decode_eta is None or self._waves > k
                or (self._waves_end is not None and k >= self._waves_end)
                or (self._waves == 0 and not self._waves_published()))

    def _flush(self) -> None:
        """Hand on the oldest due samples that are complete, in stamp order."""
        while self._pending:
            k = next(iter(self._pending))
            t_ns, pose, eta = self._pending[k]
            if not self._settled(k, eta):
                return
            del self._pending[k]
            self._on_sample(t_ns, pose, eta)
