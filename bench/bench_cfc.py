"""Throughput of the offline CFC filter, latency of the streaming one, cost of evaluate().

Baselines are measured in the same process: scipy.signal.filtfilt on the same data for the
offline filter.  Keys: ``cfc_msamples_per_s``, ``filtfilt_msamples_per_s``,
``cfc_vs_filtfilt`` (ratio of throughputs), ``cfc_stream_lag_ms``, ``cfc_stream_block_ms``
(mean processing time of one 125-sample block), ``cfc_stream_latency_ms`` (lag plus block
time, CFC 180 at 12.5 kHz), ``cfc_stream_period_ms_per_channel`` / ``..._stacked`` (one
block period of 15 channels through 15 filters, as per-channel blocks go, or one stacked
filter, as the filter node runs a frame) and their ratio, ``evaluate_ms`` (criteria of 15
channels x 1 s).
"""
from __future__ import annotations

import json
import time

import numpy as np
from scipy import signal

from msgs_py.catalogue import DROP_RIG_CHANNELS, G0
from rig_nodes.core.cfc import StreamingCfcFilter, cfc_coefficients, cfc_filter
from rig_nodes.core.criteria import evaluate

FS = 12500.0
N_CHANNELS = 15
N_SAMPLES = 12500
BLOCK = 125


def _best_time(fn, repeats: int) -> float:
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


def _test_data() -> np.ndarray:
    rng = np.random.default_rng(0)
    t = np.arange(N_SAMPLES) / FS
    pulse = 20 * G0 * np.sin(np.pi * np.clip((t - 0.2) / 0.05, 0, 1))
    return G0 + pulse + rng.normal(0, 2.0, (N_CHANNELS, N_SAMPLES))


def _drop_channels(data: np.ndarray) -> dict[str, np.ndarray]:
    t = np.arange(N_SAMPLES) / FS
    channels = {name: data[k].copy() for k, name in enumerate(DROP_RIG_CHANNELS[:N_CHANNELS])}
    channels["lumbar_fz"] = 300.0 * data[6]
    for name in ("seat_stroke", "subfloor_stroke_front", "subfloor_stroke_rear"):
        channels[name] = 0.12 * np.clip((t - 0.2) / 0.05, 0, 1)
    return channels


def run() -> dict[str, float]:
    data = _test_data()
    n = data.size
    ours = _best_time(lambda: cfc_filter(data, FS, 180), 20)
    b, a = cfc_coefficients(180, FS)
    baseline = _best_time(lambda: signal.filtfilt(b, a, data, axis=-1), 20)

    stream = StreamingCfcFilter(FS, 180)
    channel = data[0]
    stream.push(channel[:BLOCK * 2])  # past the start-up buffering
    blocks = [channel[i:i + BLOCK] for i in range(BLOCK * 2, N_SAMPLES, BLOCK)]
    start = time.perf_counter()
    for block in blocks:
        stream.push(block)
    block_ms = (time.perf_counter() - start) / len(blocks) * 1e3
    lag_ms = stream.lag_samples / FS * 1e3

    # one block period of all 15 channels: one filter each (blocks) or one stacked (a frame)
    singles = [StreamingCfcFilter(FS, 180) for _ in range(N_CHANNELS)]
    stacked = StreamingCfcFilter(FS, 180)
    for k, f in enumerate(singles):
        f.push(data[k, :BLOCK * 2])
    stacked.push(data[:, :BLOCK * 2])
    periods = range(BLOCK * 2, N_SAMPLES, BLOCK)
    start = time.perf_counter()
    for i in periods:
        for k, f in enumerate(singles):
            f.push(data[k, i:i + BLOCK])
    per_channel_ms = (time.perf_counter() - start) / len(periods) * 1e3
    start = time.perf_counter()
    for i in periods:
        stacked.push(data[:, i:i + BLOCK])
    stacked_ms = (time.perf_counter() - start) / len(periods) * 1e3

    channels = _drop_channels(data)
    evaluate_s = _best_time(lambda: evaluate(channels, FS), 10)
    return {
        "cfc_msamples_per_s": n / ours / 1e6,
        "filtfilt_msamples_per_s": n / baseline / 1e6,
        "cfc_vs_filtfilt": baseline / ours,
        "cfc_stream_lag_ms": lag_ms,
        "cfc_stream_block_ms": block_ms,
        "cfc_stream_latency_ms": lag_ms + block_ms,
        "cfc_stream_period_ms_per_channel": per_channel_ms,
        "cfc_stream_period_ms_stacked": stacked_ms,
        "cfc_stream_stacked_speedup": per_channel_ms / stacked_ms,
        "evaluate_ms": evaluate_s * 1e3,
    }


if __name__ == "__main__":
    print(json.dumps(run()))
