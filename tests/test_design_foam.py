"""The low-density foam (MAT_057) fit of ``fit-cushion``: a round trip (tests synthesised from a
known foam with noise -> its curve, HU, SHAPE and DAMP, and a held-out drop predicted), the
evaluation being the solver's own law, and the written file taken by a scenario."""
from __future__ import annotations

import json

import numpy as np
import pytest
import yaml

from rig_nodes.cli.main import main
from rig_nodes.core.design import cushion as cu
from rig_nodes.core.design.foam import fit_low_density_foam, foam_force
from sim_nodes.solver import laws

THICKNESS, AREA, SOLID = 0.0762, 0.0322580, 0.0076
TRUE = {"thickness_m": THICKNESS, "area_m2": AREA, "curve_strain_max": 0.8,
        "curve_stress_pa": [8e3, 14e3, 18e3, 21e3, 25e3, 32e3, 48e3, 90e3],
        "hysteretic_unloading": 0.6, "unloading_shape": 2.0, "damping": 0.2,
        "density_kgpm3": 90.0, "solid_thickness_m": SOLID, "bottoming_stiffness_npm": 5e7,
        "gap_m": 0.0}
NOISE = 0.01  # of each test's peak force, white


def _noisy(name, t, d, rng):
    f = foam_force(TRUE, cu.CushionTest(name, t, d, np.zeros_like(t)))
    return cu.CushionTest(name, t, d, f + rng.normal(0.0, NOISE * f.max(), f.size))


def _load_unload(name, strain, speed, rng, n=1500):
    peak = strain * THICKNESS
    t = np.linspace(0.0, 2.0 * peak / speed, n)
    return _noisy(name, t, peak - np.abs(peak - speed * t), rng)


def synthetic_tests(seed=1):
    """A static load-unload to 0.8 and one to 0.4 of the thickness, two at 1 and 3 m/s; held
    out: a compression at 2 m/s to 0.5, unloaded at 0.5 m/s."""
    rng = np.random.default_rng(seed)
    tests = [_load_unload("static-0.8", 0.8, 0.005, rng), _load_unload("static-0.4", 0.4, 0.005, rng),
             _load_unload("speed-1", 0.6, 1.0, rng), _load_unload("speed-3", 0.7, 3.0, rng)]
    peak = 0.5 * THICKNESS
    t = np.linspace(0.0, peak / 2.0 + peak / 0.5, 2000)
    d = np.where(t < peak / 2.0, 2.0 * t, peak - 0.5 * (t - peak / 2.0))
    return tests, _noisy("held-2-0.5", t, d, rng)


@pytest.fixture(scope="module")
def fitted():
    tests, held = synthetic_tests()
    return fit_low_density_foam(tests, THICKNESS, AREA, 90.0, solid_thickness_m=SOLID), tests, held


def test_the_fit_evaluates_the_solvers_law():
    """foam_force is the kernel's low_density_foam sample by sample, its state carried."""
    tests, _ = synthetic_tests()
    test = tests[2]
    p = laws.LAWS["low_density_foam"].row(TRUE)
    state, aux = np.zeros(laws.N_STATE), np.zeros(laws.N_AUX)
    direct = [laws.law_force(laws.LOW_DENSITY_FOAM, p, 0, d, r, state, 0, aux, 0)
              for d, r in zip(test.delta, test.rate, strict=True)]
    np.testing.assert_array_equal(foam_force(TRUE, test), direct)


def test_round_trip_recovers_the_foam(fitted):
    fit, _, _ = fitted
    s = fit.section
    assert s["hysteretic_unloading"] == pytest.approx(0.6, abs=0.02)
    assert s["unloading_shape"] == pytest.approx(2.0, rel=0.1)
    assert s["damping"] == pytest.approx(0.2, abs=0.01)
    knots = np.arange(1, len(s["curve_stress_pa"]) + 1) * s["curve_strain_max"] \
        / len(s["curve_stress_pa"])
    true = np.interp(knots, np.linspace(0.0, 0.8, 9), [0.0, *TRUE["curve_stress_pa"]])
    np.testing.assert_allclose(s["curve_stress_pa"], true, rtol=0.02)
    # the given numbers stand as given
    assert (s["thickness_m"], s["area_m2"], s["density_kgpm3"], s["solid_thickness_m"]) == \
        (THICKNESS, AREA, 90.0, SOLID)
    assert laws.LAWS["low_density_foam"].check({**laws.LAWS["low_density_foam"].optional,
                                                **s}) is None


def test_round_trip_predicts_the_held_out_test(fitted):
    fit, _, held = fitted
    g = cu.goodness(held, fit.force(held))
    assert g.r2 >= 0.99 and g.iso_r >= 0.9


def test_fit_cushion_writes_a_foam_file_the_rigs_take(tmp_path, capsys):
    from sim_nodes.solver import load_scenario, simulate

    tests, held = synthetic_tests(seed=5)
    paths = []
    for test in tests + [held]:
        path = tmp_path / f"{test.name}.csv"
        cu.write_test_csv(path, test)
        paths.append(path)
    out = tmp_path / "fit"
    code = main(["fit-cushion", *map(str, paths[:-1]), "--out", str(out),
                 "--thickness-m", str(THICKNESS), "--area-m2", str(AREA),
                 "--seat-area-m2", str(2 * AREA), "--law", "low-density-foam",
                 "--density-kgpm3", "90", "--solid-thickness-m", str(SOLID),
                 "--validate", str(paths[-1]), "--json"])
    assert code == 0
    summary = json.loads(capsys.readouterr().out)
    held_row = next(r for r in summary["tests"] if r["test"] == held.name)
    assert held_row["role"] == "held out" and held_row["low_density_foam"]["r2"] >= 0.99
    document = yaml.safe_load((out / "cushion.yaml").read_text())
    assert document["cushion"]["law"] == "low_density_foam"
    assert document["cushion"]["area_m2"] == pytest.approx(2 * AREA)
    assert document["specimen"]["damping"] == pytest.approx(0.2, abs=0.01)
    assert sorted(p.name for p in (out / "plots").iterdir()) == sorted(f"{t.name}.png"
                                                                       for t in tests + [held])
    # both rigs take it as written: the VDT's cushion component, the drop's cushion element
    for scenario in ("drop-3m05", "vdt-10g"):
        model = load_scenario(scenario, [f"cushion.file={out / 'cushion.yaml'}",
                                         "record.duration_s=0.05"])
        element = model.rig.element("cushion")
        assert element.law == "low_density_foam"
        assert list(element.params["curve_stress_pa"]) == document["cushion"]["curve_stress_pa"]
        assert simulate(model).channels.n_samples > 0


@pytest.mark.parametrize("extra, words", [
    ([], ("--density-kgpm3",)),
    (["--density-kgpm3", "90", "--knots", "1"], ("knots",)),
    (["--density-kgpm3", "90", "--solid-thickness-m", "0.5"], ("solid thickness",)),
])
def test_fit_cushion_foam_bad_input_is_one_line(tmp_path, capsys, extra, words):
    tests, _ = synthetic_tests()
    paths = []
    for test in tests[:2]:
        path = tmp_path / f"{test.name}.csv"
        cu.write_test_csv(path, test)
        paths.append(path)
    out = tmp_path / "fit"
    code = main(["fit-cushion", *map(str, paths), "--out", str(out), "--thickness-m",
                 str(THICKNESS), "--law", "low-density-foam", *extra])
    err = capsys.readouterr().err
    assert code == 2
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    for w in words:
        assert w in err
    assert not out.exists()
