"""Every parameter's declared interval is the one validation enforces, probed from both sides.

The documentation, the ROS descriptors and the checks all come from one declaration per
parameter (shipvib_common.schema); this probes that declaration against the configuration
classes as the nodes build them: values just outside the interval are refused with a message
naming the parameter and the same interval, values just inside are not refused by it (another
rule, such as the steepness of a sea, may still refuse them, naming itself).
"""

import dataclasses
import math

import pytest

from shipvib_common.errors import ConfigError
from shipvib_common.manifest import GRAPH
from shipvib_common.schema import spec_of

FIELDS = [(cls, f) for node in GRAPH for cls in node.config_classes() for f in dataclasses.fields(cls)]
BOUNDED = [(cls, f) for cls, f in FIELDS if spec_of(f).interval]


def probe(cls, field, value):
    try:
        cls(**{field.name: value})
    except ConfigError as err:
        return str(err)
    return None


def test_every_parameter_has_a_description_and_every_number_a_bound():
    for cls, f in FIELDS:
        spec = spec_of(f)
        assert spec.description, f"{cls.__name__}.{f.name} has no description"
        if spec.kind in (int, float):
            assert spec.interval, f"{cls.__name__}.{f.name} has no allowed interval"


@pytest.mark.parametrize(("cls", "field"), BOUNDED, ids=lambda x: getattr(x, "name", getattr(x, "__name__", "")))
def test_the_declared_interval_is_the_enforced_one(cls, field):
    spec = spec_of(field)
    integer = spec.kind is int
    span = spec.high - spec.low if math.isfinite(spec.high) else 10 * max(abs(spec.low), 1.0)
    step = 1 if integer else 1e-6 * min(span, 1e6)
    outside = [spec.low - step] + ([spec.high + step] if math.isfinite(spec.high) else [])
    inside = [spec.low + step, spec.high - step if math.isfinite(spec.high) else spec.low + span]
    if spec.low_open:
        outside.append(spec.low)
    else:
        inside.append(spec.low)
    if math.isfinite(spec.high):
        (outside if spec.high_open else inside).append(spec.high)
    expected = f"{field.name} must be {spec.allowed}"
    for value in outside:
        value = int(value) if integer else value
        if value == spec.unset:
            continue
        assert probe(cls, field, value) is not None and probe(cls, field, value).startswith(expected), (
            f"{field.name} = {value!r}: {probe(cls, field, value)!r}, expected {expected!r}")
    for value in inside:
        message = probe(cls, field, int(value) if integer else value)
        assert not (message and message.startswith(expected)), f"{field.name} = {value} refused: {message}"


@pytest.mark.parametrize(("cls", "field"), FIELDS, ids=lambda x: getattr(x, "name", getattr(x, "__name__", "")))
def test_a_value_of_the_wrong_type_is_refused_naming_the_parameter(cls, field):
    spec = spec_of(field)
    wrong = {float: "3", int: 2.5, bool: 1, str: 3, tuple: "a, b"}[spec.kind]
    message = probe(cls, field, wrong)
    assert message == f"{field.name} must be {spec.allowed}, got {wrong!r}"
