"""Speed of the impact solver on the drop-3m05 scenario (warm: JIT compiled before timing), and
with ``--cold`` the kernel's first compile into an empty cache."""
from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

from sim_nodes.solver import load_scenario, simulate, simulate_batch
from sim_nodes.solver.model import PARALLEL_FROM, integrate
from sim_nodes.solver.scenario import scaled_overrides

BATCH_VARIANTS = 1000
VARIED = ("elements.seat_ea.plateau_n", "elements.lumbar.stiffness_npm")


def variants(n: int) -> list:
    """``n`` drop-3m05 variants: seat EA plateau and lumbar stiffness spread by ±5 % about the
    scenario's own (read from it: a copy of its numbers here had gone stale)."""
    base = load_scenario("drop-3m05")
    rng = np.random.default_rng(0)
    return [base.with_overrides(scaled_overrides(base, dict(zip(VARIED, factors, strict=True))))
            for factors in rng.uniform(0.95, 1.05, size=(n, len(VARIED))).tolist()]


def timed_batch(batch: list, repeats: int) -> tuple[float, float]:
    """Wall and CPU s of one :func:`simulate_batch` of ``batch``: the medians of ``repeats``."""
    walls, cpus = [], []
    for _ in range(repeats):
        start, cpu = time.perf_counter(), time.process_time()
        simulate_batch(batch)
        walls.append(time.perf_counter() - start)
        cpus.append(time.process_time() - cpu)
    return statistics.median(walls), statistics.median(cpus)


def run(repeats: int = 21, batch_repeats: int = 3) -> dict[str, float]:
    """``solver_rtf``: simulated s / wall s of a full :func:`simulate` (median of ``repeats``);
    ``kernel_rtf`` the same for the integration alone; ``solver_steps_per_s`` integrator steps
    per wall second of the full run; ``solver_batch_runs_per_s``: complete drop-3m05 runs
    (every channel, energy history) per wall second with 1000 variants in one batch, scenarios
    already built (median of ``batch_repeats``); ``solver_batch_vs_single``: that rate over the
    rate of the same runs one :func:`simulate` call at a time (baseline in this process);
    ``solver_batch_cores`` the batch's CPU s per wall s (the cores it kept busy: on 2 cores,
    2 less what the serial Python between the threads' work costs);
    the ``planar_`` figures of :func:`run_planar`."""
    scenario = load_scenario("drop-3m05")
    result = simulate(scenario)  # JIT compile (or load the cache)
    simulated = (result.channels.n_samples - 1) / result.channels.fs
    steps = (result.channels.n_samples - 1) * scenario.get("record.substeps")

    def median_wall(fn) -> float:
        walls = []
        for _ in range(repeats):
            start = time.perf_counter()
            fn(scenario)
            walls.append(time.perf_counter() - start)
        return statistics.median(walls)

    full = median_wall(simulate)
    kernel = median_wall(integrate)
    single = median_wall(lambda s: simulate(s, full=False))  # what a batch variant returns
    batch = variants(BATCH_VARIANTS)
    simulate_batch(batch[:PARALLEL_FROM])  # the parallel kernel loaded and its threads started
    batch_wall, batch_cpu = timed_batch(batch, batch_repeats)
    # CPU seconds too: on a shared machine the wall figures say as much about the load
    return {"solver_rtf": simulated / full, "kernel_rtf": simulated / kernel,
            "solver_steps_per_s": steps / full, "simulated_s": simulated,
            "solver_batch_runs_per_s": BATCH_VARIANTS / batch_wall,
            "solver_batch_cpu_ms_per_run": 1e3 * batch_cpu / BATCH_VARIANTS,
            "solver_batch_cores": batch_cpu / batch_wall,
            "solver_batch_vs_single": single * BATCH_VARIANTS / batch_wall, **run_planar()}


ARTICULATED = "drop-3m05-articulated"


def run_planar(repeats: int = 11, batch_variants: int = 200,
               batch_repeats: int = 3) -> dict[str, float]:
    """The same figures for drop-3m05 with the articulated Hybrid II (``drop-3m05-articulated``):
    ``planar_solver_rtf`` of a full :func:`simulate`, ``planar_batch_runs_per_s`` (the median of
    ``batch_repeats``, as the 1-D one; one batch until 2026-12-24's seventh session) and its CPU
    ms per run and ``planar_batch_cores`` with ``batch_variants`` variants (lumbar hinge
    penalty stiffness spread by ±5 %); ``planar_over_1d_run_time``: a full run's wall time over
    the 1-D drop-3m05's, the two run in turn (the median of the ratios): this machine's speed
    drifts by up to 2× from one minute to the next, the ratio much less.  ``planar_settling_share``: the share of a full
    run's wall time its settling under the belts' pretension takes, against the same run with
    no settling (``record.settle_s`` 0) run in turn (the median of the rounds), and
    ``planar_settling_s`` the simulated time that settling took (its steps do not change with
    the integration step's length: a dynamic relaxation's time is set by the rig's slowest
    modes)."""
    scenario = load_scenario(ARTICULATED)
    unsettled = scenario.with_overrides(["record.settle_s=0.0"])
    one_d = load_scenario("drop-3m05")
    result = simulate(scenario)
    simulate(one_d)
    simulate(unsettled)
    simulated = (result.channels.n_samples - 1) / result.channels.fs
    walls, ratios, settling = [], [], []
    for _ in range(repeats):
        start = time.perf_counter()
        simulate(scenario)
        walls.append(time.perf_counter() - start)
        start = time.perf_counter()
        simulate(one_d)
        ratios.append(walls[-1] / (time.perf_counter() - start))
        start = time.perf_counter()
        simulate(unsettled)
        settling.append(1.0 - (time.perf_counter() - start) / walls[-1])
    rng = np.random.default_rng(0)
    batch = [scenario.with_overrides(scaled_overrides(scenario,
                                                      {"joints.lumbar.stiffness_npm": f}))
             for f in rng.uniform(0.95, 1.05, size=batch_variants).tolist()]
    simulate_batch(batch[:PARALLEL_FROM])
    wall, cpu = timed_batch(batch, batch_repeats)
    return {"planar_solver_rtf": simulated / statistics.median(walls),
            "planar_over_1d_run_time": statistics.median(ratios),
            "planar_settling_share": statistics.median(settling),
            "planar_settling_s": result.raw.settling_s,
            "planar_batch_runs_per_s": batch_variants / wall,
            "planar_batch_cpu_ms_per_run": 1e3 * cpu / batch_variants,
            "planar_batch_cores": cpu / wall}


COLD_RUN = """
import time
from sim_nodes.solver import load_scenario, simulate, simulate_batch
from sim_nodes.solver.model import PARALLEL_FROM
scenario = load_scenario({name!r})
cpu, wall = time.process_time(), time.perf_counter()
simulate(scenario)
single_cpu, single_wall = time.process_time() - cpu, time.perf_counter() - wall
simulate_batch([scenario] * PARALLEL_FROM)
print(single_cpu, single_wall, time.process_time() - cpu, time.perf_counter() - wall)
"""


def run_cold(name: str = ARTICULATED) -> dict[str, float]:
    """First-run compile of the kernel with an empty cache, in a fresh process (minutes):
    ``cold_single_cpu_s`` / ``_wall_s`` up to the end of the first :func:`simulate` of
    ``name``, ``cold_batch_cpu_s`` / ``_wall_s`` up to the end of a first batch after it."""
    with tempfile.TemporaryDirectory() as cache:
        done = subprocess.run([sys.executable, "-c", COLD_RUN.format(name=name)], check=True,
                              capture_output=True, text=True,
                              env={**os.environ, "NUMBA_CACHE_DIR": cache})
    single_cpu, single_wall, batch_cpu, batch_wall = map(float, done.stdout.split()[-4:])
    return {"cold_single_cpu_s": single_cpu, "cold_single_wall_s": single_wall,
            "cold_batch_cpu_s": batch_cpu, "cold_batch_wall_s": batch_wall}


if __name__ == "__main__":
    # --cold: the compile of an empty cache instead (minutes; not part of the warm figures)
    print(json.dumps(run_cold() if "--cold" in sys.argv[1:] else run()))
