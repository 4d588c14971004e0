"""Process supervision without ROS: first exit, stop in order, kill and name what ignores SIGTERM."""

import os
import signal
import sys
import time
from pathlib import Path

from shipvib_control.graph.supervisor import Supervisor, group_alive

PY = sys.executable
SLEEP = [PY, "-c", "import time; time.sleep(60)"]


def stubborn(ready: Path) -> list[str]:
    """A parent that ignores SIGTERM with a child in its group that does too (a hung node under a wrapper).

    It creates ``ready`` once both ignore the signal.
    """
    child = (f"import signal, time; signal.signal(signal.SIGTERM, signal.SIG_IGN); open({str(ready)!r}, 'w'); "
             "time.sleep(60)")
    return [PY, "-c", "import signal, subprocess, sys, time; signal.signal(signal.SIGTERM, signal.SIG_IGN); "
            f"subprocess.Popen([sys.executable, '-c', {child!r}]); time.sleep(60)"]


def wait_for(path: Path, timeout_s: float = 30.0) -> None:
    """Until ``path`` exists (the child says it is ready)."""
    deadline = time.monotonic() + timeout_s
    while not path.exists():
        assert time.monotonic() < deadline, f"{path} never appeared"
        time.sleep(0.01)


def test_the_first_child_to_exit_is_reported_with_its_status_and_the_rest_are_stopped():
    log = []
    with Supervisor([("sleeper", SLEEP), ("quitter", [PY, "-c", "raise SystemExit(3)"])], grace_s=10,
                    log=log.append) as sup:
        sup.start()
        child, status = sup.wait_first_exit()
        assert (child.name, status) == ("quitter", 3)
        sleeper = sup.children[0]
        assert group_alive(sleeper.pgid)
        sup.stop_all()
        assert sleeper.popen.returncode == -signal.SIGTERM and not group_alive(sleeper.pgid)
    assert log == []  # everything stopped on SIGTERM: nothing killed


def test_each_child_leads_its_own_session():
    with Supervisor([("sleeper", SLEEP)]) as sup:
        sup.start()
        (child,) = sup.children
        assert os.getsid(child.popen.pid) == child.popen.pid != os.getsid(0)


def test_a_group_that_ignores_sigterm_is_killed_after_the_grace_time_and_named(tmp_path):
    log = []
    ready = tmp_path / "ready"
    with Supervisor([("stubborn", stubborn(ready))], grace_s=0.5, log=log.append) as sup:
        sup.start()
        (child,) = sup.children
        wait_for(ready)
        sup.stop_all()
        assert child.popen.returncode == -signal.SIGKILL and not group_alive(child.pgid)
    assert log == ["stubborn still running 0.5 s after SIGTERM; killing it"]


def test_a_stop_signal_ends_the_wait_and_a_second_one_changes_nothing():
    with Supervisor([("sleeper", SLEEP)]) as sup:
        sup.start()
        signal.raise_signal(signal.SIGTERM)  # what `kill` or a terminal sends the launcher
        signal.raise_signal(signal.SIGINT)
        assert sup.wait_first_exit() is None
        assert sup.stop_signal == signal.SIGTERM
        (child,) = sup.children
    assert child.popen.returncode == -signal.SIGTERM  # leaving the block stopped it
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler  # handlers given back


def test_an_optional_child_s_exit_is_logged_once_and_the_wait_goes_on_to_the_next_exit(tmp_path):
    log = []
    go = tmp_path / "go"

    def logged(text: str) -> None:  # the supervisor has seen the viewer's exit: now the main child may end
        log.append(text)
        go.touch()

    main = [PY, "-c", f"import os, time\nwhile not os.path.exists({str(go)!r}): time.sleep(0.01)\nraise SystemExit(0)"]
    with Supervisor([("main", main), ("viewer", [PY, "-c", "raise SystemExit(3)"]), ("sleeper", SLEEP)],
                    grace_s=10, log=logged, optional=frozenset({"viewer"})) as sup:
        sup.start()
        child, status = sup.wait_first_exit()
        assert (child.name, status) == ("main", 0)  # the run's status: the viewer's 3 changes nothing
        assert [c.name for c in sup.optional_gone] == ["viewer"]
        assert group_alive(sup.children[2].pgid)  # the rest still runs until stopped
    assert log == ["viewer exited (status 3); it is optional: the run goes on without it"]
