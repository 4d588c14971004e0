"""The live view's server: ROS 2 messages in as CDR bytes, out unchanged on a Foxglove WebSocket server.

Each topic becomes a channel (message encoding ``cdr``, schema ``ros2msg``: what a bag's MCAP file
holds) when its first message arrives, so a client sees the topics the running graph publishes;
the frames go out as Foxglove ``FrameTransforms`` on :data:`TF_TOPIC`. Every message is logged at
its simulation time (:class:`~shipvib_control.view.log_time.LogTimes`); the server has the ``time``
capability and broadcasts /clock's time, so a client's clock is the run's. A client that subscribes
to a latched topic (:data:`LATCHED_TOPICS`) gets its message at once, and on :data:`TF_TOPIC` the
fixed frames: a message logged goes to every subscribed client (the SDK has no per-client send), so
the clients already there get that one message again, a harmless duplicate of a latched message.
Per-sample topics are not sent again: a client would get a duplicate, older than what it has.
A message that cannot be read (truncated, say) is skipped (or, read for its frame after it was
forwarded, its frame is), counted in :attr:`Forwarder.malformed` and reported through ``warn``; it
never stops the server. Clients cannot publish (no ``clientPublish`` capability), call services
or set parameters.
"""

from __future__ import annotations

import struct
from collections.abc import Callable

import foxglove.channels  # binds foxglove too (the SDK's top level: Channel, Context, start_server)
from foxglove.websocket import Capability, ChannelView, Client, ServerListener

from shipvib_common import contract
from shipvib_common.errors import ConfigError
from shipvib_control.bag.tf import POSE_CHILD_FRAMES
from shipvib_control.view.config import ViewConfig
from shipvib_control.view.frames import fixed_transforms, pose_transforms
from shipvib_control.view.log_time import LogTimes
from shipvib_control.view.schemas import ros2msg_schema

#: The channel of the frames (Foxglove FrameTransforms), named like the bag's tf2_msgs/TFMessage topic.
TF_TOPIC = contract.TF
SERVER_NAME = "shipvib live view"
#: The latched topics the graph publishes (LATCHED_QOS: set-up data and the run's end): their one message is
#: sent again to a client that subscribes late. The contract's, less what only the recorder writes.
LATCHED_TOPICS = contract.LATCHED_TOPICS - set(contract.SYNTHESISED_TOPICS)
#: What reading a malformed message (truncated, not little-endian CDR, a frame_id that is not UTF-8, a stamp out
#: of range) raises.
MALFORMED = (ValueError, struct.error, IndexError, OverflowError)


class Forwarder(ServerListener):
    """A Foxglove WebSocket server on ``config.host:config.port`` forwarding the messages of ``types``' topics.

    ``types`` maps each topic to its ROS 2 message type (``pkg/msg/Type``); ``depth`` is the
    subscriptions' history depth (:class:`~shipvib_control.view.log_time.LogTimes`); ``warn`` is told
    of each malformed message (the node rate-limits it). ConfigError if the server cannot listen
    there (the port is taken, say).
    """

    def __init__(self, config: ViewConfig, types: dict[str, str], depth: int,
                 warn: Callable[[str], None] = lambda text: None) -> None:
        self._types = types
        self._times = LogTimes(types, depth)
        self._warn = warn
        self.malformed = 0  # messages (or their frames) skipped: they could not be read
        self._context = foxglove.Context()  # this server's channels only (another live view may share the process)
        self._channels: dict[str, foxglove.Channel] = {}
        self._latched: dict[str, tuple[bytes, int]] = {}  # each latched topic's message and its log time
        self._tf = foxglove.channels.FrameTransformsChannel(TF_TOPIC, context=self._context)
        try:
            self.server = foxglove.start_server(name=SERVER_NAME, host=config.host, port=config.port,
                                                capabilities=[Capability.Time], server_listener=self,
                                                context=self._context)
        except RuntimeError as err:
            raise ConfigError(f"port: the live view cannot listen on {config.host}:{config.port}: {err}") from None
        self._tf.log(fixed_transforms(0), log_time=0)

    def forward(self, topic: str, data: bytes) -> None:
        """Log one serialized message of ``topic`` unchanged at its simulation time (with the messages it pairs)."""
        try:
            ready = self._times.add(topic, data)
        except MALFORMED as err:
            self._malformed(topic, err)
            return
        for name, message, t_ns in ready:
            try:
                self._log(name, message, t_ns)
            except MALFORMED as err:
                self._malformed(name, err)

    def _log(self, topic: str, data: bytes, t_ns: int) -> None:
        """Log one message at ``t_ns``; its frame, if it places one; /clock's time to the clients."""
        channel = self._channels.get(topic)
        if channel is None:
            channel = self._channels[topic] = foxglove.Channel(
                topic, schema=ros2msg_schema(self._types[topic]), message_encoding="cdr", context=self._context)
        channel.log(data, log_time=t_ns)
        if topic in LATCHED_TOPICS:
            self._latched[topic] = (data, t_ns)
        if topic == contract.CLOCK:
            self.server.broadcast_time(t_ns)
        elif topic in POSE_CHILD_FRAMES and self._tf.has_sinks():  # encoded only while a client looks at the frames
            self._tf.log(pose_transforms(topic, data), log_time=t_ns)

    def _malformed(self, topic: str, err: Exception) -> None:
        self.malformed += 1
        self._warn(f"{topic}: skipped a message that cannot be read ({type(err).__name__}: {err}); "
                   f"{self.malformed} so far")

    def on_subscribe(self, client: Client, channel: ChannelView) -> None:
        """A new subscriber to a latched topic gets its message now; to the frames' channel, the fixed frames."""
        if channel.topic == TF_TOPIC:
            now = self._times.now_ns
            self._tf.log(fixed_transforms(now), log_time=now)
        elif channel.topic in self._latched:
            data, t_ns = self._latched[channel.topic]
            self._channels[channel.topic].log(data, log_time=t_ns)

    def close(self) -> None:
        """Stop the server (clients are disconnected)."""
        self.server.stop()
