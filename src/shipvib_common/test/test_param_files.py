"""Parameter files resolve as rcl resolves them, and a file that is not one is refused by name."""

import re

import pytest

from shipvib_common.errors import ConfigError
from shipvib_common.param_files import node_values


def write(path, text):
    path.write_text(text)
    return path


def test_own_section_beats_wildcard_whatever_the_order_and_later_files_win(tmp_path):
    own = write(tmp_path / "own.yaml", "plant:\n  ros__parameters:\n    a: 1\n    b: 1\n")
    wild = write(tmp_path / "wild.yaml", "/**:\n  ros__parameters:\n    a: 2\n    c: 2\n")
    later = write(tmp_path / "later.yaml", "/plant:\n  ros__parameters:\n    b: 3\n")
    assert node_values([own, wild, later], "plant") == {"a": 1, "b": 3, "c": 2}
    assert node_values([wild, own], "plant") == {"a": 1, "b": 1, "c": 2}
    assert node_values([own, wild], "other") == {"a": 2, "c": 2}


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("plant: [\n", "not valid YAML"),
        ("- plant\n", "maps node names to sections, got list"),
        ("plant:\n  ros__parameters: 5\n", "section 'plant': 'ros__parameters' must be a mapping"),
        ("plant: 7\n", "section 'plant' must hold exactly one key, 'ros__parameters'"),
        # without ros__parameters rcl gives the values to no node: the run would silently use defaults
        ("plant:\n  a: 1\n", "section 'plant' must hold exactly one key, 'ros__parameters'"),
        # a nested section is a node in a namespace for rcl: none of ours
        ("ns:\n  plant:\n    ros__parameters:\n      a: 1\n", "section 'ns' must hold exactly one key"),
        ("plant:\n  ros__parameters:\n    a:\n", "parameter 'a' has no value"),
        ("plant:\n  ros__parameters:\n    a: []\n", "parameter 'a': a list must hold one or more values of one"),
        ("plant:\n  ros__parameters:\n    a: [1, x]\n", "parameter 'a': a list must hold one or more values"),
    ],
)
def test_a_file_that_is_not_a_parameter_file_is_refused_naming_it(tmp_path, text, message):
    path = write(tmp_path / "bad.yaml", text)
    with pytest.raises(ConfigError, match=re.escape(message)) as err:
        node_values([path], "plant")
    assert str(path) in str(err.value)


def test_nested_names_are_dotted_as_rcl_reads_them(tmp_path):
    path = write(tmp_path / "nested.yaml", "plant:\n  ros__parameters:\n    a:\n      b: 1.5\n    c: [1, 2]\n")
    assert node_values([path], "plant") == {"a.b": 1.5, "c": [1, 2]}


def test_names_stay_text_whatever_they_look_like(tmp_path):
    # rcl reads names as text: a parameter 'y' or 'on' is not the bool True, a node '1' not the integer 1
    path = write(tmp_path / "names.yaml", "'1':\n  ros__parameters:\n    y: on\n    10: n\n")
    assert node_values([path], "1") == {"y": True, "10": False}
