"""``rigtwin fit-cushion``: QLV (or LS-DYNA low-density foam) and regression-polynomial fits of
cushion component tests."""
from __future__ import annotations

import argparse
from pathlib import Path

from msgs_py.errors import InputError

NAME = "fit-cushion"
HELP = ("fit a QLV law (or LS-DYNA's low-density foam) and a regression polynomial to cushion "
        "component tests (CSV)")


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("data", nargs="+", type=Path, metavar="DATA",
                   help="component tests, CSV time_s,deflection_m,force_n (static ramps, "
                        "constant-speed compressions, drops)")
    p.add_argument("--out", required=True, type=Path, help="output folder (must not exist)")
    p.add_argument("--thickness-m", type=float, required=True,
                   help="uncompressed specimen thickness, m")
    p.add_argument("--area-m2", type=float, default=None,
                   help="indenter contact area, m² (default: the study's 50 in² foot)")
    p.add_argument("--seat-area-m2", type=float, default=None,
                   help="seat contact area, m²: forces are scaled specimen → seat by the area "
                        "ratio (default: no scaling)")
    p.add_argument("--law", choices=("exponential", "polynomial", "low-density-foam"),
                   default="exponential",
                   help="QLV with the elastic law Fe(δ) exponential or polynomial, both with "
                        "densification (default exponential); or LS-DYNA's low-density foam "
                        "(MAT_057: tabulated loading curve, hysteretic unloading, rate damping)")
    p.add_argument("--terms", type=int, default=2, help="Prony terms of G(t) (default 2)")
    p.add_argument("--density-kgpm3", type=float, default=None,
                   help="foam density, kg/m³ (low-density-foam: it scales the rate damping)")
    p.add_argument("--knots", type=int, default=None,
                   help="low-density-foam: stresses of the loading curve, at equal strain steps "
                        "up to the largest strain tested (default 8)")
    p.add_argument("--solid-thickness-m", type=float, default=None,
                   help="low-density-foam: the compacted foam's thickness, m (default 10 %% of "
                        "--thickness-m, assumed)")
    p.add_argument("--cover", type=Path, default=None,
                   help="a cover's parameter file (from an earlier fit-cushion): the written "
                        "law is the cover on this foam, two layers in series")
    p.add_argument("--validate", nargs="+", type=Path, default=[], metavar="HELD_OUT",
                   help="held-out tests (same CSV form): predicted and rated, not fitted")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")


def _positive(value: float | None, what: str) -> None:
    if value is not None and not value > 0:
        raise InputError(f"{what} must be > 0, got {value:g}")


def run(args: argparse.Namespace) -> int:
    from rig_nodes.core.design import cushion as cu
    from rig_nodes.core.io.atomic import ensure_new_output

    _positive(args.thickness_m, "--thickness-m")
    _positive(args.area_m2, "--area-m2")
    _positive(args.seat_area_m2, "--seat-area-m2")
    if not 1 <= args.terms <= 6:
        raise InputError(f"--terms must be 1..6, got {args.terms}")
    foam = args.law == "low-density-foam"
    _positive(args.density_kgpm3, "--density-kgpm3")
    _positive(args.solid_thickness_m, "--solid-thickness-m")
    if foam and args.density_kgpm3 is None:
        raise InputError("--law low-density-foam needs --density-kgpm3 (the foam's density)")
    if foam and args.cover:
        raise InputError("--cover takes a QLV foam: a cover on a low-density foam is not "
                         "modelled")
    if not foam and (args.knots or args.density_kgpm3 or args.solid_thickness_m):
        raise InputError("--density-kgpm3, --knots and --solid-thickness-m are "
                         "--law low-density-foam's")
    ensure_new_output(args.out)
    names = [p.stem for p in list(args.data) + list(args.validate)]
    if len(set(names)) != len(names):
        raise InputError("two test files share one name")
    tests = [cu.read_test_csv(p) for p in args.data]
    held_out = [cu.read_test_csv(p) for p in args.validate]
    cover = cu.read_cushion_file(args.cover) if args.cover else None
    area = args.area_m2 or cu.INDENTER_AREA_M2
    scale = (args.seat_area_m2 / area) if args.seat_area_m2 else 1.0

    regression = cu.fit_regression(tests)
    if foam:
        from rig_nodes.core.design import foam as fo

        fit = fo.fit_low_density_foam(tests, args.thickness_m, area, args.density_kgpm3,
                                      args.knots or fo.DEFAULT_KNOTS, args.solid_thickness_m)
        rows, predictions = _rated(tests, held_out, fit.force, regression, "low_density_foam")
        seat_area = float(args.seat_area_m2 or area)
        document = _document(
            args, tests, area, scale, regression, rows, fo.LAW_TEXT, "low_density_foam",
            "low-density-foam", {"law": "low_density_foam", **fit.scaled(seat_area)},
            {"law": "low_density_foam", **fit.section},
            {"law": "low-density-foam", "knots": len(fit.section["curve_stress_pa"]),
             "given": {k: fit.section[k] for k in ("density_kgpm3", "solid_thickness_m",
                                                   "bottoming_stiffness_npm")}})
        sec = fit.section
        headline = (f"low-density foam (MAT_057) at the indenter: {len(sec['curve_stress_pa'])} "
                    f"knots to strain {sec['curve_strain_max']:.3f}, stresses "
                    f"{', '.join(f'{v / 1e3:.4g}' for v in sec['curve_stress_pa'])} kPa; HU "
                    f"{sec['hysteretic_unloading']:.4f}, SHAPE {sec['unloading_shape']:.4g}, "
                    f"DAMP {sec['damping']:.4f}")
        return _written(args, document, tests + held_out, predictions, rows,
                        "low_density_foam", "MAT_057", headline, scale)
    fit = cu.fit_qlv(tests, args.thickness_m, args.law, args.terms)
    rows, predictions = _rated(tests, held_out, lambda test: fit.law.force(test.t, test.delta),
                               regression, "qlv")
    seat_law = fit.law.scaled(scale)
    if cover is not None:
        seat_law = cu.series_law(cover, seat_law, n_terms=args.terms)
    document = _document(args, tests, area, scale, regression, rows, cu.LAW_TEXT, "QLV", "qlv",
                         cu.law_mapping(seat_law), cu.law_mapping(fit.law),
                         {"elastic_law": args.law, "prony_terms": args.terms},
                         " (cover on foam, two layers in series)" if cover else "")
    law = fit.law
    headline = (f"QLV ({args.law}, {args.terms} Prony terms) at the indenter: "
                f"A {law.elastic.exponential_a_n:.4g} N, B {law.elastic.exponential_b_per_m:.4g} "
                f"/m, c {', '.join(f'{c:.4g}' for c in law.elastic.polynomial_coefficients)}, "
                f"D {law.elastic.densification_n:.4g} N; g_inf {law.prony.g_inf:.4f}, "
                + ", ".join(f"g{i + 1} {g:.4f} tau{i + 1} {t * 1e3:.3g} ms" for i, (g, t) in
                            enumerate(zip(law.prony.weights, law.prony.tau_s, strict=True))))
    return _written(args, document, tests + held_out, predictions, rows, "qlv", "QLV", headline,
                    scale)


def _document(args: argparse.Namespace, tests: list, area: float, scale: float, regression,
              rows: list, law_text: str, law: str, form: str, cushion: dict, specimen: dict,
              fit: dict, note: str = "") -> dict:
    """``cushion.yaml``'s document: the law ``law`` at the seat (``cushion``, the scenario's
    cushion ``form``) and at the indenter (``specimen``), the regression, and ``fit``'s facts
    with the weighting and each test's row."""
    from rig_nodes.core.design import cushion as cu

    return {
        "format": cu.FILE_FORMAT,
        "description": f"cushion fitted by rigtwin fit-cushion to {len(tests)} component tests"
                       + note,
        "law": law_text,
        "usage": f"the cushion section is the seat-level {law} law: a scenario takes it as "
                 f"--set cushion.file=PATH (the VDT cushion's {form} form, the drop rig's "
                 f"cushion element)",
        "contact_area_m2": float(args.seat_area_m2 or area),
        "indenter_area_m2": float(area),
        "area_scale": float(scale),
        "cushion": cushion,
        "specimen": specimen,
        "regression": {**regression.to_dict(), "at": "specimen (indenter area)"},
        "fit": {**fit, "weighting": cu.WEIGHTING, "tests": rows},
    }


def _rated(tests: list, held_out: list, predict, regression, key: str) -> tuple[list, list]:
    """Each test's row (goodness of the law under ``key`` and of the regression) and the two
    predictions."""
    from rig_nodes.core.design import cushion as cu

    rows, predictions = [], []
    for test in tests + held_out:
        law, reg = predict(test), regression.force(test.delta, test.rate)
        predictions.append((law, reg))
        rows.append({"test": test.name, "role": "fit" if test in tests else "held out",
                     "kind": test.kind, "samples": int(test.t.size),
                     "peak_force_n": float(test.force.max()),
                     "peak_deflection_m": float(test.delta.max()),
                     key: cu.goodness(test, law).to_dict(),
                     "regression": cu.goodness(test, reg).to_dict()})
    return rows, predictions


def _written(args: argparse.Namespace, document: dict, tests: list, predictions: list,
             rows: list, key: str, label: str, headline: str, scale: float) -> int:
    """Write ``cushion.yaml``, the plots and ``fit.json`` (all or nothing) and print."""
    import yaml

    from rig_nodes.cli.text import print_json
    from rig_nodes.core.io.atomic import atomic_directory, atomic_write_text
    from rig_nodes.report.cushion_plots import plot_cushion_test
    from rig_nodes.report.json_report import write_json

    with atomic_directory(args.out) as tmp:
        atomic_write_text(tmp / "cushion.yaml", yaml.safe_dump(document, sort_keys=False,
                                                               width=100))
        plots = tmp / "plots"
        plots.mkdir()
        for test, (law, reg), row in zip(tests, predictions, rows, strict=True):
            plot_cushion_test(plots / f"{test.name}.png", test.name, test.t, test.delta,
                              test.force, law, reg,
                              f"({row['role']}, {test.kind}; {label} R² {row[key]['r2']:.4f})",
                              law_label=label)
        write_json(tmp / "fit.json", {"cushion_file": "cushion.yaml", **document})
    if args.json:
        print_json({"out": str(args.out), "cushion": document["cushion"],
                    "specimen": document["specimen"], "tests": rows})
        return 0
    print(headline)
    width = max(9, len(label) + 4)  # the law's R² column, its name and a margin
    print(f"{'test':<24}{'role':<10}{'kind':<9}{label + ' R²':>{width}}{'NRMSE':>8}{'ISO R':>7}"
          f"{'poly R²':>9}{'NRMSE':>8}")
    for r in rows:
        q, g = r[key], r["regression"]
        iso = "-" if q["iso18571_r"] is None else f"{q['iso18571_r']:.3f}"
        print(f"{r['test']:<24}{r['role']:<10}{r['kind']:<9}{q['r2']:>{width}.4f}"
              f"{q['nrmse']:>8.4f}{iso:>7}{g['r2']:>9.4f}{g['nrmse']:>8.4f}")
    print(f"wrote {args.out / 'cushion.yaml'} (contact area scale {scale:.4g})")
    return 0
