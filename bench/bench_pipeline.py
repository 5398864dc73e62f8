"""Whole-graph throughput: simulator → CFC filter → evaluator + recorder as separate processes,
unpaced. pipeline_rtf = simulated seconds / wall seconds from the first raw samples received by
the recorder to the final criteria report it received; lost samples counted from the bag
(against the END event, raw and filtered, plus any gap the consumers reported)."""
from __future__ import annotations

import json
import statistics
import tempfile
import time
from pathlib import Path

from rosbags.highlevel import AnyReader

from msgs_py import topics
from msgs_py.bags import read_bag
from rig_nodes.nodes.graph import Graph, twin_parameters


def run_once(tmp: Path, duration_s: float, block_period_s: float = 0.010,
             transport: str = "frames") -> dict:
    graph = Graph(log_dir=tmp / "logs")
    bag = tmp / "bag"
    t0 = time.monotonic()
    try:
        twin = twin_parameters(bag, transport=transport)
        graph.start("recorder", "rig_nodes", "recorder", twin["recorder"])
        graph.start("evaluator", "rig_nodes", "evaluator", twin["evaluator"])
        graph.start("cfc_filter", "rig_nodes", "cfc_filter", twin["cfc_filter"])
        graph.start("simulator", "sim_nodes", "simulator", {
            **twin["simulator"], "paced": False, "start_delay": 2.0,
            "overrides": [f"record.duration_s={duration_s}"], "block_period": block_period_s})
        graph.wait(["simulator", "evaluator", "recorder"], t0 + 180)
    finally:
        graph.stop()
    contents = read_bag(bag)
    first_block = last_report = None
    with AnyReader([bag]) as reader:
        for conn, stamp, raw in reader.messages():
            if topics.stage_of(conn.topic) == "raw" and first_block is None:
                first_block = stamp
            if conn.topic == "/rig/criteria" and reader.deserialize(raw, conn.msgtype).final:
                last_report = stamp
    simulated = contents.raw.n_samples / contents.raw.fs
    wall = (last_report - first_block) * 1e-9
    end_index = round(contents.events["end"] * contents.raw.fs)
    expected = end_index - contents.raw.first_index
    lost = (expected - contents.raw.n_samples) + (expected - contents.filtered.n_samples) + sum(
        g.missing for g in contents.gaps if g.missing > 0)
    return {"pipeline_rtf": simulated / wall, "pipeline_lost_samples": int(lost),
            "pipeline_simulated_s": simulated, "pipeline_wall_s": wall}


def run(repeats: int = 3) -> dict:
    """pipeline_rtf: the graph with frames (one SampleFrame of 15 channels per 10 ms block
    period), median of ``repeats`` runs (discovery and reliable repairs make single runs
    vary); beside it one run with a SampleBlock per channel and period, the rig's standard
    per-channel topics, where the per-message cost dominates."""
    with tempfile.TemporaryDirectory() as tmp:
        frames = [run_once(Path(tmp) / f"frames{i}", duration_s=2.0) for i in range(repeats)]
        blocks = run_once(Path(tmp) / "blocks", duration_s=2.0, transport="blocks")
    rtfs = sorted(f["pipeline_rtf"] for f in frames)
    return {"pipeline_rtf": statistics.median(rtfs),
            "pipeline_rtf_runs": [round(r, 2) for r in rtfs],
            "pipeline_rtf_blocks": blocks["pipeline_rtf"],
            "pipeline_lost_samples": sum(f["pipeline_lost_samples"] for f in frames)
            + blocks["pipeline_lost_samples"],
            "pipeline_simulated_s": frames[0]["pipeline_simulated_s"]}


if __name__ == "__main__":
    print(json.dumps(run()))
