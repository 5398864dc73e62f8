"""The bench's hand-written CDR baseline (bench/handwritten_cdr.py) keeps the layout of the .msg
files: it writes the bytes the library writes and reads them back to the same blocks. A field
added to SampleBlock or SampleFrame without it made bench_codec fail (nothing timed here)."""
from __future__ import annotations

import numpy as np

from bench import bench_codec
from bench import handwritten_cdr as hand
from msgs_py import cdr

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
