"""ISO/TS 18571: agreement with the third-party `objective-rating-metrics` 1.3 implementation.

The peer is imported here only (never from rig_nodes).  It takes (n, 2) arrays of time and value
at 10 kHz and computes the DTW on an n × n matrix, so each case costs it a few seconds.
"""

from __future__ import annotations

import csv
import functools
from pathlib import Path

import numpy as np
import pytest
from scipy.signal import butter, sosfiltfilt

from bench.iso18571_peer import peer_rating, peer_scores
from rig_nodes.core.compare import iso18571, resample_to

FS = 10_000.0
TOLERANCE = 0.005


def _lumbar_like(n: int, delay: float = 0.0, scale: float = 1.0) -> np.ndarray:
    t = np.arange(n) / FS - delay
    return scale * (
        -6670.0 * np.exp(-(((t - 0.060) / 0.008) ** 2)) - 5200.0 * np.exp(-(((t - 0.085) / 0.010) ** 2))
    )


def _pair_lumbar(data: Path) -> tuple[np.ndarray, np.ndarray]:
    n = 8000
    rng = np.random.default_rng(2024)
    ref = _lumbar_like(n) + 40.0 * rng.standard_normal(n)
    tst = _lumbar_like(n, delay=0.0042, scale=0.88) + 60.0 * rng.standard_normal(n)
    return ref, tst


def _pair_half_sine_triangle(data: Path) -> tuple[np.ndarray, np.ndarray]:
    n = 6000
    t = np.arange(n) / FS
    start, duration, peak = 0.05, 0.1, 10.0 * 9.80665
    phase = (t - start) / duration
    inside = (phase >= 0.0) & (phase <= 1.0)
    half_sine = np.where(inside, peak * np.sin(np.pi * phase), 0.0)
    triangle = np.where(inside, peak * (1.0 - np.abs(2.0 * phase - 1.0)), 0.0)
    return half_sine, triangle


def _read_isomme_channel(path: Path) -> np.ndarray:
    lines = path.read_text(encoding="latin-1").splitlines()
    count = next(int(line.split(":", 1)[1]) for line in lines if line.startswith("Number of samples"))
    return np.array([float(v) for v in lines[-count:]])


def _pair_isomme(data: Path) -> tuple[np.ndarray, np.ndarray]:
    """Real 10 kHz channel (6000 samples) against a filtered, scaled, delayed copy of itself."""
    ref = _read_isomme_channel(data / "isomme_ak3t02si" / "test.001")
    smooth = sosfiltfilt(butter(2, 150.0, fs=FS, output="sos"), ref)
    tst = 0.9 * np.concatenate((np.full(15, smooth[0]), smooth[:-15]))
    return ref, tst


def _pair_nbdl(data: Path) -> tuple[np.ndarray, np.ndarray]:
    """Real head X acceleration of volunteers 1635 and 1636 (2 kHz), upsampled to 10 kHz."""
    with open(data / "nbdl_15g_frontal_sled" / "NBDL_15gFrontal_HeadXAccel.csv", encoding="utf-8-sig") as fh:
        rows = list(csv.reader(fh))[1:]
    columns = np.array([[float(v) for v in row] for row in rows])
    _, ref = resample_to(columns[:, 1], 2000.0, FS)
    _, tst = resample_to(columns[:, 3], 2000.0, FS)
    return ref, tst


PAIRS = {
    "lumbar_double_peak": _pair_lumbar,
    "half_sine_vs_triangle": _pair_half_sine_triangle,
    "isomme_neck_moment": _pair_isomme,
    "nbdl_head_x_accel": _pair_nbdl,
}


@functools.cache
def _peer_scores_of(name: str, data: Path):
    """The peer's scores and shift for pair ``name`` (computed once: each costs seconds)."""
    peer = peer_rating(*PAIRS[name](data), FS)
    return peer_scores(peer), peer._n_eps


@pytest.mark.parametrize("name", sorted(PAIRS))
def test_scores_agree_with_peer(name, real_data):
    ref, tst = PAIRS[name](real_data)
    ours = iso18571(ref, tst, FS)
    peer, peer_shift = _peer_scores_of(name, real_data)
    assert abs(round(ours.phase_shift_s * FS)) == peer_shift
    for key, value in peer.items():
        assert getattr(ours, key) == pytest.approx(value, abs=TOLERANCE), key
    # The pairs are chosen to be informative: not all-perfect, not all-zero.
    assert 0.2 < ours.R < 0.99


@pytest.mark.parametrize("name", sorted(PAIRS))
def test_command_line_agrees_with_peer(name, real_data, tmp_path, capsys):
    """`rigtwin compare REF.csv TEST.csv` rates the pair as given (no alignment): every ISO/TS
    18571 component within TOLERANCE of the peer's."""
    import json

    from msgs_py.channelset import ChannelSet
    from rig_nodes.cli.main import main
    from rig_nodes.core.io.csv_io import write_channel_csv

    ref, tst = PAIRS[name](real_data)
    paths = [tmp_path / "ref.csv", tmp_path / "test.csv"]
    for path, values in zip(paths, (ref, tst), strict=True):
        write_channel_csv(path, ChannelSet(FS, 0.0, {"lumbar_fz": values}))
    assert main(["compare", *map(str, paths), "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["alignment"]["method"] == "none" and result["alignment"]["lag_s"] == 0.0
    ours = result["channels"][0]["iso18571"]
    peer, _ = _peer_scores_of(name, real_data)
    for key, value in peer.items():
        assert ours[key] == pytest.approx(value, abs=TOLERANCE), key
