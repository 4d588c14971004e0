"""Parameters of the live view node (kept apart from the node so that the checker needs no rclpy)."""

from __future__ import annotations

import dataclasses

from shipvib_common.schema import Config, param

#: The addresses the live view may listen on: this machine's loopback addresses, literally. The Foxglove WebSocket
#: protocol has no authentication, so the server is never reachable from another host; a host name (``localhost``)
#: is refused, since it binds to whatever the resolver says.
LOOPBACK_HOSTS = ("127.0.0.1", "::1")


@dataclasses.dataclass(frozen=True)
class ViewConfig(Config):
    """Parameters of the live view: where its Foxglove WebSocket server listens."""

    host: str = param("127.0.0.1", "address the Foxglove WebSocket server listens on: a loopback address, "
                      "literally (the protocol has no authentication; the server is not reachable from another "
                      "machine)",
                      choices=LOOPBACK_HOSTS)
    port: int = param(8765, "TCP port of the Foxglove WebSocket server", low=1024, high=65535)

    @property
    def url(self) -> str:
        """The address a Foxglove client opens, e.g. ``ws://127.0.0.1:8765``."""
        host = f"[{self.host}]" if ":" in self.host else self.host
        return f"ws://{host}:{self.port}"
