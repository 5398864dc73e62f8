"""Comparison of a test channel set with a reference channel set: pairing, alignment, common
grid, and every metric per channel. One function serves the comparator node and
`rigtwin compare`, so live and offline give the same numbers."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from msgs_py.channelset import ChannelSet
from rig_nodes.core.compare import ComparisonError, align_by_threshold, common_grid, compare_channel
from rig_nodes.core.compare.channel import ChannelComparison

# channels that see the impact first and cleanest: the threshold alignment is measured on these
ALIGNMENT_CHANNELS = ("carriage_az", "floor_az", "seat_pan_az", "pelvis_az", "lumbar_fz")
ALIGNMENTS = ("none", "events", "threshold")


@dataclass
class SetComparison:
    result: dict  # JSON-ready: alignment, fs_hz, t0_s, channels[...]
    reference: ChannelSet  # both on the common, aligned grid the scores were computed on
    test: ChannelSet
    # per paired channel its scores, None where the comparison is undefined (result says why)
    scores: dict[str, ChannelComparison | None] = field(default_factory=dict)

    def channel_scores(self) -> list[dict]:
        """The fields of a ChannelScore message per channel, lag included."""
        lag = self.result["alignment"]["lag_s"]
        return [{**channel_score_fields(name, scores), "lag": lag} for name, scores in self.scores.items()]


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


def alignment_lag(reference: ChannelSet, test: ChannelSet, names: list[str], align: str, *,
                  events: tuple[dict[str, float], dict[str, float]] | None = None,
                  max_lag_s: float = 0.05) -> dict:
    """The delay of ``test`` behind ``reference`` (s, positive: the test happens later) that
    ``align`` asks for, as the JSON ``alignment`` record ``{"method", "lag_s", "channel",
    "event"}``.

    * ``none``: lag 0; the signals are rated as given, on their own time axes.
    * ``events``: the difference of the two recordings' ``impact`` event times (``events`` =
      (reference events, test events)); 0 when both time bases start the test at impact.
    * ``threshold``: measured once, on the first available channel of ALIGNMENT_CHANNELS (else
      the first pair), by a threshold crossing refined by a lag search
      (:func:`~rig_nodes.core.compare.channel.align_by_threshold`), then applied to every channel.
    """
    if align not in ALIGNMENTS:
        raise ComparisonError(f"unknown alignment {align!r} (expected {', '.join(ALIGNMENTS)})")
    record = {"method": align, "lag_s": 0.0, "channel": None, "event": None}
    if align == "events":
        ref_events, test_events = events or ({}, {})
        missing = [side for side, ev in (("reference", ref_events), ("test", test_events))
                   if "impact" not in ev]
        if missing:
            raise ComparisonError(f"alignment by events needs an impact event in the "
                                  f"{' and the '.join(missing)}; use --align none or threshold")
        record.update(lag_s=float(test_events["impact"] - ref_events["impact"]), event="impact")
    elif align == "threshold":
        channel = next((c for c in ALIGNMENT_CHANNELS if c in names), names[0])
        fs = max(reference.fs, test.fs)
        _, ref_a, tst_a = common_grid(reference.channels[channel], reference.fs, reference.t0,
                                      test.channels[channel], test.fs, test.t0, fs)
        record.update(lag_s=float(align_by_threshold(ref_a, tst_a, fs, max_lag_s=max_lag_s)),
                      channel=channel)
    return record


def describe_alignment(alignment: dict) -> str:
    """The ``alignment`` record of a comparison in words: the method and the shift applied."""
    method = alignment.get("method", "none")
    if method == "none":
        return "not aligned (rated on their own time axes)"
    source = f"{alignment.get('event') or 'impact'} events" if method == "events" \
        else f"threshold crossing on {alignment.get('channel')}"
    return f"aligned by {source}, test shifted by {(0.0 - alignment['lag_s']) * 1e3:+.3f} ms"


def compare_sets(reference: ChannelSet, test: ChannelSet, channels: list[str] | None = None, *,
                 align: str = "none",
                 events: tuple[dict[str, float], dict[str, float]] | None = None,
                 max_lag_s: float = 0.05) -> SetComparison:
    """Score every paired channel of ``test`` against ``reference``.

    Alignment is a choice (:func:`alignment_lag`): ``none`` (default) rates the signals on their
    own time axes, as ISO/TS 18571 expects (it judges phase itself); ``events`` and
    ``threshold`` shift the test by the lag they find.  The result's ``alignment`` says which
    was used and the lag applied.  Both sides are then interpolated onto one grid at the higher
    of the two rates, over the time span both cover. A channel whose comparison is undefined
    (e.g. identically zero) gets ``{"channel", "error"}`` instead of scores.
    """
    names = paired_channels(reference, test, channels)
    fs = max(reference.fs, test.fs)
    alignment = alignment_lag(reference, test, names, align, events=events, max_lag_s=max_lag_s)
    lag = alignment["lag_s"]
    grid_ref, grid_test, entries, all_scores = {}, {}, [], {}
    t = None
    for name in names:
        t, r, s = common_grid(reference.channels[name], reference.fs, reference.t0,
                              test.channels[name], test.fs, test.t0 - lag, fs)
        grid_ref[name], grid_test[name] = r, s
    t0 = float(t[0])
    for name in names:
        try:
            scores = all_scores[name] = compare_channel(grid_ref[name], grid_test[name], fs, t0=t0)
            entries.append({"channel": name, **scores.to_dict()})
        except ComparisonError as err:
            if channels and len(channels) == 1:
                raise ComparisonError(f"{name}: {err}") from None
            all_scores[name] = None
            entries.append({"channel": name, "error": str(err)})
    result = {"alignment": alignment, "fs_hz": float(fs), "t0_s": t0, "n_samples": int(len(t)), "channels": entries}
    units_ref = {n: reference.units.get(n, "") for n in names}
    return SetComparison(result, ChannelSet(fs, t0, grid_ref, units_ref),
                         ChannelSet(fs, t0, grid_test, dict(units_ref)), all_scores)


def channel_score_fields(channel: str, scores: ChannelComparison | None) -> dict:
    """The flat fields of a ChannelScore message from one channel's scores (NaN where undefined;
    no scores: grade "undefined")."""
    if scores is None:
        return {"channel_id": channel, "iso_grade": "undefined"}
    iso, sg, ru, wl, pk = scores.iso18571, scores.sprague_geers, scores.russell, scores.wavelet, scores.peak
    return {"channel_id": channel, "iso_r": iso.R, "iso_z": iso.Z, "iso_ep": iso.EP, "iso_em": iso.EM,
            "iso_es": iso.ES, "iso_grade": iso.grade, "sprague_geers_m": sg.M, "sprague_geers_p": sg.P,
            "sprague_geers_c": sg.C, "russell_m": ru.M, "russell_p": ru.P, "russell_c": ru.C,
            "wavelet_score": _num(wl.weighted_correlation), "whole_correlation": _num(wl.signal_correlation),
            "reference_peak": _num(pk["max"]["reference"]), "test_peak": _num(pk["max"]["test"])}


def _num(x) -> float:
    return float(x) if x is not None and np.isfinite(x) else float("nan")
