"""Comparison of a test channel set with a reference channel set: pairing, alignment, common
grid, and every metric per channel. One function serves the comparator node and
`rigtwin compare`, so live and offline give the same numbers."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from msgs_py.channelset import ChannelSet
from rig_nodes.core.compare import ComparisonError, align_by_threshold, common_grid, compare_channel

# channels that see the impact first and cleanest: the threshold alignment is measured on these
ALIGNMENT_CHANNELS = ("carriage_az", "floor_az", "seat_pan_az", "pelvis_az", "lumbar_fz")


@dataclass
class SetComparison:
    result: dict  # JSON-ready: alignment, fs_hz, t0_s, channels[...]
    reference: ChannelSet  # both on the common, aligned grid the scores were computed on
    test: ChannelSet


def paired_channels(reference: ChannelSet, test: ChannelSet,
                    channels: list[str] | None = None) -> list[str]:
    if channels:
        for side, chset in (("reference", reference), ("test", test)):
            missing = [c for c in channels if c not in chset.channels]
            if missing:
                raise ComparisonError(f"channel(s) {', '.join(missing)} missing in the {side}")
        return list(channels)
    common = [c for c in reference.channels if c in test.channels]
    if not common:
        raise ComparisonError("reference and test have no channel in common")
    return common


def compare_sets(reference: ChannelSet, test: ChannelSet, channels: list[str] | None = None, *,
                 aligned_by_events: bool = False, max_lag_s: float = 0.05) -> SetComparison:
    """Score every paired channel of ``test`` against ``reference``.

    Alignment: when both sides carry test events their time bases already share the test's
    time zero (``method: events``, lag 0). Otherwise the test's delay is measured once, on the
    first available channel of ALIGNMENT_CHANNELS (else the first pair), by a threshold
    crossing refined by a lag search, and applied to every channel (``method: threshold``).
    Both sides are then interpolated onto one grid at the higher of the two rates, over the
    time span both cover. A channel whose comparison is undefined (e.g. identically zero)
    gets ``{"channel", "error"}`` instead of scores.
    """
    names = paired_channels(reference, test, channels)
    fs = max(reference.fs, test.fs)
    lag, align_channel = 0.0, None
    if not aligned_by_events:
        align_channel = next((c for c in ALIGNMENT_CHANNELS if c in names), names[0])
        _, ref_a, tst_a = common_grid(reference.channels[align_channel], reference.fs,
                                      reference.t0, test.channels[align_channel], test.fs,
                                      test.t0, fs)
        lag = align_by_threshold(ref_a, tst_a, fs, max_lag_s=max_lag_s)
    grid_ref, grid_test, entries = {}, {}, []
    t = None
    for name in names:
        t, r, s = common_grid(reference.channels[name], reference.fs, reference.t0,
                              test.channels[name], test.fs, test.t0 - lag, fs)
        grid_ref[name], grid_test[name] = r, s
    t0 = float(t[0])
    for name in names:
        try:
            scores = compare_channel(grid_ref[name], grid_test[name], fs, t0=t0).to_dict()
            entries.append({"channel": name, **scores})
        except ComparisonError as err:
            if channels and len(channels) == 1:
                raise ComparisonError(f"{name}: {err}") from None
            entries.append({"channel": name, "error": str(err)})
    result = {"alignment": {"method": "events" if aligned_by_events else "threshold",
                            "lag_s": float(lag), "channel": align_channel},
              "fs_hz": float(fs), "t0_s": t0, "n_samples": int(len(t)), "channels": entries}
    units_ref = {n: reference.units.get(n, "") for n in names}
    return SetComparison(result, ChannelSet(fs, t0, grid_ref, units_ref),
                         ChannelSet(fs, t0, grid_test, dict(units_ref)))


def channel_score_fields(entry: dict) -> dict:
    """The flat fields of a ChannelScore message from one channel entry (NaN where undefined)."""
    if "error" in entry:
        return {"channel_id": entry["channel"], "iso_grade": "undefined"}
    iso, sg, ru, wl, pk = (entry["iso18571"], entry["sprague_geers"], entry["russell"],
                           entry["wavelet"], entry["peak"])
    return {"channel_id": entry["channel"], "iso_r": iso["R"], "iso_z": iso["Z"],
            "iso_ep": iso["EP"], "iso_em": iso["EM"], "iso_es": iso["ES"],
            "iso_grade": iso["grade"], "sprague_geers_m": sg["M"], "sprague_geers_p": sg["P"],
            "sprague_geers_c": sg["C"], "russell_m": ru["M"], "russell_p": ru["P"],
            "russell_c": ru["C"], "wavelet_score": _num(wl["weighted_correlation"]),
            "whole_correlation": _num(wl["signal_correlation"]),
            "reference_peak": _num(pk["max"]["reference"]), "test_peak": _num(pk["max"]["test"])}


def _num(x) -> float:
    return float(x) if x is not None and np.isfinite(x) else float("nan")
