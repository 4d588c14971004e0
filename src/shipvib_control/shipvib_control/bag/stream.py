"""A run's samples as a stream of short records, in constant memory: from a bag, or from a record.

:class:`BagStream` reads a bag once, message by message (rosbags ``Reader.messages()``, in
bag-timestamp order, i.e. sample order). The per-sample topics are interleaved; the k-th message
of each is sample k (docs/topics.md, "Pairing of header-less topics"). Each topic has a small
queue; once every queue holds a message, one of each makes a sample, and every
``chunk`` samples make a :class:`RunRecord` (built by ``reader.record_of``, the same code as
``read_run``, so its values are those of ``read_run`` bit for bit). The latched set-up messages
at t = 0 (the stored parameters, the hull points) are read first, from the bag's first chunk
only. :func:`record_chunks` cuts a record held in memory into the same records.

What the stream skips: /clock, /ship/point/twist and /ship/point/accel (no statistic reads them;
their point signals are empty in its records).
"""

from __future__ import annotations

import dataclasses
from collections import deque
from collections.abc import Iterator
from pathlib import Path

from rosbags.rosbag2 import Reader

from shipvib_common import contract
from shipvib_common.constants import NS_PER_S
from shipvib_common.multiarray import table_of
from shipvib_control.bag.cdr import TYPESTORE
from shipvib_control.bag.metadata import custom_data
from shipvib_control.bag.reader import missing_topics, record_of
from shipvib_control.bag.record import RunRecord
from shipvib_control.bag.run_info import RunInfo

#: Samples per record of a stream.
CHUNK_SAMPLES = 1000
#: Messages one per-sample topic may run ahead of another before the bag counts as not interleaved.
MAX_AHEAD = 1000
#: The per-sample topics a stream reads (those of them the bag holds).
STREAMED_TOPICS = (contract.WAVE_ELEVATION, contract.SHIP_POSE, contract.SHIP_POINT_POSE, contract.PLATFORM_REFERENCE,
                   contract.LEG_SETPOINTS, contract.PLATFORM_POSE, contract.LEG_STATE, contract.PLATFORM_CONDITIONING)


def record_chunks(record: RunRecord, size: int = CHUNK_SAMPLES) -> Iterator[RunRecord]:
    """Consecutive records of at most ``size`` samples of ``record`` (views; an empty signal stays empty)."""
    signals = record.signals()
    for start in range(0, len(record), size):
        yield dataclasses.replace(record, **{name: values[start:start + size] if len(values) else values
                                             for name, values in signals.items()})


class BagStream:
    """A run's bag, open, whose samples come as records of at most ``chunk`` samples.

    ``with BagStream(bag) as stream:`` opens it (ValueError if a per-sample topic is missing, as
    ``read_run``); then ``stream.info`` (:class:`RunInfo`), ``stream.duration_s`` and
    ``stream.samples`` are known before any sample is read, and ``stream.chunks()`` reads them.
    """

    def __init__(self, bag: Path | str, chunk: int = CHUNK_SAMPLES) -> None:
        self.bag = Path(bag)
        self.chunk = chunk
        self._reader: Reader | None = None
        self.info = RunInfo()
        self.duration_s = 0.0
        self.samples = 0
        self._parameters = ""

    def __enter__(self) -> BagStream:
        """Open the bag, check its topics and read its set-up messages."""
        self._reader = Reader(self.bag)
        self._reader.open()
        try:
            self._open()
        except BaseException:
            self._reader.close()
            raise
        return self

    def __exit__(self, *exc: object) -> None:
        """Close the bag."""
        if self._reader is not None:
            self._reader.close()
            self._reader = None

    def _open(self) -> None:
        counts = {c.topic: c.msgcount for c in self._reader.connections if c.msgcount > 0}
        missing = missing_topics(counts)
        if missing:
            raise ValueError(f"bag {self.bag} has no messages on {missing}")
        self._topics = tuple(t for t in STREAMED_TOPICS if t in counts)
        self.samples = min(counts[t] for t in self._topics)
        self.duration_s = (self._reader.end_time - 1) / NS_PER_S  # end_time: the last bag timestamp + 1 ns
        setup = [c for c in self._reader.connections if c.topic in (contract.HULL_POINTS, contract.RUN_PARAMETERS)]
        latched = {conn.topic: TYPESTORE.deserialize_cdr(raw, conn.msgtype)
                   for conn, _, raw in self._reader.messages(connections=setup, stop=1)}
        params = latched.get(contract.RUN_PARAMETERS)
        self._parameters = params.data if params is not None else ""
        hull = latched.get(contract.HULL_POINTS)
        self.info = RunInfo.from_parameters(
            self._parameters, name=self.bag.name, sea=custom_data(self.bag).get("shipvib.sea", ""),
            hull_points_m=table_of(hull, contract.HULL_POINT_FIELDS) if hull is not None and
            contract.WAVE_ELEVATION in self._topics else None)

    def chunks(self) -> Iterator[RunRecord]:
        """The bag's samples, in order, as records of at most ``chunk`` samples."""
        if self._reader is None:
            raise RuntimeError("BagStream.chunks() needs the bag open (use it as a context manager)")
        where = f"bag {self.bag}"
        queues: dict[str, deque] = {topic: deque() for topic in self._topics}
        batch: dict[str, list] = {topic: [] for topic in self._topics}
        paired = 0
        connections = [c for c in self._reader.connections if c.topic in queues]
        for conn, _, raw in self._reader.messages(connections=connections):
            queue = queues[conn.topic]
            queue.append(TYPESTORE.deserialize_cdr(raw, conn.msgtype))
            if len(queue) > MAX_AHEAD:
                raise ValueError(f"{where}: {conn.topic} runs more than {MAX_AHEAD} messages ahead of another "
                                 "per-sample topic: the topics do not interleave sample by sample")
            if not all(queues.values()):
                continue
            for topic, waiting in queues.items():
                batch[topic].append(waiting.popleft())
            paired += 1
            if paired == self.samples or len(batch[contract.SHIP_POSE]) == self.chunk:
                yield record_of(batch, where, self._parameters, self.info.sea, self.info.point_m)
                batch = {topic: [] for topic in self._topics}
            if paired == self.samples:
                return
        if batch[contract.SHIP_POSE]:
            yield record_of(batch, where, self._parameters, self.info.sea, self.info.point_m)
