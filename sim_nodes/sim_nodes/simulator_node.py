"""Simulator node: runs an impact scenario and streams every channel as a 12.5 kHz DAQ would.

The solver runs first (it is ~100x faster than real time); the node then publishes one block
period of every channel at a time, paced to the wall clock by default or as fast as the graph
takes it (``paced:=false``), with ARMED / RELEASE / IMPACT / END test events.
"""
from __future__ import annotations

import time

from rigtwin_interfaces.msg import TestEvent
from visualization_msgs.msg import MarkerArray

from msgs_py import topics
from msgs_py.blocks import block_size_for, iter_blocks
from msgs_py.catalogue import CATALOGUE
from msgs_py.messages import test_event
from msgs_py.ros.messages import live
from msgs_py.ros.node import RigNode
from msgs_py.ros.params import (
    Param,
    in_range,
    non_negative,
    one_of,
    positive,
    reliability_param,
    required,
)
from msgs_py.ros.runtime import LATCHED_QOS, SCENE_QOS, run_node, stop_soon
from msgs_py.ros.streams import StreamPublisher, stream_topics
from msgs_py.runs import new_run_id
from sim_nodes.scene_messages import SceneFrames
from sim_nodes.solver import load_scenario, simulate
from sim_nodes.solver.scene import SCENE_RATE_HZ, scene_of


class SimulatorNode(RigNode):
    MAX_PERIODS_PER_TICK = 2
    BLOCK_PERIOD_RANGE = (0.001, 0.1)  # s: 1 ms to 100 ms of samples per block

    def __init__(self, **node_options) -> None:
        super().__init__("simulator", **node_options)
        # one test per process: every parameter is fixed at start (read-only)
        values = self.declare([
            Param("scenario", "drop-3m05", "scenario name or YAML path", required),
            Param("overrides", [""], "PATH=VALUE scenario overrides"),
            Param("seed", 0, "seed of the sensor-noise generator", non_negative),
            Param("noise", False, "add the scenario's DAQ sensor noise"),
            Param("paced", True, "publish in wall-clock time"),
            Param("block_period", 0.010, f"s of samples per block ({self.BLOCK_PERIOD_RANGE[0]} "
                  f"to {self.BLOCK_PERIOD_RANGE[1]})", in_range(*self.BLOCK_PERIOD_RANGE)),
            Param("transport", "blocks", "blocks (a SampleBlock per channel) or frames (one "
                  "SampleFrame per block period, for fast unpaced runs)", one_of(topics.TRANSPORTS)),
            reliability_param(),
            Param("test_id", "", "test id (default: scenario-<time>)"),
            Param("namespace", "", "topic namespace"),
            Param("wait_for_subscribers", 0, "wait until every raw topic has this many "
                  "subscribers", non_negative),
            Param("wait_for_filtered_subscribers", 0, "... and every filtered topic this many "
                  "(graph-wide count)", non_negative),
            Param("wait_for_event_subscribers", 0, "... and the events topic this many matched "
                  "subscriptions", non_negative),
            Param("wait_timeout", 30.0, "s to wait for subscribers", positive),
            Param("announce_window", 1.0, "s to collect the consumers' announcements (rig/consumers) "
                  "before waiting until each is matched (0: do not wait for announced consumers)",
                  non_negative),
            Param("expect_consumers", [""], "consumer nodes (e.g. /cfc_filter) that must have "
                  "announced themselves for this run, and be matched, before ARMED, however long "
                  "they take to start (up to wait_timeout)"),
            Param("start_delay", 0.0, "s to wait after matching", non_negative),
            Param("unpaced_speed", 0.0, "when unpaced: at most this many times real time "
                  "(0: no limit)", non_negative),
            Param("exit_when_done", True, "stop the node after END"),
            Param("extra_channels", [""], "more sensors, 'new_id=source_id': channel new_id (of the "
                  "catalogue or its extension file) reads what source_id reads"),
            Param("scene_rate", SCENE_RATE_HZ, "frames per s of sample time of the side view on "
                  "rig/scene (visualization_msgs/MarkerArray; 0: no scene)", non_negative),
        ])
        g = values.__getitem__

        overrides = [s for s in g("overrides") if s]
        if g("noise"):
            overrides.append("daq.enabled=true")
        self.scenario = load_scenario(g("scenario"), overrides)
        self.result = simulate(self.scenario, seed=int(g("seed")))
        if self.result.raw.unsettled:
            self.get_logger().warning(self.result.raw.settling_warning)
        chset = self.result.channels
        for item in (s for s in g("extra_channels") if s):
            new, _, source = item.partition("=")
            if new not in CATALOGUE or source not in chset.channels:
                raise ValueError(f"parameter extra_channels: {item!r} is not <catalogue id>=<channel>")
            chset.channels[new] = chset.channels[source].copy()
            chset.units[new] = CATALOGUE[new].unit
        self.test_id = g("test_id") or f"{self.scenario.name}-{time.strftime('%Y%m%dT%H%M%S')}"
        # the run this test is: every message names it, and only consumers announced for it
        # (or for any run) hold the start
        self.run_id = g("run_id") or new_run_id()
        self.get_logger().info(f"test {self.test_id}, run {self.run_id}")
        self.ns = g("namespace")
        self.paced = bool(g("paced"))
        self.block_period = g("block_period")
        self.block_size = block_size_for(chset.fs, self.block_period)
        self.streams = StreamPublisher(self, "raw", self.ns, list(chset.channels), g("transport"),
                                       g("reliability"))
        self._filtered_topics = stream_topics("filtered", self.ns, chset.channels,
                                              self.streams.transport)
        self.event_pub = self.create_publisher(TestEvent, topics.events_topic(self.ns), LATCHED_QOS)
        self.announced = self.listen_for_consumers(self.ns)  # consumer node -> what it takes
        self.expected_consumers = [n for n in g("expect_consumers") if n]
        self.missing_consumers: list[str] = []
        self._announce_until = time.monotonic() + float(g("announce_window"))
        self._wait_announced = float(g("announce_window")) > 0
        self._blocks = iter_blocks(chset, self.block_size)
        self._scene = self._scene_frames(float(g("scene_rate")))
        self._scene_next = 0  # the next frame to publish
        self.scene_pub = self.create_publisher(MarkerArray, topics.scene_topic(self.ns), SCENE_QOS) \
            if self._scene else None
        self._pending = None
        self._wait = (int(g("wait_for_subscribers")), int(g("wait_for_filtered_subscribers")),
                      int(g("wait_for_event_subscribers")))
        self._wait_deadline = time.monotonic() + float(g("wait_timeout"))
        self._start_delay = float(g("start_delay"))
        self._exit_when_done = bool(g("exit_when_done"))
        unpaced_speed = g("unpaced_speed")
        # None: no limit (every block is due at once, the per-tick cap still applies)
        self.speed = 1.0 if self.paced else (unpaced_speed or None)
        self._t_start: float | None = None  # monotonic time of the first block
        self._stamp0_ns = 0
        self.published_blocks = 0
        self.finished = False
        self._timer = self.create_timer(0.001, self._tick)

    def _scene_frames(self, rate: float) -> SceneFrames | None:
        """The scene's frames as MarkerArray bytes (one template restamped and refilled per
        frame: a message object converted per frame cost more than real time at 1 kHz)."""
        if rate <= 0:
            return None
        return SceneFrames(scene_of(self.scenario, self.result.raw, rate))

    # -- the test, step by step ------------------------------------------------------------
    def _unmatched_consumers(self) -> list[str]:
        """Announced consumers whose subscriptions this node's writers have not matched yet."""
        if time.monotonic() < self._announce_until:
            return ["(announcements still being collected)"]
        pubs = [(self.event_pub, lambda role: True)] + [
            (pub, lambda role: role in ("all", "raw")) for pub in self.streams.publishers]
        never = {n for n in self.expected_consumers if n not in self.announced}
        return sorted(self.unmatched_consumers(pubs, self.announced) | never)

    def _subscribers_ready(self) -> bool:
        if self._wait_announced:
            self.missing_consumers = self._unmatched_consumers()
            if self.missing_consumers:
                return False
        raw_n, filtered_n, events_n = self._wait
        if self.event_pub.get_subscription_count() < events_n:
            return False
        if any(pub.get_subscription_count() < raw_n for pub in self.streams.publishers):
            return False
        return all(self.count_subscribers(topic) >= filtered_n for topic in self._filtered_topics)

    def _event(self, name: str, test_time: float) -> None:
        chset = self.result.channels
        stamp_ns = self._stamp0_ns + int(round((test_time - chset.t0) * 1e9))
        # ARMED names the index every stream starts at: consumers count what they miss of it
        # (and END again, for a consumer that missed ARMED)
        self.event_pub.publish(test_event(live, name, stamp_ns, self.test_id, self.scenario.name,
                                          test_time, chset.fs,
                                          chset.first_index if name in ("armed", "end") else None,
                                          run_id=self.run_id))

    def _tick(self) -> None:
        if self.finished:
            return
        if self._t_start is None:
            if not self._subscribers_ready():
                if time.monotonic() > self._wait_deadline:
                    missing = [m for m in self.missing_consumers if not m.startswith("(")]
                    self.get_logger().error(
                        "subscribers did not appear in time; starting anyway"
                        + (f" without {', '.join(missing)} (announced, not matched)" if missing else ""))
                    self._wait = (0, 0, 0)
                    self._wait_announced = False
                return
            if self._start_delay > 0:
                time.sleep(self._start_delay)
            self._t_start = time.monotonic()
            self._stamp0_ns = self.get_clock().now().nanoseconds
            events = self.result.events
            for name in ("armed", "release", "impact"):
                self._event(name, events[name])
        chset = self.result.channels
        # A block goes out once its last sample has been "acquired" on the wall clock (scaled
        # by the unpaced speed-up).
        elapsed = (float("inf") if self.speed is None
                   else (time.monotonic() - self._t_start) * self.speed)
        # at most a few block periods per tick: a burst larger than the transport's queues is
        # dropped and then repaired by the reliable protocol, which costs more than it saves
        for _ in range(self.MAX_PERIODS_PER_TICK):
            if self._pending is None:
                self._pending = next(self._blocks, None)
                if self._pending is None:
                    self._finish()
                    return
            first_index, blocks = self._pending
            offset = first_index - chset.first_index
            if (offset + self.block_size) / chset.fs > elapsed:
                return
            self.streams.publish(blocks, self._stamp_of(first_index), self.test_id, self.run_id)
            self.published_blocks += len(blocks)
            self._pending = None
            # the scene frames of this block period go out with it
            scene = self._scene
            while scene and self._scene_next < len(scene) \
                    and scene.sample_index[self._scene_next] < first_index + self.block_size:
                index = int(scene.sample_index[self._scene_next])
                self.scene_pub.publish(scene.at(self._scene_next, self._stamp_of(index)))
                self._scene_next += 1

    def _stamp_of(self, index: int) -> int:
        """Header stamp (ns) of the message whose first sample is ``index``: its acquisition
        time on the wall clock of the test's start."""
        chset = self.result.channels
        return self._stamp0_ns + int(round((index - chset.first_index) / chset.fs * 1e9))

    def _finish(self) -> None:
        chset = self.result.channels
        self._event("end", chset.t0 + chset.n_samples / chset.fs)
        self.finished = True
        self.get_logger().info(f"test {self.test_id}: published {self.published_blocks} blocks")
        if self._exit_when_done:
            # give reliable delivery of the last messages a moment before the process exits
            stop_soon(self)


def main(args: list[str] | None = None) -> int:
    return run_node(SimulatorNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
