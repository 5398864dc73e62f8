"""Evaluator node: injury criteria, running while the test runs and final at its end
(rigtwin_interfaces/CriteriaReport on /rig/criteria).

From the raw stage (the default) each criterion reads its channels CFC-filtered at the class
its standard names, exactly as ``rigtwin criteria`` does on the recorded bag; from the filtered
stage it takes the channels at the class their blocks carry, and says so per criterion."""
from __future__ import annotations

import time

from rigtwin_interfaces.msg import CriteriaReport, TestEvent

from msgs_py import topics
from msgs_py.assembly import Liveness, StreamAssembly
from msgs_py.blocks import Block
from msgs_py.catalogue import DROP_RIG_CHANNELS
from msgs_py.messages import Completeness, criteria_report, event_name, first_sample_of, run_id_of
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
from rig_nodes.core.criteria import evaluate, evaluate_raw, warm_up
from rig_nodes.report.json_report import criteria_dicts, judged, overall_verdict, write_json


class EvaluatorNode(RigNode):
    def __init__(self, **node_options) -> None:
        super().__init__("evaluator", **node_options)
        values = self.declare([
            Param("namespace", "", "topic namespace of the rig"),
            Param("source", "raw", "raw blocks (each criterion filters them at its standard's "
                  "class) or filtered ones (taken at their class)", one_of(topics.STAGES)),
            Param("channels", list(DROP_RIG_CHANNELS), "channels to evaluate",
                  catalogue_channels),
            Param("report_period", 0.1, "s between running reports", positive, dynamic=True),
            Param("final_timeout", 10.0, "s without new samples or events of the test after "
                  "which it is finalised as it stands: before END as incomplete (END never "
                  "came), after END with what is still short of END counted lost (while "
                  "samples keep arriving the evaluator is behind, not losing them)", positive,
                  dynamic=True),
            Param("stale_after", 0.05, "s without samples mid-test after which the input is "
                  "reported stale", positive),
            Param("report_path", "", "write the final report.json here"),
            reliability_param(),
            *final_report_params(),
        ], on_change=self._on_parameters)
        ns, source = values["namespace"], values["source"]
        self.channels = [c for c in values["channels"] if c]
        self.report_path = values["report_path"]
        self.final_timeout = values["final_timeout"]
        self.keep_final_report_params(values, ns)
        self.gaps = GapReporter(self)
        self.pub = self.create_publisher(CriteriaReport, topics.criteria_topic(ns), LATCHED_QOS)
        subscribe_stream(self, source, ns, self.channels, self.on_blocks, values["reliability"])
        self.create_subscription(TestEvent, topics.events_topic(ns), self.on_event, LATCHED_QOS)
        # ready once the criteria's kernels are (the simulator waits for the announcement)
        warm_up(self.channels)
        self.announce(ns, source)
        self.report_every(values["report_period"], self.on_timer)
        self.liveness = Liveness(values["stale_after"])
        self.create_timer(min(0.01, self.liveness.stale_after_s / 4), self.on_watch)
        self.source = source
        self._reset()
        self.final_report: list[dict] | None = None
        self.status = self.stream.status()
        self.verdict = "running"
        self.done = False

    def _on_parameters(self, changed: dict) -> None:
        if "report_period" in changed:
            self.report_every(changed["report_period"], self.on_timer)
        self.final_timeout = changed.get("final_timeout", self.final_timeout)

    def _reset(self) -> None:
        self.stream = StreamAssembly(self.channels)
        self.classes: dict[str, int | None] = {}  # CFC class of each channel's blocks
        self.liveness.reset()
        self.last_progress: float | None = None  # monotonic time of the test's last news
        self._behind_logged = 0.0
        self.changed = False
        self.running = RunningReports()

    def new_test(self) -> None:
        self._reset()

    def on_blocks(self, blocks: list[Block], _stamp_ns: int, test_id: str, run_id: str) -> None:
        if not self.follow(test_id, run_id, sum(b.data.size for b in blocks)):
            return
        self.last_progress = time.monotonic()
        self.classes.update((b.channel_id, b.cfc_class or None) for b in blocks)
        for gap in self.stream.add_blocks(blocks):
            self.gaps.report(gap, gap.channel_id)
        if self.liveness.fed(time.monotonic()):
            self.gaps.report_resumed(f"{self.source} samples")
        self.changed = True
        self._finalise_if_complete()

    def on_event(self, msg: TestEvent) -> None:
        # the test's start is what ARMED (or END) says, whatever other blocks arrive
        if not self.follow(msg.test_id, run_id_of(msg)):
            return
        self.last_progress = time.monotonic()
        if (first := first_sample_of(msg)) is not None:
            self.stream.start(first)
        if event_name(msg) == "end":
            self.stream.end(msg.sample_index)
            self._finalise_if_complete()

    def on_watch(self) -> None:
        """Liveness: a stream that stops mid-test is reported within ``stale_after``."""
        running = bool(self.stream.next_index) and not self.stream.ended
        silent = self.liveness.check(time.monotonic(), running)
        if silent is not None:
            self.gaps.report_stale(f"{self.source} samples", silent, self.stream.short_of_end())

    def _evaluate(self, final: bool) -> list[dict]:
        chset = self.stream.overlapping()
        status = self.stream.status(self.liveness.stalls, tuple(self.gate.notes()),
                                    "" if final else self.stream.behind())
        if chset is None:
            crit, until = [], 0.0
            if not final:
                return []
        else:
            crit = criteria_dicts(self._criteria(chset))
            until = chset.t0 + chset.n_samples / chset.fs
        if final:
            crit = judged(crit, status.complete)
            done = Completeness.of(status, overall_verdict(crit, status.complete))
        else:
            done = Completeness.of(status, "running")
        self.status, self.verdict = status, done.verdict
        stamp_ns = self.get_clock().now().nanoseconds
        self.pub.publish(criteria_report(live, crit, stamp_ns, self.gate.test_id, final, until,
                                         done, run_id=self.gate.run_id))
        return crit

    def _criteria(self, chset):
        if self.source == "raw":
            return evaluate_raw(chset.channels, chset.fs, t0=chset.t0)
        return evaluate(chset.channels, chset.fs, t0=chset.t0, classes=self.classes)

    def on_timer(self) -> None:
        if self.changed and self.running.due():
            self.changed = False
            self.running.run(lambda: self._evaluate(final=False))
            return  # news queued while this node was busy evaluating is taken before silence is judged
        if self.last_progress is None:
            return
        now = time.monotonic()
        quiet = now - self.last_progress
        if quiet > self.final_timeout:
            never = ("END" if self.stream.end_index is None
                     else "the rest of " + ", ".join(self.stream.short_of_end()))
            self.get_logger().warning(f"final report after {quiet:.1f} s without news of test "
                                      f"{self.gate.test_id}: {never} never came")
            self._final()
        elif now - self._behind_logged > 1.0 and (behind := self.stream.behind()):
            self._behind_logged = now
            self.get_logger().info(behind)

    def _finalise_if_complete(self) -> None:
        if self.stream.ended:  # every stream reached END: nothing more is coming
            self._final()

    def _final(self) -> None:
        crit = self._evaluate(final=True)
        self.final_report = crit
        status, test_id = self.status, self.gate.test_id
        self.gaps.report_status(f"{self.source} samples of {test_id}", status)
        if self.report_path:
            write_json(self.report_path, {"test_id": test_id, "run_id": self.gate.run_id,
                                          "verdict": self.verdict, "criteria": crit,
                                          **status.as_dict()})
        self.get_logger().info(f"final criteria of {test_id}: {self.verdict} "
                               f"({status.lost_samples} samples lost)")
        run_id = self.gate.run_id
        self.gate.finish()
        self.gate.forget_foreign()
        self._reset()
        self.end_after_final(self.pub, "criteria", test_id, run_id)


def main(args: list[str] | None = None) -> int:
    return run_node(EvaluatorNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
