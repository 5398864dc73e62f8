"""Cost of the high-rate messages' CDR codec: msgs_py.cdr (rosbags' typestore serialiser,
generated from the .msg files) against the hand-written codec it replaced
(bench/handwritten_cdr.py), in the same process, on the same messages.

Per block: one SampleBlock of 125 samples (10 ms at 12.5 kHz); per frame: one SampleFrame of
15 such channels. Keys: ``codec_<what>_us`` (µs per message, best of several rounds) for
``block_encode``, ``block_decode``, ``frame_encode``, ``frame_decode``, each with the
hand-written codec's ``codec_<what>_handwritten_us`` and the ratio
``codec_<what>_vs_handwritten`` (library time / hand-written time: above 1, the library is
slower); ``codec_same_bytes``: 1.0 when both write the same bytes; ``codec_graph_share`` puts
the difference in proportion: the library's extra µs per block period of the unpaced frames
pipeline (one encode and two decodes per stage, two stages) over the 10 ms the period stands for.
"""
from __future__ import annotations

import json
import time

import numpy as np

from bench import handwritten_cdr as hand
from msgs_py import cdr
from msgs_py.blocks import Block

BLOCK = 125
N_CHANNELS = 15
STAMP = 1_797_136_322_172_802_824
TEST_ID, RUN_ID = "drop-3m05-demo", "2026-12-22T11-52-26-4f1c"


def _per_call_us(fn, calls: int = 2000, rounds: int = 5) -> float:
    best = float("inf")
    for _ in range(rounds):
        start = time.perf_counter()
        for _ in range(calls):
            fn()
        best = min(best, time.perf_counter() - start)
    return best / calls * 1e6


def _blocks() -> list[Block]:
    rng = np.random.default_rng(0)
    return [Block(f"channel_{i:02d}_fz", "N", 12500.0, 1250 + i, rng.normal(size=BLOCK), 1, 180)
            for i in range(N_CHANNELS)]


def run() -> dict[str, float]:
    blocks = _blocks()
    one = blocks[0]
    block_bytes = cdr.encode_sample_block(one, STAMP, TEST_ID, RUN_ID)
    frame_bytes = cdr.encode_sample_frame(blocks, STAMP, TEST_ID, RUN_ID)
    # the same bytes from both while the .msg files have only the fields the hand-written
    # codec knows (1.0); a field added since makes the library's messages longer (0.0)
    same = (block_bytes == hand.encode_sample_block(one, STAMP, TEST_ID, RUN_ID)
            and frame_bytes == hand.encode_sample_frame(blocks, STAMP, TEST_ID, RUN_ID))
    cases = {
        "block_encode": (lambda: cdr.encode_sample_block(one, STAMP, TEST_ID, RUN_ID),
                         lambda: hand.encode_sample_block(one, STAMP, TEST_ID, RUN_ID)),
        "block_decode": (lambda: cdr.decode_sample_block(block_bytes),
                         lambda: hand.decode_sample_block(block_bytes)),
        "frame_encode": (lambda: cdr.encode_sample_frame(blocks, STAMP, TEST_ID, RUN_ID),
                         lambda: hand.encode_sample_frame(blocks, STAMP, TEST_ID, RUN_ID)),
        "frame_decode": (lambda: cdr.decode_sample_frame(frame_bytes),
                         lambda: hand.decode_sample_frame(frame_bytes)),
    }
    out: dict[str, float] = {"codec_same_bytes": float(same)}
    for what, (library, handwritten) in cases.items():
        ours, base = _per_call_us(library), _per_call_us(handwritten)
        out[f"codec_{what}_us"] = ours
        out[f"codec_{what}_handwritten_us"] = base
        out[f"codec_{what}_vs_handwritten"] = ours / base
    extra_us = sum(out[f"codec_frame_{w}_us"] - out[f"codec_frame_{w}_handwritten_us"]
                   for w in ("encode", "decode", "decode")) * 2
    out["codec_graph_share"] = extra_us / 10_000.0
    return out


if __name__ == "__main__":
    print(json.dumps({k: round(v, 3) for k, v in run().items()}))
