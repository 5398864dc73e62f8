"""What the benchmarks feed the code stays valid as the code moves on (nothing timed here; the
benchmarks themselves are too long for the suite): the hand-written CDR baseline
(bench/handwritten_cdr.py) keeps the layout of the .msg files, writing the bytes the library
writes and reading them back (a field added to SampleBlock and SampleFrame without it made
bench_codec fail), bench_load's record is one the simulator takes (a 60 s record past the
limit made it hang) and bench_solver's batch varies the scenario's own numbers."""
from __future__ import annotations

import numpy as np
import pytest

from bench import bench_codec, bench_load
from bench import handwritten_cdr as hand
from msgs_py import cdr
from msgs_py.errors import InputError
from sim_nodes.solver import load_scenario
from sim_nodes.solver.scenario import MAX_RECORD_S

ARGS = (bench_codec.STAMP, bench_codec.TEST_ID, bench_codec.RUN_ID)


def _same(ours, theirs) -> None:
    for a, b in zip(ours, theirs, strict=True):
        assert (a.channel_id, a.unit, a.sample_rate, a.first_index, a.filter_type, a.cfc_class) \
            == (b.channel_id, b.unit, b.sample_rate, b.first_index, b.filter_type, b.cfc_class)
        np.testing.assert_array_equal(a.data, b.data)


def test_the_hand_written_block_codec_writes_and_reads_the_librarys_bytes():
    block = bench_codec._blocks()[3]
    ours = cdr.encode_sample_block(block, *ARGS)
    assert hand.encode_sample_block(block, *ARGS) == ours
    theirs, stamp_ns, test_id, run_id = hand.decode_sample_block(ours)
    assert (stamp_ns, test_id, run_id) == ARGS
    _same([block], [theirs])


def test_the_hand_written_frame_codec_writes_and_reads_the_librarys_bytes():
    blocks = bench_codec._blocks()
    ours = cdr.encode_sample_frame(blocks, *ARGS)
    assert hand.encode_sample_frame(blocks, *ARGS) == ours
    theirs, stamp_ns, test_id, run_id = hand.decode_sample_frame(ours)
    assert (stamp_ns, test_id, run_id) == ARGS
    _same(blocks, theirs)
    assert cdr.decode_sample_frame(ours)[1:] == ARGS


def test_bench_loads_record_is_the_longest_a_scenario_takes():
    longest = bench_load.longest_record_s()
    scenario = load_scenario("drop-3m05", [f"record.duration_s={longest}"])
    assert scenario.get("record.pretrigger_s") + scenario.get("record.duration_s") == MAX_RECORD_S
    with pytest.raises(InputError, match="at most 60 s"):
        load_scenario("drop-3m05", [f"record.duration_s={longest + 0.01}"])


def test_the_solver_batch_spreads_about_the_scenarios_own_numbers():
    # its variants are drop-3m05 with two parameters within ±5 % of the scenario's values (a
    # copied lumbar stiffness had gone stale: every variant 25-39 % stiffer than the scenario)
    from bench import bench_solver

    base = load_scenario("drop-3m05")
    variants = bench_solver.variants(200)
    for path in bench_solver.VARIED:
        ratios = np.array([v.get(path) for v in variants]) / base.get(path)
        assert 0.95 <= ratios.min() < 0.96 and 1.04 < ratios.max() <= 1.05, path
