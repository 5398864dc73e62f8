"""Comparator node: pairs each live channel with its reference channel (e.g. a bag replayed
under /ref), aligns them, accumulates, and publishes running and final ComparisonReports;
at the end it writes the report files (report.json, PNG plots, report.html)."""
from __future__ import annotations

import time
from pathlib import Path

from rigtwin_interfaces.msg import ComparisonReport, TestEvent

from msgs_py import topics
from msgs_py.assembly import Liveness, StreamAssembly
from msgs_py.blocks import Block
from msgs_py.catalogue import DROP_RIG_CHANNELS
from msgs_py.channelset import ChannelSet
from msgs_py.messages import Completeness, comparison_report, event_name, first_sample_of, run_id_of
from msgs_py.ros.messages import live
from msgs_py.ros.node import RigNode, RunningReports
from msgs_py.ros.params import (
    Param,
    catalogue_channels,
    final_report_params,
    one_of,
    positive,
    reliability_param,
)
from msgs_py.ros.runtime import LATCHED_QOS, GapReporter, run_node
from msgs_py.ros.streams import subscribe_stream
from msgs_py.runs import RunGate
from rig_nodes.core.compare.sets import (
    SetComparison,
    compare_sets,
    completeness_record,
    default_alignment,
    side_completeness,
    warm_up,
)


class _Side(StreamAssembly):
    """One side (live or reference) of the comparison: its streams and its events."""

    def __init__(self, channels: list[str], stale_after_s: float, run_id: str) -> None:
        self.liveness = Liveness(stale_after_s)
        self.gate = RunGate(run_id)  # the side's run: the live graph's, or its player's
        super().__init__(channels)

    def reset(self) -> None:
        super().reset()
        self.events: dict[str, float] = {}
        self.last_block_at: float | None = None
        self.liveness.reset()

    def channelset(self) -> ChannelSet | None:
        return self.overlapping(self.channels, min_samples=16)


class ComparatorNode(RigNode):
    def __init__(self, **node_options) -> None:
        super().__init__("comparator", **node_options)
        values = self.declare([
            Param("namespace", "", "namespace of the live rig"),
            Param("reference_namespace", "ref", "namespace of the reference (a bag player)"),
            Param("stage", "filtered", "filtered or raw blocks", one_of(topics.STAGES)),
            Param("channels", list(DROP_RIG_CHANNELS), "channels",
                  catalogue_channels),
            Param("report_period", 1.0, "s between running reports", positive, dynamic=True),
            Param("final_timeout", 5.0, "s without new samples or events on either side, once "
                  "both have begun, after which the comparison is finalised as it stands "
                  "(incomplete when a side is short of its END, or never sent it)", positive,
                  dynamic=True),
            Param("idle_end", 2.0, "s without new blocks after which a side without END events "
                  "has ended", positive, dynamic=True),
            Param("stale_after", 0.05, "s without samples mid-test after which a side is reported "
                  "stale", positive),
            Param("report_dir", "", "write the final report files here"),
            Param("reference_run_id", "", "the run of the reference side (its player's run id); "
                  "empty: the first run heard under reference_namespace"),
            reliability_param(),
            *final_report_params(),
        ], on_change=self._on_parameters)
        g = values.__getitem__
        stage = g("stage")
        self.channels = [c for c in g("channels") if c]
        self.report_dir = g("report_dir")
        self.final_timeout = g("final_timeout")
        self.idle_end = g("idle_end")
        self.keep_final_report_params(values, g("namespace"))
        self.gaps = GapReporter(self)
        stale_after = float(g("stale_after"))
        self.sides = {side: _Side(self.channels, stale_after, g(key))
                      for side, key in (("test", "run_id"), ("reference", "reference_run_id"))}
        self.pub = self.create_publisher(ComparisonReport, topics.comparison_topic(g("namespace")),
                                         LATCHED_QOS)
        for side, ns in (("test", g("namespace")), ("reference", g("reference_namespace"))):
            subscribe_stream(self, stage, ns, self.channels,
                             lambda blocks, _stamp, test_id, run_id, s=side: self.on_blocks(
                                 s, blocks, test_id, run_id),
                             # a best-effort reader also takes the reference player (reliable)
                             g("reliability"))
            self.create_subscription(TestEvent, topics.events_topic(ns),
                                     lambda m, s=side: self.on_event(s, m), LATCHED_QOS)
        self.report_every(g("report_period"), self.on_timer)
        self.create_timer(min(0.01, stale_after / 4), self.on_watch)
        warm_up()  # ready once the scores' kernels are (the simulator waits for the announcement)
        self.announce(g("namespace"), stage)
        self.changed = False
        self.last_news: float | None = None  # monotonic time of either side's last news
        self.running = RunningReports()
        self.final_result: dict | None = None
        self.done = False

    def _on_parameters(self, changed: dict) -> None:
        if "report_period" in changed:
            self.report_every(changed["report_period"], self.on_timer)
        self.final_timeout = changed.get("final_timeout", self.final_timeout)
        self.idle_end = changed.get("idle_end", self.idle_end)

    def _follow(self, side: str, test_id: str, run_id: str, samples: int = 0) -> bool:
        """The node's one way in (RigNode.follow) per side: a side that starts a new test (e.g.
        a looping player) forgets its last test, and a final comparison already made, so the
        new pair is compared afresh."""
        s = self.sides[side]

        def new_test() -> None:
            s.reset()
            self.final_result = None
        if not self.follow(test_id, run_id, samples, gate=s.gate, new_test=new_test):
            return False
        self.last_news = time.monotonic()
        return True

    def on_blocks(self, side: str, blocks: list[Block], test_id: str, run_id: str) -> None:
        if not self._follow(side, test_id, run_id, sum(b.data.size for b in blocks)):
            return
        s = self.sides[side]
        for gap in s.add_blocks(blocks):
            self.gaps.report(gap, f"{side}/{gap.channel_id}")
        s.last_block_at = time.monotonic()
        if s.liveness.fed(s.last_block_at):
            self.gaps.report_resumed(f"{side} samples")
        self.changed = True
        self._final_if_complete()

    def on_event(self, side: str, msg: TestEvent) -> None:
        name = event_name(msg)
        if not self._follow(side, msg.test_id, run_id_of(msg)):
            return
        s = self.sides[side]
        s.events[name] = msg.test_time
        if (first := first_sample_of(msg)) is not None:
            s.start(first)
        if name == "end":
            s.end(msg.sample_index)
        self._final_if_complete()

    def on_watch(self) -> None:
        """Liveness: a side that stops mid-test is reported within ``stale_after``."""
        now = time.monotonic()
        for side, s in self.sides.items():
            running = bool(s.next_index) and not s.ended and self.final_result is None
            silent = s.liveness.check(now, running)
            if silent is not None:
                self.gaps.report_stale(f"{side} samples", silent, s.short_of_end())

    def completeness(self, final: bool) -> Completeness:
        """Both sides' completeness as one (channels named side/channel)."""
        statuses = {side: s.status(s.liveness.stalls, tuple(s.gate.notes()))
                    for side, s in self.sides.items()}
        complete = all(st.complete for st in statuses.values())
        lost = {f"{side}/{c}": n for side, st in statuses.items() for c, n in st.lost.items()}
        notes = [f"{side}: {note}" for side, st in statuses.items() for note in st.notes()]
        verdict = ("compared" if complete else "incomplete") if final else "running"
        return Completeness(complete, verdict, lost,
                            sum(st.duplicate_samples for st in statuses.values()),
                            sum(st.repaired_samples for st in statuses.values()), notes)

    def _compare(self) -> SetComparison | None:
        ref = self.sides["reference"].channelset()
        test = self.sides["test"].channelset()
        if ref is None or test is None:
            return None
        events = (self.sides["reference"].events, self.sides["test"].events)
        try:
            return compare_sets(ref, test, align=default_alignment(*events), events=events)
        except ValueError as err:  # e.g. no overlap yet: wait for more data
            self.get_logger().debug(f"no comparison yet: {err}")
            return None

    def _publish(self, comparison: SetComparison, final: bool) -> None:
        res = comparison.result
        done = self.completeness(final)
        self.pub.publish(comparison_report(
            live, comparison.channel_scores(), self.get_clock().now().nanoseconds,
            self.sides["test"].gate.test_id, self.sides["reference"].gate.test_id, final,
            res["t0_s"] + res["n_samples"] / res["fs_hz"], done,
            run_id=self.sides["test"].gate.run_id))
        if final:
            statuses = {side: s.status(s.liveness.stalls) for side, s in self.sides.items()}
            res["completeness"] = completeness_record(
                *(side_completeness(st.complete, [] if st.complete else st.notes(), st.as_dict())
                  for st in (statuses["reference"], statuses["test"])))
            for side, st in statuses.items():
                self.gaps.report_status(f"{side} samples", st)

    def on_timer(self) -> None:
        if self.final_result is not None:
            return
        if self.changed and self.running.due():
            self.changed = False
            comparison = self.running.run(self._compare)
            if comparison is not None:
                self._publish(comparison, final=False)
            # news queued while this node was busy comparing is taken before silence is judged
            return
        now = time.monotonic()
        with_events = any(s.events for s in self.sides.values())
        # a side not begun yet (a live graph still starting) is waited for; once both have
        # begun, silence on both ends the comparison
        begun = all(s.events or s.next_index for s in self.sides.values())
        if (with_events and begun and self.last_news is not None
                and now - self.last_news > self.final_timeout):
            self.get_logger().warning("final comparison without complete channels: "
                                      + "; ".join(f"{side}: " + ("END never came"
                                                                 if s.end_index is None else
                                                                 "short of END")
                                                  for side, s in self.sides.items()
                                                  if not s.ended))
            self._final()
        elif not with_events and all(s.last_block_at is not None
                                     and now - s.last_block_at > self.idle_end
                                     for s in self.sides.values()):
            # recordings without test events (e.g. imported data) end when their data stop, and
            # are judged by their streams alone, as `rigtwin compare` judges such a bag: their own
            # first and last samples are the test's, and the silence that ended them no stall
            for s in self.sides.values():
                s.start(min(s.first_index.values()))
                s.end(max(s.next_index.values()))
                if s.liveness.stale:
                    s.liveness.stale = False
                    s.liveness.stalls -= 1
            self._final()

    def _final_if_complete(self) -> None:
        if self.final_result is None and all(s.ended for s in self.sides.values()):
            self._final()

    def _final(self) -> None:
        for side in self.sides.values():
            if side.end_index is None and not side.events and side.next_index:
                side.end(max(side.next_index.values()))  # no test events: the data's own end
        comparison = self._compare()
        if comparison is None:
            self.get_logger().error("nothing to compare at the end of the test")
            self.final_result = {"channels": []}
        else:
            self._publish(comparison, final=True)
            self.final_result = comparison.result
            if self.report_dir:
                self._write_reports(comparison)
        self.get_logger().info("final comparison report published")
        test = self.sides["test"].gate
        test_id, run_id = test.test_id, test.run_id
        for s in self.sides.values():
            s.gate.finish()
            s.gate.forget_foreign()
        self.end_after_final(self.pub, "comparison", test_id, run_id,
                             published=comparison is not None)

    def _write_reports(self, comparison: SetComparison) -> None:
        from rig_nodes.report.comparison_html import write_comparison_report
        from rig_nodes.report.json_report import criteria_of

        out = Path(self.report_dir)
        out.mkdir(parents=True, exist_ok=True)
        write_comparison_report(out, comparison.reference, comparison.test, comparison.result,
                                criteria_of(comparison.reference), criteria_of(comparison.test),
                                title=f"{self.sides['test'].gate.test_id} vs "
                                      f"{self.sides['reference'].gate.test_id}",
                                reference_label=self.sides["reference"].gate.test_id or "reference",
                                test_label=self.sides["test"].gate.test_id or "test")


def main(args: list[str] | None = None) -> int:
    return run_node(ComparatorNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
