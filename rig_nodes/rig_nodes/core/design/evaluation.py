"""The one interface between the design loops and the solver.

A design point is a scenario (shipped name or YAML path) plus ``PATH=VALUE`` overrides; its
outcome is the run's channels (CFC-filtered at each channel's catalogue class, as
``rigtwin simulate`` reports them) and its criteria. Today this is
``sim_nodes.solver.load_scenario(...).with_overrides(...)`` + ``simulate(...)``, one run per
call; :func:`evaluate_batch` is the single place that will hand a whole batch to the solver's
batch kernel when it exists.

An :class:`Evaluator` is a small frozen dataclass of text and numbers, so it pickles to Dask
workers; the evaluation it describes is deterministic (no DAQ noise unless the scenario asks
for it, with its fixed seed), so a point gives the same outcome wherever it runs.
"""
from __future__ import annotations

import functools
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field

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

    def criterion(self, name: str) -> float:
        if self.error is not None:
            raise ValueError(f"design point refused by the scenario: {self.error}")
        if name not in self.criteria:
            raise ValueError(f"unknown criterion {name!r} (the run has: "
                             f"{', '.join(sorted(self.criteria))})")
        return float(self.criteria[name])


@dataclass(frozen=True)
class Evaluator:
    """Scenario + fixed overrides + ties; call with ``{path: value}`` to evaluate a point.

    ``keep`` names the channels to return (``()``: none, ``None``: all).
    """

    scenario: str
    base_overrides: tuple[str, ...] = ()
    ties: tuple[Tie, ...] = ()
    keep: tuple[str, ...] | None = None
    seed: int | None = None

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
            try:
                value = base.get(path)
            except ScenarioError as err:
                raise SpecError(str(err)) from None
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise SpecError(f"{path}: not a numeric parameter")
            values[path] = float(value)
        for tie in self.ties:
            if values[tie.source] == 0.0:
                raise SpecError(f"--tie {tie.dest}={tie.source}: the source is 0 in the base")
        return values

    def overrides(self, values: Mapping[str, float]) -> list[str]:
        """The full override list of a point: fixed ones, the point's, then the ties."""
        out = list(self.base_overrides) + [f"{p}={format_value(v)}" for p, v in values.items()]
        if self.ties:
            base = self.base()
            for tie in self.ties:
                if tie.source in values:
                    ratio = float(base.get(tie.dest)) / float(base.get(tie.source))
                    out.append(f"{tie.dest}={format_value(ratio * values[tie.source])}")
        return out

    def __call__(self, values: Mapping[str, float]) -> Outcome:
        return run_point(self.scenario, tuple(self.overrides(values)), self.keep, self.seed,
                         n_fixed=len(self.base_overrides))


@functools.lru_cache(maxsize=8)
def _base_scenario(scenario: str, overrides: tuple[str, ...]):
    from sim_nodes.solver import load_scenario

    return load_scenario(scenario, list(overrides))


def run_point(scenario: str, overrides: tuple[str, ...], keep: tuple[str, ...] | None = None,
              seed: int | None = None, n_fixed: int = 0) -> Outcome:
    """Simulate one point and measure it the way ``rigtwin simulate`` reports it (every
    channel CFC-filtered at its catalogue class, then the criteria of
    :func:`rig_nodes.core.criteria.evaluate`, which ``rigtwin simulate`` reports). The first ``n_fixed``
    overrides are shared by a whole design loop: their scenario is loaded once per process."""
    from rig_nodes.core.cfc import filter_channelset
    from rig_nodes.core.criteria import evaluate
    from sim_nodes.solver import ScenarioError, simulate

    try:
        model = _base_scenario(scenario, tuple(overrides[:n_fixed])).with_overrides(
            list(overrides[n_fixed:]))
    except ScenarioError as err:
        return Outcome(overrides, error=str(err))
    filtered = filter_channelset(simulate(model, seed=seed).channels)
    criteria = evaluate(filtered.channels, filtered.fs, t0=filtered.t0)
    if keep is not None:
        filtered = filtered.subset([c for c in keep if c in filtered.channels]) if keep else None
    return Outcome(overrides, {c.name: float(c.value) for c in criteria}, tuple(criteria),
                   filtered)


def _call(evaluator: Evaluator, values: Mapping[str, float]) -> Outcome:
    return evaluator(values)


def evaluate_batch(evaluator: Evaluator, points: Sequence[Mapping[str, float]],
                   mapper: Mapper | None = None) -> list[Outcome]:
    """Outcomes of ``points`` in their order; ``mapper(fn, items) -> list`` spreads them (a
    Dask client's, see :mod:`.parallel`), else they run here one after the other."""
    items = [(evaluator, dict(p)) for p in points]
    if mapper is None:
        return [_call(e, p) for e, p in items]
    return list(mapper(_star_call, items))


def _star_call(item: tuple[Evaluator, dict]) -> Outcome:
    return _call(*item)
