"""StreamProgress and StreamAssembly: the one tracker of where a test's streams stand."""
from __future__ import annotations

import numpy as np
import pytest

from msgs_py.assembly import StreamAssembly, StreamProgress
from msgs_py.blocks import Block


def _block(cid: str, first: int, values) -> Block:
    return Block(cid, "N", 100.0, first, np.asarray(values, dtype=float))


def test_continuous_stream_has_no_gap_and_completes_at_end():
    p = StreamProgress(["a", "b"])
    for first in (0, 5, 10):
        assert p.advance("a", first, 5) is None
        assert p.advance("b", first, 5) is None
    assert not p.complete  # END not announced yet
    p.end(15)
    assert p.complete and p.short_of_end() == [] and p.lost_samples == 0


def test_gap_and_overlap_are_reported_and_end_needs_every_expected_channel():
    p = StreamProgress(["a", "b"])
    p.advance("a", 0, 5)
    gap = p.advance("a", 8, 5)
    assert (gap.expected_index, gap.received_index, gap.missing) == (5, 8, 3)
    overlap = p.advance("a", 10, 5)  # repeats 10..12
    assert overlap.missing == -3 and p.next_index["a"] == 15  # an overlap never moves it back
    p.end(15)
    assert p.reached_end("a") and not p.complete and p.short_of_end() == ["b"]
    assert p.lost_samples == 3


def test_without_expected_channels_the_arrived_ones_decide_and_nothing_is_not_complete():
    p = StreamProgress()
    p.end(10)
    assert not p.complete  # no channel arrived: not a complete test
    p.advance("x", 0, 10)
    assert p.complete
    p.reset()
    assert p.end_index is None and not p.next_index and not p.gaps


def test_assembly_holds_gaps_at_the_last_value_and_keeps_what_came_first():
    s = StreamAssembly(["a"])
    assert s.add(_block("a", 0, [1, 2, 3])) is None
    assert s.add(_block("a", 5, [6, 7])).missing == 2
    assert s.add(_block("a", 6, [70, 8])).missing == -1
    chset = s.overlapping()
    np.testing.assert_array_equal(chset.channels["a"], [1, 2, 3, 3, 3, 6, 7, 8])
    assert chset.t0 == 0.0 and chset.fs == 100.0


def test_overlapping_cuts_to_the_common_range_and_refuses_mixed_rates():
    s = StreamAssembly()
    s.add(_block("a", 0, np.arange(10)))
    s.add(_block("b", 4, np.arange(10)))
    chset = s.overlapping()
    assert chset.t0 == pytest.approx(0.04) and chset.n_samples == 6
    np.testing.assert_array_equal(chset.channels["a"], np.arange(4, 10))
    np.testing.assert_array_equal(chset.channels["b"], np.arange(6))
    assert s.overlapping(["a", "nope"]).n_samples == 10
    assert s.overlapping(["nope"]) is None
    s.add(Block("c", "N", 50.0, 0, np.zeros(3)))
    with pytest.raises(ValueError, match="different sample rates"):
        s.overlapping()


def test_a_new_test_id_starts_a_new_test_and_the_same_one_keeps_its_progress():
    p = StreamProgress(["a"])
    assert p.begin("t1")
    p.advance("a", 0, 10)
    assert not p.begin("t1")  # e.g. its ARMED event arriving after its first blocks
    p.end(10)
    assert p.complete
    assert p.begin("t2") and not p.next_index and p.end_index is None and p.test_id == "t2"
