"""ROS 2 parameter files read the way rcl reads them, and refused where rcl would ignore or crash.

:func:`param_file_sections` reads one file into its sections (``/**`` or a node name) with
their ``ros__parameters``; :func:`node_values` resolves the values one node gets from several
files. Unlike rcl, a structure that rcl would silently apply to no node of ours (a section
without ``ros__parameters``, a nested namespace) or fail on at start-up (a null value, an empty
or mixed list) is refused here with the file and the place named, so that the launcher and the
offline runner can refuse it before any node starts.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import yaml

from shipvib_common.errors import ConfigError


class _Loader(yaml.SafeLoader):
    """Plain scalars typed as rcl types them (not by YAML 1.1): rcl_yaml_param_parser's bool, strtol and strtod rules.

    rcl reads ``y``/``n``/``yes``/``on``/... as bools, an integer as C's strtol with base 0 (``0x10`` is 16,
    ``010`` is 8) and anything else strtod parses whole as a double (``1e3``, ``.5``, ``08``); ``1_000``
    and ``1:30`` stay text (YAML 1.1 would read 1000 and 90). Keys (node and parameter names) are text.
    """

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict:
        """A mapping whose plain scalar keys stay text, as rcl reads names."""
        for key, _ in node.value:
            if isinstance(key, yaml.ScalarNode):
                key.tag = "tag:yaml.org,2002:str"
        return super().construct_mapping(node, deep)


_BOOL, _INT, _FLOAT = "tag:yaml.org,2002:bool", "tag:yaml.org,2002:int", "tag:yaml.org,2002:float"
_TRUE = frozenset("y Y yes Yes YES true True TRUE on On ON".split())
_FALSE = frozenset("n N no No NO false False FALSE off Off OFF".split())
_Loader.yaml_implicit_resolvers = {
    first: [(tag, rx) for tag, rx in resolvers if tag not in (_BOOL, _INT, _FLOAT)]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
_Loader.add_implicit_resolver(_BOOL, re.compile("^(?:" + "|".join(sorted(_TRUE | _FALSE)) + ")$"), list("yYnNtTfFoO"))
_Loader.add_implicit_resolver(_INT, re.compile(r"^[-+]?(?:0[xX][0-9a-fA-F]+|0[0-7]*|[1-9][0-9]*)$"),
                              list("-+0123456789"))
_FLOAT_TEXT = r"[-+]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN)"
_Loader.add_implicit_resolver(_FLOAT, re.compile(f"^(?:{_FLOAT_TEXT})$"), list("-+0123456789."))


def _rcl_int(loader: yaml.SafeLoader, node: yaml.ScalarNode) -> int:
    text = loader.construct_scalar(node)
    digits = text.lstrip("+-")
    base = 16 if digits[:2] in ("0x", "0X") else 8 if len(digits) > 1 and digits[0] == "0" else 10
    return int(text, base)


_Loader.add_constructor(_BOOL, lambda loader, node: loader.construct_scalar(node) in _TRUE)
_Loader.add_constructor(_INT, _rcl_int)

_SCALARS = (bool, int, float, str)


class _Dumper(yaml.SafeDumper):
    """Writes every text value quoted (rcl would read an unquoted ``1e3`` or ``true`` as a number or a bool)."""

    def ignore_aliases(self, data: object) -> bool:
        """No anchors and aliases: rcl refuses them."""
        return True

    def represent_dict(self, data: Mapping) -> yaml.MappingNode:
        """A block mapping with plain keys (node and parameter names) and quoted text values."""
        items = [(yaml.ScalarNode("tag:yaml.org,2002:str", str(key)), self.represent_data(value))
                 for key, value in data.items()]
        return yaml.MappingNode("tag:yaml.org,2002:map", items, flow_style=False)


_Dumper.add_representer(dict, _Dumper.represent_dict)
_Dumper.add_representer(str, lambda dumper, text: dumper.represent_scalar("tag:yaml.org,2002:str", text, style="'"))
_Dumper.add_representer(tuple, lambda dumper, items: dumper.represent_list(list(items)))


def param_file_text(sections: Mapping[str, Mapping[str, Any]], comment: str = "") -> str:
    """A ROS 2 parameter file with these sections (node name or ``/**`` -> parameter values).

    Written with the YAML library: text quoted, numbers in a form rcl reads back unchanged
    (``repr`` of a float, ``.inf``), lists as YAML sequences.
    """
    doc = {str(node): {"ros__parameters": dict(values)} for node, values in sections.items()}
    head = "".join(f"# {line}\n" for line in comment.splitlines())
    return head + yaml.dump(doc, Dumper=_Dumper, default_flow_style=False)


def node_values(param_files: Iterable[Path | str], node_name: str) -> dict[str, Any]:
    """The parameters a node named ``node_name`` gets from these ROS 2 parameter files (see below)."""
    return resolve_node_values([param_file_sections(Path(p)) for p in param_files], node_name)


def resolve_node_values(files: Iterable[Mapping[str, Mapping[str, Any]]], node_name: str) -> dict[str, Any]:
    """The parameters a node named ``node_name`` gets from the sections of several files, in order.

    As rcl resolves them: a value in the node's own section wins over a ``/**`` value
    whatever the file order; among sections of the same kind the later file wins.
    """
    wildcard: dict[str, Any] = {}
    own: dict[str, Any] = {}
    for sections in files:
        wildcard.update(sections.get("/**", {}))
        for key in (node_name, "/" + node_name):
            own.update(sections.get(key, {}))
    return {**wildcard, **own}


def param_file_sections(path: Path) -> dict[str, dict[str, Any]]:
    """The ``ros__parameters`` of each section (node name or ``/**``) of a ROS 2 parameter file.

    ConfigError names the file (and the section and parameter) if it is not a parameter file
    every node would read as intended.
    """
    try:
        doc = yaml.load(path.read_text(), Loader=_Loader)
    except yaml.YAMLError as err:
        raise ConfigError(f"{path}: not valid YAML: {err}") from err
    except (OSError, UnicodeDecodeError) as err:
        raise ConfigError(f"{path}: cannot read the parameter file: {err}") from err
    if doc is None:
        return {}
    if not isinstance(doc, dict):
        raise ConfigError(f"{path}: a ROS 2 parameter file maps node names to sections, got {type(doc).__name__}")
    sections = {}
    for key, section in doc.items():
        if not isinstance(section, dict) or set(section) != {"ros__parameters"}:
            raise ConfigError(f"{path}: section {key!r} must hold exactly one key, 'ros__parameters', with the "
                              f"node's parameters under it (rcl would not give them to the node)")
        values = section["ros__parameters"]
        if not isinstance(values, dict):
            raise ConfigError(f"{path}: section {key!r}: 'ros__parameters' must be a mapping of parameter names "
                              f"to values, got {values!r}")
        sections[str(key)] = _flat(path, str(key), values)
    return sections


def _flat(path: Path, section: str, values: dict, prefix: str = "") -> dict[str, Any]:
    """Parameter values by name; a nested mapping becomes dotted names (as rcl reads it)."""
    out: dict[str, Any] = {}
    for name, value in values.items():
        if not isinstance(name, str):
            raise ConfigError(f"{path}: section {section!r}: parameter names must be text, got {name!r}")
        full = prefix + name
        where = f"{path}: section {section!r}: parameter {full!r}"
        if isinstance(value, dict):
            out.update(_flat(path, section, value, full + "."))
        elif isinstance(value, list):
            kinds = {type(v) for v in value}
            if not value or len(kinds) != 1 or not kinds <= set(_SCALARS):
                raise ConfigError(f"{where}: a list must hold one or more values of one type (rcl cannot read "
                                  f"an empty or mixed list), got {value!r}")
            out[full] = value
        elif isinstance(value, _SCALARS):
            out[full] = value
        else:
            raise ConfigError(f"{where} has no value (a number, text, true/false or a list), got {value!r}")
    return out
