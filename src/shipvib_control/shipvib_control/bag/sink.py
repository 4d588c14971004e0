"""Write serialized ROS 2 messages to a rosbag2 MCAP bag with deterministic timestamps.

Every message is written unchanged (CDR bytes from a raw subscription). Its bag
timestamp is the sample time, not the arrival time, so the same run gives the same bag:
a stamped message (PoseStamped, Clock, JointState) uses its own stamp; a MarkerArray the stamp
of its first marker (an empty one: the last stamp seen); the k-th message of a
Float64MultiArray topic uses the stamp of the k-th message of its sibling (see
``STAMP_SIBLING`` in the contract) and waits for it if it arrives first.

Given :class:`~shipvib_control.bag.tf.PoseTransforms`, the sink writes TF too: /tf_static at
t = 0 when it opens, and after each pose that gives a transform its TFMessage on /tf, at the
pose's stamp. The topics it writes itself (TF, and what :meth:`BagSink.synthesise` is given) are
listed in ``custom_data["shipvib.synthesised_topics"]``. Closed, the bag's metadata names ROS 2
Jazzy as its distribution (``metadata.set_ros_distro``).
"""

from __future__ import annotations

from collections import defaultdict, deque
from pathlib import Path

import yaml
from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime
from rosbags.rosbag2 import StoragePlugin, Writer

from shipvib_common.contract import STAMP_SIBLING, TF, TF_STATIC, TOPIC_TYPES
from shipvib_control.bag.cdr import STAMPED_TYPES, TYPESTORE, own_stamp_ns
from shipvib_control.bag.metadata import RECORDER_KEY, SYNTHESISED_KEY, set_ros_distro, tool_description
from shipvib_control.bag.tf import PoseTransforms, static_transforms


def bag_qos(depth: int, reliable: bool, transient_local: bool) -> Qos:
    """A rosbag2 offered-QoS entry (rosbags' form) for the metadata of a topic."""
    never = QosTime(sec=0, nsec=0)
    return Qos(
        history=QosHistory.KEEP_LAST,
        depth=depth,
        reliability=QosReliability.RELIABLE if reliable else QosReliability.BEST_EFFORT,
        durability=QosDurability.TRANSIENT_LOCAL if transient_local else QosDurability.VOLATILE,
        deadline=never,
        lifespan=never,
        liveliness=QosLiveliness.AUTOMATIC,
        liveliness_lease_duration=never,
        avoid_ros_namespace_conventions=False,
    )


class BagSink:
    """An open MCAP bag that takes serialized messages by topic.

    Parameters
    ----------
    path : Path
        Bag directory to create (must not exist).
    qos : dict
        Offered QoS (rosbags ``Qos``) per topic to record; the topics' types come from
        the contract.
    stamped_at_zero : set of str
        Topics without a header that are written at t = 0 (latched set-up data).
    transforms : PoseTransforms, optional
        Write /tf and /tf_static (both must be in ``qos``) from the poses written.
    tool : str
        The tool that writes the bag (e.g. ``"recorder"``), named with its version in
        ``custom_data["shipvib.recorder"]``; empty: not named.

    """

    def __init__(self, path: Path, qos: dict[str, Qos], stamped_at_zero: frozenset[str] = frozenset(),
                 transforms: PoseTransforms | None = None, tool: str = "") -> None:
        if transforms is not None and not {TF, TF_STATIC} <= qos.keys():
            raise ValueError(f"a bag with transforms needs {TF} and {TF_STATIC} among its topics")
        self.path = Path(path)
        self._writer = Writer(self.path, version=9, storage_plugin=StoragePlugin.MCAP)
        self._writer.open()
        self._connections = {
            topic: self._writer.add_connection(
                topic, TOPIC_TYPES[topic], typestore=TYPESTORE, offered_qos_profiles=[profile]
            )
            for topic, profile in qos.items()
        }
        self._at_zero = stamped_at_zero
        self._stamps: dict[str, list[int]] = defaultdict(list)
        self._waiting: dict[str, deque[bytes]] = defaultdict(deque)
        self.counts: dict[str, int] = dict.fromkeys(qos, 0)
        self.last_stamp_ns = 0
        self.closed = False
        self.warnings: list[str] = []  # what went wrong in finishing the bag (it is still readable)
        self._transforms = transforms
        self._synthesised: dict[str, None] = {}  # topics the sink writes itself, in order (an ordered set)
        if tool:
            self.set_custom_data(RECORDER_KEY, tool_description(tool))
        if transforms is not None:
            self.synthesise(TF_STATIC, 0, static_transforms())
            self._synthesised[TF] = None

    def write(self, topic: str, data: bytes) -> int | None:
        """Record one serialized message of ``topic``; its bag time [ns], None for a header-less one still waiting."""
        if topic in STAMP_SIBLING:
            self._waiting[topic].append(bytes(data))
            self._flush(topic)
            return None
        msgtype = TOPIC_TYPES[topic]
        stamp = own_stamp_ns(msgtype, data)
        if msgtype in STAMPED_TYPES:
            self._stamps[topic].append(stamp)
        if stamp is None:
            stamp = 0 if topic in self._at_zero else self.last_stamp_ns
        self._put(topic, stamp, data)
        transform = self._transforms.message(topic, data) if self._transforms is not None else None
        if transform is not None:
            self._put(TF, stamp, transform)
        for child, sibling in STAMP_SIBLING.items():
            if sibling == topic and self._waiting[child]:
                self._flush(child)
        return stamp

    def _flush(self, topic: str) -> None:
        stamps = self._stamps[STAMP_SIBLING[topic]]
        queue = self._waiting[topic]
        while queue and self.counts[topic] < len(stamps):
            self._put(topic, stamps[self.counts[topic]], queue.popleft())

    def _put(self, topic: str, stamp_ns: int, data: bytes) -> None:
        self._writer.write(self._connections[topic], stamp_ns, data)
        self.counts[topic] += 1
        self.last_stamp_ns = max(self.last_stamp_ns, stamp_ns)

    def synthesise(self, topic: str, stamp_ns: int, data: bytes) -> None:
        """Record one serialized message of ``topic`` that no node published, at ``stamp_ns``."""
        self._put(topic, stamp_ns, data)
        self._synthesised[topic] = None

    def set_custom_data(self, key: str, value: str) -> None:
        """Store a string in the bag's metadata (``custom_data``)."""
        self._writer.set_custom_data(key, value)

    def close(self) -> None:
        """Write what is still pending at the last stamp seen, and close the bag (its metadata: ROS 2 Jazzy).

        Closing twice does nothing. A bag whose ros_distro cannot be rewritten stays as rosbags wrote it
        (readable; ``ros_distro: rosbags``), with the reason in :attr:`warnings`.
        """
        if self.closed:
            return
        self.closed = True
        for topic, queue in self._waiting.items():
            while queue:
                self._put(topic, self.last_stamp_ns, queue.popleft())
        if self._synthesised:
            self.set_custom_data(SYNTHESISED_KEY, ",".join(self._synthesised))
        self._writer.close()
        try:
            set_ros_distro(self.path)
        except (OSError, UnicodeError, ValueError, yaml.YAMLError) as err:
            self.warnings.append(f"the bag's ros_distro is left as written: {err}")
