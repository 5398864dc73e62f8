"""Text the command line prints: criteria tables, comparison tables, drop-test figures, JSON."""
from __future__ import annotations

import json
import sys


def print_json(payload: dict) -> None:
    json.dump(payload, sys.stdout, indent=2)
    sys.stdout.write("\n")


def format_criteria(criteria: list[dict]) -> str:
    rows = [f"{'criterion':<26}{'value':>12} {'unit':<5}{'limit':>10}  {'result':<6}{'t [ms]':>9}"
            f"{'CFC':>6}"]
    for c in criteria:
        limit = "-" if c["limit"] is None else f"{c['limit']:.4g}"
        verdict = {"fail": "FAIL", "": "-"}.get(c.get("verdict", ""), c.get("verdict", ""))
        if "verdict" not in c:
            verdict = "-" if c["pass"] is None else ("pass" if c["pass"] else "FAIL")
        t = "-" if c["time_s"] is None else f"{c['time_s'] * 1e3:.1f}"
        value = "-" if c["value"] is None else f"{c['value']:.4g}"
        cfc = c.get("cfc") or "-"
        rows.append(f"{c['name']:<26}{value:>12} {c['unit']:<5}{limit:>10}  {verdict:<6}{t:>9}"
                    f"{cfc:>6}")
    return "\n".join(rows)


def format_comparison(result: dict, reference_label: str, test_label: str) -> str:
    """The comparison table: a row per channel, a column per registered score that names a
    table header (``Column.short``)."""
    from rig_nodes.core.compare.metrics import columns
    from rig_nodes.core.compare.sets import describe_alignment

    shown = [(m, c, max(len(c.short) + 2, 8 if c.text else 7)) for m, c in columns() if c.short]
    head = f"{test_label} vs {reference_label}: {describe_alignment(result['alignment'])}"
    rows = [head, f"{'channel':<24}" + "".join(
        f" {c.short:<{w - 1}}" if c.text else f"{c.short:>{w}}" for _m, c, w in shown)]
    for e in result["channels"]:
        if "error" in e:
            rows.append(f"{e['channel']:<24}  undefined: {e['error']}")
            continue
        cells = []
        for m, c, w in shown:
            value = c.value(e.get(m.name) or {})
            cells.append(f" {value or '-':<{w - 1}}" if c.text else f"{_fmt(value, c.fmt, c.display):>{w}}")
        rows.append(f"{e['channel']:<24}" + "".join(cells))
    return "\n".join(rows)


def format_figures(figures: dict) -> str:
    """Drop-test figures of a run beside the published test and the band each is held to."""
    from rig_nodes.core.drop_figures import PUBLISHED_DROP_TEST

    rows = [f"{'figure':<32}{'twin':>10}  {'published':<24}{'band':<18}ok"]
    for target in PUBLISHED_DROP_TEST:
        value = figures[target.key]
        band = f"{target.low * target.display_scale:g}..{target.high * target.display_scale:g}"
        rows.append(f"{target.label:<32}{value * target.display_scale:>10.1f}  "
                    f"{target.published:<24}{band:<18}{'yes' if target.met_by(value) else 'NO'}")
    from rig_nodes.core.drop_figures import CRUSH_DONE_FRACTION, RESIDUAL_WINDOW_S, STROKE_START_M

    if figures.get("residuals_at_rest") is False:
        rows.append(f"  (the floor still moves {figures['subfloor_end_speed_mps'] * 1e3:.0f} mm/s "
                    f"on its columns over the record's last {RESIDUAL_WINDOW_S * 1e3:g} ms: the "
                    f"residuals are a snapshot, not the rig at rest)")

    order_ok = figures["ea_strokes_after_subfloor"]
    lead = (figures["seat_ea_stroke_start_s"] - figures["subfloor_crush_done_s"]) * 1e3
    rows.append(f"{'seat EA strokes after subfloor':<32}{'yes' if order_ok else 'no':>10}  "
                f"{'columns crush first':<24}{'':<18}{'yes' if order_ok else 'NO'}")
    at_start = figures.get("subfloor_crush_at_stroke_start")
    crushed = "" if at_start is None else f"; the subfloor then at {at_start:.1%} of it"
    rows.append(f"  (seat past {STROKE_START_M * 1e3:g} mm {lead:+.1f} ms after the subfloor "
                f"at {CRUSH_DONE_FRACTION:.0%} of its crush{crushed})")
    rows.append(f"{'seat stroke [mm]':<32}{figures['seat_stroke_max_m'] * 1e3:>10.1f}  "
                f"{'energy budget ~95-125':<24}")
    factor = figures.get("dynamic_factor")
    if factor is not None:
        rows.append(f"{'dynamic factor':<32}{factor:>10.2f}  {'~1.1 (6.7 kN test)':<24}"
                    f"  (lumbar peak / {figures['lumbar_share']:.3f} x EA plateau)")
    rows.append(f"{'seat rebound [m/s]':<32}{figures['seat_rebound_mps']:>10.2f}")
    if figures.get("pelvis_rebound_mps") is not None:
        rows.append(f"{'pelvis rebound over floor [m/s]':<32}"
                    f"{figures['pelvis_rebound_mps']:>10.2f}")
    split = figures.get("energy_split_j")
    if split:
        rows.append("energy split [J]: " + ", ".join(f"{k} {v:.0f}" for k, v in split.items()))
    return "\n".join(rows)


def _fmt(x, fmt: str = ".3f", display: str = "") -> str:
    if x is None:
        return "-"
    return f"{x * 100:{fmt}}%" if display == "percent" else format(x, fmt)
