"""The two errors a shipvib program reports in one line instead of a traceback.

- :class:`ConfigError`: a parameter (or an option that sets one) has a value that is not
  allowed. The message names the parameter and its allowed range; the program exits 2.
- :class:`DivergedError`: a model left the domain where it means anything (a state that is no
  longer finite, a leg a stroke beyond its end). The program exits 1.

Anything else raised in a node or a tool is a bug and keeps its traceback.
"""


class ConfigError(ValueError):
    """A bad parameter value: the message names the parameter and what is allowed (exit status 2)."""


class DivergedError(RuntimeError):
    """A model left its domain (e.g. a state that is no longer finite): exit status 1."""
