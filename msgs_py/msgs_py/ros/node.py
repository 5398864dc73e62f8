"""RigNode: what every rigtwin node shares.

- declared and validated parameters (msgs_py.ros.params), among them ``run_id``: the run the
  node belongs to (msgs_py.runs);
- one way to tell a new test from the one being followed and from another run's traffic
  (:meth:`RigNode.follow`, which calls the node's :meth:`RigNode.new_test`);
- the readiness announcement on rig/consumers, naming the run;
- the report timer of a node that reports while a test runs, and the spacing of its running
  reports (:class:`RunningReports`);
- ``done``: asks ``run_node`` to stop between callbacks (stop on SIGINT/SIGTERM is run_node's).
"""
from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import Any

from rclpy.node import Node
from std_msgs.msg import String

from msgs_py import topics
from msgs_py.ros.params import Param, declare_parameters
from msgs_py.ros.runtime import LATCHED_QOS, node_names, stop_soon
from msgs_py.runs import Admission, Run, RunGate


def run_id_param() -> Param:
    return Param("run_id", "", "the run this node belongs to (one id for every node of a graph): "
                 "blocks, events and reports of any other run are turned away and counted as "
                 "foreign traffic; empty: follow the first run heard, the next once its test is "
                 "finished")


def announcement(node_name: str, role: str, run_id: str) -> str:
    """The text a consumer announces on rig/consumers: its name, what it takes, its run."""
    return f"{node_name} {role} {run_id}".rstrip()


def parse_announcement(text: str) -> tuple[str, str, str]:
    """(node name, role, run id) of an announcement; run id "" for a consumer following any run."""
    name, _, rest = text.partition(" ")
    role, _, run_id = rest.partition(" ")
    return name, role, run_id.strip()


def receipt(node_name: str, run_id: str, kind: str, test_id: str) -> str:
    """The text a recorder publishes on rig/receipts once it holds the final ``kind`` report
    (criteria, comparison) of ``test_id`` of its run."""
    return f"{node_name} {run_id or '-'} {kind} {test_id}"


def parse_receipt(text: str) -> tuple[str, str, str, str]:
    """(node name, run id, kind, test id) of a receipt (the test id may hold spaces)."""
    name, run_id, kind, test_id = (text.split(" ", 3) + ["", "", ""])[:4]
    return name, "" if run_id == "-" else run_id, kind, test_id


# A role ending in PENDING: the consumer takes the stage named, and what it publishes downstream
# has not reached every consumer announced for it yet (a filter whose recorder is not matched)
PENDING = "/pending"


class RunningReports:
    """Spacing of running reports that redo the whole record so far (criteria, comparison): after
    one that took ``t`` the next waits ``t · (1/share − 1)``, so they take at most ``share`` of
    the process's time and the streams keep up when a graph runs unpaced."""

    def __init__(self, share: float = 0.2) -> None:
        self.wait_factor = 1.0 / share - 1.0
        self.next_at = 0.0  # monotonic time from which the next one may run

    def due(self) -> bool:
        return time.monotonic() >= self.next_at

    def run(self, report: Callable[[], Any]) -> Any:
        """``report()``, timed, and the next one spaced by what it took."""
        start = time.perf_counter()
        result = report()
        self.next_at = time.monotonic() + self.wait_factor * (time.perf_counter() - start)
        return result


class RigNode(Node):
    """A rclpy Node with the parameters, run gate and announcement every rigtwin node shares."""

    def __init__(self, name: str, **node_options) -> None:
        super().__init__(name, **node_options)
        self.done = False  # run_node stops the node between callbacks once it is set
        self.gate = RunGate()
        self._latched: dict[str, Any] = {}  # topic -> the latched String publisher saying on it

    def report_every(self, period_s: float, callback: Callable[[], None]) -> None:
        """(Re)start the node's report timer (``self.timer``) at ``period_s``: a changed
        ``report_period`` parameter takes effect at once."""
        if getattr(self, "timer", None) is not None:
            self.destroy_timer(self.timer)
        self.timer = self.create_timer(period_s, callback)

    def declare(self, specs: Sequence[Param],
                on_change: Callable[[dict[str, Any]], None] | None = None) -> dict[str, Any]:
        """Declare ``specs`` and ``run_id``; their checked start values by name."""
        values = declare_parameters(self, [*specs, run_id_param()], on_change)
        self.gate = RunGate(values["run_id"])
        return values

    def follow(self, test_id: str, run_id: str, samples: int = 0, gate: RunGate | None = None,
               new_test: Callable[[], None] | None = None) -> bool:
        """Whether a message of ``test_id`` / ``run_id`` belongs to the test this node follows
        (through ``gate``, default the node's own); a new test of its run starts here
        (``new_test``, default :meth:`new_test`). Another run's message is counted as foreign
        traffic (logged once per run) and must be dropped by the caller."""
        gate = gate or self.gate
        admitted = gate.admit(test_id, run_id, samples)
        if admitted is Admission.FOREIGN:
            if gate.foreign[Run(test_id, run_id)].messages == 1:
                self.get_logger().warning(
                    f"foreign traffic: {Run(test_id, run_id).label()} is not the run this node "
                    f"follows ({gate.run_id or 'none yet'}); its messages are ignored")
            return False
        if admitted is Admission.NEW:
            (new_test or self.new_test)()
        return True

    def new_test(self) -> None:
        """A new test of the followed run starts: forget the last one (nodes override)."""

    def announce(self, namespace: str, role: str) -> None:
        """Say on rig/consumers (latched) that this node takes the run's streams (``role``:
        what it takes, with PENDING while its own output is not matched yet): the simulator of
        the same run waits until every consumer announced for its run is matched, and none is
        pending, before ARMED, also across hosts, where discovery takes longer."""
        self._say(topics.consumers_topic(namespace),
                  announcement(self.get_fully_qualified_name(), role, self.gate.wanted))

    def acknowledge(self, namespace: str, kind: str, test_id: str, run_id: str) -> None:
        """Say on rig/receipts (latched) that this node holds the final ``kind`` report of
        ``test_id`` of ``run_id``. Its publisher waits for this before it ends: a matched
        subscription proves nothing where two graphs on one domain have nodes of the same
        names, and discovery is not symmetric (its own recorder may not be known to it yet)."""
        self._say(topics.receipts_topic(namespace),
                  receipt(self.get_fully_qualified_name(), run_id, kind, test_id))

    def _say(self, topic: str, text: str) -> None:
        """Publish ``text`` latched on ``topic``, through one publisher per topic."""
        pub = self._latched.get(topic)
        if pub is None:
            pub = self._latched[topic] = self.create_publisher(String, topic, LATCHED_QOS)
        pub.publish(String(data=text))

    def keep_final_report_params(self, values: dict[str, Any], namespace: str) -> None:
        """Keep the :func:`final_report_params` of ``values`` for :meth:`end_after_final`;
        with ``await_receipt``, listen for the recorders' receipts under ``namespace``."""
        self._final_params = {k: values[k]
                              for k in ("exit_when_done", "report_subscribers", "await_receipt")}
        self._held_reports = self.listen_for_receipts(namespace) if values["await_receipt"] \
            else set()

    def end_after_final(self, pub, kind: str, test_id: str, run_id: str,
                        published: bool = True) -> None:
        """With ``exit_when_done``, stop once the final ``kind`` report of ``test_id`` /
        ``run_id`` on ``pub`` (``published``: there was one) has reached ``report_subscribers``
        subscriptions and, with ``await_receipt``, a recorder of the run said it holds it."""
        values = self._final_params
        if not values["exit_when_done"]:
            return
        until = None
        if values["await_receipt"] and published:
            held = self._held_reports
            until = (f"no recorder of run {run_id or '(any)'} said it holds the final {kind} "
                     f"report of {test_id}", lambda: (run_id, kind, test_id) in held)
        # the latched report needs its publisher alive until the subscribers have it
        stop_soon(self, required={pub.topic_name: values["report_subscribers"]}, until=until)

    def listen_for_receipts(self, namespace: str) -> set[tuple[str, str, str]]:
        """(run id, kind, test id) of every final report a recorder said it holds under
        ``namespace``, kept up to date (a report's publisher looks for its own run's)."""
        held: set[tuple[str, str, str]] = set()

        def on_receipt(msg: String) -> None:
            _name, run_id, kind, test_id = parse_receipt(msg.data)
            held.add((run_id, kind, test_id))
        self.create_subscription(String, topics.receipts_topic(namespace), on_receipt,
                                 LATCHED_QOS)
        return held

    def listen_for_consumers(self, namespace: str) -> dict[str, str]:
        """The consumers announced for this node's run (or for any run) under ``namespace``,
        by node name -> role, kept up to date; another graph's nodes of the same names do not
        count."""
        announced: dict[str, str] = {}

        def on_announcement(msg: String) -> None:
            name, role, run_id = parse_announcement(msg.data)
            if run_id in ("", self.gate.wanted) and name != self.get_fully_qualified_name():
                announced[name] = role
        self.create_subscription(String, topics.consumers_topic(namespace), on_announcement,
                                 LATCHED_QOS)
        return announced

    def unmatched_consumers(self, publishers: list[tuple[Any, Callable[[str], bool]]],
                            announced: dict[str, str]) -> set[str]:
        """Announced consumers that ``publishers`` (each with which roles want it) have not
        matched yet, and those still pending downstream."""
        missing = {name for name, role in announced.items() if role.endswith(PENDING)}
        for pub, wants in publishers:
            infos = self.get_subscriptions_info_by_topic(pub.topic_name)
            present = node_names(infos)
            missing |= {name for name, role in announced.items()
                        if wants(role.removesuffix(PENDING)) and name not in present}
            if pub.get_subscription_count() < len(infos):  # discovered, not matched yet
                missing |= node_names(infos) & set(announced)
        return missing
