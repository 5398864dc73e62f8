"""Test-to-test scatter: repeats of a scenario drawn from its ``repeats`` section, and their
average (the study averaged 3 repeats per cell)."""
from __future__ import annotations

import numpy as np

from msgs_py.channelset import ChannelSet
from sim_nodes.solver.scenario import Scenario, ScenarioError, scaled_overrides


def draw_repeats(scenario: Scenario, n: int, seed: int) -> list[Scenario]:
    """``n`` repeats of ``scenario``: the pulse amplitude scattered with the coefficient of
    variation ``repeats.peak_g_cv`` (normal), the occupant seated up to ``repeats.gap_m_max``
    off the cushion (uniform).  Same scenario and seed, same repeats."""
    if n < 1:
        raise ScenarioError(f"repeats: expected at least 1, got {n}")
    if not scenario.has("repeats"):
        raise ScenarioError(f"{scenario.name}: has no repeats section (no test-to-test scatter)")
    spread = scenario.get("repeats")
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        factor = max(1.0 + spread["peak_g_cv"] * float(rng.standard_normal()), 0.05)
        gap = spread["gap_m_max"] * float(rng.uniform())
        overrides = [f"cushion.gap_m={gap!r}"]
        if scenario.has("pulse"):
            overrides += scaled_overrides(scenario, {"pulse.peak_g": factor})
        out.append(scenario.with_overrides(overrides))
    return out


def average(channel_sets: list[ChannelSet]) -> ChannelSet:
    """Sample-by-sample mean of repeats on one time base."""
    first = channel_sets[0]
    for c in channel_sets[1:]:
        if (c.fs, c.t0, c.n_samples, list(c.channels)) != \
                (first.fs, first.t0, first.n_samples, list(first.channels)):
            raise ValueError("repeats differ in time base or channels")
    mean = {name: np.mean([c.channels[name] for c in channel_sets], axis=0)
            for name in first.channels}
    return ChannelSet(first.fs, first.t0, mean, dict(first.units))
