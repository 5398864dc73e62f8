"""`rigtwin demo`: the live graph (simulator → CFC filter → evaluator, recorder) as separate
processes on a domain of its own, then the summary from what was recorded."""
from __future__ import annotations

import json
import time
from pathlib import Path

from msgs_py.bags import read_bag
from msgs_py.catalogue import DROP_RIG_CHANNELS

from .commands import format_comparison, format_criteria
from .drop_figures import drop_figures
from .graph import RECORDER_REPORT_SUBSCRIPTIONS, Graph, twin_parameters
from .io.atomic import atomic_directory
from .plots import plot_channels
from .reports import write_json

SCENARIO = "drop-3m05"
# Published figures of the drop test (REFERENCE.md §1 B) and the band the twin is held to.
TARGETS = {
    "lumbar_peak_n": ("lumbar load peak [N]", 1.0, "slightly above 6670 N", (6670.0, 6900.0)),
    "lumbar_peak_count": ("lumbar load major peaks", 1.0, "double peak", (2, 2)),
    "seat_ea_plateau_n": ("seat EA plateau [N]", 1.0, "11 kN + 12 % = 12.3 kN", (11900.0, 12700.0)),
    "subfloor_residual_front_m": ("subfloor residual front [mm]", 1e3, "112 mm", (0.104, 0.120)),
    "subfloor_residual_rear_m": ("subfloor residual rear [mm]", 1e3, "88 mm", (0.080, 0.096)),
}


def format_figures(figures: dict) -> str:
    rows = [f"{'figure':<32}{'twin':>10}  {'published':<24}{'band':<18}ok"]
    for key, (label, scale, published, (lo, hi)) in TARGETS.items():
        value = figures[key]
        ok = lo <= value <= hi
        band = f"{lo * scale:g}..{hi * scale:g}"
        rows.append(f"{label:<32}{value * scale:>10.1f}  {published:<24}{band:<18}{'yes' if ok else 'NO'}")
    order_ok = figures["ea_strokes_after_subfloor"]
    rows.append(f"{'seat EA strokes after subfloor':<32}{'yes' if order_ok else 'no':>10}  "
                f"{'columns crush first':<24}{'':<18}{'yes' if order_ok else 'NO'}")
    return "\n".join(rows)


def run_demo(out: Path, paced: bool = True, timeout: float = 120.0,
             reference: Path | None = None, transport: str = "blocks") -> int:
    with atomic_directory(out) as tmp:
        bag_path = tmp / SCENARIO
        graph = Graph(log_dir=tmp / "logs")
        t_start = time.monotonic()
        try:
            compare = reference is not None
            twin = twin_parameters(bag_path, transport=transport, comparator=compare)
            graph.start("recorder", "rig_nodes", "recorder", twin["recorder"])
            if compare:
                graph.start("comparator", "rig_nodes", "comparator",
                            {"report_dir": str(tmp / "comparison"), "exit_when_done": True,
                             "report_subscribers": RECORDER_REPORT_SUBSCRIPTIONS})
                graph.start("player", "rig_nodes", "player",
                            {"bag": str(Path(reference).resolve()), "namespace": "ref",
                             "rate": 1.0 if paced else 0.0, "wait_for_subscribers": 1,
                             "stages": ["filtered"]})
            graph.start("evaluator", "rig_nodes", "evaluator",
                        {**twin["evaluator"], "report_path": str(tmp / "criteria-live.json")})
            graph.start("cfc_filter", "rig_nodes", "cfc_filter", {**twin["cfc_filter"], "cfc": 180})
            graph.start("simulator", "sim_nodes", "simulator",
                        {**twin["simulator"], "scenario": SCENARIO, "paced": paced,
                         "test_id": f"{SCENARIO}-demo", "start_delay": 0.5})
            graph.wait(["simulator", "evaluator", "recorder"]
                       + (["player", "comparator"] if compare else []), t_start + timeout)
        finally:
            graph.stop()
        wall = time.monotonic() - t_start
        contents = read_bag(bag_path)
        raw, filtered = contents.raw, contents.filtered
        if raw is None or filtered is None:
            raise RuntimeError(f"the recorded bag lacks {'raw' if raw is None else 'filtered'} blocks")
        missing = [c for c in DROP_RIG_CHANNELS if c not in filtered.channels]
        if missing:
            raise RuntimeError(f"channels missing from the recording: {', '.join(missing)}")
        lost = sum(g.missing for g in contents.gaps if g.missing > 0)
        figures = drop_figures(filtered).to_dict()
        plots = plot_channels(filtered, tmp, f"{SCENARIO} (twin, CFC 180)")
        report = {"test_id": contents.test_id, "scenario": SCENARIO, "domain_id": graph.domain_id,
                  "paced": paced, "transport": transport, "wall_s": wall, "lost_samples": lost,
                  "criteria_final": contents.criteria_final, "criteria": contents.criteria,
                  "drop_figures": figures, "topics": contents.topics,
                  "plots": [p.name for p in plots]}
        comparison = None
        if compare:
            comparison = json.loads((tmp / "comparison" / "report.json").read_text())
            report["comparison"] = {"reference": str(reference), **comparison["comparison"]}
        write_json(tmp / "report.json", report)
    print(f"rigtwin demo: {SCENARIO}, live graph on ROS domain {graph.domain_id} "
          f"({'paced' if paced else 'unpaced'}, {transport}, {wall:.1f} s wall, "
          f"{lost} samples lost)\n")
    print("Injury criteria (final report of the evaluator node, CFC 180 channels)")
    print(format_criteria(contents.criteria))
    print("\nCalibration figures against the published drop test (REFERENCE.md §1 B)")
    print(format_figures(figures))
    if comparison is not None:
        print(f"\nLive comparison with the reference bag {reference} (comparator node)")
        print(format_comparison(comparison["comparison"], comparison["reference"],
                                comparison["test"]))
    print(f"\nwrote {out}/: {SCENARIO}/ (MCAP bag), report.json, "
          + ", ".join(p.name for p in plots)
          + (", comparison/ (report.html, report.json, plots)" if comparison else ""))
    return 0
