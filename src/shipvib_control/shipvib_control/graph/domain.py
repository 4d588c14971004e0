"""Pick a ROS domain that no participant on this host is using.

A DDS participant in domain d binds UDP ports in [7400 + 250 d, 7400 + 250 (d + 1)) (the
RTPS well-known port mapping, PB = 7400, DG = 250; OMG DDSI-RTPS 2.2, 9.6.1.1). A domain
with no bound port there has nobody in it, so a test run cannot meet a stray node.
"""

from __future__ import annotations

RTPS_PORT_BASE = 7400
RTPS_DOMAIN_GAIN = 250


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
