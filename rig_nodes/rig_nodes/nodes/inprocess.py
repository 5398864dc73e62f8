"""Running rig nodes together in one process on one executor, in a Context of their own
(for tests, benchmarks and the making of reference bags)."""
from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

import rclpy
from rclpy.node import Node
from rclpy.parameter import Parameter

from msgs_py.ros.runtime import make_executor
from rig_nodes.nodes.graph import twin_parameters


def params(**kw) -> list[Parameter]:
    return [Parameter(k, value=v) for k, v in kw.items()]


def spin_until(context, nodes: list[Node], done: Callable[[], bool], timeout_s: float) -> bool:
    """Spin ``nodes`` on one EventsExecutor until ``done()`` or the time-out; True if done."""
    executor = make_executor(context=context)
    for node in nodes:
        executor.add_node(node)
    deadline = time.monotonic() + timeout_s
    while not done() and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)
    for node in nodes:
        executor.remove_node(node)
    return done()


def record_twin(bag: Path, overrides: list[str], *, seed: int = 0, noise: bool = False,
                test_id: str = "twin", domain_id: int | None = None, timeout_s: float = 120.0,
                transport: str = "blocks") -> dict:
    """Simulator → CFC filter → evaluator, all recorded by the recorder node into ``bag``.

    Returns the evaluator's final criteria. Unpaced: the graph runs as fast as it can.
    """
    from rig_nodes.nodes.evaluator import EvaluatorNode
    from rig_nodes.nodes.filter import CfcFilterNode
    from rig_nodes.nodes.recorder import RecorderNode
    from sim_nodes.simulator_node import SimulatorNode

    twin = twin_parameters(bag, transport=transport)
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain_id)
    try:
        recorder = RecorderNode(context=context, parameter_overrides=params(**twin["recorder"]))
        # in one process the spin loop ends on the recorder: no node stops by itself (its
        # wait for acknowledgements would hold up the one executor)
        evaluator = EvaluatorNode(context=context, parameter_overrides=params(
            **{**twin["evaluator"], "exit_when_done": False}))
        cfc = CfcFilterNode(context=context, parameter_overrides=params(**twin["cfc_filter"]))
        sim = SimulatorNode(context=context, parameter_overrides=params(
            **twin["simulator"], paced=False, test_id=test_id, overrides=overrides or [""],
            seed=seed, noise=noise, exit_when_done=False))
        nodes = [recorder, evaluator, cfc, sim]
        finished = spin_until(context, nodes, lambda: recorder.done, timeout_s)
        recorder.close()
        if not finished:
            raise TimeoutError(f"recording {bag} did not finish in {timeout_s} s")
        return {"criteria": evaluator.final_report}
    finally:
        for node in locals().get("nodes", []):
            node.destroy_node()
        rclpy.shutdown(context=context)
