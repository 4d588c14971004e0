"""The ``main()`` of every shipvib node: init, spin on an EventsExecutor, always shut down."""

from __future__ import annotations

import faulthandler
import signal
import sys
from collections.abc import Callable

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from rclpy.task import Future

from shipvib_common.errors import ConfigError, DivergedError

# The spin loop looks at its stop conditions this often [s].
SPIN_SLICE_S = 0.2
# Once a node starts to shut down, its process must be gone within this time [s]. A teardown
# that hangs (in the middleware, say) dumps every thread's stack to stderr and exits 1.
SHUTDOWN_GRACE_S = 10.0


class StopRequest:
    """SIGINT/SIGTERM/SIGHUP handler that only records the signal; the spin loop acts on it.

    rclpy's own handlers shut the context down at once, in whatever callback is running,
    so a Ctrl-C could make a publish fail mid-callback. Here the loop stops between
    slices and the node is torn down with no callback in flight.
    """

    def __init__(self) -> None:
        self.signum: int | None = None
        for signum in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
            signal.signal(signum, self)

    def __call__(self, signum: int, frame: object) -> None:
        self.signum = signum

    @property
    def requested(self) -> bool:
        """Whether a stop signal has arrived."""
        return self.signum is not None


def run_node(make_node: Callable[[], Node], args: list[str] | None = None) -> int:
    """Build the node and spin it until SIGINT, SIGTERM, SIGHUP, external shutdown or its ``done`` future.

    A node that finishes on its own (e.g. the recorder once the run is complete) exposes
    ``done``, an ``rclpy.task.Future``, and may set ``exit_code``. A :class:`ConfigError` (a bad parameter) is
    printed as one line and gives exit code 2; a :class:`DivergedError` (a model left its domain) exit code 1.
    Any other exception is a bug: it keeps its traceback. A node stopped by a signal with nothing
    else to report exits 128 + the signal number (130 for Ctrl-C, 143 for SIGTERM).
    Meant as a process's ``main``: from the start of shutdown the process has
    :data:`SHUTDOWN_GRACE_S` to exit before a watchdog ends it.
    """
    stop = StopRequest()
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    node = None
    executor = None
    code = 0
    try:
        if not stop.requested:
            node = make_node()
            executor = EventsExecutor()
            executor.add_node(node)
            done = getattr(node, "done", None) or Future()
            # Spin in slices: the loop must see the stop request, and EventsExecutor.spin()
            # would not return for it.
            while not stop.requested and rclpy.ok(context=node.context) and not done.done():
                executor.spin_until_future_complete(done, timeout_sec=SPIN_SLICE_S)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        code = 2
    except DivergedError as err:
        print(f"error: {err}", file=sys.stderr)
        code = 1
    finally:
        faulthandler.dump_traceback_later(SHUTDOWN_GRACE_S, exit=True)
        if executor is not None:
            executor.shutdown()
        if node is not None:
            node.destroy_node()
            code = code or getattr(node, "exit_code", 0)
        rclpy.try_shutdown()
    if not code and stop.requested:
        code = 128 + stop.signum  # stopped by a signal: 130 for Ctrl-C, as a shell reports it
    return code
