"""ISO-MME reader/writer, on the real AK3T02SI channel file and on garbled copies of it."""
from __future__ import annotations

import os
import shutil
from pathlib import Path

import numpy as np
import pytest

from msgs_py.catalogue import CATALOGUE, G0
from msgs_py.channelset import ChannelSet
from rig_nodes.core.io import (
    IsoMmeError,
    OutputExistsError,
    read_isomme,
    read_isomme_channel,
    to_channelset,
    to_channelsets,
    write_isomme,
)


@pytest.fixture(scope="session")
def isomme_folder(real_data) -> Path:
    return real_data / "isomme_ak3t02si"

CODE = "24NECKUP00P2MOZP"


def _write_args(origins) -> tuple[dict, dict]:
    """write_isomme's codes and channel headers from a read test's channel origins."""
    return {n: o.code for n, o in origins.items()}, {n: o.header for n, o in origins.items()}


@pytest.fixture(scope="module")
def channel(isomme_folder):
    return read_isomme_channel(isomme_folder / "test.001")


def _copy_fixture(isomme_folder, tmp_path) -> Path:
    folder = tmp_path / "Channel"
    folder.mkdir()
    for name in ("test.001", "test.CHN"):
        shutil.copy(isomme_folder / name, folder / name)
    return folder


def _edit_line(path: Path, lineno: int, new: str | None) -> None:
    lines = path.read_text(encoding="ascii").splitlines(keepends=True)
    if new is None:
        del lines[lineno - 1]
    else:
        lines[lineno - 1] = new + "\n"
    path.write_text("".join(lines), encoding="ascii")


def test_fixture_channel_header_and_time_base(channel):
    assert channel.code == CODE
    assert channel.name == "Neck Upper Moment Z, IDN P1.5"
    assert channel.unit == "Nm"
    assert channel.fs == 10000.0
    assert channel.t0 == -0.1
    assert channel.values.size == 6000
    assert channel.number == 1
    assert channel.time[-1] == pytest.approx(0.4999, abs=1e-12)
    assert len(channel.header) == 33
    assert list(channel.header)[:3] == ["Channel code", "Laboratory channel code",
                                        "Customer channel code"]
    assert channel.header["Transducer natural frequency"] is None  # 28-character name
    assert channel.header["Channel frequency class"] is None
    assert channel.header["Reference channel name"] is None
    assert channel.header["Pre-filter type"] == "2000"
    assert channel.header["Channel amplitude class"] == "35"
    assert channel.header["Start offset interval"] == "-1.000000E-2"


def test_fixture_extremes_match_readme(channel):
    k_max, k_min = int(np.argmax(channel.values)), int(np.argmin(channel.values))
    assert channel.values[k_max] == pytest.approx(2.17, abs=0.005)
    assert channel.time[k_max] == pytest.approx(0.1417, abs=1e-9)
    assert channel.values[k_min] == pytest.approx(-1.54, abs=0.005)
    assert channel.time[k_min] == pytest.approx(0.0331, abs=1e-9)
    # ... and the header's own record of them.
    assert float(channel.header["First global maximum value"]) == channel.values[k_max]
    assert float(channel.header["First global minimum value"]) == channel.values[k_min]
    assert channel.values[0] == -6.774550e-4 and channel.values[-1] == 2.216970e-1


def test_read_test_from_channel_folder_and_chn(isomme_folder, channel):
    for entry in (isomme_folder, isomme_folder / "test.CHN"):
        test = read_isomme(entry, partial=True)
        assert test.name == "test"
        assert test.header == {}
        assert test.channel_list_header == {"Instrumentation standard": "SAEJ211, issued 1992",
                                            "Number of channels": "79"}
        assert len(test.channel_list) == 79
        assert test.channel_list[79] == CODE and test.channel_list[1] == "M0MBARLEMIUPACXP"
        # The file's own header is authoritative over the list.
        assert [c.code for c in test.channels] == [CODE]
        assert np.array_equal(test.channels[0].values, channel.values)
        assert any("lists channel 001 as M0MBARLEMIUPACXP" in w for w in test.warnings)
        assert any("78 of 79 listed channel files are missing" in w for w in test.warnings)


def test_fixture_round_trip_is_lossless(isomme_folder, tmp_path):
    test = read_isomme(isomme_folder, partial=True)
    chset, origins = to_channelset(test)
    assert list(chset.channels) == [CODE]  # not a catalogue channel: named by its code
    assert chset.units == {CODE: "Nm"} and origins[CODE].scale == 1.0
    codes, headers = _write_args(origins)
    out = write_isomme(tmp_path / "AK3T02SI", chset, codes, None, headers,
                       test_name="test", channel_list_header=test.channel_list_header)
    assert sorted(p.relative_to(out).as_posix() for p in out.rglob("*")) == [
        "Channel", "Channel/test.001", "Channel/test.chn", "test.mme"]
    again = read_isomme(out)
    assert again.warnings == ()
    assert again.channel_list == {1: CODE}
    assert again.channel_list_header == {"Instrumentation standard": "SAEJ211, issued 1992",
                                         "Number of channels": "1"}
    first, second = test.channels[0], again.channels[0]
    assert second.header == first.header
    assert list(second.header) == list(first.header)
    assert second.values.view(np.int64).tolist() == first.values.view(np.int64).tolist()
    assert (second.fs, second.t0, second.values.size) == (first.fs, first.t0, first.values.size)
    # Header lines come out 28-column padded, NOVALUE for missing values.
    text = (out / "Channel" / "test.001").read_text()
    assert "Reference channel name      :NOVALUE\n" in text
    assert "Transducer natural frequency:NOVALUE\n" in text
    # A second generation is byte-identical to the first.
    chset2, origins2 = to_channelset(again)
    codes2, headers2 = _write_args(origins2)
    out2 = write_isomme(tmp_path / "gen2", chset2, codes2, again.header, headers2,
                        test_name="test", channel_list_header=again.channel_list_header)
    for rel in ("test.mme", "Channel/test.chn", "Channel/test.001"):
        assert (out2 / rel).read_bytes() == (out / rel).read_bytes(), rel


def test_changed_data_updates_the_fields_that_describe_it(isomme_folder, tmp_path):
    test = read_isomme(isomme_folder, partial=True)
    chset, origins = to_channelset(test)
    codes, headers = _write_args(origins)
    doubled = ChannelSet(chset.fs, chset.t0, {CODE: 2.0 * chset.channels[CODE][::2]},
                         chset.units)
    doubled = ChannelSet(5000.0, chset.t0, doubled.channels, chset.units)
    out = write_isomme(tmp_path / "t", doubled, codes, None, headers)
    back = read_isomme(out).channels[0]
    assert back.fs == 5000.0 and back.values.size == 3000
    assert back.header["Number of samples"] == "3000"
    assert float(back.header["Sampling interval"]) == 2e-4
    assert float(back.header["First global maximum value"]) == back.values.max()
    assert float(back.header["First global minimum value"]) == back.values.min()
    k_max = int(np.argmax(back.values))
    assert float(back.header["Time of maximum value"]) == pytest.approx(-0.1 + k_max / 5000.0,
                                                                        abs=1e-12)
    assert abs(float(back.header["Time of maximum value"]) - 0.1417) < 0.001
    assert back.header["Name of the channel"] == "Neck Upper Moment Z, IDN P1.5"
    assert back.header["Channel amplitude class"] == "35"
    assert np.array_equal(back.values, doubled.channels[CODE])


def _synthetic_test(tmp_path) -> Path:
    fs, n = 12500.0, 250
    t = np.arange(n) / fs
    chset = ChannelSet(fs, -0.002, {
        "head": 30.0 * np.sin(2 * np.pi * 50 * t),  # g
        "lumbar": -5.5 * np.sin(2 * np.pi * 25 * t),  # kN
        "pelvis_disp": 12.0 * t,  # mm
        "rotation": 3.0 * t,  # deg
    }, {"head": "g", "lumbar": "kN", "pelvis_disp": "mm", "rotation": "deg"})
    codes = {"head": "11HEAD0000H2ACZA",  # catalogue head_az except for filter class
             "lumbar": "11LUSP0000H2FOZP", "pelvis_disp": "11PELV0000H2DSXP",
             "rotation": "11HEAD0000H2ANYP"}
    test_header = {"Data format edition number": "1.6", "Title": "Drop 7",
                   "Comments": "first line\nsecond line", "Laboratory name": "Prüflabor"}
    return write_isomme(tmp_path / "drop7", chset, codes, test_header)


def test_si_conversion_and_catalogue_names(tmp_path):
    test = read_isomme(_synthetic_test(tmp_path))
    assert test.header["Comments"] == "first line\nsecond line"
    assert test.header["Laboratory name"] == "Prüflabor"
    raw = {c.code: c for c in test.channels}
    chset, origins = to_channelset(test)
    assert list(chset.channels) == ["head_az", "lumbar_fz", "11PELV0000H2DSXP",
                                    "11HEAD0000H2ANYP"]
    assert chset.fs == 12500.0 and chset.t0 == -0.002
    assert np.array_equal(chset.channels["head_az"], raw["11HEAD0000H2ACZA"].values * G0)
    assert chset.units["head_az"] == CATALOGUE["head_az"].unit == "m/s^2"
    assert np.array_equal(chset.channels["lumbar_fz"], raw["11LUSP0000H2FOZP"].values * 1e3)
    assert chset.units["lumbar_fz"] == "N"
    assert np.array_equal(chset.channels["11PELV0000H2DSXP"],
                          raw["11PELV0000H2DSXP"].values * 1e-3)
    assert chset.units["11PELV0000H2DSXP"] == "m"
    assert np.array_equal(chset.channels["11HEAD0000H2ANYP"], raw["11HEAD0000H2ANYP"].values)
    assert chset.units["11HEAD0000H2ANYP"] == "deg"
    assert origins["head_az"].code == "11HEAD0000H2ACZA" and origins["head_az"].file_unit == "g"

    # The SI set written out and read back is bit-identical in SI, with SI unit fields.
    codes, headers = _write_args(origins)
    out = write_isomme(tmp_path / "si", chset, codes, test.header, headers)
    again = read_isomme(out)
    assert again.header == test.header
    si_again, _ = to_channelset(again)
    assert list(si_again.channels) == list(chset.channels)
    for name in chset.channels:
        assert np.array_equal(si_again.channels[name], chset.channels[name]), name
    assert {c.code: c.unit for c in again.channels}["11HEAD0000H2ACZA"] == "m/s**2"

    raw_set, raw_origins = to_channelset(test, si=False)
    assert raw_set.units["head_az"] == "g" and raw_origins["head_az"].scale == 1.0


def test_catalogue_unit_mismatch_is_refused(tmp_path):
    chset = ChannelSet(100.0, 0.0, {"x": np.arange(4.0)}, {"x": "deg"})
    test = read_isomme(write_isomme(tmp_path / "t", chset, {"x": "11HEAD0000H2ACZP"}))
    with pytest.raises(IsoMmeError, match=r"unit 'deg' cannot be converted to m/s\^2"):
        to_channelset(test)


def test_exact_code_wins_over_other_filter_class(tmp_path):
    chset = ChannelSet(100.0, 0.0, {"a": np.zeros(4), "b": np.ones(4)}, {"a": "g", "b": "g"})
    test = read_isomme(write_isomme(tmp_path / "t", chset,
                                    {"a": "11HEAD0000H2ACZA", "b": "11HEAD0000H2ACZP"}))
    sets, _ = to_channelsets(test)
    assert list(sets[0].channels) == ["11HEAD0000H2ACZA", "head_az"]
    assert np.all(sets[0].channels["head_az"] == G0)
    custom, _ = to_channelset(test, {"11HEAD0000H2ACZB": "head_filtered"})
    assert list(custom.channels) == ["head_filtered", "11HEAD0000H2ACZP"]


def test_channels_on_different_time_bases_are_grouped(tmp_path):
    out = tmp_path / "mixed"
    a = write_isomme(tmp_path / "a", ChannelSet(1000.0, 0.0, {"X": np.zeros(10)}),
                     {"X": "10SLED000000ACXP"})
    shutil.copytree(a, out)
    b = write_isomme(tmp_path / "b", ChannelSet(500.0, 0.0, {"Y": np.ones(5)}),
                     {"Y": "10SLED000000ACYP"})
    shutil.copy(b / "Channel" / "b.001", out / "Channel" / "a.002")
    (out / "a.mme").rename(out / "mixed.mme")
    (out / "Channel" / "a.chn").rename(out / "Channel" / "mixed.chn")
    for f in (out / "Channel").glob("a.00?"):
        f.rename(f.with_name("mixed" + f.suffix))
    test = read_isomme(out)
    sets, _ = to_channelsets(test, {})
    assert [(s.fs, list(s.channels)) for s in sets] == [(1000.0, ["10SLED000000ACXP"]),
                                                       (500.0, ["10SLED000000ACYP"])]
    with pytest.raises(IsoMmeError, match="2 different time bases"):
        to_channelset(test, {})


@pytest.mark.parametrize(("lineno", "new", "message"), [
    (22, "Unit                        Nm", r"test.001: line 22: garbled header line 'Unit"),
    (1, ":24NECKUP00P2MOZP", r"line 1: garbled header line"),
    (24, "Number of samples           :6001",
     r"'Number of samples' says 6001 but the file has 6000"),
    (24, "Number of samples           :many", r"'Number of samples' is not an integer"),
    (21, "Sampling interval           :0", r"bad sampling interval '0'"),
    (21, "Sampling interval           :-0.0001", r"bad sampling interval '-0.0001'"),
    (21, "Sampling interval           :fast", r"'Sampling interval' is not a number: 'fast'"),
    (21, "Sampling interval           :NOVALUE", r"missing 'Sampling interval'"),
    (21, None, r"missing 'Sampling interval'"),
    (23, "Time of first sample        :NOVALUE", r"missing 'Time of first sample'"),
    (4, "Reference channel           :explicit", r"only the implicit time base"),
    (1000, "0.12.5", r"line 1000: non-numeric sample '0.12.5'"),
    (40, "", r"line 40: empty sample line"),
    (41, "nan", r"line 41: non-finite sample 'nan'"),
    (6033, None, r"says 6000 but the file has 5999"),
])
def test_garbled_channel_files_are_rejected(isomme_folder, tmp_path, lineno, new, message):
    folder = _copy_fixture(isomme_folder, tmp_path)
    _edit_line(folder / "test.001", lineno, new)
    with pytest.raises(IsoMmeError, match=message) as info:
        read_isomme_channel(folder / "test.001")
    assert "\n" not in str(info.value)
    with pytest.raises(IsoMmeError, match=message):
        read_isomme(folder)


def test_missing_and_garbled_test_files(isomme_folder, tmp_path):
    with pytest.raises(IsoMmeError, match="no such file"):
        read_isomme_channel(tmp_path / "test.001")
    with pytest.raises(IsoMmeError, match="no such file or folder"):
        read_isomme(tmp_path / "nothing")
    with pytest.raises(IsoMmeError, match="no .mme or .chn file"):
        read_isomme(tmp_path)
    folder = _copy_fixture(isomme_folder, tmp_path)
    _edit_line(folder / "test.CHN", 3, "Name of channel 001 M0MBARLEMIUPACXP")
    with pytest.raises(IsoMmeError, match=r"test.CHN: line 3: garbled header line"):
        read_isomme(folder)
    lonely = tmp_path / "lonely"
    lonely.mkdir()
    (lonely / "test.mme").write_text("Title :x\n")
    for entry in (lonely, lonely / "test.mme"):
        with pytest.raises(IsoMmeError, match="lonely: no Channel folder"):
            read_isomme(entry)
    os.remove(folder / "test.001")
    _edit_line(folder / "test.CHN", 3, "Name of channel 001         :M0MBARLEMIUPACXP")
    with pytest.raises(IsoMmeError, match="no channel files test.NNN"):
        read_isomme(folder)


def test_test_folder_picks_up_mme_next_to_channel_folder(isomme_folder, tmp_path):
    folder = _copy_fixture(isomme_folder, tmp_path)
    (tmp_path / "test.mme").write_text("Data format edition number  :1.6\nTitle :AK3T02SI\n")
    for entry in (tmp_path, tmp_path / "test.mme", folder, folder / "test.CHN"):
        test = read_isomme(entry, partial=True)
        assert test.header == {"Data format edition number": "1.6", "Title": "AK3T02SI"}
        assert [c.code for c in test.channels] == [CODE]


def test_write_is_atomic_and_refuses_existing(tmp_path):
    chset = ChannelSet(1000.0, 0.0, {"seat_pan_az": np.arange(5.0)})
    out = write_isomme(tmp_path / "run", chset)
    assert read_isomme(out).channels[0].code == CATALOGUE["seat_pan_az"].iso_code
    before = (out / "Channel" / "run.001").read_bytes()
    with pytest.raises(OutputExistsError, match="refusing to overwrite existing"):
        write_isomme(out, ChannelSet(1000.0, 0.0, {"seat_pan_az": np.ones(5)}))
    assert (out / "Channel" / "run.001").read_bytes() == before
    with pytest.raises(ValueError, match="non-finite"):
        write_isomme(tmp_path / "bad", ChannelSet(1000.0, 0.0, {"x": np.array([0, np.nan])}),
                     {"x": "10SLED000000ACXP"})
    with pytest.raises(ValueError, match="no ISO code for channel 'x'"):
        write_isomme(tmp_path / "bad", ChannelSet(1000.0, 0.0, {"x": np.zeros(2)}))
    assert sorted(os.listdir(tmp_path)) == ["run"]
    write_isomme(out, ChannelSet(1000.0, 0.0, {"seat_pan_az": np.ones(5)}), overwrite=True)
    assert np.all(read_isomme(out).channels[0].values == 1.0)
