"""The argument parser of every shipvib command line: a bad option is one line and exit status 2."""

from __future__ import annotations

import argparse
import sys
from typing import NoReturn


class OneLineParser(argparse.ArgumentParser):
    """argparse without the usage dump on an error: ``prog: error: message`` and exit status 2."""

    def error(self, message: str) -> NoReturn:
        """Print one line naming the problem and exit 2."""
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        raise SystemExit(2)
