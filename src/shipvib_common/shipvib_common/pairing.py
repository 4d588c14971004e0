"""Pair the k-th messages of two topics that describe the same sample.

The contract (docs/topics.md): "The k-th /platform/reference and the k-th /platform/leg_setpoints of a run
belong to the same sample." The same holds for /clock and /waves/elevation. A
Float64MultiArray has no header, so its time is that of its stamped partner.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from typing import Any


class KthPairer:
    """Calls ``on_pair(stamped, data)`` once the k-th message of both streams has arrived."""

    def __init__(self, on_pair: Callable[[Any, Any], None]) -> None:
        self._on_pair = on_pair
        self._stamped: deque = deque()
        self._data: deque = deque()

    def stamped(self, msg: Any) -> None:
        """Take the next message of the stamped stream."""
        self._stamped.append(msg)
        self._drain()

    def data(self, msg: Any) -> None:
        """Take the next message of the header-less stream."""
        self._data.append(msg)
        self._drain()

    def _drain(self) -> None:
        while self._stamped and self._data:
            self._on_pair(self._stamped.popleft(), self._data.popleft())
