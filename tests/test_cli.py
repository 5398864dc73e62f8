"""The rigtwin command line: outputs of the offline commands and one-line errors on bad input."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from msgs_py.bags import read_bag
from msgs_py.catalogue import CATALOGUE, DROP_RIG_CHANNELS
from rig_nodes.cli.main import main
from rig_nodes.core.cfc import cfc_filter
from rig_nodes.core.io.csv_io import read_channel_csv


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def assert_one_line_error(code: int, err: str, *words: str) -> None:
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    for w in words:
        assert w in lines[0], lines[0]


@pytest.fixture(scope="module")
def sim_csv(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("sim") / "run"
    assert main(["simulate", "drop-3m05", "--format", "csv", "--out", str(out)]) == 0
    return out


@pytest.mark.parametrize("name, override, where", [
    ("drop-3m05", "elements.lumbar.stiffness_npm=1e13", "in the settling"),  # ω h far above 2
    ("drop-3m05-articulated", "joints.lumbar.stiffness_npm=1e13", "ms: a stiffness")])
def test_a_diverged_run_is_one_line_naming_it_and_writes_nothing(tmp_path, capsys, name,
                                                                 override, where):
    code, _, err = run(capsys, "simulate", name, "--set", override, "--out", tmp_path / "out")
    assert_one_line_error(code, err, "the solution diverged", where, "record.substeps 2")
    assert not (tmp_path / "out").exists()


def test_channels_lists_the_catalogue(capsys):
    code, out, _ = run(capsys, "channels")
    assert code == 0
    for cid in CATALOGUE:
        assert cid in out
    assert "specific force" in out and "compression" in out


def test_simulate_csv_writes_raw_channels_and_report(sim_csv):
    chset = read_channel_csv(sim_csv / "channels.csv")
    assert set(chset.channels) == set(DROP_RIG_CHANNELS)
    assert chset.fs == 12500.0
    report = json.loads((sim_csv / "report.json").read_text())
    names = {c["name"] for c in report["criteria"]}
    assert "lumbar_compression_peak" in names and "dri" in names
    assert report["drop_figures"]["lumbar_peak_n"] > 0


def test_simulate_mcap_bag_opens_with_rosbags(tmp_path, capsys):
    code, out, _ = run(capsys, "simulate", "drop-3m05", "--out", tmp_path / "m",
                       "--set", "base.height_m=2.0")
    assert code == 0
    bag = read_bag(tmp_path / "m" / "drop-3m05")
    assert set(bag.raw.channels) == set(DROP_RIG_CHANNELS)
    assert bag.criteria_final and bag.events["release"] == pytest.approx(
        -np.sqrt(2 * 2.0 / 9.80665), rel=1e-6)


def test_filter_matches_the_core(sim_csv, tmp_path, capsys):
    out = tmp_path / "f.csv"
    code, _, _ = run(capsys, "filter", "--cfc", "60", sim_csv / "channels.csv", out)
    assert code == 0
    raw = read_channel_csv(sim_csv / "channels.csv")
    filt = read_channel_csv(out)
    np.testing.assert_array_equal(filt.channels["lumbar_fz"],
                                  cfc_filter(raw.channels["lumbar_fz"], raw.fs, 60))


def test_criteria_json(sim_csv, capsys):
    code, out, _ = run(capsys, "criteria", sim_csv / "channels.csv", "--json", "--cfc", "180")
    assert code == 0
    payload = json.loads(out)
    crit = {c["name"]: c for c in payload["criteria"]}
    assert set(crit["dri"]) == {"name", "value", "unit", "limit", "pass", "time_s", "verdict",
                                "cfc"}
    assert {c["cfc"] for c in payload["criteria"]} == {180}
    assert payload["complete"] is True and payload["verdict"] in ("pass", "fail")
    assert crit["lumbar_compression_peak"]["unit"] == "N"
    assert crit["lumbar_compression_peak"]["limit"] == 6672.0
    assert crit["dri"]["limit"] == 18.0


def test_criteria_state_the_class_their_standard_names(sim_csv, capsys):
    """By default each criterion reads the raw channels at its own class; --as-filtered takes
    them as they are and states no class."""
    raw = read_channel_csv(sim_csv / "channels.csv")
    code, out, _ = run(capsys, "criteria", sim_csv / "channels.csv", "--json")
    assert code == 0
    crit = {c["name"]: c for c in json.loads(out)["criteria"]}
    assert (crit["lumbar_compression_peak"]["cfc"], crit["hic15"]["cfc"],
            crit["chest_az_3ms"]["cfc"], crit["dri"]["cfc"]) == (600, 1000, 180, 180)
    assert crit["lumbar_compression_peak"]["value"] == pytest.approx(
        cfc_filter(raw.channels["lumbar_fz"], raw.fs, 600).max(), rel=1e-12)
    code, out, _ = run(capsys, "criteria", sim_csv / "channels.csv", "--json", "--as-filtered")
    assert code == 0
    crit = {c["name"]: c for c in json.loads(out)["criteria"]}
    assert crit["lumbar_compression_peak"]["cfc"] is None
    assert crit["lumbar_compression_peak"]["value"] == raw.channels["lumbar_fz"].max()
    code, out, _ = run(capsys, "criteria", sim_csv / "channels.csv")
    assert code == 0 and "CFC" in out.splitlines()[0]
    code, _, err = run(capsys, "criteria", sim_csv / "channels.csv", "--as-filtered", "--cfc", "60")
    assert code == 2 and "exclude each other" in err


def test_channels_state_each_class_and_who_names_it(capsys):
    code, out, _ = run(capsys, "channels")
    assert code == 0
    lines = out.splitlines()
    lumbar = next(k for k, line in enumerate(lines) if line.startswith("lumbar_fz "))
    assert " 600 " in lines[lumbar] and "14 CFR 2x.562" in lines[lumbar + 1]
    assert any(line.startswith("hic15") and "1000" in line for line in lines)


def _write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


@pytest.mark.parametrize("content,words", [
    ("", ["empty"]),
    ("time_s,lumbar_fz\n0,1\n0.0001,nan\n0.0002,3\n", ["line 3"]),
    ("time_s,lumbar_fz\n0,1\n0.0002,2\n0.0001,3\n", ["line 4"]),
    ("time_s,warp_drive\n0,1\n0.0001,2\n", ["warp_drive"]),
    ("time_s,lumbar_fz\n0,1\n0.0001,abc\n", ["line 3"]),
])
def test_criteria_rejects_bad_csv(tmp_path, capsys, content, words):
    code, _, err = run(capsys, "criteria", _write(tmp_path / "bad.csv", content))
    assert_one_line_error(code, err, *words)


def test_filter_bad_input_writes_nothing(tmp_path, capsys):
    bad = _write(tmp_path / "bad.csv", "time_s,lumbar_fz\n0,1\n0.0001,inf\n")
    out = tmp_path / "out.csv"
    code, _, err = run(capsys, "filter", "--cfc", "180", bad, out)
    assert_one_line_error(code, err)
    assert not out.exists()


def test_missing_file(tmp_path, capsys):
    code, _, err = run(capsys, "criteria", tmp_path / "nope.csv")
    assert_one_line_error(code, err, "nope.csv")


@pytest.mark.parametrize("override,key", [
    ("bodies.pelvis.mass_kg=-74", "bodies.pelvis.mass_kg"),
    ("no.such.key=1", "no.such.key"),
    ("elements.seat_ea.densification_onset_m=0", "elements.seat_ea.densification_onset_m"),
    ("base.height_m=tall", "base.height_m"),
])
def test_simulate_rejects_bad_override(tmp_path, capsys, override, key):
    code, _, err = run(capsys, "simulate", "drop-3m05", "--set", override, "--out", tmp_path / "o")
    assert_one_line_error(code, err, key)
    assert not (tmp_path / "o").exists()


def test_simulate_refuses_to_overwrite(tmp_path, capsys):
    existing = tmp_path / "mine"
    existing.mkdir()
    (existing / "keep.txt").write_text("precious")
    code, _, err = run(capsys, "simulate", "drop-3m05", "--out", existing)
    assert_one_line_error(code, err)
    assert (existing / "keep.txt").read_text() == "precious"


def test_bad_option_is_one_line(capsys):
    code, _, err = run(capsys, "filter", "--cfc", "123", "a.csv", "b.csv")
    assert_one_line_error(code, err, "--cfc")


def test_no_traceback_from_the_real_entry_point(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "rig_nodes.cli", "criteria",
                           str(tmp_path / "missing.csv")], capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr


@pytest.mark.parametrize("bug", [ValueError("operands could not be broadcast"), KeyError("seat_pz"),
                                 IndexError("index 3 is out of bounds")])
def test_a_bug_reads_as_a_bug_not_as_bad_input(monkeypatch, capsys, bug):
    """An exception from rigtwin's own code (here planted in the criteria verb) is not the
    user's mistake: traceback, a line saying it is an internal error, exit 1, never exit 2."""
    from rig_nodes.cli.verbs import criteria

    def broken(args):
        raise bug

    monkeypatch.setattr(criteria, "run", broken)
    code, _, err = run(capsys, "criteria", "any.csv")
    assert code == 1
    assert "Traceback" in err and type(bug).__name__ in err
    assert err.strip().splitlines()[-1].startswith("rigtwin: internal error")
    assert "bad input" not in err


def test_every_user_error_class_is_an_input_error():
    """The errors the verbs raise for a user's scenario, spec, file or option all mark
    themselves as input (exit 2); UnknownChannelError stays a KeyError for its callers."""
    from msgs_py.bags import BagError
    from msgs_py.errors import InputError, UnknownChannelError
    from rig_nodes.cli.main import UsageError
    from rig_nodes.core.design.spec import SpecError
    from rig_nodes.core.io.csv_io import CsvFormatError
    from rig_nodes.core.io.isomme import IsoMmeError
    from sim_nodes.solver import ScenarioError

    for cls in (BagError, UsageError, SpecError, CsvFormatError, IsoMmeError, ScenarioError,
                UnknownChannelError):
        assert issubclass(cls, InputError), cls
    assert issubclass(UnknownChannelError, KeyError)
    assert str(UnknownChannelError("unknown channel 'x'")) == "unknown channel 'x'"


def test_simulate_says_when_the_settling_ends_still_moving(tmp_path, capsys):
    # the seated dummy is static after ~0.49 s under the belts' pretension; cut at 0.1 s its
    # record starts from a pose still moving, which the run says (and report.json keeps)
    code, _, err = run(capsys, "simulate", "drop-3m05-articulated", "--format", "csv",
                       "--set", "record.settle_s=0.1", "--out", tmp_path / "short")
    assert code == 0 and "still moving after record.settle_s = 0.1 s" in err
    report = json.loads((tmp_path / "short" / "report.json").read_text())
    assert report["settling"]["static"] is False
    assert report["settling"]["s"] == pytest.approx(0.1, rel=1e-3)
    code, _, err = run(capsys, "simulate", "drop-3m05-articulated", "--format", "csv",
                       "--out", tmp_path / "shipped")
    assert code == 0 and "warning" not in err
    report = json.loads((tmp_path / "shipped" / "report.json").read_text())
    assert report["settling"]["static"] is True and 0.3 < report["settling"]["s"] < 1.0
