"""The design loops' one interface to the solver: overrides, ties, refused designs, and the
same outcome through the in-process and the Dask mapper; every design verb refuses to
overwrite its output."""
from __future__ import annotations

import pytest

from rig_nodes.cli.main import main
from rig_nodes.core.design.evaluation import Evaluator, evaluate_batch
from rig_nodes.core.design.spec import SpecError, Tie, parse_bound

SHORT = ("record.duration_s=0.08",)


def test_ties_follow_their_source_in_the_base_ratio():
    ev = Evaluator("drop-3m05", SHORT, (Tie("elements.seat_ea.peak_n", "elements.seat_ea.plateau_n"),))
    overrides = ev.overrides({"elements.seat_ea.plateau_n": 22000.0})
    assert overrides[0] == SHORT[0]
    assert "elements.seat_ea.plateau_n=22000.0" in overrides
    peak = float(next(o for o in overrides if o.startswith("elements.seat_ea.peak_n=")).split("=")[1])
    from sim_nodes.solver import load_scenario

    base = load_scenario("drop-3m05")
    ratio = base.get("elements.seat_ea.peak_n") / base.get("elements.seat_ea.plateau_n")
    assert peak == pytest.approx(22000.0 * ratio) and peak > 22000.0


def test_a_refused_design_is_an_outcome_not_an_exception():
    ev = Evaluator("drop-3m05", SHORT)
    outcome = ev({"elements.seat_ea.plateau_n": 20000.0})  # above its initiation peak: the law refuses
    assert outcome.error and "peak" in outcome.error
    with pytest.raises(ValueError):
        outcome.criterion("dri")


def test_a_diverged_design_is_an_outcome_and_the_batch_stands():
    # a lumbar spring far too stiff for the explicit step (ω h far above 2) diverges in the
    # settling; its neighbour in the same batch is measured as if alone
    ev = Evaluator("drop-3m05", SHORT, keep=())
    point = {"elements.lumbar.stiffness_npm": 2.5e6}
    stiff, sound = evaluate_batch(ev, [{"elements.lumbar.stiffness_npm": 1e13}, point])
    assert stiff.error.startswith("the solution diverged in the settling")
    assert "record.substeps" in stiff.error
    assert sound.error is None and sound.criteria == ev(point).criteria


def test_outcome_matches_what_simulate_reports(tmp_path):
    import json

    ev = Evaluator("drop-3m05", SHORT, keep=("lumbar_fz",))
    outcome = ev({"elements.seat_ea.plateau_n": 10500.0})
    assert list(outcome.channels.channels) == ["lumbar_fz"]
    out = tmp_path / "sim"
    assert main(["simulate", "drop-3m05", *[a for o in outcome.overrides for a in ("--set", o)],
                 "--format", "csv", "--out", str(out)]) == 0
    report = json.loads((out / "report.json").read_text())
    assert {c["name"]: c["value"] for c in report["criteria"]} == outcome.criteria


def test_unknown_paths_and_non_numbers_are_refused():
    with pytest.raises(SpecError, match="unknown key"):
        Evaluator("drop-3m05").check(["elements.seat_ea.nothing"])
    with pytest.raises(SpecError, match="not a numeric"):
        Evaluator("drop-3m05").check(["name"])
    with pytest.raises(SpecError, match="unknown scenario"):
        Evaluator("no-such-scenario").check([])
    assert parse_bound("a=1:2.5").high == 2.5


def test_batch_keeps_the_order_of_its_points():
    ev = Evaluator("drop-3m05", SHORT, keep=())
    points = [{"elements.seat_ea.plateau_n": v} for v in (9000.0, 11000.0, 10000.0)]
    outcomes = evaluate_batch(ev, points)
    assert [o.overrides[-1] for o in outcomes] == [f"elements.seat_ea.plateau_n={v['elements.seat_ea.plateau_n']!r}"
                                                  for v in points]


@pytest.mark.parametrize("argv", [
    ["calibrate", "drop-3m05", "bags/drop-3m05-as-tested", "--vary",
     "elements.seat_ea.plateau_n=9000:15000", "--channels", "seat_stroke"],
    ["scatter", "drop-3m05", "--vary", "elements.seat_ea.plateau_n=normal(11000,10)", "--runs", "3"],
    ["optimize", "drop-3m05", "--minimize", "dri", "--vary", "elements.seat_ea.plateau_n=9000:11500"],
])
def test_design_verbs_refuse_an_existing_output(tmp_path, capsys, argv):
    out = tmp_path / "exists"
    out.mkdir()
    (out / "keep.txt").write_text("mine")
    code = main([*argv, "--workers", "0", "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1 and "refusing to overwrite" in err
    assert (out / "keep.txt").read_text() == "mine"


def test_a_batch_on_the_batch_kernel_gives_each_point_its_single_run():
    """evaluate_batch hands the points to simulate_batch together (9 variants: the parallel
    kernel); each outcome equals the point's own run through `simulate`, channel by channel."""
    import numpy as np

    from rig_nodes.core.cfc import LIVE_CFC, filter_channelset
    from sim_nodes.solver import load_scenario, simulate

    ev = Evaluator("vdt-10g", ("record.duration_s=0.12", "cushion.form=control"), keep=None)
    points = [{"cushion.control.forces_n[2]": 500.0 + 400.0 * j, "cushion.control.forces_n[6]":
               9000.0 - 300.0 * j} for j in range(9)]
    points.append({"cushion.control.forces_n[2]": -1.0})  # refused: a cushion only pushes
    batch = evaluate_batch(ev, points)
    assert "only pushes" in batch[-1].error
    for point, outcome in zip(points[:-1], batch[:-1], strict=True):
        single = filter_channelset(simulate(load_scenario("vdt-10g", ev.overrides(point))).channels,
                                   LIVE_CFC)  # kept channels: at the live stage's class
        assert set(outcome.channels.channels) == set(single.channels)
        for name, values in single.channels.items():
            np.testing.assert_array_equal(outcome.channels.channels[name], values)
        assert outcome.criteria == ev(point).criteria
    assert len({o.criteria["lumbar_compression_peak"] for o in batch[:-1]}) == 9


def test_points_that_move_a_lever_arm_share_a_batch():
    """A lever arm is a number of the design point, not of the rig's topology: points that move
    the seat's attachment along the floor batch together, each equal to its own run."""
    ev = Evaluator("drop-3m05", SHORT, keep=None)
    points = [{"elements.seat_ea.from_x_m": x} for x in (-0.04, -0.06, -0.02)]
    batch = evaluate_batch(ev, points)
    for point, outcome in zip(points, batch, strict=True):
        assert outcome.error is None
        single = ev(point)
        assert outcome.criteria == single.criteria
        for name, values in single.channels.channels.items():
            assert (outcome.channels.channels[name] == values).all(), name
    assert len({o.criteria["lumbar_compression_peak"] for o in batch}) == 3


def test_a_tie_pattern_ties_an_element_family():
    from rig_nodes.core.design.spec import expand_ties

    ev = Evaluator("drop-3m05")
    ties = expand_ties([Tie("elements.column_*.peak_n", "elements.column_fl.plateau_n"),
                        Tie("elements.column_*.plateau_n", "elements.column_fl.plateau_n")],
                       ev.numeric_paths(), ["elements.column_fl.plateau_n"])
    assert {t.dest for t in ties} == {f"elements.column_{c}.{k}" for c in ("fl", "fr", "rl", "rr")
                                      for k in ("peak_n", "plateau_n")} - {"elements.column_fl.plateau_n"}
    overrides = Evaluator("drop-3m05", (), ties).overrides({"elements.column_fl.plateau_n": 7000.0})
    assert "elements.column_rr.peak_n=8400.0" in overrides  # the base 6600/5500, above 7000
    with pytest.raises(SpecError, match="matches no parameter"):
        expand_ties([Tie("elements.nothing_*.x", "elements.column_fl.plateau_n")], ev.numeric_paths(), [])
    with pytest.raises(SpecError, match="given twice"):
        expand_ties([Tie("elements.column_f*.peak_n", "a"), Tie("elements.column_*l.peak_n", "a")],
                    ev.numeric_paths(), [])


@pytest.mark.parametrize("scenario", ["drop-3m05", "vdt-10g"])
def test_a_design_filters_only_what_its_criteria_read(scenario):
    """The criteria of the channels CRITERIA_CHANNELS names alone are the criteria of the whole
    run, value for value (each channel filtered at its criterion's class, as the evaluator
    does); a design point measures them that way and filters nothing else."""
    from rig_nodes.core.criteria import CRITERIA_CHANNELS, evaluate_raw
    from sim_nodes.solver import load_scenario, simulate

    channels = simulate(load_scenario(scenario, list(SHORT))).channels
    read = channels.subset([c for c in channels.channels if c in CRITERIA_CHANNELS])
    assert len(read.channels) < len(channels.channels)
    whole = evaluate_raw(channels.channels, channels.fs, t0=channels.t0)
    assert repr(evaluate_raw(read.channels, read.fs, t0=read.t0)) == repr(whole)  # nan reads as nan
    assert {c.cfc for c in whole if c.name == "lumbar_compression_peak"} <= {600}
    outcome = Evaluator(scenario, SHORT, keep=())({})
    assert repr(list(outcome.criteria_full)) == repr(whole) and outcome.channels is None


def test_a_design_problem_reads_its_criteria_bit_for_bit():
    """A vdt-10g control-force batch, as the optimiser runs it (one batch-kernel call, only the
    channels of the minimised and the constrained criteria filtered), gives each point the
    values of its own full run evaluated with every channel at its class, bit for bit; the
    filter there is scipy's lfilter written out, and the scenario each point came from is
    untouched by the overrides."""
    import numpy as np

    from rig_nodes.core.criteria import evaluate
    from rig_nodes.core.design.optimize import DesignProblem
    from rig_nodes.core.design.spec import parse_constraint
    from sim_nodes.solver import load_scenario, simulate
    from tests.test_cfc import _scipy_cfc

    fixed = ("cushion.form=control",)
    evaluator = Evaluator("vdt-10g", fixed, keep=())
    bounds = [parse_bound(f"cushion.control.forces_n[{k}]=0:25000") for k in range(8)]
    problem = DesignProblem([evaluator], bounds, "lumbar_compression_peak",
                            [parse_constraint("chest_az_peak<=60")])
    units = np.random.default_rng(3).uniform(0.05, 0.95, size=(4, len(bounds)))
    base_forces = evaluator.base().get("cushion.control.forces_n")
    for u, (outcome,) in zip(units, problem.run(units), strict=True):
        assert {"lumbar_compression_peak", "chest_az_peak"} <= set(outcome.criteria)
        assert "hic15" not in outcome.criteria and "dri" not in outcome.criteria
        channels = simulate(load_scenario("vdt-10g", list(outcome.overrides))).channels
        classes = {"lumbar_fz": 600, "chest_az": 180, "head_az": 1000, "seat_pan_az": 180}
        reference = evaluate({c: _scipy_cfc(channels.channels[c], channels.fs, k, "sae")
                              for c, k in classes.items()}, channels.fs, channels.t0,
                             classes=classes)
        whole = evaluator(problem.point(u))
        for c in reference:
            if c.name in outcome.criteria:
                assert outcome.criteria[c.name] == c.value == whole.criteria[c.name], c.name
        assert {c.name for c in reference} == set(whole.criteria)
    assert evaluator.base().get("cushion.control.forces_n") == base_forces
