"""The test-isolation helper skips a domain whose RTPS ports are bound."""

import socket

from shipvib_control.graph.domain import RTPS_DOMAIN_GAIN, RTPS_PORT_BASE, bound_udp_ports, domain_in_use, free_domain


def test_a_bound_rtps_port_marks_its_domain_in_use_and_free_domain_skips_it():
    ports = bound_udp_ports()
    domain = next(d for d in range(160, 200) if not (domain_in_use(d, ports) or domain_in_use(d + 1, ports)))
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        sock.bind(("127.0.0.1", RTPS_PORT_BASE + RTPS_DOMAIN_GAIN * domain + 11))  # a participant's user unicast port
        assert domain_in_use(domain, bound_udp_ports())
        assert not domain_in_use(domain + 1, {RTPS_PORT_BASE + RTPS_DOMAIN_GAIN * domain + 11})
        assert free_domain(domain, 2, 0) == domain + 1
    assert not domain_in_use(domain, bound_udp_ports())  # released again
