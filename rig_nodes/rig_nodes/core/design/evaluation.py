"""The one interface between the design loops and the solver.

A design point is a scenario (shipped name or YAML path) plus ``PATH=VALUE`` overrides; its
outcome is the run's channels (CFC-filtered at each channel's catalogue class, as
``rigtwin simulate`` reports them) and its criteria; only the channels the criteria read (those
a loop names: an optimisation its objective and constraints, a fit none) and the kept ones are
filtered (the others would be thrown away). A path may name one entry of a list,
``PATH[i]`` (e.g. ``cushion.control.forces_n[3]``, a knot of the generic control force): the
point's override then writes the whole list.

:func:`evaluate_batch` hands a batch to the solver's batch kernel: the points' scenarios go to
``simulate_batch`` together (the compiled kernel, parallel over variants), grouped by rig
topology; a variant gives the samples of its single run, so a point has the same outcome in any
batch as alone. Spread over Dask, each chunk of points is one such batch.

An :class:`Evaluator` is a small frozen dataclass of text and numbers, so it pickles to Dask
workers; the evaluation it describes is deterministic (no DAQ noise unless the scenario asks
for it, with its fixed seed), so a point gives the same outcome wherever it runs.
"""
from __future__ import annotations

import functools
import re
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field, replace

from msgs_py.channelset import ChannelSet
from rig_nodes.core.criteria import Criterion
from rig_nodes.core.design.spec import SpecError, Tie, format_value

Mapper = Callable[[Callable, Iterable], list]


@dataclass(frozen=True)
class Outcome:
    """What one design point gave. ``error`` is set (and the rest empty) when the scenario
    refused the point, e.g. an initiation peak below its plateau: an infeasible design."""

    overrides: tuple[str, ...]
    criteria: dict[str, float] = field(default_factory=dict)  # name -> value (nan: undefined)
    criteria_full: tuple[Criterion, ...] = ()
    channels: ChannelSet | None = None
    error: str | None = None
    figures: dict = field(default_factory=dict)  # the evaluator's ``measure`` of the run

    def criterion(self, name: str) -> float:
        if self.error is not None:
            raise SpecError(f"design point refused by the scenario: {self.error}")
        if name not in self.criteria:
            raise SpecError(f"unknown criterion {name!r} (the run has: "
                             f"{', '.join(sorted(self.criteria))})")
        return float(self.criteria[name])


@dataclass(frozen=True)
class Evaluator:
    """Scenario + fixed overrides + ties; call with ``{path: value}`` to evaluate a point.

    ``keep`` names the channels to return (``()``: none, ``None``: all). ``criteria`` names
    the criteria a loop reads (``None``: all): only their channels are filtered and evaluated,
    so an outcome holds those criteria and the others of the same channels. ``measure``, a
    module-level function of the run (``SimResult`` with its full state, unfiltered), gives
    the outcome's ``figures`` (e.g. the figures of a published test).
    """

    scenario: str
    base_overrides: tuple[str, ...] = ()
    ties: tuple[Tie, ...] = ()
    keep: tuple[str, ...] | None = None
    seed: int | None = None
    measure: Callable | None = None
    criteria: tuple[str, ...] | None = None

    def base(self):
        return _base_scenario(self.scenario, self.base_overrides)

    def check(self, paths: Sequence[str]) -> dict[str, float]:
        """Raise a one-line error for any path the scenario does not have (or that is not a
        number); return each path's base value."""
        from sim_nodes.solver import ScenarioError

        try:
            base = self.base()
        except ScenarioError as err:
            raise SpecError(str(err)) from None
        values = {}
        for path in list(paths) + [t.dest for t in self.ties] + [t.source for t in self.ties]:
            values[path] = _numeric(base, path)
        for tie in self.ties:
            if values[tie.source] == 0.0:
                raise SpecError(f"--tie {tie.dest}={tie.source}: the source is 0 in the base")
        return values

    def numeric_paths(self) -> list[str]:
        """Every numeric parameter path of the base scenario (what a tie pattern can match)."""
        from sim_nodes.solver import ScenarioError

        try:
            data = self.base().to_dict()
        except ScenarioError as err:
            raise SpecError(str(err)) from None
        out: list[str] = []

        def walk(node, prefix: str) -> None:
            for key, value in node.items():
                if isinstance(value, dict):
                    walk(value, f"{prefix}{key}.")
                elif isinstance(value, (int, float)) and not isinstance(value, bool):
                    out.append(f"{prefix}{key}")
        walk(data, "")
        return out

    def overrides(self, values: Mapping[str, float]) -> list[str]:
        """The full override list of a point: fixed ones, the point's, then the ties (list
        entries ``PATH[i]`` folded into one ``PATH=[...]`` override per list)."""
        assigned = dict(values)
        if self.ties or any("[" in p for p in values):
            base = self.base()
            for tie in self.ties:
                if tie.source in values:
                    ratio = _numeric(base, tie.dest) / _numeric(base, tie.source)
                    assigned[tie.dest] = ratio * values[tie.source]
        out = list(self.base_overrides)
        lists: dict[str, list[float]] = {}
        for path, value in assigned.items():
            match = _INDEXED.match(path)
            if match is None:
                out.append(f"{path}={format_value(value)}")
                continue
            name, index = match.group(1), int(match.group(2))
            if name not in lists:
                lists[name] = [float(v) for v in base.get(name)]
                out.append(name)  # placeholder: the list is written once, in place
            lists[name][index] = float(value)
        return [f"{o}=[{','.join(format_value(v) for v in lists[o])}]" if o in lists else o
                for o in out]

    def __call__(self, values: Mapping[str, float]) -> Outcome:
        return evaluate_batch(self, [values])[0]


_INDEXED = re.compile(r"^(.+)\[(\d+)\]$")


def _numeric(base, path: str) -> float:
    """The number at ``path`` (``PATH[i]``: entry i of a list) of a loaded scenario."""
    from sim_nodes.solver import ScenarioError

    match = _INDEXED.match(path)
    try:
        value = base.get(match.group(1) if match else path)
    except ScenarioError as err:
        raise SpecError(str(err)) from None
    if match:
        if not isinstance(value, (list, tuple)):
            raise SpecError(f"{path}: {match.group(1)} is not a list")
        if int(match.group(2)) >= len(value):
            raise SpecError(f"{path}: {match.group(1)} has {len(value)} entries")
        value = value[int(match.group(2))]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SpecError(f"{path}: not a numeric parameter")
    return float(value)


@functools.lru_cache(maxsize=8)
def _base_scenario(scenario: str, overrides: tuple[str, ...]):
    from sim_nodes.solver import load_scenario

    return load_scenario(scenario, list(overrides))


def run_points(scenario: str, points: Sequence[tuple[str, ...]],
               keep: tuple[str, ...] | None = None, seed: int | None = None,
               n_fixed: int = 0, measure: Callable | None = None,
               criteria: tuple[str, ...] | None = None) -> list[Outcome]:
    """Simulate the points (each a full override tuple) as batches of the solver's batch kernel
    and measure each the way ``rigtwin simulate`` reports it (each channel CFC-filtered at its
    catalogue class, then the criteria of :func:`rig_nodes.core.criteria.evaluate`; only the
    channels the criteria read, those of ``criteria`` when given, and ``keep`` are filtered).
    The first
    ``n_fixed`` overrides are shared by a whole design loop: their scenario is loaded once per
    process. Points whose rigs differ in topology (the solver's ``topology_key``, e.g. another
    cushion form) go to separate batches; a point the scenario refuses, or whose run diverged,
    is an outcome with its error. ``measure`` (see :class:`Evaluator`) is applied to each run,
    which then keeps its full state."""
    from sim_nodes.solver import ScenarioError, simulate_batch, topology_key

    out: list[Outcome | None] = [None] * len(points)
    groups: dict[tuple, list[tuple[int, object]]] = {}
    for i, overrides in enumerate(points):
        try:
            model = _base_scenario(scenario, tuple(overrides[:n_fixed])).with_overrides(
                list(overrides[n_fixed:]))
        except ScenarioError as err:
            out[i] = Outcome(tuple(overrides), error=str(err))
            continue
        groups.setdefault(topology_key(model), []).append((i, model))
    for members in groups.values():
        results = simulate_batch([m for _, m in members], [seed] * len(members),
                                 full=measure is not None)
        for (i, _), result in zip(members, results, strict=True):
            if result.raw.divergence:  # an outcome with its error, as a refused point
                out[i] = Outcome(tuple(points[i]), error=result.raw.divergence)
                continue
            out[i] = _measure(tuple(points[i]), result.channels, keep, criteria)
            if measure is not None:
                out[i] = replace(out[i], figures=measure(result))
    return out  # type: ignore[return-value]


def _measure(overrides: tuple[str, ...], channels: ChannelSet,
             keep: tuple[str, ...] | None, names: tuple[str, ...] | None = None) -> Outcome:
    from rig_nodes.core.cfc import LIVE_CFC, filter_channelset
    from rig_nodes.core.criteria import evaluate_raw

    # the criteria as the evaluator computes them (each channel at its standard's class: only
    # the channels they read are filtered); the kept channels at the live stage's class, the one
    # a fit compares with a recorded filtered stage
    criteria = evaluate_raw(channels.channels, channels.fs, t0=channels.t0, names=names)
    filtered = None
    if keep is None:
        filtered = filter_channelset(channels, LIVE_CFC)
    elif keep:
        filtered = filter_channelset(channels.subset([c for c in keep if c in channels.channels]),
                                     LIVE_CFC)
    return Outcome(overrides, {c.name: float(c.value) for c in criteria}, tuple(criteria),
                   filtered)


def _batch_call(evaluator: Evaluator, points: list[dict]) -> list[Outcome]:
    try:
        overrides = [tuple(evaluator.overrides(p)) for p in points]
    except SpecError as err:
        return [Outcome((), error=str(err)) for _ in points]
    return run_points(evaluator.scenario, overrides, evaluator.keep, evaluator.seed,
                      n_fixed=len(evaluator.base_overrides), measure=evaluator.measure,
                      criteria=evaluator.criteria)


def evaluate_batch(evaluator: Evaluator, points: Sequence[Mapping[str, float]],
                   mapper: Mapper | None = None) -> list[Outcome]:
    """Outcomes of ``points`` in their order, as batches of the solver's batch kernel;
    ``mapper(batch_fn, items) -> list`` spreads chunks of them (a Dask client's, see
    :mod:`.parallel`), else they run here as one batch."""
    items = [dict(p) for p in points]
    fn = functools.partial(_batch_call, evaluator)
    if mapper is None:
        return fn(items)
    return list(mapper(fn, items))
