"""Benchmark of the comparison cores.

* ``iso18571_speedup_vs_peer``: time of the third-party `objective-rating-metrics` 1.3 ISO/TS 18571
  rating (full n × n DTW) over ours (banded DTW, FFT phase search) on the same 10 kHz pair of
  8000 samples, median of a few warm runs each.
* ``iso18571_peer_max_abs_diff``: largest |ours − peer| over Z, EP, EM, ES and R on that pair.
* ``compare_channel_ms``: every metric of ``compare_channel`` for one 1 s channel at 12.5 kHz,
  warm, median.

Run: ``PYTHONPATH=rig_nodes .venv/bin/python bench/bench_compare.py``
"""

from __future__ import annotations

import json
import time

import numpy as np

from bench.iso18571_peer import peer_rating, peer_scores
from rig_nodes.core.compare import compare_channel, iso18571

FS_ISO = 10_000.0
FS_DAQ = 12_500.0


def _lumbar_like(t: np.ndarray, delay: float = 0.0, scale: float = 1.0) -> np.ndarray:
    t = t - delay
    return scale * (
        -6670.0 * np.exp(-(((t - 0.060) / 0.008) ** 2)) - 5200.0 * np.exp(-(((t - 0.085) / 0.010) ** 2))
    )


def _pair(fs: float, n: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(7)
    t = np.arange(n) / fs
    ref = _lumbar_like(t) + 40.0 * rng.standard_normal(n)
    tst = _lumbar_like(t, delay=0.0042, scale=0.88) + 60.0 * rng.standard_normal(n)
    return ref, tst


def _median_time(fn, runs: int) -> float:
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return float(np.median(times))


def run() -> dict[str, float]:
    ref, tst = _pair(FS_ISO, 8000)

    def peer() -> dict[str, float]:
        return peer_scores(peer_rating(ref, tst, FS_ISO))

    def ours():
        return iso18571(ref, tst, FS_ISO)

    peer_result = peer()  # warm-up (JIT compilation of the peer's DTW)
    our_scores = ours()  # warm-up (loads or compiles our cached kernels)
    peer_s = _median_time(peer, 3)
    our_s = _median_time(ours, 7)
    max_diff = max(abs(getattr(our_scores, key) - value) for key, value in peer_result.items())

    ref_daq, tst_daq = _pair(FS_DAQ, int(FS_DAQ))
    compare_channel(ref_daq, tst_daq, FS_DAQ)
    channel_s = _median_time(lambda: compare_channel(ref_daq, tst_daq, FS_DAQ), 7)

    return {
        "iso18571_samples": float(ref.size),
        "iso18571_peer_s": peer_s,
        "iso18571_ours_s": our_s,
        "iso18571_speedup_vs_peer": peer_s / our_s,
        "iso18571_peer_max_abs_diff": float(max_diff),
        "compare_channel_ms": channel_s * 1e3,
    }


if __name__ == "__main__":
    print(json.dumps(run()))
