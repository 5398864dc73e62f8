"""Optimisation: a known optimum of an analytic toy problem through the same optimiser, seed
reproducibility, and a short drop-3m05 design whose optimum `rigtwin simulate` reproduces."""
from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import COLUMN_TIES

from rig_nodes.cli.main import main
from rig_nodes.core.design.optimize import optimise
from rig_nodes.core.design.spec import SpecError, parse_bound, parse_constraint


def toy(units: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """min (x − 0.3)² + (y − 0.7)²  s.t.  x + y ≥ 1.2: optimum (0.4, 0.8), value 0.02."""
    x, y = units[:, 0], units[:, 1]
    return (x - 0.3) ** 2 + (y - 0.7) ** 2, (x + y - 1.2)[:, None]


def test_known_optimum_of_a_constrained_toy_problem():
    result = optimise(toy, 2, 1, maxiter=30, popsize=10, seed=1)
    assert result.feasible
    np.testing.assert_allclose(result.u, [0.4, 0.8], atol=2e-3)
    assert result.objective == pytest.approx(0.02, abs=1e-4)
    assert result.margins[0] >= -1e-9
    # the local refinement does not make the global result worse
    assert result.objective <= result.global_best + 1e-12


def test_unconstrained_toy_and_seed_reproducibility():
    def bowl(u):
        return np.sum((u - 0.25) ** 2, axis=1), np.zeros((u.shape[0], 0))
    a = optimise(bowl, 3, 0, maxiter=10, popsize=6, seed=4)
    b = optimise(bowl, 3, 0, maxiter=10, popsize=6, seed=4)
    np.testing.assert_array_equal(a.u, b.u)
    np.testing.assert_allclose(a.u, 0.25, atol=1e-4)


def test_constraint_specs():
    c = parse_constraint("chest_az_peak<=60")
    assert (c.criterion, c.op, c.limit) == ("chest_az_peak", "<=", 60.0)
    assert c.margin(50.0) == 10.0
    assert parse_constraint("dri>=1").margin(0.5) == -0.5
    with pytest.raises(SpecError):
        parse_constraint("chest<60")
    with pytest.raises(SpecError):
        parse_bound("a=2:1")


DROP_ARGS = ["--minimize", "lumbar_compression_peak",
             "--constraint", "seat_stroke_max<=0.125", "--constraint", "subfloor_stroke_max<=0.125",
             "--vary", "elements.seat_ea.plateau_n=7000:12000", "--vary", "elements.column_fl.plateau_n=4500:6500",
             "--tie", "elements.seat_ea.peak_n=elements.seat_ea.plateau_n",
             *COLUMN_TIES,
             "--set", "elements.seat_ea.installation_factor=1.0", "--set", "record.duration_s=0.12",
             "--maxiter", "3", "--popsize", "4", "--local-iterations", "3", "--workers", "0"]


def test_drop_design_optimum_is_reproduced_by_simulate(tmp_path, capsys):
    out = tmp_path / "opt"
    assert main(["optimize", "drop-3m05", *DROP_ARGS, "--out", str(out), "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    optimum = payload["optimum"]
    assert optimum["feasible"]
    assert all(m["met"] for m in optimum["constraint_margins"])
    base = payload["baseline"]["objective"]["worst_case"]
    best = optimum["objective"]["worst_case"]
    assert best < base
    assert "Reproduce: `rigtwin simulate drop-3m05" in (out / "summary.md").read_text()
    written = (out / "optimum-0-drop-3m05.txt").read_text().split()
    assert written == optimum["cases"][0]["overrides"]
    sim = tmp_path / "sim"
    assert main(["simulate", "drop-3m05", *[a for o in written for a in ("--set", o)],
                 "--format", "csv", "--out", str(sim)]) == 0
    capsys.readouterr()
    report = json.loads((sim / "report.json").read_text())
    assert report["criteria"] == optimum["cases"][0]["criteria"]
    lumbar = next(c for c in report["criteria"] if c["name"] == "lumbar_compression_peak")
    assert lumbar["value"] == best


@pytest.mark.parametrize("extra, words", [
    (["--minimize", "no_such", "--vary", "elements.seat_ea.plateau_n=9000:12000"], ("unknown criterion",)),
    (["--minimize", "dri", "--vary", "elements.seat_ea.plateau_n=12000:9000"], ("below HIGH",)),
    (["--minimize", "dri", "--vary", "elements.seat_ea.plateau_n=9000:12000", "--constraint", "dri<"],
     ("malformed",)),
    (["--minimize", "dri", "--vary", "nope.x=1:2"], ("unknown key",)),
])
def test_optimize_bad_input_is_one_line(tmp_path, capsys, extra, words):
    code = main(["optimize", "drop-3m05", *extra, "--workers", "0", "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    for w in words:
        assert w in err, err
    assert not (tmp_path / "o").exists()


def test_cases_take_the_worst_case_of_the_objective(tmp_path, capsys):
    import yaml

    from sim_nodes.solver import load_scenario

    data = load_scenario("drop-3m05").to_dict()
    data["name"] = "drop-2m50"
    data["base"]["height_m"] = 2.5
    other = tmp_path / "drop-2m50.yaml"
    other.write_text(yaml.safe_dump(data))
    out = tmp_path / "opt"
    args = [a if a != "3" else "1" for a in DROP_ARGS]  # one generation, one SLSQP iteration
    assert main(["optimize", "drop-3m05", *args, "--cases", str(other), "--out", str(out),
                 "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["cases"] == ["drop-3m05", str(other)]
    for side in ("baseline", "optimum"):
        peaks = [next(c["value"] for c in case["criteria"] if c["name"] == "lumbar_compression_peak")
                 for case in payload[side]["cases"]]
        assert len(peaks) == 2 and peaks[0] != peaks[1]
        assert payload[side]["objective"]["worst_case"] == max(peaks)
    assert len(payload["optimum"]["constraint_margins"]) == 4
    assert (out / "optimum-1-drop-2m50.txt").is_file()
