"""Run a scenario: DAQ channels, test events and energy history; variants in one batch.

The drop-test figures (lumbar peak, EA plateau, residual strokes...) are measured from the
channels, as a lab measures them from its recording: :mod:`rig_nodes.core.drop_figures`."""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from msgs_py.catalogue import CATALOGUE
from msgs_py.channelset import ChannelSet
from msgs_py.errors import InputError
from sim_nodes.solver.daq import acquire, sensor_models
from sim_nodes.solver.energy import EnergyHistory
from sim_nodes.solver.model import RawResult, assemble_variants, run_model, run_variants
from sim_nodes.solver.scenario import Scenario


@dataclass(frozen=True)
class SimResult:
    """Outcome of :func:`simulate`.

    ``channels`` holds the scenario's sensors (SI, catalogue sign conventions) with
    t0 = −pretrigger and time zero at first ground contact (drop) or the pulse's start;
    ``events`` the test times in s of ``armed``, ``release``, ``impact`` and ``end``; ``energy``
    the energy history on the same time base; ``impact_speed_mps`` the speed at time zero.
    """

    channels: ChannelSet
    events: dict[str, float]
    energy: EnergyHistory
    impact_speed_mps: float
    raw: RawResult


def ideal_channels(raw: RawResult) -> dict[str, np.ndarray]:
    """Catalogue channels as perfect sensors would read them, in the scenario's order."""
    return {name: np.ascontiguousarray(raw.sensors[:, k])
            for k, name in enumerate(raw.model.topology.channels)}


def _result(scenario: Scenario, raw: RawResult, seed: int | None) -> SimResult:
    ideal = ideal_channels(raw)
    daq = scenario.get("daq")
    if daq["enabled"]:
        signals = acquire(ideal, sensor_models(daq), daq["seed"] if seed is None else int(seed))
    else:
        signals = ideal
    units = {name: CATALOGUE[name].unit for name in signals}
    channels = ChannelSet(raw.fs, raw.t0, signals, units)
    height = raw.model.height_m[raw.variant]
    release = -math.sqrt(2.0 * height / raw.model.gravity)
    events = {
        "armed": release - scenario.get("base.armed_lead_s"),
        "release": release,
        "impact": 0.0,
        "end": raw.t0 + (channels.n_samples - 1) / raw.fs,
    }
    speed = math.sqrt(2.0 * raw.model.gravity * height)
    return SimResult(channels, events, raw.energy_history, speed, raw)


class SolverDivergedError(InputError):
    """A scenario whose run is not a solution (:attr:`RawResult.divergence`)."""


def simulate(scenario: Scenario, seed: int | None = None, substeps: int | None = None,
             full: bool = True) -> SimResult:
    """Simulate a scenario.  ``seed`` (default: ``daq.seed``) drives the DAQ noise only.

    Same scenario and seed give bit-identical channels.  Raises :class:`SolverDivergedError`
    where the run diverged.
    """
    raw = run_model(assemble_variants([scenario], substeps), full)[0]
    if raw.divergence:
        raise SolverDivergedError(f"{scenario.name}: {raw.divergence}")
    return _result(scenario, raw, seed)


def simulate_batch(scenarios: Sequence[Scenario], seeds: Sequence[int | None] | None = None,
                   full: bool = False) -> list[SimResult]:
    """Simulate variants of one rig together (the compiled kernel on the batch's threads,
    parallel over variants, group by group: :func:`~sim_nodes.solver.model.run_variants`).

    Each variant gives the same samples as its :func:`simulate` run; one that diverged is
    returned as it ran (its ``raw.divergence`` says where), not raised: the others stand."""
    scenarios = list(scenarios)
    seeds = list(seeds) if seeds is not None else [None] * len(scenarios)
    raws = run_variants(scenarios, full)
    return [_result(s, r, seed) for s, r, seed in zip(scenarios, raws, seeds, strict=True)]
