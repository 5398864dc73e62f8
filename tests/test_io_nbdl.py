"""NBDL 15 g frontal sled CSVs (real data in tests/data)."""
from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from msgs_py.catalogue import G0
from rig_nodes.core.io import NbdlFormatError, load_nbdl, read_nbdl_csv


@pytest.fixture(scope="session")
def nbdl_folder(real_data) -> Path:
    return real_data / "nbdl_15g_frontal_sled"

SUBJECTS = ["1635", "1636", "1637", "1638", "1639", "1641", "1644"]
CHANNELS = ["head_ax", "head_az", "head_ry_accel", "head_x_disp", "head_z_disp", "head_ry",
            "t1_ax", "t1_az"]


@pytest.fixture(scope="module")
def subjects(nbdl_folder):
    return load_nbdl(nbdl_folder)


def test_subjects_time_base_and_channels(subjects):
    assert list(subjects) == SUBJECTS
    for chset in subjects.values():
        assert chset.fs == 2000.0 and chset.t0 == 0.0 and chset.n_samples == 599
        assert list(chset.channels) == CHANNELS
        assert chset.time[-1] == pytest.approx(0.299, abs=1e-15)
        assert chset.units == {"head_ax": "m/s^2", "head_az": "m/s^2",
                               "head_ry_accel": "rad/s^2", "head_x_disp": "m",
                               "head_z_disp": "m", "head_ry": "rad", "t1_ax": "m/s^2",
                               "t1_az": "m/s^2"}


def test_known_values_are_converted_to_si(subjects):
    # Rows copied from the files: HeadXAccel "0.5,-0.055638,...", HeadXDisp last row
    # "299,331.0756355,...", HeadYRotDisp last row "299, 19.66522933, ...",
    # T1XAccel "23.5,...,23.5,6.5e-05" (subject 1644), HeadYRotAccel last row "299,153.64".
    assert subjects["1635"].channels["head_ax"][1] == -0.055638 * G0
    assert subjects["1635"].channels["head_x_disp"][598] == 331.0756355 * 1e-3
    assert subjects["1635"].channels["head_ry"][598] == pytest.approx(
        np.deg2rad(19.66522933), rel=1e-15)
    assert subjects["1644"].channels["t1_ax"][47] == 6.5e-05 * G0
    assert subjects["1635"].channels["head_ry_accel"][598] == 153.64


def test_head_x_acceleration_minimum_in_readme_range(subjects):
    # README: head X accel minimum -26 ... -38 g (the data reach -38.2 g for PID 1638).
    minima = [s.channels["head_ax"].min() / G0 for s in subjects.values()]
    assert all(-38.5 <= m <= -26.0 for m in minima), minima
    assert min(minima) < -38.0 and max(minima) > -26.5
    # Frontal deceleration: the head displaces forward, up to ~330 mm; rotation up to ~94 deg.
    assert max(s.channels["head_x_disp"].max() for s in subjects.values()) == pytest.approx(
        0.331, abs=0.001)
    assert 90 < np.rad2deg(max(s.channels["head_ry"].max() for s in subjects.values())) < 95


def test_single_file_keeps_file_units(nbdl_folder):
    raw = read_nbdl_csv(nbdl_folder / "NBDL_15gFrontal_HeadYRotDisp.csv")  # no BOM, ", " separated
    assert list(raw) == SUBJECTS
    assert raw["1635"].units == {"HeadYRotDisp": "deg"}
    assert raw["1635"].channels["HeadYRotDisp"][598] == 19.66522933
    bom = read_nbdl_csv(nbdl_folder / "NBDL_15gFrontal_HeadXAccel.csv")
    assert bom["1635"].channels["HeadXAccel"][1] == -0.055638


def _copy(nbdl_folder, tmp_path, name="NBDL_15gFrontal_HeadXAccel.csv") -> Path:
    target = tmp_path / name
    shutil.copy(nbdl_folder / name, target)
    return target


def _replace_line(path: Path, lineno: int, text: str) -> None:
    lines = path.read_text(encoding="utf-8-sig").splitlines()
    lines[lineno - 1] = text
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


def test_non_uniform_and_mismatched_times_are_rejected(nbdl_folder, tmp_path):
    path = _copy(nbdl_folder, tmp_path)
    _replace_line(path, 300, ",".join(["148.9", "1.0"] * 7))
    with pytest.raises(NbdlFormatError, match=r"line 300: non-uniform sampling"):
        read_nbdl_csv(path)
    _replace_line(path, 300, ",".join(["149", "1.0"] * 6 + ["149.5", "1.0"]))
    with pytest.raises(NbdlFormatError, match=r"line 300: subjects' time columns differ"):
        read_nbdl_csv(path)


def test_bad_header_and_name(nbdl_folder, tmp_path):
    path = _copy(nbdl_folder, tmp_path)
    _replace_line(path, 1, "PID 1635,,Subject 2,,PID 1637,,PID 1638,,PID 1639,,PID 1641,,PID 1644,")
    with pytest.raises(NbdlFormatError, match=r"line 1, field 3: expected 'PID nnnn'"):
        read_nbdl_csv(path)
    other = tmp_path / "volunteers.csv"
    other.write_text("PID 1,\n0,0\n")
    with pytest.raises(NbdlFormatError, match="not an NBDL file name"):
        read_nbdl_csv(other)
    with pytest.raises(NbdlFormatError, match="not a folder"):
        load_nbdl(tmp_path / "missing")


def test_partial_folder_and_time_base_conflict(nbdl_folder, tmp_path):
    _copy(nbdl_folder, tmp_path, "NBDL_15gFrontal_HeadZAccel.csv")
    partial = load_nbdl(tmp_path)
    assert list(partial["1641"].channels) == ["head_az"]
    odd = _copy(nbdl_folder, tmp_path, "NBDL_15gFrontal_T1XAccel_fromMAT.csv")
    lines = odd.read_text().splitlines()
    odd.write_text("\n".join(lines[:-1]) + "\n")  # one sample short
    with pytest.raises(NbdlFormatError, match=r"T1XAccel_fromMAT.csv: subject 1635 has time base"):
        load_nbdl(tmp_path)
