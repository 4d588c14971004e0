"""The parameter schema: what a declaration allows, says and hands to rcl."""

import dataclasses
import math

import numpy as np
import pytest

from shipvib_common.errors import ConfigError
from shipvib_common.schema import Config, Spec, param, specs

HS = Spec(float, "significant wave height Hs [m]", "m", 0.0, 30.0, low_open=True, unset=0.0, unset_meaning="from level")
LEVEL = Spec(int, "sea state", "", 0, 9, unset=-1, unset_meaning="not given")


def test_allowed_values_in_words():
    assert HS.allowed == "0 (from level) or in (0, 30] m"
    assert LEVEL.allowed == "-1 (not given) or an integer in [0, 9]"
    assert Spec(str, "", choices=("a", "b")).allowed == "one of a, b"
    assert Spec(float, "", "Hz", 0.0, 1.0, rule="at most 0.1 * rate").allowed == "in [0, 1] Hz, at most 0.1 * rate"
    assert Spec(int, "", "", 1, math.inf).allowed == "an integer in [1, inf]"


@pytest.mark.parametrize(("spec", "value", "expected"), [
    (HS, 5, 5.0), (HS, np.float32(2.5), 2.5), (HS, 0.0, 0.0), (HS, 30.0, 30.0),
    (LEVEL, 6.0, 6), (LEVEL, np.int64(-1), -1),
    (Spec(int, "", "", 0, 2**63 - 1), 2**63 - 1, 2**63 - 1),  # compared as integers, not floats
    (Spec(str, "", choices=("pierson-moskowitz",)), " Pierson_Moskowitz", "pierson-moskowitz"),
    (Spec(tuple, ""), [1, 2.5], (1.0, 2.5)), (Spec(tuple, ""), ["a"], ("a",)),
    (Spec(float, "", "m", 0.0, math.inf, low_open=True), math.inf, math.inf),
])
def test_accepted_values_are_coerced_to_the_parameter_type(spec, value, expected):
    checked = spec.check("p", value)
    assert checked == expected and type(checked) is type(expected)


@pytest.mark.parametrize(("spec", "value"), [
    (HS, 31.0), (HS, -1.0), (HS, math.nan), (HS, math.inf), (HS, "3"), (HS, True), (HS, 10**400),
    (LEVEL, 10), (LEVEL, -2), (LEVEL, 2.5), (LEVEL, math.inf),
    (Spec(int, "", "", 0, 2**63 - 1), 2**63), (Spec(bool, ""), 1), (Spec(str, ""), 3),
    (Spec(str, "", choices=("a",)), "b"), (Spec(tuple, ""), "ab"), (Spec(tuple, ""), [1, "a"]),
    (Spec(float, "", "", 0.0, 1.0, high_open=True), 1.0),
])
def test_refused_values_name_the_parameter_and_what_it_allows(spec, value):
    with pytest.raises(ConfigError) as err:
        spec.check("p", value)
    assert str(err.value) == f"p must be {spec.allowed}, got {value!r}"


def test_rcl_gets_the_closed_hull_of_the_interval_and_the_sentinel():
    assert HS.ros_range() == (0.0, 30.0) and LEVEL.ros_range() == (-1, 9)
    assert Spec(str, "").ros_range() is None and Spec(float, "").ros_range() is None


@dataclasses.dataclass(frozen=True)
class Pair(Config):
    low_hz: float = param(1.0, "lower [Hz]", "Hz", low=0.0, high=10.0)
    high_hz: float = param(2.0, "upper [Hz]", "Hz", low=0.0, high=10.0, rule="above low_hz")

    def check(self) -> None:
        if not self.high_hz > self.low_hz:
            raise ConfigError(f"high_hz must be above low_hz = {self.low_hz:g} Hz, got {self.high_hz!r}")


def test_a_configuration_checks_each_field_then_its_rules_across_fields():
    assert Pair(low_hz=3, high_hz=4) == Pair(3.0, 4.0)
    with pytest.raises(ConfigError, match=r"^low_hz must be in \[0, 10\] Hz, got 11"):
        Pair(low_hz=11)
    with pytest.raises(ConfigError, match="^high_hz must be above low_hz = 3 Hz, got 2.0"):
        Pair(low_hz=3)
    assert Pair.from_values({"low_hz": 0.5, "unrelated": 1}) == Pair(0.5, 2.0)
    assert list(specs(Pair)) == ["low_hz", "high_hz"] and specs(Pair)["high_hz"].rule == "above low_hz"
