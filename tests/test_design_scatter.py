"""Scatter: sampling, Wilson intervals, corridors and ratings; the same seed gives the same
results in this process and on a local Dask cluster of several worker processes."""
from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import COLUMN_TIES

from msgs_py.channelset import ChannelSet
from rig_nodes.cli.main import main
from rig_nodes.core.design.scatter import corridor_rating, sample_points, wilson_interval
from rig_nodes.core.design.spec import SpecError, parse_distribution

SHORT = "record.duration_s=0.1"
VARY = ["--vary", "elements.seat_ea.plateau_n=normal(11000,600)",
        "--vary", "elements.column_fl.plateau_n=uniform(5200,5800)",
        "--tie", "elements.seat_ea.peak_n=elements.seat_ea.plateau_n",
        *COLUMN_TIES,
        "--set", "elements.seat_ea.installation_factor=1.0", "--set", SHORT]

def test_wilson_interval_known_values():
    assert wilson_interval(5, 20) == pytest.approx((0.11186, 0.46870), abs=1e-5)
    lo, hi = wilson_interval(0, 40)
    assert lo == 0.0 and hi == pytest.approx(0.08762, abs=1e-5)
    assert wilson_interval(40, 40)[1] == 1.0


def test_distributions_sample_what_they_say():
    rng_points = sample_points([parse_distribution("a=normal(10,2)"),
                                parse_distribution("b=uniform(1,3)"),
                                parse_distribution("c=lognormal(5,0.1)")], 20000, seed=3)
    a = np.array([p["a"] for p in rng_points])
    b = np.array([p["b"] for p in rng_points])
    c = np.array([p["c"] for p in rng_points])
    assert a.mean() == pytest.approx(10, abs=0.05) and a.std() == pytest.approx(2, rel=0.03)
    assert b.min() >= 1 and b.max() <= 3 and b.mean() == pytest.approx(2, abs=0.02)
    assert np.median(c) == pytest.approx(5, rel=0.01)
    assert sample_points([parse_distribution("a=normal(10,2)")], 5, 1) \
        == sample_points([parse_distribution("a=normal(10,2)")], 5, 1)
    assert sample_points([parse_distribution("a=normal(10,2)")], 5, 1) \
        != sample_points([parse_distribution("a=normal(10,2)")], 5, 2)


@pytest.mark.parametrize("text", ["a=normal(1)", "a=gauss(1,2)", "a=normal(1,-2)",
                                  "a=uniform(3,1)", "a=lognormal(-1,0.1)", "a"])
def test_bad_distributions_are_refused(text):
    with pytest.raises(SpecError):
        parse_distribution(text)


def test_corridor_rating_is_one_on_the_mean_and_zero_far_away():
    t = np.linspace(0, 0.1, 101)
    mean = np.sin(40 * t) * 1000.0
    stats = {"mean": mean, "std": np.full_like(t, 20.0), "p2.5": mean - 40, "p97.5": mean + 40}
    on = ChannelSet(1000.0, 0.0, {"x": mean.copy()})
    far = ChannelSet(1000.0, 0.0, {"x": mean + 5000.0})
    assert corridor_rating(t, stats, on, "x")["rating"] == 1.0
    assert corridor_rating(t, stats, far, "x")["rating"] == 0.0
    half = ChannelSet(1000.0, 0.0, {"x": mean + 40.0 + 0.45 * 1000.0 / 2})
    assert 0.0 < corridor_rating(t, stats, half, "x")["rating"] < 1.0


def _scatter(tmp_path, name, workers, capsys, runs=6, seed=7, extra=()):
    out = tmp_path / name
    code = main(["scatter", "drop-3m05", *VARY, "--runs", str(runs), "--seed", str(seed),
                 "--channels", "lumbar_fz,seat_stroke", "--workers", str(workers),
                 "--out", str(out), "--json", *extra])
    assert code == 0
    return out, json.loads(capsys.readouterr().out)


def test_scatter_exceedance_agrees_with_its_runs(tmp_path, capsys):
    out, payload = _scatter(tmp_path, "s", 0, capsys, runs=12,
                            extra=("--rate", "bags/drop-3m05-as-tested"))
    assert payload["accepted_runs"] == 12
    rows = {r["criterion"]: r for r in payload["exceedance"]}
    lines = (out / "runs.csv").read_text().splitlines()
    header = lines[0].split(",")
    lumbar = np.array([float(line.split(",")[header.index("lumbar_compression_peak")])
                       for line in lines[1:]])
    row = rows["lumbar_compression_peak"]
    assert row["exceedances"] == int(np.sum(lumbar > row["limit"]))
    assert row["probability"] == pytest.approx(row["exceedances"] / 12)
    lo, hi = row["wilson95"]
    assert lo <= row["probability"] <= hi
    assert row["mean"] == pytest.approx(lumbar.mean())
    corridor = np.loadtxt(out / "corridors" / "lumbar_fz.csv", delimiter=",", skiprows=1)
    assert np.all(corridor[:, 3] <= corridor[:, 4]) and np.all(corridor[:, 4] <= corridor[:, 5])
    assert (out / "corridors" / "lumbar_fz.png").is_file()
    assert "lumbar_compression_peak" in (out / "summary.md").read_text()
    assert {r["channel"] for r in payload["corridor_rating"]} == {"lumbar_fz", "seat_stroke"}


def test_same_seed_same_results_on_a_local_dask_cluster(tmp_path, capsys):
    here, p_here = _scatter(tmp_path, "here", 0, capsys)
    cluster, p_cluster = _scatter(tmp_path, "cluster", 2, capsys)
    assert p_here == p_cluster
    assert (here / "runs.csv").read_bytes() == (cluster / "runs.csv").read_bytes()
    for c in ("lumbar_fz", "seat_stroke"):
        assert (here / "corridors" / f"{c}.csv").read_bytes() \
            == (cluster / "corridors" / f"{c}.csv").read_bytes()


@pytest.mark.parametrize("extra, words", [
    (["--vary", "elements.seat_ea.plateau_n=normal(1)", "--runs", "4"], ("takes 2",)),
    (["--vary", "elements.seat_ea.plateau_n=normal(11000,100)", "--runs", "1"], ("--runs",)),
    (["--vary", "seat.nothing=normal(1,1)", "--runs", "4"], ("unknown key",)),
    (["--vary", "elements.seat_ea.plateau_n=normal(11000,100)", "--runs", "4", "--channels", "x"],
     ("no channel",)),
])
def test_scatter_bad_input_is_one_line(tmp_path, capsys, extra, words):
    code = main(["scatter", "drop-3m05", *extra, "--workers", "0", "--out",
                 str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    for w in words:
        assert w in err, err
    assert not (tmp_path / "o").exists()


def test_same_seed_same_results_through_a_scheduler_address(tmp_path, capsys):
    from distributed import LocalCluster

    here, p_here = _scatter(tmp_path, "here", 0, capsys, runs=4)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None, worker_dashboard_address=None,
                      silence_logs=50) as cluster:
        out = tmp_path / "remote"
        code = main(["scatter", "drop-3m05", *VARY, "--runs", "4", "--seed", "7",
                     "--channels", "lumbar_fz,seat_stroke", "--scheduler",
                     cluster.scheduler_address, "--out", str(out), "--json"])
        assert code == 0
        p_remote = json.loads(capsys.readouterr().out)
    assert p_remote == p_here
    assert (out / "runs.csv").read_bytes() == (here / "runs.csv").read_bytes()
