"""Channel CSV reader/writer and the atomic output helpers."""
from __future__ import annotations

import os

import numpy as np
import pytest

from msgs_py.catalogue import CATALOGUE
from msgs_py.channelset import ChannelSet
from rig_nodes.core.io import (
    CsvFormatError,
    OutputError,
    OutputExistsError,
    atomic_directory,
    atomic_write_bytes,
    atomic_write_text,
    ensure_new_output,
    read_channel_csv,
    snap_sample_rate,
    write_channel_csv,
)


def _random_set(n=12500, fs=12500.0, t0=-0.01, names=("seat_pan_az", "lumbar_fz", "extra")):
    rng = np.random.default_rng(7)
    # Wide dynamic range and awkward values: the round trip must be bit exact for all of them.
    channels = {name: rng.standard_normal(n) * 10.0 ** rng.integers(-12, 6, n) for name in names}
    channels[names[0]][:3] = [0.0, -0.0, 5e-324]
    return ChannelSet(fs, t0, channels)


def _write_text(tmp_path, text, name="in.csv"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8", newline="")
    return path


def _good_rows(n=5, fs=100.0):
    return [f"{k / fs!r},{k * 1.5!r},{-k!r}" for k in range(n)]


def test_round_trip_is_bit_exact(tmp_path):
    original = _random_set()
    path = tmp_path / "run.csv"
    write_channel_csv(path, original)
    back = read_channel_csv(path)
    assert back.fs == 12500.0
    assert back.t0 == original.t0
    assert list(back.channels) == list(original.channels)
    for name, values in original.channels.items():
        assert np.array_equal(back.channels[name].view(np.int64), values.view(np.int64)), name
    # Catalogue channels get their catalogue unit; unknown channels have none.
    assert back.units == {"seat_pan_az": CATALOGUE["seat_pan_az"].unit,
                          "lumbar_fz": CATALOGUE["lumbar_fz"].unit}
    assert np.array_equal(back.time, original.time)


def test_header_and_first_row_format(tmp_path):
    chset = ChannelSet(1000.0, 0.0, {"a": np.array([0.1, 0.2, 0.3]), "b": np.ones(3)})
    path = tmp_path / "x.csv"
    write_channel_csv(path, chset)
    lines = path.read_text().splitlines()
    assert lines == ["time_s,a,b", "0.0,0.1,1.0", "0.001,0.2,1.0", "0.002,0.3,1.0"]


@pytest.mark.parametrize("fs", [12500.0, 10000.0, 2000.0, 1.0e6, 12.0])
def test_sample_rate_is_snapped_to_an_integer(tmp_path, fs):
    # Times typed the way a spreadsheet would produce them: rounded to 12 significant digits.
    rows = [f"{k / fs:.12g},{k}" for k in range(1000)]
    path = _write_text(tmp_path, "\n".join(["time_s,x", *rows]) + "\n")
    assert read_channel_csv(path).fs == fs


def test_non_integer_rate_is_kept():
    assert snap_sample_rate(2000.0 / 3.0) == 2000.0 / 3.0
    assert snap_sample_rate(12499.999999999998) == 12500.0


def test_bom_and_crlf_are_tolerated(tmp_path):
    text = "\ufefftime_s,a\r\n0,1\r\n0.5,2\r\n1,3\r\n"
    back = read_channel_csv(_write_text(tmp_path, text))
    assert back.fs == 2.0 and back.t0 == 0.0
    assert back.channels["a"].tolist() == [1.0, 2.0, 3.0]


def test_uniformity_tolerance(tmp_path):
    fs = 1000.0
    k = np.arange(200)
    small = k / fs
    small[50] += 1e-4 / fs  # a tenth of the tolerance: accepted
    rows = [f"{t!r},{i}" for i, t in enumerate(small.tolist())]
    assert read_channel_csv(_write_text(tmp_path, "\n".join(["time_s,x", *rows]))).fs == fs
    big = k / fs
    big[50] += 2e-2 / fs
    rows = [f"{t!r},{i}" for i, t in enumerate(big.tolist())]
    with pytest.raises(CsvFormatError, match=r"line 52: non-uniform sampling"):
        read_channel_csv(_write_text(tmp_path, "\n".join(["time_s,x", *rows]), "b.csv"))
    # A dropped sample in a long record is located at the gap (times 49 -> 51 ms).
    dropped = np.delete(k / fs, 50)
    rows = [f"{t!r},1" for t in dropped.tolist()]
    with pytest.raises(CsvFormatError, match=r"line 5[12]: non-uniform sampling"):
        read_channel_csv(_write_text(tmp_path, "\n".join(["time_s,x", *rows]), "c.csv"))


@pytest.mark.parametrize(("text", "message"), [
    ("", r"empty file"),
    ("\n\n", r"empty file"),
    ("0,1\n1,2\n2,3\n", r"line 1: header must start with 'time_s', got '0'"),
    ("t,a\n0,1\n1,2\n", r"line 1: header must start with 'time_s', got 't'"),
    ("time_s\n0\n1\n", r"line 1: no channel columns"),
    ("time_s,a,a\n0,1,1\n1,2,2\n", r"line 1: duplicate column 'a'"),
    ("time_s,a,\n0,1,1\n1,2,2\n", r"line 1: column 3 has an empty name"),
    ("time_s,a,b\n0,1,2\n1,2\n2,3,4\n", r"line 3: expected 3 fields, got 2"),
    ("time_s,a,b\n0,1,2\n1,2,x7\n2,3,4\n", r"line 3, column 'b': not a number: 'x7'"),
    ("time_s,a,b\n0,1,2\n1,nan,3\n2,3,4\n", r"line 3, column 'a': non-finite value nan"),
    ("time_s,a,b\n0,1,2\n1,2,3\n2,3,-inf\n", r"line 4, column 'b': non-finite value -inf"),
    ("time_s,a\n0,1\n", r"needs at least 2 samples, got 1"),
    ("time_s,a\n", r"needs at least 2 samples, got 0"),
    ("time_s,a\n0,1\n1,2\n0.5,3\n", r"line 4: time 0.5 does not increase \(previous 1.0\)"),
    ("time_s,a\n0,1\n1,2\n1,3\n", r"line 4: time 1.0 does not increase"),
    ("time_s,a\n0,1\n1,2\n2,3\n3.5,4\n4,5\n5,6\n",
     r"line 5: non-uniform sampling, time 3.5 is 0.5 sample intervals off"),
    ("time_s,a\n0,1\n\n1,2\n", r"line 3: empty line"),
    ("time_s,a\n0,1\n  \n1,2\n2,3\n", r"line 3: empty line"),
])
def test_malformed_files_are_rejected_with_one_line(tmp_path, text, message):
    path = _write_text(tmp_path, text)
    with pytest.raises(CsvFormatError, match=message) as info:
        read_channel_csv(path)
    assert "\n" not in str(info.value)
    assert str(path) in str(info.value)


def test_missing_file(tmp_path):
    with pytest.raises(CsvFormatError, match="no such file"):
        read_channel_csv(tmp_path / "nope.csv")


def test_unknown_channel_is_named(tmp_path):
    path = _write_text(tmp_path, "\n".join(["time_s,seat_pan_az,pelvis_gz", *_good_rows()]))
    with pytest.raises(CsvFormatError, match=r"unknown channel 'pelvis_gz'"):
        read_channel_csv(path, known_channels=CATALOGUE)
    ok = _write_text(tmp_path, "\n".join(["time_s,seat_pan_az,pelvis_az", *_good_rows()]), "ok.csv")
    assert list(read_channel_csv(ok, known_channels=CATALOGUE).channels) == ["seat_pan_az",
                                                                              "pelvis_az"]


def test_write_refuses_existing_file_unless_asked(tmp_path):
    path = tmp_path / "out.csv"
    path.write_text("precious")
    chset = ChannelSet(10.0, 0.0, {"a": np.arange(3.0)})
    with pytest.raises(OutputExistsError, match=r"refusing to overwrite existing .*out.csv"):
        write_channel_csv(path, chset)
    assert path.read_text() == "precious"
    write_channel_csv(path, chset, overwrite=True)
    assert read_channel_csv(path).channels["a"].tolist() == [0.0, 1.0, 2.0]
    assert sorted(os.listdir(tmp_path)) == ["out.csv"]


@pytest.mark.parametrize(("chset", "message"), [
    (ChannelSet(10.0, 0.0, {"a": np.array([0.0, np.nan, 1.0])}),
     r"channel 'a' has a non-finite value at sample 1"),
    (ChannelSet(10.0, 0.0, {"a,b": np.arange(3.0)}), r"cannot be a CSV column"),
    (ChannelSet(10.0, 0.0, {"time_s": np.arange(3.0)}), r"cannot be a CSV column"),
    (ChannelSet(10.0, 0.0, {"a": np.arange(1.0)}), r"at least 2 samples"),
    (ChannelSet(10.0, 0.0, {}), r"no channels"),
])
def test_unwritable_sets_leave_nothing(tmp_path, chset, message):
    with pytest.raises(ValueError, match=message):
        write_channel_csv(tmp_path / "out.csv", chset)
    assert os.listdir(tmp_path) == []


# --- atomic helpers ---------------------------------------------------------------------------

def test_atomic_write_replaces_and_cleans_up(tmp_path):
    path = tmp_path / "f.txt"
    atomic_write_text(path, "one")
    atomic_write_text(path, "two\n")
    assert path.read_text() == "two\n"
    with pytest.raises(TypeError):
        atomic_write_bytes(path, "not bytes")  # type: ignore[arg-type]
    assert path.read_text() == "two\n"
    assert os.listdir(tmp_path) == ["f.txt"]
    mode = path.stat().st_mode & 0o777
    assert mode & 0o044, "a report must be readable by others like any file the user makes"


def test_atomic_write_no_clobber(tmp_path):
    path = tmp_path / "f.bin"
    path.write_bytes(b"old")
    with pytest.raises(OutputExistsError, match="refusing to overwrite existing"):
        atomic_write_bytes(path, b"new", overwrite=False)
    assert path.read_bytes() == b"old"
    atomic_write_bytes(tmp_path / "g.bin", b"new", overwrite=False)
    assert (tmp_path / "g.bin").read_bytes() == b"new"
    assert sorted(os.listdir(tmp_path)) == ["f.bin", "g.bin"]


def test_missing_output_folder_is_a_one_line_error(tmp_path):
    with pytest.raises(OutputError, match="output folder does not exist"):
        atomic_write_text(tmp_path / "no" / "f.txt", "x")
    with pytest.raises(OutputError, match="output folder does not exist"), atomic_directory(tmp_path / "no" / "d"):
        pass


def test_ensure_new_output(tmp_path):
    ensure_new_output(tmp_path / "free")
    (tmp_path / "taken").mkdir()
    with pytest.raises(OutputExistsError):
        ensure_new_output(tmp_path / "taken")
    ensure_new_output(tmp_path / "taken", overwrite=True)


def test_atomic_directory_success_and_failure(tmp_path):
    final = tmp_path / "result"
    with atomic_directory(final) as work:
        assert work.parent == tmp_path and not final.exists()
        (work / "a.txt").write_text("a")
    assert (final / "a.txt").read_text() == "a"
    assert os.listdir(tmp_path) == ["result"]

    # A failing run never touches what the user already had, and leaves no temp folder.
    with pytest.raises(RuntimeError), atomic_directory(final, overwrite=True) as work:
        (work / "b.txt").write_text("b")
        raise RuntimeError("solver diverged")
    assert sorted(os.listdir(final)) == ["a.txt"]
    assert os.listdir(tmp_path) == ["result"]

    with pytest.raises(OutputExistsError), atomic_directory(final):
        pass
    with atomic_directory(final, overwrite=True) as work:
        (work / "c.txt").write_text("c")
    assert sorted(os.listdir(final)) == ["c.txt"]
    assert os.listdir(tmp_path) == ["result"]


def test_atomic_directory_refuses_output_created_meanwhile(tmp_path):
    final = tmp_path / "result"
    with pytest.raises(OutputExistsError), atomic_directory(final) as work:
        (work / "x").write_text("x")
        final.mkdir()
        (final / "theirs").write_text("theirs")
    assert os.listdir(final) == ["theirs"]
    assert os.listdir(tmp_path) == ["result"]
