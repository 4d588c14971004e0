"""Start a set of processes, watch them, and stop them all: the launcher's process supervision.

Each process runs in a session (and process group) of its own, so a terminal's Ctrl-C or
hang-up reaches the supervisor alone, and a signal sent to the group also reaches a program
started under a wrapper (``ros2 run`` execs nothing: the node is its child). Stopping sends
every group SIGTERM, in start order, and kills a group still alive after the grace time, naming
it. A stop signal (SIGINT, SIGTERM, SIGHUP) only sets a flag that the watch loop acts on, and a
second one while the processes stop changes nothing. An optional process (a viewer the run does
not need) that exits is logged, once, with its status, and the watch goes on. Nothing here knows
about ROS.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

#: How often the watch loop looks at the processes and the stop flag [s].
POLL_S = 0.05
#: How long a killed group may take to vanish (SIGKILL acts at once, the exit is asynchronous) [s].
KILL_WAIT_S = 5.0
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)


def group_alive(pgid: int) -> bool:
    """Whether any live (non-zombie) process is in process group ``pgid`` (Linux /proc)."""
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as f:
                stat = f.read()
        except OSError:
            continue
        # "pid (comm) state ppid pgrp ...": comm may hold spaces and parentheses
        state, _ppid, pgrp = stat.rsplit(")", 1)[1].split()[:3]
        if int(pgrp) == pgid and state != "Z":
            return True
    return False


@dataclass
class Child:
    """One supervised process."""

    name: str
    argv: list[str]
    popen: subprocess.Popen | None = None

    @property
    def pgid(self) -> int:
        """Its process group (its own pid: it leads a session)."""
        return self.popen.pid


@dataclass
class Supervisor:
    """Start ``commands`` (name, argv) in order, each in its own session; see the module docstring.

    The exit of a command named in ``optional`` is logged and does not end :meth:`wait_first_exit`.
    """

    commands: Sequence[tuple[str, list[str]]]
    env: dict[str, str] | None = None
    grace_s: float = 20.0
    log: Callable[[str], None] = field(default=lambda text: print(text, file=sys.stderr, flush=True))
    optional: frozenset[str] = frozenset()
    stop_signal: int | None = None
    children: list[Child] = field(default_factory=list)
    optional_gone: list[Child] = field(default_factory=list)  # the optional children that have exited, in order

    def __enter__(self) -> Supervisor:
        """Take over the stop signals (they set :attr:`stop_signal`)."""
        self._previous = {s: signal.signal(s, self._on_signal) for s in STOP_SIGNALS}
        return self

    def __exit__(self, *exc: object) -> None:
        """Stop whatever still runs and give the signals back."""
        self.stop_all()
        for signum, handler in self._previous.items():
            signal.signal(signum, handler)

    def _on_signal(self, signum: int, frame: object) -> None:
        if self.stop_signal is None:
            self.stop_signal = signum

    def start(self) -> None:
        """Start every command, in order (a stop signal that arrives meanwhile ends the starting)."""
        for name, argv in self.commands:
            if self.stop_signal is not None:
                return
            child = Child(name, list(argv))
            child.popen = subprocess.Popen(argv, env=self.env, start_new_session=True)
            self.children.append(child)

    def wait_first_exit(self) -> tuple[Child, int] | None:
        """Block until a child exits (returns it and its status) or a stop signal arrives (returns None).

        An optional child's exit is logged, once, and the wait goes on (see :attr:`optional_gone`).
        """
        while self.stop_signal is None:
            for child in self.children:  # the optional ones first: one gone is named even if the run ends now
                if child.name in self.optional and child not in self.optional_gone and child.popen.poll() is not None:
                    self.optional_gone.append(child)
                    self.log(f"{child.name} exited (status {child.popen.returncode}); it is optional: "
                             "the run goes on without it")
            for child in self.children:
                status = child.popen.poll()
                if status is not None and child.name not in self.optional:
                    return child, status
            time.sleep(POLL_S)
        return None

    def stop_all(self) -> None:
        """SIGTERM to every running group; SIGKILL (named in the log) to a group alive after the grace time."""
        running = [c for c in self.children if c.popen.poll() is None or group_alive(c.pgid)]
        for child in running:
            try:
                os.killpg(child.pgid, signal.SIGTERM)
            except ProcessLookupError:
                pass
        deadline = time.monotonic() + self.grace_s
        for child in running:
            while (child.popen.poll() is None or group_alive(child.pgid)) and time.monotonic() < deadline:
                time.sleep(POLL_S)
            if child.popen.poll() is None or group_alive(child.pgid):
                self.log(f"{child.name} still running {self.grace_s:g} s after SIGTERM; killing it")
                try:
                    os.killpg(child.pgid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
                child.popen.wait()
                gone = time.monotonic() + KILL_WAIT_S
                while group_alive(child.pgid) and time.monotonic() < gone:
                    time.sleep(POLL_S)
