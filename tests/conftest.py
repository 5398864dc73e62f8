"""Shared fixtures: every ROS test gets its own domain id and local-host discovery."""
from __future__ import annotations

import os
import random
from pathlib import Path

import pytest

os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
os.environ.pop("ROS_LOCALHOST_ONLY", None)


@pytest.fixture
def ros_domain(monkeypatch) -> int:
    """A domain id of this test's own (1..101), set for rclpy and for child processes."""
    domain = random.Random(os.getpid() * 7919 + random.getrandbits(16)).randint(1, 101)
    monkeypatch.setenv("ROS_DOMAIN_ID", str(domain))
    return domain


@pytest.fixture
def rclpy_context(ros_domain):
    """A fresh rclpy Context on the test's own domain, shut down afterwards."""
    import rclpy

    context = rclpy.Context()
    rclpy.init(context=context, domain_id=ros_domain)
    yield context
    if context.ok():
        rclpy.shutdown(context=context)


REAL_DATA = Path(__file__).resolve().parent / "data"


@pytest.fixture(scope="session")
def real_data() -> Path:
    """The real measured data kept in the repository (tests/data, see its README)."""
    return REAL_DATA


# The one short test the multi-process and real-client tests run: 0.1 s after first contact
# (scenario overrides as the simulator's `overrides` parameter takes them).
SHORT_TEST_OVERRIDES = ["record.duration_s=0.1"]


@pytest.fixture(scope="session")
def short_test() -> list[str]:
    return list(SHORT_TEST_OVERRIDES)
