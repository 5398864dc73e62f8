"""Comparison of a test channel set with a reference channel set: pairing, alignment, common
grid, and every metric per channel. One function serves the comparator node and
`rigtwin compare`, so live and offline give the same numbers."""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from msgs_py.channelset import ChannelSet
from msgs_py.messages import ChannelScores
from rig_nodes.core.compare import ComparisonError, align_by_threshold, common_grid, compare_channel
from rig_nodes.core.compare.channel import ChannelComparison
from rig_nodes.core.compare.metrics import nest, scores_of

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

    def channel_scores(self) -> list[ChannelScores]:
        """Each channel's scores as named values (what a ChannelScore message carries)."""
        lag = float(self.result["alignment"]["lag_s"])
        return [ChannelScores(e["channel"], lag, *scores_of(e), e.get("error", ""))
                for e in self.result["channels"]]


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


def warm_up() -> None:
    """Load the compiled kernels a comparison runs (ISO/TS 18571's, the wavelets') now: the
    first :func:`compare_sets` costs ~0.25 s against ~0.05 s for the next, and a comparator
    should not pay it in a live test's first running comparison. One channel, 1000 samples,
    its scores dropped."""
    t = np.arange(1000) / 10_000.0
    compare_sets(ChannelSet(10_000.0, 0.0, {"warm_up": np.sin(40.0 * t)}),
                 ChannelSet(10_000.0, 0.0, {"warm_up": np.sin(40.0 * t + 0.1)}))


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
            entries.append({"channel": name, **scores})
        except ComparisonError as err:
            if channels and len(channels) == 1:
                raise ComparisonError(f"{name}: {err}") from None
            all_scores[name] = None
            entries.append({"channel": name, "error": str(err)})
    result = {"alignment": alignment, "fs_hz": float(fs), "t0_s": t0, "n_samples": int(len(t)), "channels": entries}
    units_ref = {n: reference.units.get(n, "") for n in names}
    return SetComparison(result, ChannelSet(fs, t0, grid_ref, units_ref),
                         ChannelSet(fs, t0, grid_test, dict(units_ref)), all_scores)


def entry_of(scores: ChannelScores) -> dict:
    """A channel's named scores (e.g. read from a ComparisonReport) as its JSON entry: the
    metrics' dicts, holding the values the message carried (or ``{"channel", "error"}``)."""
    if scores.error:
        return {"channel": scores.channel_id, "error": scores.error}
    return {"channel": scores.channel_id, **nest(scores.values, scores.texts)}


def default_alignment(reference_events: dict[str, float], test_events: dict[str, float]) -> str:
    """The alignment a comparison uses unless told: ``events`` when both sides carry an impact
    event, else ``none`` (the comparator node and `rigtwin compare` alike). Not ``threshold``:
    every rigtwin stream counts its samples from its own test's time zero, so without events
    the two sides are already on one time axis, and ISO/TS 18571 rates a phase error itself
    (a threshold shift would hide it)."""
    return "events" if "impact" in reference_events and "impact" in test_events else "none"


def side_completeness(complete: bool, problems: list[str], status: Mapping | None) -> dict:
    """One side's record in a comparison's ``completeness``: whether it is complete, why not,
    and what its streams lost, replayed and repaired (``status``: ``StreamStatus.as_dict()`` of
    the stage compared; zero and empty when there is none, e.g. a CSV file)."""
    status = status or {}
    return {"complete": bool(complete), "problems": list(problems),
            "lost_by_channel": {c: int(n) for c, n in (status.get("lost_by_channel") or {}).items() if n},
            "duplicate_samples": int(status.get("duplicate_samples", 0)),
            "repaired_samples": int(status.get("repaired_samples", 0)),
            "notes": list(status.get("notes") or [])}


def completeness_record(reference: dict, test: dict, final: bool = True) -> dict:
    """A comparison's ``completeness``, one shape for `rigtwin compare` and the comparator node:
    ``{"complete", "verdict", "reference": side, "test": side}`` with each side as
    :func:`side_completeness` gives it; verdict ``compared`` or ``incomplete`` (``running``
    before the end)."""
    complete = reference["complete"] and test["complete"]
    verdict = ("compared" if complete else "incomplete") if final else "running"
    return {"complete": complete, "verdict": verdict, "reference": reference, "test": test}
