"""Report files: criteria as JSON-ready dicts, report.json written atomically."""
from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from msgs_py.channelset import ChannelSet
from rig_nodes.core.criteria import NOT_EVALUABLE, Criterion, evaluate
from rig_nodes.core.io.atomic import atomic_write_text

INCOMPLETE = "incomplete"


def criterion_dict(c: Criterion) -> dict[str, Any]:
    """The command line's JSON shape: name, value, unit, limit, pass, time_s, verdict (pass,
    fail, not evaluable, incomplete; "" without a limit); ``pass`` is None unless the verdict
    is pass or fail."""
    return {"name": c.name, "value": _finite(c.value), "unit": c.unit,
            "limit": c.limit, "pass": c.passed, "time_s": c.time_s, "verdict": c.verdict}


def judged(criteria: list[dict[str, Any]], complete: bool) -> list[dict[str, Any]]:
    """The criteria of a test whose data are ``complete`` or not: on incomplete data no
    criterion with a limit passes or fails, its verdict is "incomplete"."""
    if complete:
        return criteria
    return [{**c, "pass": None, "verdict": INCOMPLETE} if c["limit"] is not None else c
            for c in criteria]


def overall_verdict(criteria: list[dict[str, Any]], complete: bool) -> str:
    """incomplete, not evaluable, fail or pass: a verdict is never better than its data."""
    if not complete:
        return INCOMPLETE
    verdicts = {c.get("verdict", "") for c in criteria}
    for worst in (INCOMPLETE, NOT_EVALUABLE, "fail"):
        if worst in verdicts:
            return worst
    return "pass" if criteria else NOT_EVALUABLE


def criteria_dicts(criteria: list[Criterion]) -> list[dict[str, Any]]:
    return [criterion_dict(c) for c in criteria]


def criteria_of(chset: ChannelSet) -> list[dict[str, Any]]:
    """Every criterion the channels of ``chset`` allow, as JSON-ready dicts."""
    return criteria_dicts(evaluate(chset.channels, chset.fs, t0=chset.t0))


def _finite(x: float) -> float | None:
    return float(x) if x is not None and math.isfinite(x) else None


def write_json(path: str | Path, payload: dict[str, Any]) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_text(path, json.dumps(payload, indent=2, sort_keys=False) + "\n")
    return path
