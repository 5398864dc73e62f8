"""Faults made visible (issue 11): a killed or restarted filter, a killed or interrupted
recorder, a stalled stream. Each node runs as its own process over real DDS; a probe node in the
test process watches /diagnostics, /rig/criteria and the streams, and kills on cue."""
from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node
from rigtwin_interfaces.msg import CriteriaReport, SampleBlock
from rigtwin_interfaces.msg import TestEvent as EventMessage  # not collected as a test class

from msgs_py import topics
from msgs_py.bags import BagError, read_bag
from msgs_py.catalogue import DROP_RIG_CHANNELS
from msgs_py.cdr import decode_blocks
from msgs_py.messages import completeness_of, criterion_from_message
from msgs_py.ros.runtime import DIAGNOSTICS_QOS, LATCHED_QOS, STREAM_QOS
from rig_nodes.nodes.graph import Graph, twin_parameters
from tests.waiting import Spinner, spin_until, wait_until

REFERENCE = Path(__file__).resolve().parents[1] / "bags" / "drop-3m05-as-tested"
FS = 12500.0
STALE_AFTER_S = 0.5  # the stall test's stale_after (the nodes' default is 0.05)


class Probe:
    """Watches the graph from the test process: diagnostics, criteria, one raw and one
    filtered stream (raw=True, so nothing is deserialised but the block header)."""

    def __init__(self, context) -> None:
        self.node = Node("probe", context=context)
        self.diagnostics: list[tuple[float, DiagnosticArray]] = []
        self.reports: list[CriteriaReport] = []
        self.raw_until = -(10**9)
        self.filtered_until = -(10**9)
        self.node.create_subscription(DiagnosticArray, topics.DIAGNOSTICS,
                                      lambda m: self.diagnostics.append((time.monotonic(), m)),
                                      DIAGNOSTICS_QOS)
        self.node.create_subscription(CriteriaReport, topics.criteria_topic(), self.reports.append,
                                      LATCHED_QOS)
        # the simulator waits for this one too: the probe is matched before the stream starts
        self.node.create_subscription(EventMessage, topics.events_topic(), lambda _m: None, LATCHED_QOS)
        self.node.create_subscription(SampleBlock, topics.raw_topic("lumbar_fz"), self._raw,
                                      STREAM_QOS, raw=True)
        self.node.create_subscription(SampleBlock, topics.filtered_topic("lumbar_fz"),
                                      self._filtered, STREAM_QOS, raw=True)

    def _raw(self, cdr: bytes) -> None:
        block = decode_blocks(cdr, frame=False)[0][0]
        self.raw_until = max(self.raw_until, block.first_index + block.data.size)

    def _filtered(self, cdr: bytes) -> None:
        block = decode_blocks(cdr, frame=False)[0][0]
        self.filtered_until = max(self.filtered_until, block.first_index + block.data.size)

    def spin(self, context, done, timeout_s: float) -> bool:
        # one spinner for the probe's life (see Spinner)
        if getattr(self, "_spinner", None) is None:
            self._spinner = Spinner(context, [self.node])
        return self._spinner.until(done, timeout_s)

    def final(self) -> CriteriaReport | None:
        return next((r for r in self.reports if r.final), None)

    def statuses(self, name: str, message_start: str) -> list[tuple[float, object]]:
        return [(t, s) for t, m in self.diagnostics for s in m.status
                if s.name == name and s.message.startswith(message_start)]


def _start_twin(graph: Graph, bag: Path, duration_s: float, *, evaluator: dict | None = None,
                simulator: dict | None = None, recorder: dict | None = None) -> dict[str, dict]:
    """The twin's processes started; their parameters (one run id) returned, to restart one."""
    # these tests are of an evaluator whose input dies with the filter: it takes the
    # filter's stage (the twin's own evaluator takes the raw stage)
    twin = twin_parameters(bag, evaluator_source="filtered")
    graph.start("recorder", "rig_nodes", "recorder", {**twin["recorder"], **(recorder or {})})
    graph.start("evaluator", "rig_nodes", "evaluator",
                {**twin["evaluator"], "report_path": str(bag.parent / "report.json"),
                 **(evaluator or {})})
    graph.start("cfc_filter", "rig_nodes", "cfc_filter", twin["cfc_filter"])
    graph.start("simulator", "sim_nodes", "simulator",
                {**twin["simulator"], "paced": True, "exit_when_done": False,
                 "wait_for_event_subscribers": twin["simulator"]["wait_for_event_subscribers"] + 1,
                 "overrides": [f"record.duration_s={duration_s}"], **(simulator or {})})
    return twin


def _start_recorded_stream(graph: Graph, bag: Path, duration_s: float) -> None:
    """A recorder and a paced simulator that starts once the recorder and the probe listen."""
    graph.start("recorder", "rig_nodes", "recorder", {"output": str(bag)})
    graph.start("simulator", "sim_nodes", "simulator",
                {"paced": True, "wait_for_subscribers": 1, "wait_for_event_subscribers": 2,
                 "exit_when_done": False, "overrides": [f"record.duration_s={duration_s}"]})


def _rigtwin(*args) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "rig_nodes.cli", *map(str, args)],
                          capture_output=True, text=True, timeout=120)


def _kill_filter_when_streaming(graph: Graph, probe: Probe, context, at_index: int,
                                duration_s: float = 4.0) -> float:
    """SIGKILL the filter once it filters live (it may start after the stream, warming up its
    compiled kernels, and catch up in a burst) and past ``at_index``, or, when a loaded machine
    keeps it behind to the end, once the raw stream has ended (before the evaluator's
    final_timeout can run out)."""
    def live() -> bool:  # ... and the evaluator has been taking the filtered stream
        return (probe.filtered_until >= at_index
                and (probe.filtered_until >= probe.raw_until - int(0.05 * FS)
                     or probe.raw_until >= int(duration_s * FS))
                and any(not r.final and r.evaluated_until > 0 for r in probe.reports))
    assert probe.spin(context, live, 90), \
        f"the filter never filtered live; its log: {graph.last_log_line('cfc_filter')}"
    graph.procs["cfc_filter"].send_signal(signal.SIGKILL)
    killed_at = time.monotonic()
    graph.procs["cfc_filter"].wait(timeout=10)
    return killed_at


def test_a_killed_filter_makes_the_final_report_incomplete_not_a_pass(tmp_path, ros_domain,
                                                                      rclpy_context):
    """Once: SIGKILLed cfc_filter at impact -> final=True, all criteria passing, lost 0."""
    graph = Graph(log_dir=tmp_path / "logs", domain_id=ros_domain)
    bag = tmp_path / "run" / "bag"
    probe = Probe(rclpy_context)
    try:
        # final_timeout: longer than the test after the kill, so that END comes (the evaluator
        # then counts what the dead filter never sent; a reliable writer to the dead filter's
        # reader can slow the simulator until DDS drops that reader), and the filter dies before
        # it however late the machine lets it be
        # (the recorder waits longer still, for the evaluator's final report)
        _start_twin(graph, bag, 4.0, evaluator={"final_timeout": 30.0},
                    recorder={"final_timeout": 60.0})
        killed_at = _kill_filter_when_streaming(graph, probe, rclpy_context, at_index=0)  # impact
        stale = lambda: [(t, x) for t, x in probe.statuses("/evaluator", "stale input")  # noqa: E731
                         if t >= killed_at]
        assert probe.spin(rclpy_context, lambda: bool(stale()), 60), \
            f"no stale-input diagnostic; evaluator: {graph.last_log_line('evaluator')}"
        detected_ms = (stale()[0][0] - killed_at) * 1e3
        assert probe.spin(rclpy_context, lambda: probe.final() is not None, 90)
        probe.spin(rclpy_context, lambda: bool(probe.statuses("/evaluator", "filtered samples of")), 5)
        graph.wait(["evaluator"], time.monotonic() + 30)
    finally:
        graph.stop()
        probe.node.destroy_node()
    print(f"[killed filter] stale input on /diagnostics {detected_ms:.0f} ms after SIGKILL")
    final = probe.final()
    done = completeness_of(final)
    assert not done.complete and done.verdict == "incomplete"
    assert set(done.lost) == set(DROP_RIG_CHANNELS) and all(n > 0 for n in done.lost.values()), \
        done.notes
    criteria = [criterion_from_message(c) for c in final.criteria]
    assert criteria and all(c["pass"] is None for c in criteria if c["limit"] is not None)
    assert {c["verdict"] for c in criteria if c["limit"] is not None} == {"incomplete"}
    import json

    report = json.loads((bag.parent / "report.json").read_text())
    assert report["verdict"] == "incomplete" and report["complete"] is False
    assert report["lost_samples"] == sum(done.lost.values()) > 0
    # /diagnostics carried the loss, the evaluator's final status says so
    final_status = probe.statuses("/evaluator", "filtered samples of")
    assert final_status, [(s.name, s.message) for _, m in probe.diagnostics for s in m.status]
    assert final_status[-1][1].level == b"\x02"
    # the bag: raw whole, filtered short of END; the command line says so and exits 3
    contents = read_bag(bag)
    assert not contents.complete and contents.status["filtered"].lost_samples > 0
    assert contents.criteria_completeness.verdict == "incomplete"
    result = _rigtwin("compare", REFERENCE, bag)
    assert result.returncode == 3 and "incomplete" in result.stderr
    assert _rigtwin("compare", REFERENCE, bag, "--allow-incomplete").returncode == 0
    result = _rigtwin("criteria", bag, "--json")
    assert result.returncode == 3 and json.loads(result.stdout)["verdict"] == "incomplete"


def test_a_restarted_filter_resumes_and_the_report_says_the_gap_was_repaired(
        tmp_path, ros_domain, rclpy_context):
    # over UDP alone: on shared memory the restarted filter now and then heard nothing at all
    # (not the latched events, not the history; 1 run in 8 with a core busy), the Fast DDS defect
    # of a port reopened after a SIGKILL (graph.UDP_ONLY_ENV); the repair is what is tested here
    graph = Graph(log_dir=tmp_path / "logs", domain_id=ros_domain, udp_only=True)
    bag = tmp_path / "run" / "bag"
    probe = Probe(rclpy_context)
    try:
        twin = _start_twin(graph, bag, 4.0, evaluator={"final_timeout": 30.0})
        _kill_filter_when_streaming(graph, probe, rclpy_context, at_index=0)
        # the same filter restarted: of the same run
        restarted = graph.start("cfc_filter", "rig_nodes", "cfc_filter", twin["cfc_filter"])
        assert probe.spin(rclpy_context, lambda: probe.final() is not None, 60), \
            f"no final report; evaluator: {graph.last_log_line('evaluator')}"
        shared_memory = [line for line in Path(f"/proc/{restarted.pid}/maps").read_text().splitlines()
                         if "/dev/shm/fastrtps" in line]
        graph.wait(["recorder", "evaluator"], time.monotonic() + 30)
    finally:
        graph.stop()
        probe.node.destroy_node()
    assert not shared_memory  # the restarted filter took the stream over UDP
    done = completeness_of(probe.final())
    assert done.complete and done.verdict in ("pass", "fail") and not any(done.lost.values())
    assert done.duplicate_samples > 0  # the restarted filter sent the test again from its start
    assert any("repaired" in note for note in done.notes)
    # overlaps were deduplicated, not reported one by one
    assert not probe.statuses("/evaluator", "overlap")
    contents = read_bag(bag)
    assert contents.complete, contents.problems()
    assert contents.status["filtered"].duplicate_samples == 0  # none written twice
    assert contents.filtered.n_samples == contents.raw.n_samples


def test_a_killed_recorder_leaves_a_recoverable_bag(tmp_path, ros_domain, rclpy_context):
    """SIGKILL at 1.5 s of a 3 s stream: at least the first 1.3 s come back."""
    graph = Graph(log_dir=tmp_path / "logs", domain_id=ros_domain)
    bag = tmp_path / "bag"
    probe = Probe(rclpy_context)
    try:
        _start_recorded_stream(graph, bag, 2.95)
        # 1.5 s into the stream (it starts 50 ms before impact, at index -625)
        assert probe.spin(rclpy_context, lambda: probe.raw_until >= -625 + int(1.5 * FS), 90)
        graph.procs["recorder"].send_signal(signal.SIGKILL)
        graph.procs["recorder"].wait(timeout=10)
    finally:
        graph.stop()
        probe.node.destroy_node()
    assert bag.is_dir() and not (bag / "metadata.yaml").exists()  # under its final name
    with pytest.raises(BagError):
        read_bag(bag)
    result = _rigtwin("bag", "recover", bag, "--json")
    assert result.returncode == 0, result.stderr
    again = _rigtwin("bag", "recover", bag)  # a bag that opens is left as it is
    assert again.returncode == 2 and "nothing to recover" in again.stderr
    contents = read_bag(bag)
    kept_s = contents.raw.n_samples / contents.raw.fs
    print(f"[killed recorder] recovered {kept_s:.3f} s of raw samples "
          "(killed 1.5 s into a 3.0 s stream)")
    assert kept_s >= 1.3
    assert not contents.complete and "no END event" in contents.problems()
    # the recovered file opens in the other readers too: rosbags from its metadata, mcap
    # with its CRC checks and summary
    from mcap.reader import make_reader
    from rosbags.highlevel import AnyReader

    with AnyReader([bag]) as reader:
        in_rosbags = sum(1 for _ in reader.messages())
    with open(next(bag.glob("*.mcap")), "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        summary = reader.get_summary()
        assert sum(1 for _ in reader.iter_messages()) == summary.statistics.message_count
    assert in_rosbags == summary.statistics.message_count > 0


def test_an_interrupted_recorder_marks_its_bag_incomplete(tmp_path, ros_domain, rclpy_context):
    """Once: SIGINT finalised a readable bag without END and compare rated it 'excellent'."""
    graph = Graph(log_dir=tmp_path / "logs", domain_id=ros_domain)
    bag = tmp_path / "bag"
    probe = Probe(rclpy_context)
    try:
        _start_recorded_stream(graph, bag, 2.0)
        assert probe.spin(rclpy_context, lambda: probe.raw_until >= int(0.3 * FS), 90)
        graph.procs["recorder"].send_signal(signal.SIGINT)
        assert graph.procs["recorder"].wait(timeout=20) == 0
    finally:
        graph.stop()
        probe.node.destroy_node()
    contents = read_bag(bag)
    assert contents.custom["rigtwin.complete"] == "false"
    assert not contents.complete and "no END event" in contents.problems()
    result = _rigtwin("compare", REFERENCE, bag)
    assert result.returncode == 3
    assert "INCOMPLETE" in result.stdout and "no END event" in result.stderr


def test_a_stalled_stream_is_reported_stale_once_it_stops_and_never_while_it_runs(rclpy_context):
    """The evaluator and the comparator say so on /diagnostics after ``stale_after`` of silence,
    never while the stream runs at its pace (how soon: printed here; on an idle machine
    ``stale_after`` plus one 10 ms watch period, not a 10 s time-out)."""
    import numpy as np
    from rclpy.parameter import Parameter

    from msgs_py.blocks import Block
    from msgs_py.cdr import encode_sample_block
    from rig_nodes.nodes.comparator import ComparatorNode
    from rig_nodes.nodes.evaluator import EvaluatorNode

    ctx = rclpy_context
    # stale_after well above the 10 ms between two blocks and the scheduling delays of a loaded
    # machine, so that a report while the stream runs would be a fault, not the machine's pace
    one = [Parameter("channels", value=["lumbar_fz"]), Parameter("stale_after", value=STALE_AFTER_S)]
    evaluator = EvaluatorNode(context=ctx, parameter_overrides=[
        *one, Parameter("source", value="filtered")])
    comparator = ComparatorNode(context=ctx, parameter_overrides=one)
    probe = Node("probe", context=ctx)
    seen: list[tuple[float, str, str]] = []
    probe.create_subscription(
        DiagnosticArray, topics.DIAGNOSTICS,
        lambda m: seen.extend((time.monotonic(), s.name, s.message) for s in m.status), DIAGNOSTICS_QOS)
    pubs = [probe.create_publisher(SampleBlock, topics.filtered_topic("lumbar_fz", ns), STREAM_QOS)
            for ns in ("", "ref")]
    nodes = [evaluator, comparator, probe]
    assert spin_until(ctx, nodes, lambda: all(p.get_subscription_count() >= 1 for p in pubs), 60)
    sent: list[float] = []
    for first in range(0, 100 * 125, 125):  # 1 s of a paced stream (twice stale_after), then silence
        for pub in pubs:
            pub.publish(encode_sample_block(Block("lumbar_fz", "N", FS, first, np.ones(125)), 0, "t"))
        sent.append(time.monotonic())
        spin_until(ctx, nodes, lambda: False, 0.01)
    last_at = sent[-1]
    stale = {"/evaluator": "stale input on filtered samples", "/comparator": "stale input on test samples"}
    assert spin_until(ctx, nodes, lambda: all(any(n == name and m == msg for _, n, m in seen)
                                              for name, msg in stale.items()), 60), seen
    for node in nodes:
        node.destroy_node()
    delays = {name: min((t for t, n, m in seen if n == name and m == msg), default=float("inf")) - last_at
              for name, msg in stale.items()}
    print("[stall] stale input reported " + ", ".join(
        f"{name} {d * 1e3:.0f} ms" for name, d in delays.items()) + " after the last block")
    # each said so only once the stream had been silent for stale_after at least
    assert all(d >= STALE_AFTER_S for d in delays.values()), delays
    # and not while the stream ran at its pace (10 ms a block), unless this process itself held
    # the stream up for half of stale_after (then the machine stalled it: printed, not failed)
    held_up_s = float(np.diff(sent).max())
    early = [(n, m) for t, n, m in seen if m.startswith("stale") and t < last_at]
    print(f"[stall] longest gap between two blocks sent: {held_up_s * 1e3:.0f} ms")
    assert not early or held_up_s >= STALE_AFTER_S / 2, early


def test_a_node_ending_by_itself_waits_for_a_required_subscriber_that_comes_late(rclpy_context):
    """stop_soon: a node that has published its last report (latched) does not end until as
    many subscriptions as it was told to reach are matched and hold it: one created a second
    later still gets the report (the Foxglove view of a graph, discovered late on a loaded
    machine, had missed the evaluator's final criteria)."""
    import threading

    from std_msgs.msg import String

    from msgs_py.ros.runtime import stop_soon

    ctx = rclpy_context
    node = Node("reporter", context=ctx)
    node.done = False
    pub = node.create_publisher(String, "late/report", LATCHED_QOS)
    pub.publish(String(data="final"))
    stop_soon(node, delay_s=0.05, ack_timeout_s=60.0, required={pub.topic_name: 1})
    got: list[str] = []
    late: list[Node] = []

    def subscribe_late() -> None:
        late.append(Node("late_viewer", context=ctx))
        late[0].create_subscription(String, "late/report", lambda m: got.append(m.data),
                                    LATCHED_QOS)

    start = time.monotonic()
    threading.Timer(1.0, subscribe_late).start()
    assert spin_until(ctx, [node], lambda: node.done, 90)
    ended_after = time.monotonic() - start
    assert late, "the node ended before its required subscriber existed"
    assert spin_until(ctx, late, lambda: got == ["final"], 30), got
    print(f"[stop_soon] ended {ended_after:.2f} s after its report, the subscriber came at 1 s")
    for n in (node, *late):
        n.destroy_node()


def test_a_node_ending_without_its_required_subscriber_says_so(rclpy_context, capfd):
    """...and past its time-out it ends anyway, saying which topic had fewer subscriptions than
    it needed: the report some subscriber misses is named, not silently lost."""
    from std_msgs.msg import String

    from msgs_py.ros.runtime import stop_soon

    node = Node("lonely_reporter", context=rclpy_context)
    node.done = False
    pub = node.create_publisher(String, "lonely/report", LATCHED_QOS)
    pub.publish(String(data="final"))
    stop_soon(node, delay_s=0.05, ack_timeout_s=0.5, required={pub.topic_name: 2})
    assert spin_until(rclpy_context, [node], lambda: node.done, 60)
    node.destroy_node()
    err = capfd.readouterr().err
    assert "stopping after 0.5 s with 0 of the 2 subscriptions /lonely/report needs matched" \
        in err, err


def test_a_final_report_waits_for_the_receipt_of_its_own_runs_recorder(rclpy_context):
    """await_receipt: a matched subscription is no proof where two graphs on one domain have a
    recorder of the same name, so the evaluator ends only once a recorder of its own run said
    on rig/receipts that it holds the final report; another run's receipt does not count."""
    from rclpy.parameter import Parameter
    from std_msgs.msg import String

    from msgs_py.ros.node import RigNode
    from msgs_py.ros.params import final_report_params

    ctx = rclpy_context
    reporter = RigNode("reporter", context=ctx)
    values = reporter.declare(final_report_params())
    assert values["await_receipt"] is False  # the default: no recorder is assumed
    reporter.destroy_node()
    reporter = RigNode("reporter", context=ctx, parameter_overrides=[
        Parameter("exit_when_done", value=True), Parameter("await_receipt", value=True),
        Parameter("run_id", value="mine")])
    reporter.keep_final_report_params(reporter.declare(final_report_params()), "")
    pub = reporter.create_publisher(String, "receipt/report", LATCHED_QOS)
    pub.publish(String(data="final"))
    recorder = RigNode("recorder", context=ctx)  # a recorder: it takes the report
    recorder.create_subscription(String, "receipt/report", lambda m: None, LATCHED_QOS)
    reporter.end_after_final(pub, "criteria", "t 1", "mine")
    nodes = [reporter, recorder]
    recorder.acknowledge("", "criteria", "t 1", "theirs")  # another graph's recorder
    recorder.acknowledge("", "comparison", "t 1", "mine")  # another report
    assert not spin_until(ctx, nodes, lambda: reporter.done, 2.0)
    recorder.acknowledge("", "criteria", "t 1", "mine")
    assert spin_until(ctx, nodes, lambda: reporter.done, 60)
    for n in nodes:
        n.destroy_node()


def test_the_simulator_waits_for_announced_consumers_and_names_a_missing_one(rclpy_context):
    """Consumers announce themselves (rig/consumers) before ARMED; the simulator starts once
    each is matched, or after its time-out naming who is missing."""
    from rclpy.parameter import Parameter

    from msgs_py.ros.node import RigNode
    from rig_nodes.nodes.evaluator import EvaluatorNode
    from sim_nodes.simulator_node import SimulatorNode

    ctx = rclpy_context
    def sim_params(wait_timeout: float) -> list[Parameter]:
        return [Parameter("paced", value=False), Parameter("exit_when_done", value=False),
                Parameter("announce_window", value=0.3),
                Parameter("wait_timeout", value=wait_timeout),
                Parameter("overrides", value=["record.duration_s=0.02"])]

    evaluator = EvaluatorNode(context=ctx)
    # a time-out longer than the wait: started, it was by the match
    sim = SimulatorNode(context=ctx, parameter_overrides=sim_params(600.0))
    assert spin_until(ctx, [evaluator, sim], lambda: sim._t_start is not None, 120)
    assert "/evaluator" in sim.announced and sim.missing_consumers == []
    for node in (evaluator, sim):
        node.destroy_node()
    ghost = RigNode("ghost", context=ctx)
    ghost.announce("", "raw")  # announced, but it never subscribes
    sim = SimulatorNode(context=ctx, parameter_overrides=sim_params(2.0))
    t = time.monotonic()
    assert spin_until(ctx, [ghost, sim], lambda: sim._t_start is not None, 60)
    assert time.monotonic() - t >= 2.0 and sim.missing_consumers == ["/ghost"]  # not before it
    for node in (ghost, sim):
        node.destroy_node()


def test_the_filter_carries_its_input_holes_into_its_output(rclpy_context):
    """Raw samples lost (best-effort streams): the filter runs on over them but publishes
    nothing at their indices, so the filtered stream lacks exactly the raw holes; its output
    around them stays on the sample grid, and the tail still comes at END."""
    import numpy as np

    from msgs_py.blocks import Block
    from msgs_py.cdr import decode_sample_block
    from msgs_py.messages import test_event
    from msgs_py.ros.messages import live
    from rig_nodes.nodes.filter import CfcFilterNode
    from rig_nodes.nodes.inprocess import params

    ctx = rclpy_context
    cfc = CfcFilterNode(context=ctx, parameter_overrides=params(channels=["lumbar_fz"]))
    got: set[int] = set()

    def on_filtered(cdr: bytes) -> None:
        block = decode_sample_block(cdr)[0]
        assert not got & set(range(block.first_index, block.first_index + block.data.size))
        got.update(range(block.first_index, block.first_index + block.data.size))
    cfc.create_subscription(SampleBlock, "/rig/filtered/lumbar_fz", on_filtered, STREAM_QOS, raw=True)
    fs, n, end = 12500.0, 125, 2000
    holes = {(500, 625), (1000, 1250)}
    signal = np.sin(np.arange(end) / 40.0) * 1e3
    try:
        for first in range(0, end, n):
            if any(a <= first < b for a, b in holes):
                continue
            cfc.on_blocks([Block("lumbar_fz", "N", fs, first, signal[first:first + n])], 0, "holes", "")
        cfc.on_event(test_event(live, "end", 0, "holes", "drop-3m05", end / fs, fs))
        expected = set(range(end)) - {i for a, b in holes for i in range(a, b)}
        spin_until(ctx, [cfc], lambda: got >= expected, 60)
        assert got == expected
        assert cfc.progress.lost_samples == 375 and not cfc.streams
    finally:
        cfc.destroy_node()


def test_armed_names_the_first_sample_and_consumers_count_what_they_miss_of_the_start(
        rclpy_context, short_test):
    """The simulator's ARMED carries the index every stream starts at; a consumer that lost the
    first blocks of every channel (no channel tells it where the test starts) still counts them."""
    import numpy as np

    from msgs_py.blocks import Block
    from msgs_py.messages import first_sample_of, test_event
    from msgs_py.ros.messages import live
    from rig_nodes.nodes.filter import CfcFilterNode
    from rig_nodes.nodes.inprocess import params
    from sim_nodes.simulator_node import SimulatorNode

    ctx = rclpy_context
    probe = Node("armed_probe", context=ctx)
    armed = []
    probe.create_subscription(EventMessage, topics.events_topic(),
                              lambda m: armed.append(m) if m.event == 0 else None, LATCHED_QOS)
    sim = SimulatorNode(context=ctx, parameter_overrides=params(
        paced=False, test_id="armed", overrides=short_test, wait_for_event_subscribers=1,
        announce_window=0.0, exit_when_done=False))
    try:
        assert spin_until(ctx, [sim, probe], lambda: bool(armed), 60)
        chset = sim.result.channels
        assert first_sample_of(armed[0]) == chset.first_index == round(chset.t0 * chset.fs)
    finally:
        sim.destroy_node()
        probe.destroy_node()

    cfc = CfcFilterNode(context=ctx, parameter_overrides=params(channels=["lumbar_fz", "head_az"]))
    try:
        fs, n, start, end = 12500.0, 125, -625, 1000
        cfc.on_event(test_event(live, "armed", 0, "late", "drop-3m05", -1.0, fs, start))
        for first in range(start + 2 * n, end, n):  # the first two blocks of both channels lost
            cfc.on_blocks([Block(c, "N", fs, first, np.zeros(n)) for c in ("lumbar_fz", "head_az")],
                          0, "late", "")
        cfc.on_event(test_event(live, "end", 0, "late", "drop-3m05", end / fs, fs))
        assert cfc.progress.lost_by_channel() == {"lumbar_fz": 2 * n, "head_az": 2 * n}
    finally:
        cfc.destroy_node()


def test_a_graph_says_at_once_that_a_node_refused_its_parameters(tmp_path, ros_domain):
    """A node that exits on bad parameters is named by ``Graph.check`` as soon as it has gone
    (bench_load had waited its whole 5 min time-out on a simulator that had refused a record
    longer than 60 s), with its one-line error."""
    graph = Graph(log_dir=tmp_path / "logs", domain_id=ros_domain)
    try:
        graph.start("simulator", "sim_nodes", "simulator",
                    {"scenario": "drop-3m05", "overrides": ["record.duration_s=60.0"]})
        assert wait_until(lambda: graph.procs["simulator"].poll() is not None, 60)
        with pytest.raises(RuntimeError, match=r"^simulator exited with code [1-9]\d*: error: "
                                               r"record\.pretrigger_s \+ record\.duration_s: "
                                               r"at most 60 s, got 60\.05$"):
            graph.check()
    finally:
        graph.stop()
