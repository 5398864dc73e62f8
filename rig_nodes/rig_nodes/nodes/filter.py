"""CFC filter node: raw sample blocks (or frames) in, SAE J211-1 (or ISO 6487) filtered blocks
(or frames, parameter ``transport``) out, live (msgs_py.ros.streams).

Each channel runs a fixed-lag streaming filter (rig_nodes.core.cfc.StreamingCfcFilter) whose output
matches the offline forward-backward filter; the channels of a frame that share a CFC class and
arrive aligned run as one stacked filter. The END event flushes the tails.
"""
from __future__ import annotations

import time

import numpy as np
from rigtwin_interfaces.msg import TestEvent

from msgs_py import topics
from msgs_py.assembly import StreamProgress
from msgs_py.blocks import FILTER_TYPES, FILTER_VARIANTS, Block
from msgs_py.catalogue import CATALOGUE, CFC_CLASSES, DROP_RIG_CHANNELS
from msgs_py.messages import event_name, first_sample_of, run_id_of
from msgs_py.ros.node import PENDING, RigNode
from msgs_py.ros.params import (
    Param,
    catalogue_channels,
    no_duplicates,
    non_negative,
    one_of,
    positive,
    reliability_param,
)
from msgs_py.ros.runtime import LATCHED_QOS, GapReporter, run_node
from msgs_py.ros.streams import INPUT_GIVE_UP_S, StreamPublisher, subscribe_stream
from rig_nodes.core.cfc import LIVE_CFC, CfcInputError, StreamingCfcFilter, warm_up


def parse_channel_classes(items: list[str], default: int) -> dict[str, int]:
    """'channel=CLASS' overrides on top of ``default`` for every catalogue channel."""
    classes = {cid: default for cid in CATALOGUE}
    no_duplicates([item.partition("=")[0] for item in items], "channel")
    for item in items:
        cid, sep, value = item.partition("=")
        if not sep:
            raise ValueError(f"entry {item!r}: expected <catalogue channel>=<class>")
        if cid not in CATALOGUE:
            raise ValueError(f"entry {item!r}: unknown channel {cid!r}")
        if not value.isdigit() or int(value) not in CFC_CLASSES:
            raise ValueError(f"entry {item!r}: the class is not one of "
                             f"{', '.join(map(str, CFC_CLASSES))}")
        classes[cid] = int(value)
    return classes


class _Stream:
    """One fixed-lag filter over one channel, or over a stack of channels of one CFC class that
    arrive aligned (the scan of a frame): one filter state and one pair of sample indices."""

    def __init__(self, blocks: list[Block], cfc: int, variant: str) -> None:
        first = blocks[0]
        self.channel_ids = [b.channel_id for b in blocks]
        self.units = [b.unit for b in blocks]
        self.sample_rate = first.sample_rate
        self.cfc = cfc
        self.filter_type = FILTER_TYPES[variant]
        self.filter = StreamingCfcFilter(first.sample_rate, cfc, variant)
        self.next_out = self.next_in = first.first_index  # output / input sample index
        self.last: np.ndarray | None = None  # the newest input sample of each channel
        self.withheld: list[tuple[int, int]] = []  # index ranges [start, stop) never published

    def push(self, data: np.ndarray) -> list[Block]:
        """Filter the next input samples ``data`` (one row per channel)."""
        self.last = data[..., -1:]
        self.next_in += data.shape[-1]
        return self.output(self.filter.push(data))

    def bridge(self, start: int, stop: int) -> list[Block]:
        """Input samples [start, stop) were lost. The filter state cannot skip them, so it runs
        on over the last value held; the outputs at those indices are withheld, so the filtered
        stream has the same hole as its input and its consumers count the same loss."""
        self.withheld.append((start, stop))
        shape = (*self.last.shape[:-1], stop - start)
        return self.push(np.broadcast_to(self.last, shape))

    def finish(self) -> list[Block]:
        """The remaining samples (the offline end treatment); none when too few came to filter."""
        try:
            return self.output(self.filter.flush())
        except CfcInputError:
            return []

    def output(self, data: np.ndarray) -> list[Block]:
        """Blocks of the filtered samples ``data`` (one row per channel) that follow on, less
        the withheld ranges."""
        rows = data.reshape(len(self.channel_ids), -1)
        start, stop = self.next_out, self.next_out + rows.shape[1]
        self.next_out = stop
        spans, at = [], start
        for a, b in sorted(self.withheld):
            if a > at:
                spans.append((at, min(a, stop)))
            at = max(at, b)
        if at < stop:
            spans.append((at, stop))
        self.withheld = [(a, b) for a, b in self.withheld if b > stop]
        return [Block(cid, unit, self.sample_rate, a, row[a - start:b - start], self.filter_type, self.cfc)
                for a, b in spans if a < b
                for cid, unit, row in zip(self.channel_ids, self.units, rows, strict=True)]


def _check_channel_cfc(items: list[str]) -> None:
    parse_channel_classes([s for s in items if s], CFC_CLASSES[0])


class CfcFilterNode(RigNode):
    def __init__(self, **node_options) -> None:
        super().__init__("cfc_filter", **node_options)
        # the filter settings may change at run time; they apply from the next test on
        values = self.declare([
            Param("cfc", LIVE_CFC, f"default CFC class ({', '.join(map(str, CFC_CLASSES))}); "
                  "a change applies from the next test", one_of(CFC_CLASSES), dynamic=True),
            Param("variant", "sae", "sae (SAE J211-1 Appendix C) or iso (ISO 6487); from the "
                  "next test", one_of(FILTER_VARIANTS), dynamic=True),
            Param("channel_cfc", [""], "per-channel classes, e.g. ['head_az=1000', "
                  "'lumbar_fz=600']; from the next test", _check_channel_cfc, dynamic=True),
            Param("channels", list(DROP_RIG_CHANNELS), "catalogue channels to filter",
                  catalogue_channels),
            Param("namespace", "", "topic namespace of the rig (e.g. 'ref' for a replayed bag)"),
            Param("transport", "blocks", "output as blocks (a SampleBlock per channel) or "
                  "frames (one SampleFrame per input message); either input is taken",
                  one_of(topics.TRANSPORTS)),
            reliability_param(),
            Param("output_reliability", "", "the filtered stream's delivery when it differs from "
                  "the raw one's (reliable on this host, best_effort across a lossy link); "
                  "default: as reliability", one_of(("", *topics.RELIABILITIES))),
            Param("final_timeout", 10.0, "s without raw samples after which a test that never "
                  "sent END is given up (its raw input reported incomplete)", positive),
            Param("announce_window", 0.5, "s to collect the announcements of the filtered "
                  "stream's consumers (rig/consumers) before waiting until each is matched; "
                  "the simulator starts once this filter says it is (0: do not wait)",
                  non_negative),
        ], on_change=self._on_parameters)
        self.final_timeout = values["final_timeout"]
        self.settings = {k: values[k] for k in ("cfc", "variant", "channel_cfc")}
        self._apply_settings()
        ns = values["namespace"]
        channels = [c for c in values["channels"] if c]
        self.gaps = GapReporter(self)
        # key: the channel ids a filter runs over (one, or a frame's aligned channels of a class)
        self.streams: dict[tuple[str, ...], _Stream] = {}
        self.out = StreamPublisher(self, "filtered", ns, channels, values["transport"],
                                   values["output_reliability"] or values["reliability"])
        self.subs = subscribe_stream(self, "raw", ns, channels, self.on_blocks, values["reliability"])
        self.create_subscription(TestEvent, topics.events_topic(ns), self.on_event, LATCHED_QOS)
        self.progress = StreamProgress(channels)
        self._last_block_at = time.monotonic()
        self._reported = False
        self.create_timer(0.25, self._check_end)
        # expected at once, ready only once the compiled kernels are, and once the filtered
        # stream reaches every consumer announced for it (a recorder that expects it): the
        # simulator waits for both
        self.ns = ns
        self.announce(ns, "raw" + PENDING)
        self.downstream = self.listen_for_consumers(ns)
        warm_up()
        if values["announce_window"] > 0:
            self._collect_until = time.monotonic() + values["announce_window"]
            self._readiness = self.create_timer(0.02, self._announce_when_matched)
        else:
            self.announce(ns, "raw")

    def _announce_when_matched(self) -> None:
        if time.monotonic() < self._collect_until:
            return
        pubs = [(pub, lambda role: role in ("all", "filtered")) for pub in self.out.publishers]
        takers = {n: r for n, r in self.downstream.items()
                  if r.removesuffix(PENDING) in ("all", "filtered")}
        if self.unmatched_consumers(pubs, takers):
            return
        self.destroy_timer(self._readiness)
        self.announce(self.ns, "raw")

    def _on_parameters(self, changed: dict) -> None:
        self.settings.update({k: v for k, v in changed.items() if k in self.settings})
        if not self.streams:  # between tests: at once
            self._apply_settings()

    def _apply_settings(self) -> None:
        self.variant = self.settings["variant"]
        self.classes = parse_channel_classes([s for s in self.settings["channel_cfc"] if s],
                                             self.settings["cfc"])

    def new_test(self) -> None:
        """A new test: forget the last one's streams, take the current settings (an ARMED that
        arrives after its test's first blocks changes nothing)."""
        self.progress.reset()
        self.streams.clear()
        self._apply_settings()
        self._reported = False

    def _aligned_groups(self, blocks: list[Block]) -> list[list[Block]]:
        """The blocks grouped by CFC class, first index and length, in arrival order: each
        group is filtered as one stack of channels (one compiled call instead of one each)."""
        groups: dict[tuple[int, int, int], list[Block]] = {}
        for block in blocks:
            key = (self.classes[block.channel_id], block.first_index, block.data.size)
            groups.setdefault(key, []).append(block)
        return list(groups.values())

    def on_blocks(self, blocks: list[Block], stamp_ns: int, test_id: str, run_id: str) -> None:
        if not self.follow(test_id, run_id, sum(b.data.size for b in blocks)):
            return
        out: list[Block] = []
        for group in self._aligned_groups(blocks):
            key = tuple(b.channel_id for b in group)
            # missing samples are reported and left out of the output (_Stream.bridge); samples
            # behind the filter's input (history sent again, or a late sample whose hole the
            # filter has bridged: best-effort streams may reorder) are not filtered, and a hole
            # they would fill stays lost, as it is from the output
            stream = self.streams.get(key)
            first, size = group[0].first_index, group[0].data.size
            if stream is not None and first < stream.next_in:
                first, size = stream.next_in, first + size - stream.next_in
                if size <= 0:
                    continue
            extended, gap = 0, None
            for cid in key:
                accepted = self.progress.accept(cid, first, size)
                if accepted.gap is not None:
                    self.gaps.report(accepted.gap, topics.raw_topic(cid))
                extended, gap = accepted.extended, accepted.gap or gap
            self._last_block_at = time.monotonic()
            if not extended:
                continue
            new_from = first + size - extended
            if stream is not None and gap is not None and stream.next_in == gap.expected_index:
                out += stream.bridge(gap.expected_index, gap.received_index)
            if stream is None or stream.next_in != new_from:
                if stream is not None:  # a group it cannot continue: end that stream first
                    out += stream.finish()
                stream = self.streams[key] = _Stream(group, self.classes[key[0]], self.variant)
                stream.next_out = stream.next_in = new_from
            data = group[0].data if len(group) == 1 else np.stack([b.data for b in group])
            out += stream.push(data[..., data.shape[-1] - extended:])
        self.out.publish(out, stamp_ns, test_id, run_id)
        self._flush_complete(stamp_ns)

    def on_event(self, msg: TestEvent) -> None:
        # Events travel on their own topic, so END may overtake the last blocks: each stream
        # is flushed once its input has reached END's sample index.
        if not self.follow(msg.test_id, run_id_of(msg)):
            return
        if (first := first_sample_of(msg)) is not None:
            self.progress.start(first)
        if event_name(msg) != "end":
            return
        self.progress.end(msg.sample_index)
        self._flush_complete(msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec)

    def _check_end(self) -> None:
        """Once END is known: report the test's raw input as complete, or, when it stays
        short of END for INPUT_GIVE_UP_S, the samples it lost (also those missing at the end).
        A test whose END never comes is given up after ``final_timeout`` without samples."""
        p = self.progress
        if self._reported or not p.next_index:
            return
        quiet = time.monotonic() - self._last_block_at
        if p.end_index is None and quiet <= self.final_timeout:
            return
        if p.ended or quiet > INPUT_GIVE_UP_S:
            self._finish_test()

    def _finish_test(self) -> None:
        """The test is over (whole, or given up): report its raw input, and take the next."""
        p = self.progress
        if not self._reported:
            self._reported = True
            self.gate.finish()
            # what came of the streams short of END goes out too: their consumers then miss
            # exactly what this filter missed
            tails = [b for stream in self.streams.values() for b in stream.finish()]
            if tails:
                self.out.publish(tails, time.time_ns(), self.gate.test_id, self.gate.run_id)
            self.streams.clear()
            self.gaps.report_status(f"raw samples of {self.gate.test_id or 'the test'}",
                                    p.status(foreign=tuple(self.gate.notes())))

    def _flush_complete(self, stamp_ns: int) -> None:
        done = [key for key in self.streams if all(map(self.progress.reached_end, key))]
        if not done:
            return
        tails = [b for key in done for b in self.streams[key].finish()]
        self.out.publish(tails, stamp_ns, self.gate.test_id, self.gate.run_id)
        for key in done:
            del self.streams[key]
        if self.progress.ended and not self.streams:
            self._finish_test()


def main(args: list[str] | None = None) -> int:
    return run_node(CfcFilterNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
