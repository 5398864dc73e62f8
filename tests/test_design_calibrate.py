"""Calibration: a synthetic round trip, the as-tested reference bag (EA load), identifiability
and one-line errors."""
from __future__ import annotations

import json

import pytest

from rig_nodes.cli.main import main
from rig_nodes.core.design.calibrate import Calibration, recorded_channels
from rig_nodes.core.design.evaluation import Evaluator
from rig_nodes.core.design.spec import Tie, parse_bound

SHORT = "record.duration_s=0.12"
DESIGN = ("elements.seat_ea.installation_factor=1.0",)
EA_TIE = (Tie("elements.seat_ea.peak_n", "elements.seat_ea.plateau_n"),)
AS_TESTED_EA_N = 12300.0  # 11 kN sizing x 1.12 (bags/README.md)


@pytest.fixture(scope="module")
def synthetic_recording(tmp_path_factory):
    """A 'recording' made by the model itself with the EA at 11.8 kN (CSV, raw channels)."""
    out = tmp_path_factory.mktemp("rec") / "run"
    assert main(["simulate", "drop-3m05", "--format", "csv", "--out", str(out), "--set", SHORT,
                 *[a for o in DESIGN for a in ("--set", o)], "--set", "elements.seat_ea.plateau_n=11800",
                 "--set", "elements.seat_ea.peak_n=12993.7"]) == 0
    return out / "channels.csv"


def test_round_trip_recovers_the_plateau_it_was_made_with(synthetic_recording):
    channels = ("seat_stroke", "seat_ea_fz")
    reference = recorded_channels(synthetic_recording, channels)
    evaluator = Evaluator("drop-3m05", DESIGN + (SHORT,), EA_TIE)
    cal = Calibration(evaluator, [parse_bound("elements.seat_ea.plateau_n=9000:15000")], reference,
                      channels)
    result = cal.run({"elements.seat_ea.plateau_n": 11000.0}, maxiter=4, popsize=5)
    (p,) = result.parameters
    assert p.value == pytest.approx(11800.0, rel=2e-3)
    assert result.error_best < 1e-5 < result.error_start
    assert p.ci_linear[0] <= p.value <= p.ci_linear[1]


def test_a_parameter_the_channels_do_not_see_is_not_identifiable(synthetic_recording):
    channels = ("seat_stroke",)
    reference = recorded_channels(synthetic_recording, channels)
    evaluator = Evaluator("drop-3m05", DESIGN + (SHORT, "elements.seat_ea.plateau_n=11800",
                                                 "elements.seat_ea.peak_n=12993.7"))
    # the head-neck spring barely touches the seat stroke
    cal = Calibration(evaluator, [parse_bound("elements.neck.damping_nspm=100:2000")], reference,
                      channels)
    result = cal.run({"elements.neck.damping_nspm": 500.0}, maxiter=0)
    assert not result.parameters[0].identifiable


def test_calibrate_recovers_the_as_tested_ea_load_from_the_reference_bag(tmp_path, capsys):
    out = tmp_path / "cal"
    code = main(["calibrate", "drop-3m05", "bags/drop-3m05-as-tested",
                 "--vary", "elements.seat_ea.plateau_n=9000:15000", "--set", "elements.seat_ea.installation_factor=1.0",
                 "--tie", "elements.seat_ea.peak_n=elements.seat_ea.plateau_n",
                 "--channels", "seat_stroke,seat_ea_fz", "--maxiter", "6", "--workers", "0",
                 "--out", str(out), "--json"])
    assert code == 0
    payload = json.loads(capsys.readouterr().out)
    (p,) = payload["parameters"]
    assert p["start"] == 11000.0
    assert p["value"] == pytest.approx(AS_TESTED_EA_N, rel=0.02)
    lo, hi = p["ci95_profile"]
    assert lo < p["value"] < hi
    assert p["identifiable"]
    assert payload["error"]["best"] < 0.1 * payload["error"]["start"]
    assert payload["scores"]["best"]["seat_stroke"]["iso18571_r"] > 0.9
    written = (out / "overrides.txt").read_text().split()
    assert written == payload["overrides"]
    assert (out / "channels.png").is_file()
    assert "elements.seat_ea.plateau_n" in (out / "summary.md").read_text()


@pytest.mark.parametrize("extra, words", [
    (["--vary", "elements.seat_ea.plateau_n=15000:9000"], ("below HIGH",)),
    (["--vary", "elements.seat_ea.no_such=1:2"], ("unknown key",)),
    (["--vary", "elements.seat_ea.plateau_n=1:2"], ("outside",)),
    (["--vary", "elements.seat_ea.plateau_n=9000:15000", "--channels", "no_channel"], ("no channel",)),
])
def test_calibrate_bad_input_is_one_line(tmp_path, capsys, extra, words):
    argv = ["calibrate", "drop-3m05", "bags/drop-3m05-as-tested", "--out", str(tmp_path / "o"),
            "--workers", "0"]
    if "--channels" not in extra:
        argv += ["--channels", "seat_stroke"]
    code = main(argv + extra)
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    for w in words:
        assert w in err, err
    assert not (tmp_path / "o").exists()
