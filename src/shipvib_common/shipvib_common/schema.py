"""The parameter schema: every parameter declared once, as data, with what it allows.

A configuration is a frozen dataclass derived from :class:`Config` whose fields are declared with
:func:`param`: default, description, unit and allowed values (an interval, open or closed at
either end; a "not given" sentinel outside it; integers only; a list of choices). Everything
else comes from that one declaration:

- validation: ``Config.__post_init__`` coerces and checks each field (:meth:`Spec.check`) and
  then runs the class's own rules across fields (:meth:`Config.check`); a bad value raises
  :class:`~shipvib_common.errors.ConfigError` "name must be <allowed>, got <value>";
- the ROS parameter descriptor of each field (``shipvib_common.parameters``): description,
  ``floating_point_range``/``integer_range`` as far as rcl can express them;
- the parameter checker and the launcher's checks (they build the same dataclasses);
- the generated parameter reference, ``docs/parameters.md``.

A bound that depends on another field (a draft within the hull depth, a cut-off below a tenth
of the sample rate) is stated in words in ``rule`` and checked in :meth:`Config.check`.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from collections.abc import Mapping
from typing import Any, ClassVar, TypeVar

from shipvib_common.errors import ConfigError

C = TypeVar("C", bound="Config")


def _is_number(value: Any) -> bool:
    """A real number that is not a bool (numpy scalars included: numpy registers them as numbers.Real)."""
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


@dataclasses.dataclass(frozen=True)
class Spec:
    """What one parameter is and allows (see :func:`param`)."""

    kind: type  # float, int, bool, str or tuple
    description: str
    unit: str = ""
    low: float = -math.inf
    high: float = math.inf
    low_open: bool = False
    high_open: bool = False
    unset: float | None = None
    unset_meaning: str = ""
    choices: tuple[str, ...] = ()
    rule: str = ""

    @property
    def interval(self) -> str:
        """The allowed interval with its unit, e.g. ``(0, 30] m`` ('' if unbounded)."""
        if self.low == -math.inf and self.high == math.inf:
            return ""
        lb = "(" if self.low_open else "["
        rb = ")" if self.high_open else "]"
        unit = f" {self.unit}" if self.unit else ""
        def bound(x: float) -> str:
            return str(int(x)) if self.kind is int and math.isfinite(x) else f"{x:g}"

        return f"{lb}{bound(self.low)}, {bound(self.high)}{rb}{unit}"

    @property
    def allowed(self) -> str:
        """What the value may be, in words: '0 (from level) or in (0, 30] m', 'one of a, b'."""
        if self.choices:
            text = "one of " + ", ".join(self.choices)
        elif self.kind is bool:
            text = "true or false"
        elif self.kind is str:
            text = "any text"
        elif self.kind is tuple:
            text = "a list"
        elif self.kind is int:
            text = f"an integer in {self.interval}" if self.interval else "an integer"
        else:
            text = f"in {self.interval}" if self.interval else "a finite number"
        if self.unset is not None:
            text = f"{self.unset:g} ({self.unset_meaning}) or {text}"
        return f"{text}, {self.rule}" if self.rule else text

    def check(self, name: str, value: Any) -> Any:
        """``value`` coerced to the parameter's type and checked; ConfigError naming ``name`` if not allowed.

        An integer is accepted for a float and a whole float for an integer; text choices are
        matched case-insensitively with ``_`` for ``-``; NaN is never allowed.
        """
        bad = ConfigError(f"{name} must be {self.allowed}, got {value!r}")
        if self.kind is bool:
            if not isinstance(value, bool):
                raise bad
            return value
        if self.kind is str:
            if not isinstance(value, str):
                raise bad
            if self.choices:
                key = value.strip().lower().replace("_", "-")
                if key not in self.choices:
                    raise bad
                return key
            return value
        if self.kind is tuple:
            if isinstance(value, str) or not hasattr(value, "__iter__"):
                raise bad
            items = list(value)
            if all(isinstance(v, str) for v in items):
                return tuple(items)
            if all(_is_number(v) for v in items):
                return tuple(float(v) for v in items)
            raise bad
        if not _is_number(value):
            raise bad
        try:
            if self.kind is int:
                if not float(value).is_integer():
                    raise bad
                number: float | int = int(value)  # compared as an integer: a seed may be 2**63 - 1
            else:
                number = float(value)
        except OverflowError:  # an integer beyond any float
            raise bad from None
        if self.kind is float and math.isnan(number):
            raise bad
        if self.unset is not None and number == self.unset:
            return number
        above = number > self.low if self.low_open else number >= self.low
        below = number < self.high if self.high_open else number <= self.high
        if not (above and below):
            raise bad
        return number

    def ros_range(self) -> tuple[float, float] | None:
        """The closed interval rcl can enforce (the sentinel included), or None if unbounded."""
        if self.kind not in (int, float) or (self.low == -math.inf and self.high == math.inf):
            return None
        low, high = self.low, self.high
        if self.unset is not None:
            low, high = min(low, self.unset), max(high, self.unset)
        return low, high


def param(default: Any, description: str, unit: str = "", *, low: float = -math.inf, high: float = math.inf,
          low_open: bool = False, high_open: bool = False, unset: float | None = None, unset_meaning: str = "",
          choices: tuple[str, ...] = (), rule: str = "") -> Any:
    """A configuration field: its default and its :class:`Spec` (the parameter's type is the default's).

    Parameters
    ----------
    default : float, int, bool, str or tuple
        Default value; its type is the parameter's type.
    description : str
        What the parameter means, with its unit in brackets, e.g. "significant wave height Hs [m]".
    unit : str
        SI unit of the bounds ('' for dimensionless).
    low, high, low_open, high_open
        The allowed interval; open ends excluded.
    unset, unset_meaning
        A "not given" value allowed outside the interval, and what it means.
    choices : tuple of str
        The allowed names of a text parameter.
    rule : str
        A constraint across fields, in words (checked in ``Config.check``).
    """
    kind = tuple if isinstance(default, (tuple, list)) else type(default)
    spec = Spec(kind, description, unit, low, high, low_open, high_open, unset, unset_meaning, tuple(choices), rule)
    if kind is tuple:
        return dataclasses.field(default_factory=lambda: tuple(default), metadata={"spec": spec})
    return dataclasses.field(default=default, metadata={"spec": spec})


def spec_of(field: dataclasses.Field) -> Spec:
    """The :class:`Spec` of a configuration field."""
    return field.metadata["spec"]


def specs(cls: type) -> dict[str, Spec]:
    """The :class:`Spec` of every field of a configuration class, by name (declaration order)."""
    return {f.name: spec_of(f) for f in dataclasses.fields(cls)}


def field_default(field: dataclasses.Field) -> Any:
    """The default of a configuration field."""
    if field.default is not dataclasses.MISSING:
        return field.default
    return field.default_factory()


class Config:
    """Base of every configuration dataclass: fields checked against their :class:`Spec`, then :meth:`check`.

    Subclasses are ``@dataclasses.dataclass(frozen=True)`` with every field declared by :func:`param`.
    """

    __dataclass_fields__: ClassVar[dict]

    def __post_init__(self) -> None:
        """Coerce and check every field, then the rules across fields."""
        for f in dataclasses.fields(self):
            object.__setattr__(self, f.name, spec_of(f).check(f.name, getattr(self, f.name)))
        self.check()

    def check(self) -> None:
        """Rules that involve several fields; raise ConfigError naming the parameter (none by default)."""

    @classmethod
    def from_values(cls: type[C], values: Mapping[str, Any]) -> C:
        """Build from raw values keyed by field name; names that are not fields are ignored."""
        names = {f.name for f in dataclasses.fields(cls)}
        return cls(**{k: v for k, v in values.items() if k in names})
