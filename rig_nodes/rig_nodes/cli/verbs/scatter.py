"""``rigtwin scatter``: propagate parameter scatter into corridors and exceedance odds."""
from __future__ import annotations

import argparse
from pathlib import Path

from rig_nodes.cli.design_options import add_design_options

NAME = "scatter"
HELP = "propagate parameter scatter: channel corridors, probability of exceeding each limit"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenario", help="scenario name (see `rigtwin scenarios`) or YAML path")
    p.add_argument("--vary", action="append", required=True, metavar="PATH=DIST",
                   help="scattered parameter: normal(MEAN,SD), uniform(LO,HI), "
                        "lognormal(MEDIAN,SIGMA_LN), triangular(LO,MODE,HI) (repeatable)")
    p.add_argument("--runs", type=int, required=True, help="number of sampled runs")
    p.add_argument("--channels", default=None,
                   help="comma-separated channels to build corridors of (default: all)")
    p.add_argument("--rate", type=Path, default=None, metavar="BAG",
                   help="rate this recorded test (bag or CSV) against the corridors")
    p.add_argument("--out", required=True, type=Path, help="output folder (must not exist)")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    add_design_options(p, seed_help="seed of the sampling (same seed, same runs)")


def run(args: argparse.Namespace) -> int:
    import math

    import numpy as np

    from rig_nodes.cli.design_options import evaluator_from, mapper_from
    from rig_nodes.cli.text import print_json
    from rig_nodes.core.design.scatter import corridor_rating, run_scatter
    from rig_nodes.core.design.spec import SpecError, parse_distribution
    from rig_nodes.core.io.atomic import atomic_directory, atomic_write_text, ensure_new_output
    from rig_nodes.report.design_plots import plot_corridor
    from rig_nodes.report.design_summary import scatter_markdown
    from rig_nodes.report.json_report import write_json

    distributions = [parse_distribution(v) for v in args.vary]
    if args.runs < 2:
        raise SpecError(f"--runs must be at least 2, got {args.runs}")
    ensure_new_output(args.out)
    evaluator, _ = evaluator_from(args, [d.path for d in distributions])
    channels = None
    if args.channels:
        channels = [c.strip() for c in args.channels.split(",") if c.strip()]
        probe = evaluator({})
        if probe.error:
            raise SpecError(probe.error)
        unknown = [c for c in channels if c not in probe.channels.channels]
        if unknown:
            raise SpecError(f"--channels: the scenario has no channel(s) {', '.join(unknown)}")
    rated = None
    if args.rate is not None:
        from rig_nodes.core.cfc import filter_channelset
        from rig_nodes.core.io.recordings import load_recording

        rated = filter_channelset(load_recording(args.rate, prefer="raw").channels)
    with mapper_from(args, "scatter") as mapper:
        result = run_scatter(evaluator, distributions, args.runs, args.seed, mapper)
    if not result.valid:
        raise SpecError("the scenario refused every sampled run: "
                        + (result.outcomes[0].error or ""))
    if channels is None:
        channels = sorted(result.valid[0].channels.channels)
    t, corridors = result.corridors(channels)
    exceedance = result.exceedance()
    ratings = []
    if rated is not None:
        ratings = [corridor_rating(t, corridors[c], rated, c) for c in channels
                   if c in rated.channels]
        if not ratings:
            raise SpecError(f"{args.rate}: no channel in common with the corridors")
    payload = {"scenario": args.scenario, "runs": args.runs, "seed": args.seed,
               "accepted_runs": len(result.valid),
               "refused_runs": [{"run": i, "error": o.error}
                                for i, o in enumerate(result.outcomes) if o.error],
               "parameters": [{"path": d.path, "distribution": d.label} for d in distributions],
               "fixed_overrides": list(args.overrides),
               "exceedance": exceedance, "corridor_rating": ratings,
               "rated_test": str(args.rate) if args.rate else None}
    with atomic_directory(args.out) as tmp:
        write_json(tmp / "scatter.json", payload)
        atomic_write_text(tmp / "summary.md", scatter_markdown(payload))
        names = [d.path for d in distributions]
        crit_names = [c.name for c in result.valid[0].criteria_full]
        lines = [",".join(["run", *names, *crit_names])]
        for i, (point, outcome) in enumerate(zip(result.points, result.outcomes, strict=True)):
            values = [outcome.criteria.get(c) for c in crit_names]
            lines.append(",".join([str(i), *(repr(point[n]) for n in names),
                                   *(repr(v) if v is not None and math.isfinite(v) else ""
                                     for v in values)]))
        atomic_write_text(tmp / "runs.csv", "\n".join(lines) + "\n")
        folder = tmp / "corridors"
        folder.mkdir()
        for c in channels:
            stats = corridors[c]
            table = np.column_stack([t, stats["mean"], stats["std"], stats["p2.5"],
                                     stats["p50"], stats["p97.5"]])
            body = "\n".join(",".join(repr(float(v)) for v in row) for row in table)
            atomic_write_text(folder / f"{c}.csv", "time_s,mean,std,p2.5,p50,p97.5\n" + body + "\n")
            test_curve = None
            if rated is not None and c in rated.channels:
                test_curve = np.interp(t, rated.time, rated.channels[c], left=np.nan,
                                       right=np.nan)
            plot_corridor(folder / f"{c}.png", c, t, stats, test_curve,
                          str(args.rate.name) if args.rate else "test")
    if args.json:
        print_json(payload)
    else:
        print(f"{len(result.valid)} of {args.runs} runs (seed {args.seed})")
        print(f"{'criterion':<26}{'mean':>10}{'2σ':>10}{'limit':>10}{'P(exceed)':>11}  "
              f"95 % Wilson")
        for row in exceedance:
            two_sigma = "-" if row["std"] is None else f"{2 * row['std']:.4g}"
            print(f"{row['criterion']:<26}{row['mean']:>10.4g}{two_sigma:>10}"
                  f"{row['limit']:>10.4g}{row['probability']:>11.3f}  "
                  f"{row['wilson95'][0]:.3f}..{row['wilson95'][1]:.3f}")
        for r in ratings:
            print(f"corridor rating {r['channel']}: {r['rating']:.3f} "
                  f"(inside ±2σ {r['inside_2sigma']:.0%})")
        print(f"wrote {args.out}")
    return 0
