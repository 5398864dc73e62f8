"""Where each node falls behind real time on this machine: the paced graph of
``bench_load`` (simulator → CFC filter → evaluator + recorder, separate processes, frames
transport, RELIABLE) at increasing channel counts, ``TEST_S`` of test after impact each (the
record, from ARMED to END, is about 5.8 s longer: the drop's pre-trigger).

Each node's lag comes from its own evidence. The simulator's: how long after END's acquisition
time its log says END went out (its stream was that late). The others', counted from that
moment, since they can go no faster than their input:

- cfc_filter: its "raw samples ... complete" diagnostic (sent once its input reached END and
  its output was flushed), as recorded in the bag;
- evaluator: its "final criteria" log line; beside it, the largest "behind: ... s of data
  short of END" it logged while its data were still on their way, and the samples it counted
  lost;
- recorder: the last raw message it wrote (the bag's log time); beside it, when it closed the
  bag (which also waits for the evaluator's final report).

The simulator runs without its scene (``scene_rate`` 0) unless ``--scene`` is given: its 1000
MarkerArray frames per second of sample time are a view, not a measurement, and on the shared 2
cores they alone kept the simulator behind real time (END 5 s late at 17 channels, 21 s at 64),
so the other nodes were never offered the real-time rate.

A node is behind at a channel count when its lag exceeds ``LAG_LIMIT_FRACTION`` of the record
(it processed at least that much short of real time), or it used ``CPU_LIMIT`` of a core or more
while the stream went out (CPU seconds / wall seconds, from /proc), or it had not finished
``AFTER_END_S`` after END. A downstream node that keeps up with a late simulator kept up with
what it was given (``delivered_msamples_per_s``), not necessarily with real time. Figures:
``behind_channels_<node>`` (the smallest channel count of the sweep at which the node was
behind; None: at none of them), the lost samples (from the bag: 0 with RELIABLE, late is not
lost), the load average at each run (the machine is shared: the figures hold on this machine
under that load) and each run's numbers."""
from __future__ import annotations

import contextlib
import os
import re
import sys
import tempfile
import time
from collections.abc import Iterable, Mapping
from pathlib import Path

import numpy as np

from bench.bench_load import _cpu_seconds, start_graph

COUNTS = (17, 32, 64, 96, 128)  # 17: the drop rig's own channels
TEST_S = 10.0
LAG_LIMIT_FRACTION = 0.1
FS = 12500.0
CPU_LIMIT = 0.95
AFTER_END_S = 60.0
START_LIMIT_S = 120.0  # start-up (imports, discovery, the solve) until END is due
# a view, not a measurement: without it the simulator offers the real-time rate (see above)
SIMULATOR = {"scene_rate": 0.0}
NODES = ("simulator", "cfc_filter", "evaluator", "recorder")

_LOG_LINE = re.compile(r"^\[\w+\] \[(\d+(?:\.\d+)?)\] \[[^\]]*\]: (.*)$")
_BEHIND_S = re.compile(r"^behind: .*up to ([\d.]+) s of data short of END")
_FINAL = re.compile(r"^final criteria of .*: (\w+) \((\d+) samples lost\)")


def is_behind(lag_s: float | None, cpu_share: float | None, *, lag_limit_s: float,
              cpu_limit: float = CPU_LIMIT) -> bool:
    """Whether a node fell behind real time: it finished its input up to END more than
    ``lag_limit_s`` after END, or never (``lag_s`` None), or it used ``cpu_limit`` of a core or
    more over the test."""
    if lag_s is None:
        return True
    return lag_s > lag_limit_s or (cpu_share is not None and cpu_share >= cpu_limit)


def first_behind(behind: Mapping[int, Iterable[str]], node: str) -> int | None:
    """The smallest channel count at which ``node`` is among the nodes behind (None: at none)."""
    return min((n for n, nodes in behind.items() if node in nodes), default=None)


def log_lines(path: Path) -> list[tuple[float, str]]:
    """(wall time in s, message) of each line of a node's log that has a ROS log prefix."""
    if not path.exists():
        return []
    out = []
    for line in path.read_text(errors="replace").splitlines():
        if m := _LOG_LINE.match(line):
            out.append((float(m.group(1)), m.group(2)))
    return out


def _first(lines: list[tuple[float, str]], pattern: str) -> float | None:
    return next((t for t, text in lines if re.search(pattern, text)), None)


def _share(samples: list[tuple[float, float]], t0: float, t1: float) -> float | None:
    """CPU seconds per wall second between t0 and t1, from (wall time, CPU seconds) samples
    (linearly interpolated between them)."""
    if len(samples) < 2 or t1 <= t0 or samples[0][0] > t0 or samples[-1][0] < t1:
        return None

    times, seconds = zip(*samples, strict=True)
    return float(np.interp(t1, times, seconds) - np.interp(t0, times, seconds)) / (t1 - t0)


def _bag_times(bag: Path) -> dict[str, float | None]:
    """From the bag: the acquisition time of the streams' first sample (from ARMED, which is
    stamped at its own test time, the armed lead before the release: not the stream's start)
    and of END, the log time of the last raw sample message written, the filter's "complete"
    diagnostic (all in wall s)."""
    from msgs_py import interfaces, messages, topics
    from msgs_py.bags import open_bag

    out: dict[str, float | None] = {"start": None, "end": None, "last_raw": None,
                                    "filter_done": None}
    with open_bag(bag) as reader:
        wanted = [c for c in reader.connections
                  if c.msgtype in (interfaces.TEST_EVENT, interfaces.DIAGNOSTIC_ARRAY)
                  or (c.msgtype in (interfaces.SAMPLE_FRAME, interfaces.SAMPLE_BLOCK)
                      and topics.stage_of(c.topic) == "raw")]
        for conn, log_ns, raw in reader.messages(connections=wanted):
            if conn.msgtype in (interfaces.SAMPLE_FRAME, interfaces.SAMPLE_BLOCK):
                out["last_raw"] = max(out["last_raw"] or 0.0, log_ns / 1e9)
                continue
            msg = reader.deserialize(raw, conn.msgtype)
            stamp = msg.header.stamp.sec + msg.header.stamp.nanosec / 1e9
            if conn.msgtype == interfaces.TEST_EVENT:
                name = messages.event_name(msg)
                if name == "armed" and (first := messages.first_sample_of(msg)) is not None:
                    out["start"] = stamp + first / msg.sample_rate - msg.test_time
                elif name == "end":
                    out["end"] = stamp
            elif out["filter_done"] is None and any(
                    s.name.endswith("cfc_filter") and s.message.startswith("raw samples")
                    for s in msg.status):
                out["filter_done"] = stamp
    return out


def _bag_outcome(bag: Path) -> tuple[int | None, bool]:
    """The samples missing from the bag (None: unreadable) and whether it is complete."""
    from msgs_py.bags import BagError, read_bag

    try:
        contents = read_bag(bag)
    except BagError:
        return None, False
    return int(sum(st.lost_samples for st in contents.status.values())), contents.complete


def run_once(tmp: Path, n_channels: int, test_s: float = TEST_S,
             simulator: dict | None = None) -> dict:
    """One paced run of ``n_channels``; ``simulator``: its parameters beyond the twin's
    (SIMULATOR by default, ``{}``: as the twin runs it)."""
    simulator = SIMULATOR if simulator is None else simulator
    load = os.getloadavg()
    cpu: dict[str, list[tuple[float, float]]] = {}
    logs = tmp / "logs"
    graph = None
    try:
        graph, bag = start_graph(tmp, n_channels, test_s, simulator)
        give_up = time.time() + START_LIMIT_S + test_s
        end_out = None
        # CPU of every node sampled until the evaluator and the recorder end by themselves, or
        # AFTER_END_S after END
        while (any(graph.procs[n].poll() is None for n in ("evaluator", "recorder"))
               and time.time() < give_up):
            now = time.time()
            for name, proc in graph.procs.items():
                with contextlib.suppress(OSError, IndexError, ValueError):  # ended
                    cpu.setdefault(name, []).append((now, _cpu_seconds(proc.pid)))
            if end_out is None and (end_out := _first(log_lines(logs / "simulator.log"),
                                                      r"^test .*: published")) is not None:
                give_up = end_out + AFTER_END_S
            time.sleep(0.25)
        now = time.time()
        for name, proc in graph.procs.items():  # the last sample of those still running
            with contextlib.suppress(OSError, IndexError, ValueError):
                cpu.setdefault(name, []).append((now, _cpu_seconds(proc.pid)))
    finally:
        if graph is not None:
            graph.stop()
        os.environ.pop("RIGTWIN_CATALOGUE_EXTENSION", None)
    times = _bag_times(bag)
    sim, evaluator, recorder = (log_lines(logs / f"{n}.log")
                                for n in ("simulator", "evaluator", "recorder"))
    start, end, end_out = times["start"], times["end"], _first(sim, r"^test .*: published")
    since = end_out or end

    def after(t: float | None, ref: float | None = since) -> float | None:
        return None if t is None or ref is None else round(t - ref, 3)
    final = next(((t, int(m.group(2)), m.group(1)) for t, text in evaluator
                  if (m := _FINAL.match(text))), (None, None, None))
    lost, complete = _bag_outcome(bag)
    behind_s = [float(m.group(1)) for _, text in evaluator if (m := _BEHIND_S.match(text))]
    lag = {"simulator": after(end_out, end), "cfc_filter": after(times["filter_done"]),
           "evaluator": after(final[0]), "recorder": after(times["last_raw"])}
    record_s = None if start is None or end is None else end - start
    # CPU over the stream as it went out (from its first sample to END)
    share = {n: (None if start is None or since is None else _share(cpu.get(n, []), start, since))
             for n in NODES}
    limit = None if record_s is None else LAG_LIMIT_FRACTION * record_s
    return {"channels": n_channels, "loadavg": [round(v, 2) for v in load],
            "record_s": None if record_s is None else round(record_s, 3),
            # what the simulator delivered: n × 12.5 kHz when it keeps up with the wall clock
            "delivered_msamples_per_s": (None if record_s is None or end_out is None else
                                         round(n_channels * FS * record_s / (end_out - start) / 1e6, 3)),
            "lag_s": lag, "cpu_share": {n: None if v is None else round(v, 3)
                                        for n, v in share.items()},
            "behind": [n for n in NODES if limit is None
                       or is_behind(lag[n], share[n], lag_limit_s=limit)],
            "evaluator_behind_max_s": max(behind_s, default=0.0),
            "evaluator_lost_samples": final[1], "evaluator_verdict": final[2],
            "recorder_closed_after_end_s": after(_first(recorder, r"^bag written")),
            "lost_samples": lost, "bag_complete": complete}


def sweep(counts: Iterable[int] = COUNTS, test_s: float = TEST_S,
          simulator: dict | None = None) -> dict:
    runs = []
    for n in counts:
        with tempfile.TemporaryDirectory() as tmp:
            runs.append(run_once(Path(tmp), n, test_s, simulator))
        print(f"  {n} channels: {runs[-1]}", file=sys.stderr, flush=True)
    behind = {r["channels"]: r["behind"] for r in runs}
    lost = [r["lost_samples"] for r in runs]
    return {**{f"behind_channels_{node}": first_behind(behind, node) for node in NODES},
            "behind_counts": [r["channels"] for r in runs], "behind_test_s": test_s,
            "behind_scene": bool((SIMULATOR if simulator is None else simulator)
                                 .get("scene_rate", 1.0)),
            "behind_lost_samples": None if None in lost else sum(lost),
            # late is not lost: every bag and final report complete
            "behind_all_complete": all(r["bag_complete"] and r["evaluator_verdict"]
                                       not in (None, "incomplete") for r in runs),
            "behind_loadavg_1min": [r["loadavg"][0] for r in runs],
            "behind_runs": runs}


def run() -> dict:
    return sweep()


if __name__ == "__main__":
    import json

    args = sys.argv[1:]
    scene = "--scene" in args  # the simulator as the twin runs it, scene and all
    counts = [int(a) for a in args if a != "--scene"] or list(COUNTS)
    print(json.dumps(sweep(counts, simulator={} if scene else None)))
