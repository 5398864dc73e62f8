"""Sustained load: 32 channels at 12.5 kHz for 60 s of paced (real-time) stream (the longest
record a scenario takes: 59.95 s after drop-3m05's 50 ms pretrigger) through
simulator → CFC filter → evaluator + recorder, as separate processes, frames transport.

The 17 channels beyond the drop rig's 15 come from a lab's catalogue extension file
(``RIGTWIN_CATALOGUE_EXTENSION``) and the simulator's ``extra_channels`` (each a second sensor
on a point the solver has). Figures: ``load_channels_sustained`` (channels carried with 0 lost
samples, raw and filtered, counted from the bag against END), the lost samples, and each node's
CPU share (CPU seconds / wall seconds of the run, from /proc; 1.0 = one whole core)."""
from __future__ import annotations

import contextlib
import os
import tempfile
import time
from pathlib import Path

import yaml

from msgs_py.catalogue import DROP_RIG_CHANNELS
from rig_nodes.nodes.graph import Graph, twin_parameters
from sim_nodes.solver import load_scenario
from sim_nodes.solver.scenario import MAX_RECORD_S

SOURCES = ("carriage_az", "floor_az", "seat_pan_az", "pelvis_az", "chest_az", "head_az")


def _cpu_seconds(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def start_graph(tmp: Path, n_channels: int, duration_s: float,
                simulator: dict | None = None) -> tuple[Graph, Path]:
    """The paced graph of ``n_channels`` (the drop rig's, then second accelerometers from a
    catalogue extension) for ``duration_s`` of test, started in ``tmp``; its bag's path.
    ``simulator``: more simulator parameters (e.g. ``scene_rate``). The
    extension is named in RIGTWIN_CATALOGUE_EXTENSION, which the caller removes once the graph
    has stopped."""
    extra = [f"aux_az_{i:02d}" for i in range(1, n_channels - len(DROP_RIG_CHANNELS) + 1)]
    extension = tmp / "lab-channels.yaml"
    extension.write_text(yaml.safe_dump({"channels": [
        {"id": cid, "quantity": "acceleration", "unit": "m/s^2", "default_cfc": 180,
         "meaning": f"second accelerometer beside {SOURCES[i % len(SOURCES)]}"}
        for i, cid in enumerate(extra)]}))
    os.environ["RIGTWIN_CATALOGUE_EXTENSION"] = str(extension)  # the graph's processes inherit it
    channels = [*DROP_RIG_CHANNELS, *extra]
    graph = Graph(log_dir=tmp / "logs")
    bag = tmp / "bag"
    twin = twin_parameters(bag, transport="frames")
    try:
        _start_nodes(graph, twin, channels, extra, duration_s, simulator or {})
    except BaseException:
        graph.stop()
        raise
    return graph, bag


def _start_nodes(graph: Graph, twin: dict, channels: list[str], extra: list[str],
                 duration_s: float, simulator: dict) -> None:
    graph.start("recorder", "rig_nodes", "recorder", {**twin["recorder"], "channels": channels})
    graph.start("evaluator", "rig_nodes", "evaluator",
                {**twin["evaluator"], "channels": channels, "report_period": 1.0})
    graph.start("cfc_filter", "rig_nodes", "cfc_filter", {**twin["cfc_filter"], "channels": channels})
    graph.start("simulator", "sim_nodes", "simulator", {
        **twin["simulator"], "paced": True, "exit_when_done": False,
        "overrides": [f"record.duration_s={duration_s}"],
        # (an empty list would reach ROS as a parameter without a type)
        "extra_channels": [f"{cid}={SOURCES[i % len(SOURCES)]}" for i, cid in enumerate(extra)]
        or [""], **simulator})


def longest_record_s() -> float:
    """The longest duration_s drop-3m05 takes: the record's limit less its pretrigger."""
    return MAX_RECORD_S - load_scenario("drop-3m05").get("record.pretrigger_s")


def run_once(tmp: Path, n_channels: int = 32, duration_s: float | None = None) -> dict:
    duration_s = longest_record_s() if duration_s is None else duration_s
    cpu: dict[str, float] = {}
    t0 = time.monotonic()
    graph = None
    try:
        graph, bag = start_graph(tmp, n_channels, duration_s)
        started = time.monotonic()
        seconds: dict[str, float] = {}
        # CPU of every node, sampled until the evaluator and the recorder end by themselves
        while (any(graph.procs[n].poll() is None for n in ("evaluator", "recorder"))
               and time.monotonic() < t0 + duration_s + 240):
            graph.check()  # a node that refused its parameters: say so now, not in 5 min
            for name, proc in graph.procs.items():
                with contextlib.suppress(OSError, IndexError, ValueError):  # ended: its last sample stands
                    seconds[name] = _cpu_seconds(proc.pid)
            time.sleep(0.5)
        wall = time.monotonic() - started
        graph.wait(["evaluator", "recorder"], time.monotonic() + 30)
        cpu = {name: s / wall for name, s in seconds.items()}
    finally:
        if graph is not None:
            graph.stop()
        os.environ.pop("RIGTWIN_CATALOGUE_EXTENSION", None)
    from msgs_py.bags import read_bag

    contents = read_bag(bag)
    lost = sum(st.lost_samples for st in contents.status.values())
    carried = min(len(contents.raw.channels), len(contents.filtered.channels))
    return {"load_channels_sustained": carried if lost == 0 and contents.complete else 0,
            "load_channels_offered": n_channels, "load_duration_s": duration_s,
            "load_lost_samples": int(lost), "load_wall_s": round(wall, 1),
            "load_cpu_share": {k: round(v, 3) for k, v in cpu.items()},
            "load_samples_per_s": n_channels * 12500}


def run() -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        return run_once(Path(tmp))
