"""A node that is not part of the graph: the manifest tests add it as an entry of their own."""

from __future__ import annotations

import dataclasses

from rclpy.node import Node
from rclpy.task import Future

from shipvib_common.parameters import declare_config
from shipvib_common.schema import Config, param


@dataclasses.dataclass(frozen=True)
class DummyConfig(Config):
    """The dummy node's one parameter."""

    dummy_gain: float = param(1.0, "a gain of the dummy node [-]", low=0.0, high=2.0)


class DummyNode(Node):
    """Declares its parameters, then is done at once (it ends a dummy graph)."""

    def __init__(self, **node_kwargs) -> None:
        super().__init__("dummy", **node_kwargs)
        self.config = declare_config(self, DummyConfig)
        self.done = Future()
        self.done.set_result(True)
