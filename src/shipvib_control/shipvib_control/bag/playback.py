"""What a bag replay publishes, in which order and with which stamps: the player's core (no rclpy).

A :class:`Playback` opens a rosbag2 bag with rosbags and streams the selected topics in bag-time
order as serialized messages, unchanged (the bytes the original publishers wrote), under their
remapped names, within ``[start_offset, start_offset + duration]`` of the bag's first message
(both ends, as the samples of a run).
For a lockstep replay the stream is cut into samples: a sample ends with a message of the pace
topic (``/ship/pose``), and a lockstep player releases samples one window at a time.

``/clock``: with ``clock`` set the bag's own /clock is played, and a bag without one gets a
``rosgraph_msgs/Clock`` synthesised at each pace message's stamp, just before it. Looping shifts
every stamp of pass p (message headers and bag times) by p times the span of one pass (its
duration plus one sample period), so stamps keep increasing.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Iterator
from pathlib import Path

from rosbags.rosbag2 import Reader, ReaderError

from shipvib_common import contract
from shipvib_common.constants import NS_PER_S
from shipvib_common.errors import ConfigError
from shipvib_control.bag.cdr import CLOCK_TYPE, STAMPED_TYPES, clock_message, stamp_ns_of_cdr, with_stamp


def parse_remaps(remaps: tuple[str, ...]) -> dict[str, str]:
    """``("OLD:=NEW", ...)`` as a mapping; ConfigError naming a malformed one."""
    out = {}
    for item in remaps:
        old, sep, new = item.partition(":=")
        if not sep or not old.startswith("/") or not new.startswith("/") or " " in item:
            raise ConfigError(f"remap must be OLD:=NEW with two absolute topic names, got {item!r}")
        out[old] = new
    return out


@dataclasses.dataclass(frozen=True)
class Message:
    """One message to publish: topic (remapped), type, time [ns] and CDR bytes."""

    topic: str
    msgtype: str
    t_ns: int
    data: bytes


class Playback:
    """A bag's selected topics as a stream of messages (see the module docstring).

    Parameters
    ----------
    bag : path of a rosbag2 directory
    topics, exclude : topic names to play (empty: every topic a node published, i.e. not the recorder's own
        ``contract.SYNTHESISED_TOPICS``) and to leave out
    remaps : ``OLD:=NEW`` topic renames
    start_offset_s, duration_s : the played span [s] from the bag's first message (duration 0: to the end)
    clock : play /clock (synthesised at the pace messages' stamps if the bag has none)
    pace_topic : the topic whose messages end a sample (lockstep)
    """

    def __init__(self, bag: Path | str, topics: tuple[str, ...] = (), exclude: tuple[str, ...] = (),
                 remaps: tuple[str, ...] = (), start_offset_s: float = 0.0, duration_s: float = 0.0,
                 clock: bool = False, pace_topic: str = contract.SHIP_POSE) -> None:
        self.bag = Path(bag)
        if not (self.bag / "metadata.yaml").is_file():
            raise ConfigError(f"bag: {self.bag} is not a rosbag2 bag (no metadata.yaml)")
        try:
            with Reader(self.bag) as reader:
                if reader.message_count == 0:
                    raise ConfigError(f"bag: {self.bag} holds no messages")
                connections = list(reader.connections)
                self.start_ns, self.end_ns = reader.start_time, reader.end_time - 1  # rosbags: last time + 1
        except (ReaderError, OSError, KeyError, ValueError) as err:
            raise ConfigError(f"bag: cannot read {self.bag}: {err}") from None
        if start_offset_s < 0.0 or duration_s < 0.0:
            raise ConfigError(f"start offset and duration must be >= 0 s, got {start_offset_s:g} and {duration_s:g}")
        in_bag = {c.topic for c in connections}
        unknown = [t for t in (*topics, *exclude) if t not in in_bag]
        if unknown:
            raise ConfigError(f"topic {unknown[0]} is not in the bag; it has {', '.join(sorted(in_bag))}")
        # by default, what the nodes published: not what the recorder wrote itself (TF, the parameters)
        wanted = set(topics or in_bag - set(contract.SYNTHESISED_TOPICS)) - set(exclude)
        if clock and contract.CLOCK in in_bag:
            wanted.add(contract.CLOCK)
        self.synthesise_clock = clock and contract.CLOCK not in in_bag
        self.connections = [c for c in connections if c.topic in wanted]
        self.remaps = parse_remaps(remaps)
        self.pace_topic = pace_topic
        self.from_ns = self.start_ns + round(start_offset_s * NS_PER_S)
        # both ends, as a run's samples: [S, S + D]
        self.to_ns = self.end_ns + 1 if duration_s == 0.0 else self.from_ns + round(duration_s * NS_PER_S) + 1
        if self.from_ns > self.end_ns:
            raise ConfigError(f"start offset {start_offset_s:g} s is beyond the bag's "
                              f"{(self.end_ns - self.start_ns) / NS_PER_S:g} s")

    def out_topic(self, topic: str) -> str:
        """The name a topic is published under."""
        return self.remaps.get(topic, topic)

    def topics(self) -> dict[str, tuple[str, list]]:
        """Published topic -> (type, offered QoS profiles as recorded in the metadata)."""
        out = {self.out_topic(c.topic): (c.msgtype, list(c.ext.offered_qos_profiles)) for c in self.connections}
        if self.synthesise_clock:
            out[self.out_topic(contract.CLOCK)] = (CLOCK_TYPE, [])
        return out

    def count(self, topic: str) -> int:
        """Messages of ``topic`` (a bag topic) in the played span."""
        conns = [c for c in self.connections if c.topic == topic]
        if not conns:
            return 0
        with Reader(self.bag) as reader:
            return sum(1 for _ in reader.messages(conns, start=self.from_ns, stop=self.to_ns))

    @functools.cache  # noqa: B019 (one Playback per player: the cache lives as long as the bag is played)
    def sample_rate_hz(self) -> float:
        """The rate of the pace topic [Hz], from its first two messages' stamps."""
        conns = [c for c in self.connections if c.topic == self.pace_topic]
        if not conns:
            raise ConfigError(f"bag: {self.bag} has no {self.pace_topic}")
        with Reader(self.bag) as reader:
            stamps = [stamp_ns_of_cdr(raw) for _, (_, _, raw) in zip(range(2), reader.messages(conns), strict=False)]
        if len(stamps) < 2 or stamps[1] <= stamps[0]:
            raise ConfigError(f"bag: {self.bag} needs two {self.pace_topic} messages of increasing stamps")
        return NS_PER_S / (stamps[1] - stamps[0])

    def messages(self, shift_ns: int = 0) -> Iterator[Message]:
        """One pass over the played span, stamps shifted by ``shift_ns`` (looping)."""
        with Reader(self.bag) as reader:
            for conn, t_ns, raw in reader.messages(self.connections, start=self.from_ns, stop=self.to_ns):
                data = bytes(raw)
                if shift_ns and conn.msgtype in STAMPED_TYPES:
                    data = with_stamp(data, stamp_ns_of_cdr(data) + shift_ns)
                if self.synthesise_clock and conn.topic == self.pace_topic:
                    stamp = stamp_ns_of_cdr(data)
                    yield Message(self.out_topic(contract.CLOCK), CLOCK_TYPE, t_ns + shift_ns, clock_message(stamp))
                yield Message(self.out_topic(conn.topic), conn.msgtype, t_ns + shift_ns, data)

    @functools.cached_property
    def span_ns(self) -> int:
        """Bag time one pass covers [ns]: from its first message to its last, plus one sample period.

        The shift of a loop's next pass, so that its first sample follows the last one a period on.
        """
        try:
            period_ns = round(NS_PER_S / self.sample_rate_hz())
        except ConfigError:  # no pace topic: one nanosecond apart
            period_ns = 1
        return min(self.to_ns - 1, self.end_ns) - self.from_ns + period_ns

    def samples(self) -> Iterator[list[Message]]:
        """The pass cut into samples, each ending with a message of the pace topic (lockstep).

        Messages after the last pace message go with the last sample, so there are exactly as many
        samples as pace messages.
        """
        pace = self.out_topic(self.pace_topic)
        done: list[Message] | None = None  # the last complete sample, held until the next one is
        sample: list[Message] = []
        for message in self.messages():
            sample.append(message)
            if message.topic == pace:
                if done is not None:
                    yield done
                done, sample = sample, []
        if done is not None:
            yield done + sample
