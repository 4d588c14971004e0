"""Node ``live_view``: the running graph on a Foxglove WebSocket server (``shipvib-run --view``).

Subscribes raw to every topic the graph publishes (the manifest's inputs of ``live_view``: the
contract's topics but the ones the recorder writes itself) and hands the CDR bytes to a
:class:`~shipvib_control.view.forwarder.Forwarder`, which serves them unchanged on
``ws://host:port`` (loopback only, :class:`~shipvib_control.view.config.ViewConfig`) together
with the frames. Open it in Foxglove: Open connection -> Foxglove WebSocket. It records nothing
and paces nothing: a slow client loses messages, the run does not wait for it. A malformed
message is not forwarded, and warned about at most every :data:`WARN_EVERY_S`; the node is
optional in the manifest: if it fails, the run goes on without it.
"""

from __future__ import annotations

from rclpy.node import Node

from shipvib_common import contract
from shipvib_common.manifest import LIVE_VIEW, node_name
from shipvib_common.node_main import run_node
from shipvib_common.parameters import declare_config
from shipvib_common.qos import DATA_QOS
from shipvib_control.bag.player import message_class
from shipvib_control.view.config import ViewConfig
from shipvib_control.view.forwarder import Forwarder

#: At most one warning about malformed messages per this many seconds (each gives the count so far).
WARN_EVERY_S = 5.0


class LiveView(Node):
    """Wiring: every topic of the graph in (serialized), the Foxglove server out."""

    def __init__(self, **node_kwargs) -> None:
        super().__init__(node_name(__name__), **node_kwargs)
        config = declare_config(self, ViewConfig)
        types = {topic: contract.TOPIC_TYPES[topic] for topic in LIVE_VIEW.inputs}
        logger = self.get_logger()
        self.forwarder = Forwarder(config, types, DATA_QOS.depth,
                                   warn=lambda text: logger.warning(text, throttle_duration_sec=WARN_EVERY_S))
        for topic, kind in types.items():  # the data QoS takes the latched topics' last message too
            self.create_subscription(message_class(kind), topic,
                                     lambda data, topic=topic: self.forwarder.forward(topic, data), DATA_QOS, raw=True)
        self.get_logger().info(f"live view on {config.url} (Foxglove: Open connection -> Foxglove WebSocket)")

    def destroy_node(self) -> None:
        """Stop the server, then destroy the node."""
        self.forwarder.close()
        super().destroy_node()


def main(args: list[str] | None = None) -> int:
    """Run the live view until Ctrl-C or the end of the run."""
    return run_node(LiveView, args)


if __name__ == "__main__":
    raise SystemExit(main())
