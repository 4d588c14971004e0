"""The graph's configuration from its parameter files, checked before any node starts.

rcl silently ignores a parameter that no node declares, so a misspelt name would leave a run
on its default. :func:`check_param_files` refuses it (with a "did you mean"), refuses a node
section that names no node of the manifest, and builds every node's configuration dataclasses
from the values the node would get, which validates every value with the node's own schema.
The launcher, the offline runner and the recorder use it; none of this imports rclpy.
"""

from __future__ import annotations

import dataclasses
import difflib
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from shipvib_common.errors import ConfigError
from shipvib_common.manifest import ALL_NODES, GRAPH, NodeSpec
from shipvib_common.param_files import param_file_sections, param_file_text, resolve_node_values
from shipvib_waves.config import SeaConfig

#: Parameters every rclpy node declares or reads by itself.
RCLPY_PARAMETERS = frozenset({"use_sim_time", "start_type_description_service"})
#: rclpy reads ``qos_overrides.<topic>.<publisher|subscription>.<policy>`` (dotted names).
QOS_OVERRIDES_PREFIX = "qos_overrides."

#: Parameters of the one run or the one platform: every node that declares one must run with the same value
#: (graph.yaml sets them in ``/**``): the run's pacing, sample rate and length, the legs' limits, which the
#: plant enforces, and the envelope, which the conditioner keeps and the plant's park on lost set-points too.
RUN_WIDE = ("mode", "realtime_factor", "sample_rate_hz", "duration_s", "max_force_n", "max_velocity_m_s",
            "max_acceleration_m_s2", "leg_margin_m", "braking_m_s2")

#: A parameter source: a file path, or (name, sections) built in memory (the launcher's overrides).
Sections = Mapping[str, Mapping[str, Any]]


def node_parameters(graph: tuple[NodeSpec, ...] = GRAPH) -> dict[str, frozenset[str]]:
    """The parameters each node of the graph declares, by node name (rclpy's own included)."""
    return {
        spec.name: RCLPY_PARAMETERS.union(*({f.name for f in dataclasses.fields(c)} for c in spec.config_classes()))
        for spec in graph
    }


def graph_of(names: Iterable[str]) -> tuple[NodeSpec, ...]:
    """The nodes of the manifest with these names, in start order (no names: the whole graph)."""
    names = list(names)
    if not names:
        return GRAPH
    known = {spec.name: spec for spec in ALL_NODES}
    unknown = [n for n in names if n not in known]
    if unknown:
        raise ConfigError(f"nodes must be nodes of the manifest ({', '.join(known)}), got {unknown[0]!r}")
    return tuple(known[n] for n in names)


def _sections(sources: Iterable[Path | str | tuple[str, Sections]]) -> list[tuple[str, Sections]]:
    """Each source as (its name for messages, its sections)."""
    out = []
    for source in sources:
        if isinstance(source, tuple):
            out.append(source)
        else:
            out.append((str(source), param_file_sections(Path(source))))
    return out


def check_names(sources: list[tuple[str, Sections]], graph: tuple[NodeSpec, ...] = GRAPH) -> None:
    """ConfigError for a node section no node has, or a name its node (``/**``: any node) does not declare.

    A section of a node of the manifest that is not in ``graph`` (a replay runs part of the graph)
    is checked all the same: the same files serve every graph.
    """
    known = node_parameters(tuple({spec.name: spec for spec in (*ALL_NODES, *graph)}.values()))
    everything = frozenset().union(*known.values())
    for where, sections in sources:
        for section, names in sections.items():
            node = section.lstrip("/")
            if section != "/**" and node not in known:
                raise ConfigError(f"{where}: unknown node section {section!r}; the graph's nodes: {', '.join(known)}")
            allowed = everything if section == "/**" else known[node]
            for name in names:
                if name not in allowed and not name.startswith(QOS_OVERRIDES_PREFIX):
                    hint = difflib.get_close_matches(name, allowed, n=1)
                    suggestion = f"; did you mean {hint[0]!r}?" if hint else ""
                    raise ConfigError(f"{where}: {section}: unknown parameter {name!r}{suggestion}")


def check_param_files(sources: Iterable[Path | str | tuple[str, Sections]],
                      graph: tuple[NodeSpec, ...] = GRAPH) -> dict[str, tuple[Any, ...]]:
    """Every node's configurations (in its manifest order) by node name; ConfigError for a bad name or value.

    ``sources`` are parameter files or in-memory ``(name, sections)`` pairs, later ones winning
    as rcl lets them (a node's own section beats ``/**`` whatever the order).
    """
    parsed = _sections(sources)
    check_names(parsed, graph)
    configs = {}
    for spec in graph:
        values = resolve_node_values([sections for _, sections in parsed], spec.name)
        built = []
        for cls in spec.config_classes():
            try:
                built.append(cls.from_values(values))
            except ConfigError as err:
                raise ConfigError(f"{spec.name}: {err}") from None
        configs[spec.name] = tuple(built)
    check_run_wide(configs)
    return configs


def check_run_wide(configs: dict[str, tuple[Any, ...]]) -> None:
    """ConfigError when two nodes would run with different values of a ``RUN_WIDE`` parameter."""
    for name in RUN_WIDE:
        values = {node: getattr(c, name) for node, built in configs.items() for c in built if hasattr(c, name)}
        if len(set(values.values())) > 1:
            found = ", ".join(f"{node} {value!r}" for node, value in values.items())
            raise ConfigError(f"{name} must be the same for every node that declares it (set it in /**), got {found}")


def config_of(configs: dict[str, tuple[Any, ...]], cls: type) -> Any:
    """The configuration of class ``cls`` among every node's (nodes that share a class hold equal ones)."""
    found = {c for node in configs.values() for c in node if isinstance(c, cls)}
    if len(found) != 1:
        raise ConfigError(f"the nodes hold {len(found)} different {cls.__name__} configurations, expected one")
    return found.pop()


def run_record(files: Iterable[Path | str], nodes: Iterable[str] = (), sea: str = "") -> tuple[str, str]:
    """What a bag keeps of a run's parameters: every node's parameters as a parameter file, and the sea in one line.

    ``nodes`` are the run's nodes (none: the whole graph); ``sea`` says what drives the run when
    it is not the wave generator's sea (a replay).
    """
    files = [Path(f) for f in files]
    configs = check_param_files(files, graph_of(nodes))
    text = param_file_text(resolved_sections(configs), "every parameter of every node of the run, as resolved "
                           "from: " + ", ".join(str(f) for f in files))
    waves = [c for node in configs.values() for c in node if isinstance(c, SeaConfig)]
    return text, sea or (waves[0].describe() if waves else "")


def resolved_sections(configs: dict[str, tuple[Any, ...]]) -> dict[str, dict[str, Any]]:
    """Every parameter of every node with the value it runs with: a complete parameter file's sections."""
    out: dict[str, dict[str, Any]] = {}
    for node, node_configs in configs.items():
        values: dict[str, Any] = {}
        for config in node_configs:
            values.update({f.name: getattr(config, f.name) for f in dataclasses.fields(config)})
        out[node] = values
    return out
