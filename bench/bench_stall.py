"""Stall detection: how soon the evaluator and the comparator say ``stale input`` on /diagnostics
once a paced stream stops, at their default ``stale_after`` (50 ms), in one process.

A probe publishes one channel's filtered blocks on both sides (test and reference) every 10 ms
for 0.3 s, then nothing. Figures: ``stall_detected_ms_evaluator`` and
``stall_detected_ms_comparator`` (from the last block sent to the diagnostic's receipt, median
of the repeats; ``stale_after`` plus one 10 ms watch period on an idle machine) and
``stall_false_reports`` (stale reports while the stream ran, summed over the repeats: 0 unless
the machine held the publisher up for ``stale_after``). The tests assert the behaviour (stale
only after ``stale_after`` of silence, never while the stream runs); this measures the delay."""
from __future__ import annotations

import statistics
import time

import numpy as np

from msgs_py import topics

FS = 12500.0
STALE = {"/evaluator": "stale input on filtered samples",
         "/comparator": "stale input on test samples"}


def run_once(domain: int) -> tuple[dict[str, float], int]:
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.node import Node
    from rclpy.parameter import Parameter
    from rigtwin_interfaces.msg import SampleBlock

    from msgs_py.blocks import Block
    from msgs_py.cdr import encode_sample_block
    from msgs_py.ros.runtime import DIAGNOSTICS_QOS, STREAM_QOS, make_executor
    from rig_nodes.nodes.comparator import ComparatorNode
    from rig_nodes.nodes.evaluator import EvaluatorNode

    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=domain)
    one = [Parameter("channels", value=["lumbar_fz"])]
    # the evaluator on the filtered stage the probe sends (its default, raw, would hear nothing)
    nodes = [EvaluatorNode(context=ctx, parameter_overrides=[
                 *one, Parameter("source", value="filtered")]),
             ComparatorNode(context=ctx, parameter_overrides=one), Node("probe", context=ctx)]
    probe = nodes[-1]
    seen: list[tuple[float, str, str]] = []
    probe.create_subscription(
        DiagnosticArray, topics.DIAGNOSTICS,
        lambda m: seen.extend((time.monotonic(), s.name, s.message) for s in m.status),
        DIAGNOSTICS_QOS)
    pubs = [probe.create_publisher(SampleBlock, topics.filtered_topic("lumbar_fz", ns), STREAM_QOS)
            for ns in ("", "ref")]
    executor = make_executor(context=ctx)
    for node in nodes:
        executor.add_node(node)

    def spin(done, timeout_s: float) -> None:
        deadline = time.monotonic() + timeout_s
        while not done() and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.005)

    try:
        spin(lambda: all(p.get_subscription_count() >= 1 for p in pubs), 60)
        for first in range(0, 30 * 125, 125):
            for pub in pubs:
                pub.publish(encode_sample_block(
                    Block("lumbar_fz", "N", FS, first, np.ones(125)), 0, "bench"))
            last_at = time.monotonic()
            spin(lambda: False, 0.01)
        spin(lambda: all(any(n == name and m == msg for _, n, m in seen)
                         for name, msg in STALE.items()), 30)
    finally:
        for node in nodes:
            executor.remove_node(node)
            node.destroy_node()
        rclpy.shutdown(context=ctx)
    delays = {name: (min((t for t, n, m in seen if n == name and m == msg), default=float("nan"))
                     - last_at) * 1e3 for name, msg in STALE.items()}
    false_reports = sum(1 for t, _, m in seen if m.startswith("stale") and t < last_at)
    return delays, false_reports


def run(repeats: int = 5) -> dict[str, float]:
    from rig_nodes.nodes.graph import coordinated_domain_id

    with coordinated_domain_id() as domain:
        runs = [run_once(domain) for _ in range(repeats)]
    out = {f"stall_detected_ms_{name.strip('/')}": statistics.median(d[name] for d, _ in runs)
           for name in STALE}
    out["stall_false_reports"] = float(sum(f for _, f in runs))
    return out


if __name__ == "__main__":
    print(run())
