"""Range and choice checks for values that are not ROS parameters (constructor arguments, CLI options).

Both use the parameter schema's :class:`~shipvib_common.schema.Spec`, so a bad value is
reported exactly as a bad parameter is: ConfigError "name must be in [low, high] unit, got value".
"""

from __future__ import annotations

from shipvib_common.schema import Spec


def check_range(name: str, value: float, low: float, high: float, unit: str = "", *,
                low_open: bool = False, high_open: bool = False) -> float:
    """Return ``value`` as a float, or raise ConfigError "name must be in [low, high] unit, got value".

    ``low_open``/``high_open`` exclude the bound; NaN is refused, and so is an infinity unless a
    closed bound is infinite.
    """
    return Spec(float, "", unit, low, high, low_open, high_open).check(name, value)


def check_choice(name: str, value: object, choices: tuple[str, ...]) -> str:
    """The canonical form of ``value`` (lower case, ``_`` -> ``-``) if it is one of ``choices``.

    Otherwise ConfigError "name must be one of a, b, c, got value".
    """
    return Spec(str, "", choices=tuple(choices)).check(name, str(value))
