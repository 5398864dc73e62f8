"""Shared fixtures: every ROS test gets its own domain id and local-host discovery."""
from __future__ import annotations

import os
import random
from pathlib import Path
from typing import NamedTuple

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


class CliResult(NamedTuple):
    """What one in-process ``rigtwin`` call returned and printed: ``(code, out, err)``."""

    code: int
    out: str
    err: str

    def assert_one_line_error(self, *words: str) -> None:
        """Exit 2, one line on stderr naming each of ``words``, no traceback."""
        assert self.code == 2, (self.code, self.err)
        assert len(self.err.strip().splitlines()) == 1 and "Traceback" not in self.err, self.err
        for w in words:
            assert w in self.err, self.err


@pytest.fixture
def rigtwin(capsys):
    """Run ``rigtwin ARGS...`` in process: ``rigtwin("compare", a, b, "--json") -> CliResult``."""
    from rig_nodes.cli.main import main

    def run(*argv) -> CliResult:
        code = main([str(a) for a in argv])
        out, err = capsys.readouterr()
        return CliResult(code, out, err)

    return run


# The one short test the multi-process and real-client tests run: 0.1 s after first contact
# (scenario overrides as the simulator's `overrides` parameter takes them).
SHORT_TEST_OVERRIDES = ["record.duration_s=0.1"]


@pytest.fixture(scope="session")
def short_test() -> list[str]:
    return list(SHORT_TEST_OVERRIDES)
