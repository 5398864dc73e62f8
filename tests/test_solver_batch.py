"""Many variants of one rig in one kernel call: each gives the samples of its own run."""
from __future__ import annotations

import numpy as np
import pytest

from sim_nodes.solver import load_scenario, simulate, simulate_batch, topology_key
from sim_nodes.solver.model import BATCH_GROUP, PARALLEL_FROM, assemble_variants


def _variants(n: int) -> list:
    base = load_scenario("drop-3m05")
    return [base.with_overrides([f"elements.seat_ea.plateau_n={10500.0 + 40.0 * k}",
                                 f"bodies.torso.mass_kg={30.0 + 0.2 * k}"]) for k in range(n)]


# serial and parallel kernels, and groups in flight together (the last one run serially)
@pytest.mark.parametrize("n", [3, PARALLEL_FROM + 2, 2 * BATCH_GROUP + 3])
def test_each_variant_of_a_batch_is_bit_identical_to_its_single_run(n):
    scenarios = _variants(n)
    batch = simulate_batch(scenarios, full=True)
    for k in sorted({0, n // 2, BATCH_GROUP, n - 1} & set(range(n))):
        single = simulate(scenarios[k])
        for name, values in single.channels.channels.items():
            assert np.array_equal(batch[k].channels.channels[name], values), (k, name)
        assert np.array_equal(batch[k].energy.balance_error, single.energy.balance_error)
    # and the variants really differ
    peaks = [r.channels.channels["seat_ea_fz"].max() for r in batch]
    assert len(set(peaks)) == n


def test_variants_must_share_the_rig():
    base = load_scenario("drop-3m05")
    other = base.with_overrides(["elements.lumbar.law=contact"])
    assert topology_key(other) != topology_key(base)
    with pytest.raises(ValueError, match="share"):
        assemble_variants([base, other])
    shorter = base.with_overrides(["record.duration_s=0.1"])
    assert topology_key(shorter) != topology_key(base)
    with pytest.raises(ValueError, match="record"):
        assemble_variants([base, shorter])
    # in a batch of several groups, a later group's variant is held to the first's rig too
    with pytest.raises(ValueError, match="share"):
        simulate_batch([base] * (BATCH_GROUP + 1) + [other])


def test_lever_arms_are_numbers_of_a_variant():
    """Variants that differ only in where an element meets its bodies are the same rig: they run
    in one batch, each with its own levers, and give the samples of their single runs."""
    base = load_scenario("drop-3m05")
    moved = [base.with_overrides([f"elements.seat_ea.from_x_m={x}", f"elements.feet.from_x_m={f}"])
             for x, f in ((-0.04, 0.3), (-0.06, 0.2), (-0.02, 0.25))]
    assert len({topology_key(s) for s in [base, *moved]}) == 1
    batch = simulate_batch(moved, full=True)
    for scenario, result in zip(moved, batch, strict=True):
        single = simulate(scenario)
        for name, values in single.channels.channels.items():
            assert np.array_equal(result.channels.channels[name], values), name
    pitch = [r.raw.displacement[:, r.raw.body("floor") + 1].min() for r in batch]
    assert len(set(pitch)) == 3  # the levers took effect, per variant
