"""``rigtwin simulate`` on the VDT: its channels, the known-answer contract paths, repeats."""
from __future__ import annotations

import json

import numpy as np
import pytest

from msgs_py.bags import read_bag
from msgs_py.catalogue import G0, VDT_CHANNELS
from rig_nodes.cli.main import main
from rig_nodes.core.io.csv_io import read_channel_csv


def test_vdt_bag_holds_the_vdt_channels(tmp_path, capsys):
    assert main(["simulate", "vdt-12g", "--out", str(tmp_path / "v")]) == 0
    bag = read_bag(tmp_path / "v" / "vdt-12g")
    assert set(VDT_CHANNELS) <= set(bag.raw.channels)
    assert bag.criteria_final
    assert bag.raw.channels["carriage_az"].max() == pytest.approx(12.0 * G0, rel=1e-6)


def test_contract_paths_of_the_two_mass_linear_form(tmp_path, capsys):
    out = tmp_path / "c"
    assert main(["simulate", "vdt-10g", "--format", "csv", "--out", str(out),
                 "--set", "occupant.form=two-mass", "--set", "occupant.pelvis_kg=25",
                 "--set", "occupant.upper_kg=30", "--set", "occupant.spine.stiffness_npm=1e5",
                 "--set", "occupant.spine.damping_nspm=900", "--set", "cushion.form=linear",
                 "--set", "cushion.stiffness_npm=2e5", "--set", "cushion.damping_nspm=500",
                 "--set", "pulse.peak_g=8", "--set", "pulse.duration_s=0.12"]) == 0
    chset = read_channel_csv(out / "channels.csv")
    assert chset.channels["carriage_az"].max() == pytest.approx(8.0 * G0, rel=1e-6)
    assert chset.channels["lumbar_fz"].max() > 1000.0
    assert "head_az" not in chset.channels  # the two-mass form has no head


def test_repeats_write_each_repeat_and_their_average(tmp_path, capsys):
    out = tmp_path / "r"
    assert main(["simulate", "vdt-10g", "--repeats", "3", "--seed", "4", "--format", "csv",
                 "--out", str(out)]) == 0
    report = json.loads((out / "report.json").read_text())
    peaks = [r["pulse_peak_g"] for r in report["repeats"]]
    assert len(set(peaks)) == 3 and all(8.5 < p < 11.5 for p in peaks)
    sets = [read_channel_csv(out / f"repeat-{k}" / "channels.csv") for k in (1, 2, 3)]
    mean = read_channel_csv(out / "average" / "channels.csv")
    expected = np.mean([s.channels["lumbar_fz"] for s in sets], axis=0)
    np.testing.assert_allclose(mean.channels["lumbar_fz"], expected, rtol=1e-9, atol=1e-6)
    assert not np.array_equal(sets[0].channels["lumbar_fz"], sets[1].channels["lumbar_fz"])
    again = tmp_path / "r2"
    assert main(["simulate", "vdt-10g", "--repeats", "3", "--seed", "4", "--format", "csv",
                 "--out", str(again)]) == 0
    assert json.loads((again / "report.json").read_text())["repeats"] == report["repeats"]


def test_repeats_need_a_scatter_section(tmp_path, capsys):
    assert main(["simulate", "drop-3m05", "--repeats", "2", "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "repeats" in err[0]
    assert not (tmp_path / "x").exists()
