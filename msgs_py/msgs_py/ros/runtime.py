"""What every rigtwin node shares: QoS profiles, gap diagnostics and a clean ``main()``."""
from __future__ import annotations

import gc
import signal
import sys
import time
from collections.abc import Callable

import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions

from msgs_py import topics
from msgs_py.assembly import Gap, StreamStatus

# Deep enough that an unpaced run (about 100 blocks per channel-topic per simulated second)
# loses nothing: the consumers count first-sample indices and report any gap anyway.
# TRANSIENT_LOCAL: discovery is not symmetric (a publisher may see a subscription before the
# subscriber has matched it), so a reader that matches late still gets the test from its start.
STREAM_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=5000,
                        reliability=ReliabilityPolicy.RELIABLE,
                        durability=DurabilityPolicy.TRANSIENT_LOCAL)
# The same stream sent once per sample (parameter ``reliability:=best_effort``): what the
# transport drops stays lost (no acknowledgements, no repairs) and is counted. TRANSIENT_LOCAL
# as above: a reader that matches late is still sent the history once.
BEST_EFFORT_STREAM_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=5000,
                                    reliability=ReliabilityPolicy.BEST_EFFORT,
                                    durability=DurabilityPolicy.TRANSIENT_LOCAL)


def stream_qos(reliability: str = "reliable") -> QoSProfile:
    """The QoS of a sample stream for a node's ``reliability`` parameter (topics.RELIABILITIES).
    Events and reports stay reliable whatever it is: END gives the count every consumer needs."""
    if reliability not in topics.RELIABILITIES:
        raise ValueError(f"parameter reliability: {reliability!r} is not one of "
                         f"{', '.join(topics.RELIABILITIES)}")
    return STREAM_QOS if reliability == "reliable" else BEST_EFFORT_STREAM_QOS


# Events and reports are few; late joiners (a recorder started last) still get them.
LATCHED_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100,
                         reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
DIAGNOSTICS_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100,
                             reliability=ReliabilityPolicy.RELIABLE)
# the side view: ~100 frames per s of wall time, kept for a second of a slow subscriber
SCENE_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000,
                       reliability=ReliabilityPolicy.RELIABLE)


class GapReporter:
    """Publishes stream gaps/overlaps of a node on /diagnostics (diagnostic_msgs)."""

    def __init__(self, node: Node) -> None:
        self._node = node
        self._pub = node.create_publisher(DiagnosticArray, topics.DIAGNOSTICS, DIAGNOSTICS_QOS)
        self.gaps: list[Gap] = []

    def report(self, gap: Gap, topic: str) -> None:
        self.gaps.append(gap)
        kind = "gap" if gap.missing > 0 else "overlap"
        self._node.get_logger().warning(
            f"{kind} on {topic}: expected index {gap.expected_index}, got {gap.received_index}")
        self.publish(DiagnosticStatus.WARN, f"{kind} on {topic}", {
            "channel_id": gap.channel_id, "expected_index": str(gap.expected_index),
            "received_index": str(gap.received_index), "missing_samples": str(gap.missing)})

    def report_stale(self, what: str, silent_s: float, waiting: list[str]) -> None:
        """The input stopped mid-test (e.g. a killed upstream node)."""
        self._node.get_logger().warning(f"stale input on {what}: nothing for {silent_s * 1e3:.0f} ms")
        self.publish(DiagnosticStatus.WARN, f"stale input on {what}", {
            "silent_ms": f"{silent_s * 1e3:.1f}", "channels_short_of_end": " ".join(waiting)})

    def report_resumed(self, what: str) -> None:
        self.publish(DiagnosticStatus.OK, f"input resumed on {what}", {})

    def report_status(self, what: str, status: StreamStatus) -> None:
        """Where a finished (or abandoned) test's streams stand: ERROR when samples are lost."""
        values = {"complete": str(status.complete).lower(), "lost_samples": str(status.lost_samples),
                  "duplicate_samples": str(status.duplicate_samples),
                  "repaired_samples": str(status.repaired_samples), "stalls": str(status.stalls)}
        values.update({f"lost/{c}": str(n) for c, n in status.lost.items() if n})
        if status.complete:
            self.publish(DiagnosticStatus.OK, f"{what} complete", values)
            return
        self._node.get_logger().error(f"{what} incomplete: {'; '.join(status.notes())}")
        self.publish(DiagnosticStatus.ERROR, f"{what} incomplete", values)

    def publish(self, level: bytes, message: str, values: dict[str, str]) -> None:
        status = DiagnosticStatus(level=level, name=self._node.get_fully_qualified_name(),
                                  message=message, hardware_id="rigtwin",
                                  values=[KeyValue(key=k, value=v) for k, v in values.items()])
        array = DiagnosticArray(status=[status])
        array.header.stamp = self._node.get_clock().now().to_msg()
        if self._node.context.ok():  # after SIGINT only the log is left to say it
            self._pub.publish(array)


def node_names(infos) -> set[str]:
    """Fully qualified node names of endpoint infos (get_subscriptions_info_by_topic)."""
    return {("" if i.node_namespace == "/" else i.node_namespace.rstrip("/")) + "/" + i.node_name
            for i in infos}


def stop_soon(node: Node, delay_s: float = 0.2, ack_timeout_s: float = 10.0,
              required: dict[str, int] | None = None,
              until: tuple[str, Callable[[], bool]] | None = None) -> None:
    """Have ``run_node`` stop ``node`` once its subscribers hold everything it published.

    A reliable writer repairs lost samples only while it exists, and discovery is neither
    instantaneous nor symmetric: a subscriber may not be matched yet, or not even known. So the
    node waits (up to ``ack_timeout_s`` in all) until each publisher has matched every
    subscriber the graph knows of its topic, and at least ``required[topic]`` of them (e.g. a
    recorder that must get the final report), ``until`` (what it waits for, and the test: a
    recorder's receipt of the report, which names the run, where a matched subscription may be
    another graph's node of the same name) holds, and all its data is acknowledged. It polls
    from a timer, so the node's callbacks (a receipt) keep running meanwhile; what still falls
    short at the time-out is said in a warning, and the node stops all the same.
    """
    required = required or {}
    begin = time.monotonic() + delay_s
    deadline = begin + ack_timeout_s

    def short() -> list[str]:
        missing = []
        for pub in node.publishers:
            need = max(required.get(pub.topic_name, 0), node.count_subscribers(pub.topic_name))
            if pub.get_subscription_count() < need:
                missing.append(f"{pub.get_subscription_count()} of the {need} subscriptions "
                               f"{pub.topic_name} needs matched")
        if until is not None and not until[1]():
            missing.append(until[0])
        return missing

    def poll() -> None:
        now = time.monotonic()
        if node.done or now < begin:
            return
        missing = short()
        if missing and now < deadline:
            return
        if missing:
            node.get_logger().warning(f"stopping after {ack_timeout_s:g} s with "
                                      + "; ".join(missing) + ": they may miss what it published")
        for pub in node.publishers:
            pub.wait_for_all_acked(Duration(seconds=max(0.0, deadline - time.monotonic())))
        node.done = True
    node.create_timer(0.01, poll)


def make_executor(context=None):
    """The EventsExecutor: on 2 cores it takes ~6x more messages/s than the single-threaded one."""
    from rclpy.experimental import EventsExecutor

    return EventsExecutor(context=context)


def rcl_reason(err: Exception) -> str:
    """The user's part of an rcl error: without rcl's prefix and its source locations."""
    text = str(err).replace("failed to initialize rcl: ", "")
    return text.split(", at /")[0].strip()


class _StopRequest:
    """SIGINT/SIGTERM as a request to stop between callbacks: raised as KeyboardInterrupt in the
    middle of one, it once cut a bag record half-written (the recorder then closed a truncated
    file). A second signal interrupts at once, for a callback that does not return. rclpy is
    initialised with SignalHandlerOptions.NO, so these handlers are the only ones."""

    def __init__(self) -> None:
        self.requested = False
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, self._on_signal)

    def _on_signal(self, signum, frame) -> None:
        if self.requested:
            raise KeyboardInterrupt
        self.requested = True


def run_node(factory: Callable[[], Node], args: list[str] | None = None) -> int:
    """Spin one node until it asks to stop (``node.done``) or SIGINT/SIGTERM; always clean up."""
    try:
        rclpy.init(args=args if args is not None else sys.argv,
                   signal_handler_options=SignalHandlerOptions.NO)
    except RuntimeError as err:  # rcl's error: a malformed --ros-args rule, a missing params file
        print(f"error: {rcl_reason(err)}", file=sys.stderr)
        return 2
    node = None
    code = 0
    stop = _StopRequest()
    try:
        node = factory()
        # what the imports and the node's set-up made lives as long as the process: out of the
        # collector's sight, whose full passes over it took ~10 % of a busy evaluator's time
        gc.freeze()
        executor = make_executor()
        executor.add_node(node)
        while rclpy.ok() and not stop.requested and not getattr(node, "done", False):
            executor.spin_once(timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except ValueError as err:  # a bad parameter: one line, non-zero exit
        print(f"error: {err}", file=sys.stderr)
        code = 2
    finally:
        if node is not None:
            close = getattr(node, "close", None)
            if close is not None:
                close()
            node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    # a node that stopped on a failure of its own (a full disk) says so by its exit code
    return code or int(getattr(node, "exit_code", 0) or 0)
