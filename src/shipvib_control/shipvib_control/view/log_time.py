"""The log time of each forwarded message: the sample's simulation time, read from the CDR bytes.

The bag's rule (``shipvib_control.bag.sink``): a message that carries its own time
(``bag.cdr.own_stamp_ns``: a header stamp, /clock's time, a MarkerArray's first marker's stamp) is
logged at it, the k-th message of a header-less Float64MultiArray topic at the stamp of the k-th
message of its partner (``STAMP_SIBLING``: the stamped topic the same node publishes with it, for
the same sample), anything else (latched set-up data, /shipvib/run_complete) at the latest
simulation time seen. So a live view's times are the bag's, not wall-clock arrival times.

A header-less message that comes before its partner's k-th message waits for it (the partner is
published first, so the wait is the delivery skew between two topics of one node). Memory is
bounded by ``depth``, the subscriptions' history depth: a partner's stamps are kept for its last
``depth`` messages, and at most ``depth`` messages of a topic wait. A message whose partner stamp
cannot come any more (the partner's k-th message has passed without a stamp, or was more than
``depth`` messages ago; or the message is more than ``depth`` ahead of its partner) is logged at
the partner's latest stamp instead, and counted in :attr:`LogTimes.unpaired`.

Pairing by count is exact while the live view receives every message of both topics from their
first one, as the recorder does; if it lost m messages of one of them (a subscription history
overflowing) or joined them m messages apart, their pairs are m samples off from then on.
"""

from __future__ import annotations

from shipvib_common.contract import STAMP_SIBLING
from shipvib_control.bag.cdr import own_stamp_ns

#: A message ready to be logged: its topic, its bytes and its log time [ns].
Timed = tuple[str, bytes, int]


def _forget_up_to(by_count: dict[int, object], last: int) -> list:
    """Remove the entries of ``by_count`` (keys increasing in insertion order) whose key is at most ``last``."""
    gone = []
    while by_count and next(iter(by_count)) <= last:
        gone.append(by_count.pop(next(iter(by_count))))
    return gone


class LogTimes:
    """Simulation time [ns] of each message of a stream of topics (``types``: topic -> message type).

    ``depth``: the subscriptions' history depth (how far apart a topic and its partner may be).
    """

    def __init__(self, types: dict[str, str], depth: int) -> None:
        self._types = types
        self._depth = depth
        self._partner = {child: partner for child, partner in STAMP_SIBLING.items() if {child, partner} <= types.keys()}
        self._children = {p: [c for c, q in self._partner.items() if q == p] for p in set(self._partner.values())}
        self._stamps: dict[str, dict[int, int]] = {p: {} for p in self._children}  # partner: its k-th stamp, by k
        self._held: dict[str, dict[int, bytes]] = {c: {} for c in self._partner}  # waiting for their partner, by k
        self._counts = dict.fromkeys(types, 0)
        self._latest: dict[str, int] = {}  # each partner's latest stamp
        self.now_ns = 0  # the latest simulation time seen
        self.unpaired = 0  # header-less messages logged at their partner's latest stamp (no exact pair)

    def add(self, topic: str, data: bytes) -> list[Timed]:
        """The messages to log now, with their log times, on the arrival of one little-endian CDR message.

        That is the message itself, unless it waits for its partner, and the waiting messages its
        stamp pairs. ValueError or struct.error if a stamp cannot be read from ``data``.
        """
        k = self._counts[topic] = self._counts[topic] + 1
        if topic in self._partner:
            return self._pair(topic, k, data)
        t_ns = own_stamp_ns(self._types[topic], data)
        t_ns = self.now_ns if t_ns is None else t_ns
        ready = [self._at(topic, data, t_ns)]
        if topic in self._children:
            self._latest[topic] = t_ns
            stamps = self._stamps[topic]
            stamps[k] = t_ns
            if len(stamps) > self._depth:
                del stamps[next(iter(stamps))]
            for child in self._children[topic]:
                held = self._held[child]
                if held:
                    if k in held:
                        ready.append(self._at(child, held.pop(k), t_ns))
                    ready += [self._unpaired(child, d) for d in _forget_up_to(held, k)]  # their partners are gone
        return ready

    def _pair(self, topic: str, k: int, data: bytes) -> list[Timed]:
        """The k-th message of a header-less ``topic``: at its partner's k-th stamp, now or once it comes."""
        partner = self._partner[topic]
        stamp = self._stamps[partner].get(k)
        if stamp is not None:
            return [self._at(topic, data, stamp)]
        if k <= self._counts[partner]:  # its partner's k-th has passed without a stamp kept for it
            return [self._unpaired(topic, data)]
        held = self._held[topic]
        held[k] = bytes(data)
        return [self._unpaired(topic, d) for d in _forget_up_to(held, k - self._depth)]

    def _unpaired(self, topic: str, data: bytes) -> Timed:
        self.unpaired += 1
        return self._at(topic, data, self._latest.get(self._partner[topic], self.now_ns))

    def _at(self, topic: str, data: bytes, t_ns: int) -> Timed:
        if t_ns > self.now_ns:
            self.now_ns = t_ns
        return topic, data, t_ns
