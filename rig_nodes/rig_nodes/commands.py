"""Implementations of the ``rigtwin`` subcommands (parsing lives in cli.py)."""
from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

from msgs_py.blocks import FILTER_CFC_SAE
from msgs_py.catalogue import CATALOGUE
from msgs_py.channelset import ChannelSet

from .cli import print_json

# the repository's bags/ (env.sh sets RIGTWIN_ROOT; the source tree's when run from it)
REFERENCE_BAG = (Path(os.environ.get("RIGTWIN_ROOT", Path(__file__).resolve().parents[2]))
                 / "bags" / "drop-3m05-as-tested")


# -- small shared pieces ----------------------------------------------------------------------

def filter_channelset(chset: ChannelSet, cfc: int | None = None, variant: str = "sae"
                      ) -> ChannelSet:
    """CFC-filter every channel: at ``cfc`` when given, else at its catalogue default class."""
    from .cfc import cfc_filter

    out = {name: cfc_filter(x, chset.fs, cfc or _default_cfc(name), variant)
           for name, x in chset.channels.items()}
    return ChannelSet(chset.fs, chset.t0, out, dict(chset.units))


def _default_cfc(name: str) -> int:
    entry = CATALOGUE.get(name)
    return entry.default_cfc if entry else 180


def criteria_of(chset: ChannelSet) -> list[dict]:
    from .criteria import evaluate
    from .reports import criteria_dicts

    return criteria_dicts(evaluate(chset.channels, chset.fs, t0=chset.t0))


def format_criteria(criteria: list[dict]) -> str:
    rows = [f"{'criterion':<26}{'value':>12} {'unit':<5}{'limit':>10}  {'result':<6}{'t [ms]':>9}"]
    for c in criteria:
        limit = "-" if c["limit"] is None else f"{c['limit']:.4g}"
        verdict = "-" if c["pass"] is None else ("pass" if c["pass"] else "FAIL")
        t = "-" if c["time_s"] is None else f"{c['time_s'] * 1e3:.1f}"
        value = "-" if c["value"] is None else f"{c['value']:.4g}"
        rows.append(f"{c['name']:<26}{value:>12} {c['unit']:<5}{limit:>10}  {verdict:<6}{t:>9}")
    return "\n".join(rows)


def _read_csv(path: Path) -> ChannelSet:
    from .io.csv_io import read_channel_csv

    return read_channel_csv(path, known_channels=CATALOGUE)


# -- subcommands ------------------------------------------------------------------------------

def cmd_channels(args: argparse.Namespace) -> int:
    print(f"{'channel':<24}{'unit':<7}{'CFC':>5}  {'sign convention':<62}meaning")
    for c in CATALOGUE.values():
        print(f"{c.id:<24}{c.unit:<7}{c.default_cfc:>5}  {c.sign:<62}{c.meaning}")
    return 0


def cmd_scenarios(args: argparse.Namespace) -> int:
    from sim_nodes.solver import list_scenarios

    for name in list_scenarios():
        print(name)
    return 0


def cmd_simulate(args: argparse.Namespace) -> int:
    from sim_nodes.solver import load_scenario, simulate

    from .io.atomic import atomic_directory
    from .reports import write_json

    overrides = list(args.overrides) + (["daq.enabled=true"] if args.noise else [])
    scenario = load_scenario(args.scenario, overrides)
    t_wall = time.perf_counter()
    result = simulate(scenario, seed=args.seed)
    wall = time.perf_counter() - t_wall
    raw = result.channels
    filtered = filter_channelset(raw)
    criteria = criteria_of(filtered)
    report = simulation_report(scenario.name, result, filtered, criteria)
    with atomic_directory(args.out) as tmp:
        if args.format == "csv":
            from .io.csv_io import write_channel_csv

            write_channel_csv(tmp / "channels.csv", raw)
        else:
            from msgs_py.bags import write_channelset_bag

            bag = tmp / scenario.name
            write_channelset_bag(bag, raw, test_id=scenario.name, scenario=scenario.name,
                                 events=result.events, criteria=criteria, filtered=filtered,
                                 filter_type=FILTER_CFC_SAE, cfc_class=180)
        write_json(tmp / "report.json", report)
    print(format_criteria(criteria))
    print(f"\nsimulated {raw.n_samples / raw.fs:.3f} s in {wall:.3f} s wall; wrote {args.out}")
    return 0


def simulation_report(scenario: str, result, filtered: ChannelSet, criteria: list[dict]) -> dict:
    from .drop_figures import drop_figures

    figures = drop_figures(filtered).to_dict() if "lumbar_fz" in filtered.channels else {}
    return {"scenario": scenario, "sample_rate_hz": filtered.fs, "t0_s": filtered.t0,
            "n_samples": filtered.n_samples, "events": result.events,
            "criteria_filter": "CFC per catalogue default (SAE J211-1)", "criteria": criteria,
            "drop_figures": figures}


def cmd_filter(args: argparse.Namespace) -> int:
    from .io.csv_io import write_channel_csv

    chset = _read_csv(args.input)
    out = filter_channelset(chset, args.cfc, args.variant)
    write_channel_csv(args.output, out)
    print(f"filtered {len(out.channels)} channel(s) x {out.n_samples} samples at CFC {args.cfc} "
          f"({args.variant}) -> {args.output}", file=sys.stderr)
    return 0


def cmd_criteria(args: argparse.Namespace) -> int:
    chset = _read_csv(args.input)
    if args.cfc:
        chset = filter_channelset(chset, args.cfc, args.variant)
    criteria = criteria_of(chset)
    if not criteria:
        raise ValueError(f"{args.input}: no channel that any criterion uses")
    if args.json:
        print_json({"criteria": criteria})
    else:
        print(format_criteria(criteria))
    return 0


def cmd_demo(args: argparse.Namespace) -> int:
    from .demo import run_demo

    out = args.out or Path("demo-out") / time.strftime("run-%Y%m%d-%H%M%S")
    out.parent.mkdir(parents=True, exist_ok=True)
    reference = None if args.no_compare else (args.reference or REFERENCE_BAG)
    return run_demo(out, paced=not args.unpaced, transport=args.transport, timeout=args.timeout,
                    reference=reference if reference and Path(reference).exists() else None)


def cmd_compare(args: argparse.Namespace) -> int:
    from .comparison import compare_sets
    from .convert import load_recording

    reference, test = load_recording(args.reference), load_recording(args.test)
    by_events = "impact" in reference.events and "impact" in test.events
    comparison = compare_sets(reference.channels, test.channels, args.channels or None,
                              aligned_by_events=by_events)
    if args.report:
        from .compare_report import write_comparison_report
        from .io.atomic import atomic_directory

        with atomic_directory(args.report) as tmp:
            write_comparison_report(tmp, comparison.reference, comparison.test, comparison.result,
                                    reference.criteria or criteria_of(comparison.reference),
                                    test.criteria or criteria_of(comparison.test),
                                    title=f"{test.label} vs {reference.label}",
                                    reference_label=reference.label, test_label=test.label)
    if args.json:
        print_json(comparison.result)
    else:
        print(format_comparison(comparison.result, reference.label, test.label))
    return 0


def format_comparison(result: dict, reference_label: str, test_label: str) -> str:
    align = result["alignment"]
    head = (f"{test_label} vs {reference_label}: aligned by {align['method']}"
            + (f" (lag {align['lag_s'] * 1e3:.2f} ms on {align['channel']})"
               if align["method"] != "events" else ""))
    rows = [head, f"{'channel':<24}{'ISO R':>7} {'grade':<10}{'Z':>6}{'EP':>6}{'EM':>6}{'ES':>6}"
                  f"{'S&G C':>8}{'wavelet':>9}{'whole r':>9}{'peak err':>10}"]
    for e in result["channels"]:
        if "error" in e:
            rows.append(f"{e['channel']:<24}  undefined: {e['error']}")
            continue
        iso, wl = e["iso18571"], e["wavelet"]
        peak_err = e["peak"]["abs"]["rel_error"]
        rows.append(f"{e['channel']:<24}{iso['R']:>7.3f} {iso['grade']:<10}{iso['Z']:>6.2f}"
                    f"{iso['EP']:>6.2f}{iso['EM']:>6.2f}{iso['ES']:>6.2f}"
                    f"{e['sprague_geers']['C']:>8.3f}{_fmt(wl['weighted_correlation']):>9}"
                    f"{_fmt(wl['signal_correlation']):>9}"
                    f"{_fmt(peak_err, pct=True):>10}")
    return "\n".join(rows)


def _fmt(x, pct: bool = False) -> str:
    if x is None:
        return "-"
    return f"{x * 100:+.1f}%" if pct else f"{x:.3f}"


def cmd_import(args: argparse.Namespace) -> int:
    from .convert import import_csv, import_isomme

    path = (import_csv if args.format == "csv" else import_isomme)(args.source, args.out)
    print(f"wrote {path}", file=sys.stderr)
    return 0


def cmd_export(args: argparse.Namespace) -> int:
    from .convert import export_csv, export_isomme

    path = (export_csv if args.format == "csv" else export_isomme)(args.bag, args.out)
    print(f"wrote {path}", file=sys.stderr)
    return 0
