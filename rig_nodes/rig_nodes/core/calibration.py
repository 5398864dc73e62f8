"""Calibration of the drop-3m05 model against the published test results (REFERENCE §1 B),
measured from the model's channels with the same definitions as a recording (drop_figures).

Only the parameters tagged ``calibrated`` in the scenario move; published values stay fixed.
The search is a bounded differential evolution over :data:`CALIBRATED`, minimising
:func:`objective`: the squared misses of the targets scaled by their tolerance bands, plus graded
terms for the qualitative results (a clear double lumbar peak, the seat stroking after the
subfloor crush, no bottoming of seat or columns) so the search has a slope towards them.  Run as
a script to print the best parameter set as overrides::

    python -m rig_nodes.core.calibration [--maxiter N] [--seed S]
"""
from __future__ import annotations

import argparse
import json
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import differential_evolution
from scipy.signal import find_peaks

from rig_nodes.core.drop_figures import PUBLISHED_DROP_TEST, drop_figures
from sim_nodes.solver import elements as el
from sim_nodes.solver.model import RawResult
from sim_nodes.solver.scenario import Scenario, ScenarioError, load_scenario
from sim_nodes.solver.simulate import SimResult, simulate

TARGETS = tuple(t for t in PUBLISHED_DROP_TEST if t.key != "lumbar_peak_count")
EXPECTED_LUMBAR_PEAKS = next(t.low for t in PUBLISHED_DROP_TEST if t.key == "lumbar_peak_count")
WANTED_LEAD_S = 0.001  # seat EA stroke start after the subfloor crush end, with a margin
# Margins of the double peak over the major-peak definition of the summary (≥ 50 % of the
# maximum, prominence ≥ 10 % of it), so that the calibrated peaks do not hang on a threshold
WANTED_HEIGHT, WANTED_PROMINENCE = 0.6, 0.15
EXCLUDED_PROMINENCE = 0.05
PEAK_SHAPE_SCALE = 0.02
BOTTOMING_FORCE_SCALE_N = 2000.0  # column force above its crush law that costs as much as one band


@dataclass(frozen=True)
class Parameter:
    """A calibrated scenario parameter and its search range (``log``: search its logarithm)."""

    path: str
    low: float
    high: float
    log: bool = False


COLUMNS = ("column_fl", "column_fr", "column_rl", "column_rr")
ATD_MASS_KG = 74.0  # published: the pelvis takes what the other segments leave of it
ATD_OTHER_PATHS = ("bodies.head.mass_kg", "bodies.legs.mass_kg", "bodies.flesh.mass_kg")

CALIBRATED = (
    Parameter("bodies.torso.mass_kg", 30.5, 35.5),  # 35-40 kg above the lumbar load cell with head
    Parameter("elements.lumbar.stiffness_npm", 2.0e5, 3.0e6, log=True),
    Parameter("elements.lumbar.damping_nspm", 500.0, 1.0e4, log=True),
    Parameter("elements.cushion.thickness_m", 0.051, 0.114),  # the published foam range
    Parameter("elements.cushion.exponential_a_n", 100.0, 5000.0, log=True),
    Parameter("elements.cushion.exponential_b_per_m", 10.0, 100.0),
    Parameter("elements.cushion.densification_n", 100.0, 1.0e4, log=True),
    Parameter("elements.cushion.g_inf", 0.2, 0.8),
    Parameter("bodies.bucket.mass_kg", 6.0, 15.0),
    Parameter("elements.seat_ea.peak_n", 11500.0, 16000.0),
    Parameter("elements.seat_ea.peak_decay_m", 0.001, 0.02, log=True),
    Parameter("elements.seat_ea.rate_factor", 1.05, 1.25),
    Parameter("elements.shoulder_belt.stiffness_npm", 1.0e3, 6.0e4, log=True),
    Parameter("elements.shoulder_belt.slack_m", 0.0, 0.05),
    Parameter("elements.column_*.peak_n", 5600.0, 9000.0),
    Parameter("elements.column_*.rate_factor", 1.05, 1.2),
    Parameter("elements.column_*.plateau_rise_n", 0.0, 1100.0),  # "slight": at most 20 %
    Parameter("elements.seat_ea.from_x_m", -0.05, 0.06),
    Parameter("bodies.floor.mass_kg", 20.0, 55.0),  # whole drop mass stays within 110-150 kg
)


def _paths(path: str) -> list[str]:
    """A parameter shared by the four columns is written once as ``column_*``."""
    return [path.replace("column_*", c) for c in COLUMNS] if "column_*" in path else [path]


def overrides_for(x: np.ndarray, base: Scenario) -> list[str]:
    """``PATH=VALUE`` overrides of the parameter vector ``x`` (search coordinates)."""
    out = []
    for value, parameter in zip(x, CALIBRATED, strict=True):
        real = math.exp(value) if parameter.log else float(value)
        out.extend(f"{path}={real!r}" for path in _paths(parameter.path))
        if parameter.path == "elements.cushion.g_inf":
            weights = np.asarray(base.get("elements.cushion.prony_weights"), dtype=float)
            scaled = weights / weights.sum() * (1.0 - real)
            out.append("elements.cushion.prony_weights=["
                       + ", ".join(repr(float(w)) for w in scaled) + "]")
        if parameter.path == "elements.seat_ea.from_x_m":
            out.append(f"sensors.floor_az.x_m={real!r}")  # the floor accelerometer at the seat
        if parameter.path == "bodies.torso.mass_kg":
            pelvis = ATD_MASS_KG - real - sum(base.get(p) for p in ATD_OTHER_PATHS)
            out.append(f"bodies.pelvis.mass_kg={pelvis!r}")
    return out


def misfit(figures: dict) -> float:
    """Scaled squared target misses plus penalties for the qualitative results."""
    cost = sum(((figures[t.key] - t.value) / t.tolerance) ** 2 for t in TARGETS)
    cost += 4.0 * (figures["lumbar_peak_count"] - EXPECTED_LUMBAR_PEAKS) ** 2
    # the subfloor crushes first, then the seat strokes: a lead short of WANTED_LEAD_S is
    # penalised per millisecond
    lead = figures["seat_ea_stroke_start_s"] - figures["subfloor_crush_done_s"]
    if not math.isfinite(lead):
        return 1e6
    cost += (min(lead - WANTED_LEAD_S, 0.0) / 0.001) ** 2
    cost += (max(figures["seat_stroke_max_m"] - 0.12, 0.0) / 0.002) ** 2  # no bottoming
    return float(cost) if math.isfinite(cost) else 1e6


def double_peak_miss(lumbar: np.ndarray) -> float:
    """Graded miss of "exactly two clear lumbar peaks" (0 when met with the margins above).

    The peak count alone is a step the search cannot climb; this scores the second most
    prominent local maximum against the wanted height and prominence, and the third against
    the prominence a minor wiggle may have, all as fractions of the maximum.
    """
    top = float(lumbar.max())
    if not top > 0.0:
        return 1e6
    index, shape = find_peaks(lumbar, prominence=0.0)
    order = np.argsort(shape["prominences"])[::-1]
    heights = list(lumbar[index[order]] / top) + [0.0] * (EXPECTED_LUMBAR_PEAKS + 1)
    prominences = list(shape["prominences"][order] / top) + [0.0] * (EXPECTED_LUMBAR_PEAKS + 1)
    second = EXPECTED_LUMBAR_PEAKS - 1
    miss = (max(WANTED_HEIGHT - heights[second], 0.0) / PEAK_SHAPE_SCALE) ** 2
    miss += (max(WANTED_PROMINENCE - prominences[second], 0.0) / PEAK_SHAPE_SCALE) ** 2
    miss += (max(prominences[second + 1] - EXCLUDED_PROMINENCE, 0.0) / PEAK_SHAPE_SCALE) ** 2
    return float(miss)


def bottoming_miss(raw: RawResult) -> float:
    """Graded miss of "no subfloor column densifies" (0 when none does).

    A column that bottoms stops at the densification onset whatever else changes, so its
    residual stroke gives the search no slope; the force it takes above the highest load of its
    crush law before densification (peak or end of the rising plateau, at full rate) does.
    """
    miss = 0.0
    for column in COLUMNS:
        k = raw.element(column)
        p = raw.model.variants[raw.variant].params[k]
        highest = p[el.CRUSH_FORCE_SCALE] * p[el.CRUSH_RATE_FACTOR] * max(
            p[el.CRUSH_PEAK], p[el.CRUSH_PLATEAU]
            + p[el.CRUSH_PLATEAU_SLOPE] * p[el.CRUSH_DENSIFICATION_ONSET])
        excess = float(raw.force[:, k].max()) - highest
        miss += (max(excess, 0.0) / BOTTOMING_FORCE_SCALE_N) ** 2
    return miss


def objective(result: SimResult) -> float:
    """What the search minimises: the sum of the three misses above."""
    lumbar = result.raw.force[:, result.raw.element("lumbar")]
    return misfit(drop_figures(result.channels).to_dict()) + double_peak_miss(lumbar) \
        + bottoming_miss(result.raw)


def evaluate(x: np.ndarray, base: Scenario) -> float:
    try:
        scenario = base.with_overrides(overrides_for(x, base))
    except ScenarioError:
        return 1e6
    return objective(simulate(scenario))


def calibrate(base: Scenario, maxiter: int = 40, seed: int = 0,
              popsize: int = 8) -> tuple[list[str], SimResult]:
    """Best overrides found for ``base`` and the run they give."""
    bounds = [(math.log(p.low), math.log(p.high)) if p.log else (p.low, p.high)
              for p in CALIBRATED]
    x0 = np.array([math.log(base.get(p.path)) if p.log else base.get(p.path) for p in CALIBRATED])
    x0 = np.clip(x0, [b[0] for b in bounds], [b[1] for b in bounds])
    result = differential_evolution(evaluate, bounds, args=(base,), maxiter=maxiter,
                                    popsize=popsize, seed=seed, x0=x0, tol=1e-8, polish=False)
    best = overrides_for(result.x, base)
    return best, simulate(base.with_overrides(best))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="drop-3m05")
    parser.add_argument("--maxiter", type=int, default=40)
    parser.add_argument("--popsize", type=int, default=8)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    base = load_scenario(args.scenario)
    best, result = calibrate(base, args.maxiter, args.seed, args.popsize)
    print(json.dumps({"overrides": best, "figures": drop_figures(result.channels).to_dict(),
                      "objective": objective(result)}, indent=2))


if __name__ == "__main__":
    main()
