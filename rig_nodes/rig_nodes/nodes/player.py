"""Bag player node: replays the sample blocks (or frames) and test events of a rosbag2 bag (MCAP or
sqlite3) under a namespace of choice (e.g. /ref), at the recorded rate, scaled, or as fast as
the subscribers take it. Messages go out exactly as recorded (serialised CDR, no re-encoding)."""
from __future__ import annotations

import time
from pathlib import Path

from rcl_interfaces.msg import ParameterDescriptor
from rclpy.node import Node
from rigtwin_interfaces.msg import SampleBlock, SampleFrame, TestEvent

from msgs_py import interfaces, topics
from msgs_py.bags import BagError, open_bag
from msgs_py.ros.runtime import LATCHED_QOS, STREAM_QOS, run_node, stop_soon

_REPLAYED = {interfaces.SAMPLE_BLOCK: (SampleBlock, STREAM_QOS),
             interfaces.SAMPLE_FRAME: (SampleFrame, STREAM_QOS),
             interfaces.TEST_EVENT: (TestEvent, LATCHED_QOS)}


def load_messages(path: Path) -> list[tuple[str, str, int, bytes]]:
    """(topic below the rig root, msgtype, log time ns, CDR) of the replayable messages."""
    out = []
    with open_bag(path) as reader:
        conns = [c for c in reader.connections if c.msgtype in _REPLAYED]
        for conn, stamp_ns, raw in reader.messages(connections=conns):
            rel = conn.topic[conn.topic.find("/rig/"):] if "/rig/" in conn.topic else None
            if rel is not None:
                out.append((rel, conn.msgtype, int(stamp_ns), bytes(raw)))
    if not out:
        raise BagError(f"bag {path} holds no sample blocks, frames or test events")
    return out


class PlayerNode(Node):
    BURST_BYTES = 160_000

    def __init__(self, **node_options) -> None:
        super().__init__("player", **node_options)
        p = self.declare_parameter
        p("bag", "", ParameterDescriptor(description="bag folder or .mcap/.db3 file (required)"))
        p("namespace", "ref", ParameterDescriptor(description="namespace to replay under"))
        p("rate", 1.0, ParameterDescriptor(
            description="speed factor on the recorded timing; 0 = as fast as subscribers take it"))
        p("start_offset", 0.0, ParameterDescriptor(description="s of the recording to skip"))
        p("stages", ["raw", "filtered"], ParameterDescriptor(
            description="which sample-block stages to replay (raw, filtered)"))
        p("loop", False, ParameterDescriptor(description="start over at the end"))
        p("wait_for_subscribers", 0, ParameterDescriptor(
            description="wait until a sample-block topic and the events topic have this many "
                        "subscribers"))
        p("wait_timeout", 30.0, ParameterDescriptor(description="s to wait for subscribers"))
        p("exit_when_done", True, ParameterDescriptor(description="stop after the last message"))
        g = lambda name: self.get_parameter(name).value  # noqa: E731
        if not g("bag"):
            raise ValueError("parameter bag: the bag path is required")
        self.rate = float(g("rate"))
        if self.rate < 0:
            raise ValueError("parameter rate must be >= 0")
        stages = set(g("stages"))
        messages = [m for m in load_messages(Path(g("bag")))
                    if m[1] == interfaces.TEST_EVENT or topics.stage_of(m[0]) in stages]
        if not messages:
            raise ValueError(f"parameter stages: the bag has no {sorted(stages)} blocks")
        t_first = messages[0][2]
        offset_ns = int(float(g("start_offset")) * 1e9)
        # events are kept whatever the offset: they carry the test's time base
        self.messages = [m for m in messages if m[2] - t_first >= offset_ns
                         or m[1] == interfaces.TEST_EVENT]
        self.t_first = t_first + offset_ns
        ns = g("namespace")
        self.pubs = {}
        for rel, msgtype, _, _ in self.messages:
            if rel not in self.pubs:
                cls, qos = _REPLAYED[msgtype]
                self.pubs[rel] = self.create_publisher(cls, topics.join_namespace(ns, rel.lstrip("/")), qos)
        self.loop = bool(g("loop"))
        self.exit_when_done = bool(g("exit_when_done"))
        self.wait_for = int(g("wait_for_subscribers"))
        self.deadline = time.monotonic() + float(g("wait_timeout"))
        self.position = 0
        self.t_start: float | None = None
        self.published = 0
        self.done = False
        self.finished = False
        self.create_timer(0.001, self._tick)

    def _ready(self) -> bool:
        # Every subscriber the graph knows of a topic is matched; some block topic, and the
        # events topic (they carry the time base the comparison aligns on), have at least
        # wait_for_subscribers. Block topics nobody listens to do not hold the replay up.
        matched = all(pub.get_subscription_count() >= self.count_subscribers(pub.topic_name)
                      for pub in self.pubs.values())
        blocks = [pub for rel, pub in self.pubs.items() if "/rig/events" not in rel]
        events = [pub for rel, pub in self.pubs.items() if "/rig/events" in rel]
        return (matched and any(p.get_subscription_count() >= self.wait_for for p in blocks)
                and all(p.get_subscription_count() >= self.wait_for for p in events))

    def _tick(self) -> None:
        if self.finished:
            return
        if self.t_start is None:
            if not self._ready() and time.monotonic() < self.deadline:
                return
            self.t_start = time.monotonic()
        elapsed_ns = (time.monotonic() - self.t_start) * 1e9
        # as fast as possible: about ten block periods of 15 channels per tick, blocks or frames
        budget = self.BURST_BYTES
        while self.position < len(self.messages):
            rel, _, stamp_ns, cdr = self.messages[self.position]
            if self.rate > 0 and max(0, stamp_ns - self.t_first) / self.rate > elapsed_ns:
                return
            self.pubs[rel].publish(cdr)
            self.position += 1
            self.published += 1
            budget -= len(cdr)
            if self.rate == 0 and budget <= 0:
                return
        if self.loop:
            self.position, self.t_start = 0, time.monotonic()
            return
        self.finished = True
        self.get_logger().info(f"replayed {self.published} messages")
        if self.exit_when_done:
            # leave reliable delivery of the last messages a moment before the process exits
            stop_soon(self)


def main(args: list[str] | None = None) -> int:
    return run_node(PlayerNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
