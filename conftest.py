"""Test isolation for every test in the repository.

Each pytest run gets its own ROS domain (one that no participant on the host uses, searched
from an offset given by the process id, so two runs on one host do not meet) and DDS
discovery limited to localhost, before anything imports rclpy. The launcher picks its domain
the same way (``shipvib_control.graph.domain``).
"""

import os

import pytest
from hypothesis import settings

from shipvib_control.graph.domain import free_domain

# Property-based tests are deterministic (the same examples every run, no example database) and
# have no per-example deadline: the machines are shared and noisy.
settings.register_profile("shipvib", derandomize=True, database=None, deadline=None, print_blob=True)
settings.load_profile("shipvib")

os.environ["ROS_DOMAIN_ID"] = str(free_domain(1, 50, os.getpid()))  # 1..50; processes 51..100; no-spin 101..150
os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.pop("ROS_STATIC_PEERS", None)


@pytest.fixture
def context():
    """A ROS context for a test that builds nodes without spinning them.

    It lives in a domain of its own (101..150), so what its nodes publish (transient local)
    never reaches a graph test, even if a node outlives its test.
    """
    import rclpy

    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=free_domain(101, 50, os.getpid()))
    yield ctx
    rclpy.try_shutdown(context=ctx)
