"""``rigtwin simulate``: an offline solver run, no ROS graph."""
from __future__ import annotations

import argparse
import functools
import sys
import time
from pathlib import Path

from msgs_py.blocks import FILTER_CFC_SAE
from msgs_py.channelset import ChannelSet
from msgs_py.errors import InputError
from rig_nodes.cli.text import format_criteria

NAME = "simulate"
CRITERIA_FILTER = ("each criterion from its channels filtered at the CFC class its standard "
                   "names (SAE J211-1 Appendix C filter; the class is given per criterion); "
                   "drop figures at CFC 180")
HELP = "offline solver run, no ROS graph"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenario", help="scenario name (see `rigtwin scenarios`) or YAML path")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="PATH=VALUE",
                   help="override a scenario parameter (repeatable)")
    p.add_argument("--format", choices=("mcap", "csv"), default="mcap")
    p.add_argument("--seed", type=int, default=0,
                   help="seed of the sensor-noise generator and of the repeats' scatter")
    p.add_argument("--noise", action="store_true", help="add the scenario's DAQ sensor noise")
    p.add_argument("--repeats", type=int, default=0, metavar="N",
                   help="N repeats with the scenario's test-to-test scatter, each written to "
                        "repeat-<k>/ and their average to average/")
    p.add_argument("--animate", action="store_true",
                   help="also write animation.gif: the side view of the run (stick figure) "
                        "with the lumbar load beside it")
    p.add_argument("--out", required=True, type=Path, help="output folder (must not exist)")


def run(args: argparse.Namespace) -> int:
    from rig_nodes.core.cfc import LIVE_CFC, default_cfc, filter_channelset
    from rig_nodes.core.io.atomic import atomic_directory
    from rig_nodes.report.json_report import criteria_of_raw, write_json
    from sim_nodes.scene_messages import SceneFrames
    from sim_nodes.solver import load_scenario, simulate, simulate_batch
    from sim_nodes.solver.repeats import average, draw_repeats
    from sim_nodes.solver.scene import scene_of

    if args.animate and args.repeats:
        raise InputError("--animate draws one run: not with --repeats")

    overrides = list(args.overrides) + (["daq.enabled=true"] if args.noise else [])
    scenario = load_scenario(args.scenario, overrides)
    t_wall = time.perf_counter()
    if args.repeats:
        repeats = draw_repeats(scenario, args.repeats, args.seed)
        results = simulate_batch(repeats, seeds=[args.seed + k for k in range(len(repeats))])
        for k, r in enumerate(results, start=1):
            if r.raw.divergence:
                raise InputError(f"{scenario.name}, repeat {k}: {r.raw.divergence}")
    else:
        results = [simulate(scenario, seed=args.seed)]
    wall = time.perf_counter() - t_wall

    cells = scenario.get("specimen.cells") if scenario.has("specimen.cells") else None
    scene = scene_of(scenario, results[0].raw) if not args.repeats else None

    def scene_messages() -> list:
        """Each scene frame's time and its MarkerArray bytes by stamp."""
        frames = SceneFrames(scene)
        return [(float(t), functools.partial(frames.at, f)) for f, t in enumerate(scene.times)]

    def write(folder: Path, raw: ChannelSet, events: dict[str, float], energy=None) -> list[dict]:
        # the bag's filtered stage is what the live filter node publishes (CFC 180); each
        # criterion reads its channels at the class its standard names
        filtered = filter_channelset(raw, LIVE_CFC)
        criteria = criteria_of_raw(raw)
        report = simulation_report(scenario.name, events, filtered, criteria, cells)
        if "sled_ax" in raw.channels:  # the sled's pulse at the sled channel's own class
            sled = filter_channelset(raw.subset(["sled_ax"]))
            report["sled_pulse"] = sled_pulse(sled, default_cfc("sled_ax"))
        if energy is not None:
            from sim_nodes.solver.energy import energy_by_group

            report["energy"] = energy_by_group(energy)
            report["settling"] = {"s": results[0].raw.settling_s,
                                  "static": not results[0].raw.unsettled}
        folder.mkdir(parents=True, exist_ok=True)
        if args.format == "csv":
            from rig_nodes.core.io.csv_io import write_channel_csv

            write_channel_csv(folder / "channels.csv", raw)
        else:
            from msgs_py.bags import write_channelset_bag

            write_channelset_bag(folder / scenario.name, raw, test_id=scenario.name,
                                 scenario=scenario.name, events=events, criteria=criteria,
                                 filtered=filtered, filter_type=FILTER_CFC_SAE, cfc_class=LIVE_CFC,
                                 scene=scene_messages() if scene is not None else ())
        write_json(folder / "report.json", report)
        return criteria

    with atomic_directory(args.out) as tmp:
        if args.repeats:
            summary = {"scenario": scenario.name, "seed": args.seed, "repeats": []}
            for k, (s, r) in enumerate(zip(repeats, results, strict=True), start=1):
                crit = write(tmp / f"repeat-{k}", r.channels, r.events)
                summary["repeats"].append({
                    "repeat": k, "pulse_peak_g": s.get("pulse.peak_g") if s.has("pulse") else None,
                    "cushion_gap_m": s.get("cushion.gap_m"), "criteria": crit})
            criteria = write(tmp / "average", average([r.channels for r in results]),
                             results[0].events)
            summary["average"] = {"criteria": criteria}
            write_json(tmp / "report.json", summary)
        else:
            criteria = write(tmp, results[0].channels, results[0].events, results[0].energy)
            if args.animate:
                from rig_nodes.report.animation import animate

                animate(scene, results[0].channels, tmp / "animation.gif",
                        f"{scenario.name}: side view")
    print(format_criteria(criteria))
    for warning in sorted({r.raw.settling_warning for r in results if r.raw.unsettled}):
        print(f"warning: {warning}", file=sys.stderr)
    raw = results[0].channels
    if {"specimen_fz", "specimen_stroke"} <= set(raw.channels):
        from rig_nodes.core.drop_figures import specimen_figures

        figures = specimen_figures(filter_channelset(raw, LIVE_CFC), cells)
        per_cell = figures.get("specimen_plateau_n_per_cell")
        print(f"\nspecimen plateau {figures['specimen_plateau_n']:.0f} N (CFC 180)"
              + (f" = {per_cell:.1f} N per cell" if per_cell is not None else "")
              + f", stroke {1e3 * figures['specimen_stroke_max_m']:.1f} mm")
    if "sled_ax" in raw.channels:
        pulse = sled_pulse(raw)
        print(f"\nsled pulse (raw channel): peak {pulse['peak_g']:.2f} g at "
              f"{1e3 * pulse['time_to_peak_s']:.2f} ms, delta-v {pulse['delta_v_mps']:.3f} m/s")
    what = f"{len(results)} repeats of " if args.repeats else ""
    print(f"\nsimulated {what}{raw.n_samples / raw.fs:.3f} s in {wall:.3f} s wall; wrote {args.out}")
    return 0


def simulation_report(scenario: str, events: dict[str, float], filtered: ChannelSet,
                      criteria: list[dict], cells: float | None = None) -> dict:
    from rig_nodes.core.drop_figures import drop_figures, specimen_figures

    figures = drop_figures(filtered).to_dict() if {"lumbar_fz", "seat_ea_fz", "seat_stroke",
                                                   "subfloor_stroke_front",
                                                   "subfloor_stroke_rear"} \
        <= set(filtered.channels) else {}
    report = {"scenario": scenario, "sample_rate_hz": filtered.fs, "t0_s": filtered.t0,
              "n_samples": filtered.n_samples, "events": events,
              "criteria_filter": CRITERIA_FILTER, "criteria": criteria,
              "drop_figures": figures}
    if {"specimen_fz", "specimen_stroke"} <= set(filtered.channels):
        report["specimen_figures"] = specimen_figures(filtered, cells)
    return report


def sled_pulse(chset: ChannelSet, cfc: int | None = None) -> dict:
    """The sled's pulse as its channel measures it (``cfc``: the class it was filtered at, None
    raw), and what of 27.562(b)(1) it meets."""
    from dataclasses import asdict

    from rig_nodes.core.sled import pulse_figures

    figures = pulse_figures(chset.channels["sled_ax"], chset.fs, chset.t0)
    return {**asdict(figures), "cfc": cfc, "meets_27_562_b1": figures.meets()}
