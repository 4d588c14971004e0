"""What every shipvib command line shares: bad input is one line naming the problem and exit status 2.

A tool parses with :class:`OneLineParser` (argparse without the usage dump), raises
:class:`InputError` for input it refuses (an option, an unreadable or unwritable file), and runs
through :func:`run_cli`, which turns that into ``prog: error: message`` and status 2.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from typing import NoReturn


class InputError(Exception):
    """Bad command-line input or an unusable file: reported on one line, exit status 2."""


class OneLineParser(argparse.ArgumentParser):
    """argparse whose errors are an :class:`InputError` (one line), not a usage dump."""

    def error(self, message: str) -> NoReturn:
        """Refuse the command line in one line."""
        raise InputError(message)


def run_cli(prog: str, run: Callable[[], object]) -> int:
    """Run a tool's body: 0 when it returns, 2 with one line on an :class:`InputError` (``--help``: its status)."""
    try:
        run()
    except InputError as err:
        print(f"{prog}: error: {err}", file=sys.stderr)
        return 2
    except SystemExit as done:  # --help
        return int(done.code or 0)
    return 0
