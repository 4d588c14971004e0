"""Pick a ROS domain that no participant on this host is using, and the environment of a run's nodes.

A DDS participant in domain d binds UDP ports in [7400 + 250 d, 7400 + 250 (d + 1)) (the
RTPS well-known port mapping, PB = 7400, DG = 250; OMG DDSI-RTPS 2.2, 9.6.1.1). A domain
with no bound port there has nobody in it, so a test run cannot meet a stray node.
"""

from __future__ import annotations

import os

from shipvib_common.errors import ConfigError

RTPS_PORT_BASE = 7400
RTPS_DOMAIN_GAIN = 250
#: Domains the launcher picks from when ROS_DOMAIN_ID is not set (the tests use 1..150 in three ranges).
DOMAIN_RANGE = (1, 100)
MAX_DOMAIN_ID = 232  # highest domain whose RTPS ports fit in 16 bits (DDSI-RTPS 9.6.1.1, PB 7400, DG 250)


def bound_udp_ports() -> set[int]:
    """Local UDP ports bound on this host (IPv4 and IPv6)."""
    ports = set()
    for table in ("/proc/net/udp", "/proc/net/udp6"):
        try:
            with open(table) as f:
                rows = f.read().splitlines()[1:]
        except OSError:
            continue
        ports.update(int(row.split()[1].rsplit(":", 1)[1], 16) for row in rows)
    return ports


def domain_in_use(domain: int, ports: set[int]) -> bool:
    """Whether any port of ``domain``'s RTPS range is bound."""
    low = RTPS_PORT_BASE + RTPS_DOMAIN_GAIN * domain
    return any(low <= p < low + RTPS_DOMAIN_GAIN for p in ports)


def free_domain(first: int, count: int, start: int) -> int:
    """The first unused domain of ``first .. first + count - 1``, scanning from offset ``start``.

    Falls back to the domain at ``start`` when every one is in use.
    """
    ports = bound_udp_ports()
    candidates = [first + (start + i) % count for i in range(count)]
    return next((d for d in candidates if not domain_in_use(d, ports)), candidates[0])


def domain_environment(env: dict[str, str]) -> dict[str, str]:
    """The nodes' environment: the caller's ROS_DOMAIN_ID (checked) or a free one, localhost discovery."""
    env = dict(env)
    given = env.get("ROS_DOMAIN_ID", "")
    if given:
        if not (given.isascii() and given.isdigit()) or int(given) > MAX_DOMAIN_ID:
            raise ConfigError(f"ROS_DOMAIN_ID must be a whole number in [0, {MAX_DOMAIN_ID}], got {given!r}")
    else:
        first, last = DOMAIN_RANGE
        env["ROS_DOMAIN_ID"] = str(free_domain(first, last - first + 1, os.getpid()))
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    return env
