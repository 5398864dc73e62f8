"""Comparing recordings: the reference bags, rigtwin compare / import / export, bad input."""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from msgs_py.bags import read_bag
from msgs_py.channelset import ChannelSet
from rig_nodes.cli.main import main
from rig_nodes.core.compare.sets import compare_sets
from rig_nodes.core.io.csv_io import write_channel_csv
from rig_nodes.core.io.isomme import read_isomme
from rig_nodes.core.io.recordings import load_recording

ROOT = Path(__file__).resolve().parents[1]
BAGS = ROOT / "bags"
@pytest.fixture(scope="session")
def isomme_folder(real_data) -> Path:
    return real_data / "isomme_ak3t02si"

NBDL_PIDS = ["1635", "1636", "1637", "1638", "1639", "1641", "1644"]


def run(capsys, *argv) -> tuple[int, str, str]:
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def design_run(tmp_path_factory) -> Path:
    """The twin at design values: the seat absorber at its 11 kN sizing."""
    out = tmp_path_factory.mktemp("design") / "run"
    assert main(["simulate", "drop-3m05", "--set", "elements.seat_ea.installation_factor=1.0", "--out",
                 str(out)]) == 0
    return out / "drop-3m05"


def _scores(result: dict) -> dict[str, dict]:
    return {e["channel"]: e for e in result["channels"]}


def test_reference_bags_are_small_and_documented():
    readme = (BAGS / "README.md").read_text()
    for name in ["drop-3m05-as-tested"] + [f"nbdl-15g-{p}" for p in NBDL_PIDS]:
        size = sum(f.stat().st_size for f in (BAGS / name).rglob("*") if f.is_file())
        assert 0 < size < 10e6, name
        # each bag has its section: by name, or as one of the nbdl-15g-<PID> family
        assert f"## {name} " in readme or (name.startswith("nbdl-15g-") and "## nbdl-15g-<PID> " in readme)
    assert "SYNTHETIC" in readme


def test_design_run_vs_as_tested_shows_the_mismatch_where_it_is(design_run, capsys):
    code, out, _ = run(capsys, "compare", BAGS / "drop-3m05-as-tested", design_run, "--json")
    assert code == 0
    result = json.loads(out)
    assert result["alignment"]["method"] == "events"
    s = _scores(result)
    # at its sizing the absorber carries ~11 % less load, the seat strokes further, and the
    # occupant's loads follow; the structure below the seat hardly notices
    assert s["seat_ea_fz"]["sprague_geers"]["M"] < -0.03
    mismatch = {c: s[c]["sprague_geers"]["C"] for c in ("seat_ea_fz", "seat_stroke")}
    agree = {c: s[c]["sprague_geers"]["C"] for c in ("subfloor_stroke_front",
                                                     "subfloor_stroke_rear")}
    # (issue 9 model: seat EA 0.071, seat stroke 0.038 against subfloor 0.021 / 0.007)
    assert min(mismatch.values()) > 1.5 * max(agree.values()), (mismatch, agree)
    for c in agree:
        assert s[c]["iso18571"]["R"] > 0.9, c
    assert s["seat_stroke"]["iso18571"]["R"] < s["subfloor_stroke_front"]["iso18571"]["R"]
    # peaks: the absorber and the lumbar load are lower by several per cent, the structure the
    # same to a fraction of one
    for c in ("seat_ea_fz", "lumbar_fz"):
        assert s[c]["peak"]["max"]["rel_error"] < -0.02, c
    for c in ("carriage_az", "floor_az", "subfloor_fz_fl", "subfloor_fz_rr"):
        assert abs(s[c]["peak"]["max"]["rel_error"]) < 0.01, c


def test_nbdl_subjects_scatter_like_real_people():
    recs = {p: load_recording(BAGS / f"nbdl-15g-{p}") for p in NBDL_PIDS}
    ratings = []
    for other in NBDL_PIDS[1:]:
        res = compare_sets(recs["1635"].channels, recs[other].channels, ["head_ax", "head_az"],
                           align="threshold")
        for e in res.result["channels"]:
            ratings.append(e["iso18571"]["R"])
        assert res.result["alignment"]["method"] == "threshold"
    ratings = np.array(ratings)
    # real subjects are alike but not identical: no rating is perfect, none is hopeless,
    # and the ratings spread
    assert ratings.max() < 0.99 and ratings.min() > 0.4
    assert ratings.std() > 0.01
    self_score = compare_sets(recs["1635"].channels, recs["1635"].channels, ["head_ax"])
    assert _scores(self_score.result)["head_ax"]["iso18571"]["R"] == pytest.approx(1.0)


def test_compare_bag_and_csv_give_the_same_numbers(design_run, tmp_path, capsys):
    chset = read_bag(design_run).filtered
    csv = tmp_path / "design.csv"
    write_channel_csv(csv, chset)
    _, out_bag, _ = run(capsys, "compare", BAGS / "drop-3m05-as-tested", design_run, "--json",
                        "--channel", "lumbar_fz")
    code, out_csv, _ = run(capsys, "compare", BAGS / "drop-3m05-as-tested", csv, "--json",
                           "--channel", "lumbar_fz")
    assert code == 0
    bag_r = json.loads(out_bag)["channels"][0]["iso18571"]["R"]
    csv_r = json.loads(out_csv)["channels"][0]["iso18571"]["R"]
    # the CSV has no events: it is rated as given, on the same test time base the bag has
    assert json.loads(out_csv)["alignment"]["method"] == "none"
    assert csv_r == pytest.approx(bag_r, abs=0.01)


def test_isomme_import_export_round_trip_is_lossless(isomme_folder, tmp_path, capsys):
    bag, back = tmp_path / "iso-bag", tmp_path / "iso-back"
    assert run(capsys, "import", "isomme", isomme_folder, "--out", bag, "--partial")[0] == 0
    assert run(capsys, "export", "isomme", bag, "--out", back)[0] == 0
    original, again = read_isomme(isomme_folder, partial=True), read_isomme(back)
    a, b = original.channels[0], again.channels[0]
    assert a.code == b.code == "24NECKUP00P2MOZP"
    np.testing.assert_array_equal(a.values, b.values)
    assert (a.fs, a.t0, a.unit) == (b.fs, b.t0, b.unit)
    for key, value in a.header.items():
        assert b.header.get(key) == value, key


def test_csv_import_export_round_trip(tmp_path, capsys):
    t = np.arange(500)
    chset = ChannelSet(12500.0, -0.01, {"lumbar_fz": np.sin(t / 20.0) * 3000.0,
                                        "seat_stroke": t * 1e-4})
    src = tmp_path / "in.csv"
    write_channel_csv(src, chset)
    assert run(capsys, "import", "csv", src, "--out", tmp_path / "b")[0] == 0
    assert run(capsys, "export", "csv", tmp_path / "b", "--out", tmp_path / "e")[0] == 0
    assert (tmp_path / "e" / "channels.csv").read_text() == src.read_text()


def _one_line(code: int, err: str, *words: str) -> None:
    assert code == 2
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    for w in words:
        assert w in err


def test_compare_rejects_unreadable_and_truncated_bags(tmp_path, capsys):
    broken = tmp_path / "broken"
    shutil.copytree(BAGS / "nbdl-15g-1635", broken)
    mcap = next(broken.glob("*.mcap"))
    mcap.write_bytes(mcap.read_bytes()[: mcap.stat().st_size // 2])
    _one_line(*run(capsys, "compare", BAGS / "nbdl-15g-1635", broken)[::2])
    garbage = tmp_path / "garbage.mcap"
    garbage.write_bytes(b"not a bag at all")
    _one_line(*run(capsys, "compare", garbage, BAGS / "nbdl-15g-1635")[::2])
    _one_line(*run(capsys, "compare", tmp_path / "nope", BAGS / "nbdl-15g-1635")[::2], "nope")


def test_compare_rejects_missing_channel_and_disjoint_times(tmp_path, capsys):
    code, _, err = run(capsys, "compare", BAGS / "nbdl-15g-1635", BAGS / "drop-3m05-as-tested",
                       "--channel", "head_ax")
    _one_line(code, err, "head_ax")
    a = ChannelSet(1000.0, 0.0, {"lumbar_fz": np.sin(np.arange(100) / 5.0)})
    b = ChannelSet(1000.0, 5.0, {"lumbar_fz": np.sin(np.arange(100) / 5.0)})
    write_channel_csv(tmp_path / "a.csv", a)
    write_channel_csv(tmp_path / "b.csv", b)
    _one_line(*run(capsys, "compare", tmp_path / "a.csv", tmp_path / "b.csv")[::2])


def test_compare_constant_signals_give_no_nan(tmp_path, capsys):
    t = np.arange(2000) / 12500.0
    pulse = np.where((t > 0.02) & (t < 0.06), np.sin((t - 0.02) / 0.04 * np.pi), 0.0) * 5000.0
    a = ChannelSet(12500.0, 0.0, {"lumbar_fz": pulse, "seat_stroke": np.full(t.size, 0.01)})
    b = ChannelSet(12500.0, 0.0, {"lumbar_fz": pulse * 1.1, "seat_stroke": np.full(t.size, 0.02)})
    write_channel_csv(tmp_path / "a.csv", a)
    write_channel_csv(tmp_path / "b.csv", b)
    code, out, _ = run(capsys, "compare", tmp_path / "a.csv", tmp_path / "b.csv", "--json")
    assert code == 0
    assert "NaN" not in out and "Infinity" not in out
    scores = _scores(json.loads(out))
    assert scores["lumbar_fz"]["sprague_geers"]["M"] == pytest.approx(0.1, abs=1e-3)
    # two constants, the test twice the reference: same shape and phase, 100 % magnitude error
    stroke = scores["seat_stroke"]
    assert stroke["sprague_geers"]["M"] == pytest.approx(1.0) and stroke["sprague_geers"]["P"] == 0.0
    iso = stroke["iso18571"]
    assert (iso["EP"], iso["EM"], iso["ES"]) == (1.0, 0.0, 1.0)
    assert iso["Z"] == 0.0 and iso["R"] == pytest.approx(0.4) and iso["grade"] == "poor"


def test_compare_report_folder(tmp_path, capsys):
    out = tmp_path / "rep"
    code, stdout, _ = run(capsys, "compare", BAGS / "nbdl-15g-1635", BAGS / "nbdl-15g-1641",
                          "--channel", "head_ax", "--channel", "head_az", "--report", out)
    assert code == 0 and "head_ax" in stdout
    report = json.loads((out / "report.json").read_text())
    assert [c["channel"] for c in report["comparison"]["channels"]] == ["head_ax", "head_az"]
    html = (out / "report.html").read_text()
    assert html.count('src="data:image/png;base64,') >= 4
    # no test events in these bags: rated as given, and the report says so
    assert report["comparison"]["alignment"]["method"] == "none"
    assert "not aligned (rated on their own time axes)" in html and "not aligned" in stdout
    # the folder exists now: a second run must refuse, and leave it as it was
    before = sorted(p.name for p in out.iterdir())
    code, _, err = run(capsys, "compare", BAGS / "nbdl-15g-1635", BAGS / "nbdl-15g-1641",
                       "--report", out)
    _one_line(code, err)
    assert sorted(p.name for p in out.iterdir()) == before


FS_ANALYTIC = 10_000.0


def _cli_scores(capsys, tmp_path: Path, reference: np.ndarray, test: np.ndarray,
                *extra: str) -> dict:
    """`rigtwin compare` on two CSV files holding ``reference`` and ``test`` as lumbar_fz."""
    paths = []
    for name, values in (("ref", reference), ("test", test)):
        path = tmp_path / f"{name}.csv"
        write_channel_csv(path, ChannelSet(FS_ANALYTIC, 0.0, {"lumbar_fz": values}))
        paths.append(path)
    code, out, err = run(capsys, "compare", *paths, "--json", *extra)
    assert code == 0, err
    return json.loads(out)


def _pulse(shift_s: float = 0.0) -> np.ndarray:
    t = np.arange(3000) / FS_ANALYTIC
    return 6000.0 * np.exp(-0.5 * ((t - 0.15 - shift_s) / 0.012) ** 2)


@pytest.mark.parametrize(("case", "factor", "shift_s"), [
    ("scaled", 1.3, 0.0), ("inverted", -1.0, 0.0), ("shifted", 1.0, 0.006)])
def test_sprague_geers_and_russell_through_the_cli_match_their_analytic_answers(
        tmp_path, capsys, case, factor, shift_s):
    """REFERENCE §6 definitions on a Gaussian pulse m (sigma 12 ms) and c = k m or m(t - tau):
    S&G M = k - 1 (|k| - 1 in energy), P = 0 (scaled), 1 (inverted), arccos(exp(-tau²/4σ²))/π
    (shifted; the pulse lies well inside the record); Russell with the same P."""
    m, c = _pulse(), factor * _pulse(shift_s)
    result = _cli_scores(capsys, tmp_path, m, c)
    assert result["alignment"] == {"method": "none", "lag_s": 0.0, "channel": None, "event": None}
    entry = result["channels"][0]
    k = abs(factor)
    phase = {"scaled": 0.0, "inverted": 1.0,
             "shifted": np.arccos(np.exp(-shift_s**2 / (4 * 0.012**2))) / np.pi}[case]
    sg_m = k - 1.0
    relative = (k**2 - 1.0) / k
    ru_m = np.sign(relative) * np.log10(1.0 + abs(relative))
    expected = {"sprague_geers": (sg_m, phase, np.hypot(sg_m, phase)),
                "russell": (ru_m, phase, np.sqrt(np.pi / 4 * (ru_m**2 + phase**2)))}
    for metric, (mm, pp, cc) in expected.items():
        got = entry[metric]
        assert (got["M"], got["P"], got["C"]) == pytest.approx((mm, pp, cc), abs=1e-3), metric
    # asked for, a threshold alignment takes a shift out again and leaves an inverted copy be
    (tmp_path / "aligned").mkdir()
    aligned = _cli_scores(capsys, tmp_path / "aligned", m, c, "--align", "threshold")
    assert aligned["alignment"]["lag_s"] == pytest.approx(shift_s, abs=1e-4)
    assert aligned["channels"][0]["sprague_geers"]["P"] == pytest.approx(
        1.0 if case == "inverted" else 0.0, abs=1e-3)


def test_align_events_is_refused_without_events(tmp_path, capsys):
    paths = []
    for name in ("a", "b"):
        paths.append(tmp_path / f"{name}.csv")
        write_channel_csv(paths[-1], ChannelSet(FS_ANALYTIC, 0.0, {"lumbar_fz": _pulse()}))
    _one_line(*run(capsys, "compare", *paths, "--align", "events")[::2], "impact")


def test_command_line_offers_the_alignments_of_the_core():
    from rig_nodes.cli.verbs.compare import ALIGNMENTS as CLI_ALIGNMENTS
    from rig_nodes.core.compare.sets import ALIGNMENTS

    assert CLI_ALIGNMENTS == ALIGNMENTS


def test_the_comparators_warm_up_leaves_no_trace_in_later_scores():
    """A comparator loads the scores' kernels before it announces itself; a comparison after
    it scores as one in a fresh process would (the same numbers)."""
    from rig_nodes.core.compare.sets import warm_up

    fs = 12500.0
    t = np.arange(2000) / fs

    def sides():
        return (ChannelSet(fs, -0.05, {"lumbar_fz": 1000.0 * np.sin(40.0 * t)}),
                ChannelSet(fs, -0.05, {"lumbar_fz": 1000.0 * np.sin(40.0 * t + 0.1)}))

    before = compare_sets(*sides()).channel_scores()
    assert warm_up() is None
    assert compare_sets(*sides()).channel_scores() == before
