"""TDMS and MDF4 import, on files the libraries' own projects ship: the TDMS samples inside the
nptdms wheel (written by LabVIEW) and two MDF 4.10 test resources of asammdf (tests/data), plus
an MDF written by asammdf's own writer API for a catalogue drop channel set."""
from __future__ import annotations

import json
from pathlib import Path

import nptdms
import numpy as np
import pytest
from asammdf import MDF, Signal
from nptdms import TdmsFile

from msgs_py.bags import read_bag
from msgs_py.catalogue import G0
from rig_nodes.core.io.conventions import CONVENTIONS_KEY
from rig_nodes.core.io.daq import read_mdf, read_tdms
from rig_nodes.core.io.isomme import read_isomme

NPTDMS_DATA = Path(nptdms.__file__).parent / "test" / "data"
LUMBAR = "11LUSP0000H2FOZP"


def test_tdms_labview_example_through_a_channel_map(tmp_path, rigtwin):
    src = NPTDMS_DATA / "big_endian.tdms"  # LabVIEW example (time domain), big-endian
    channels = {c.name: c for c in read_tdms(src)}
    assert set(channels) == {"Measured Data/Amplitude sweep", "Measured Data/Phase sweep"}
    sweep = channels["Measured Data/Amplitude sweep"]
    assert (sweep.fs, sweep.t0, sweep.values.size, sweep.unit) == (1000.0, 0.0, 3500, None)
    bag = tmp_path / "bag"
    rigtwin("import", "tdms", src, "--out", bag).assert_one_line_error("Amplitude sweep", "--map")
    rigtwin("import", "tdms", src, "--out", bag, "--map",
            f"Amplitude sweep={LUMBAR}").assert_one_line_error("unit", "--unit")
    assert rigtwin("import", "tdms", src, "--out", bag,
                   "--map", f"Amplitude sweep={LUMBAR}", "--unit", "Amplitude sweep=kN",
                   "--map", "Measured Data/Phase sweep=11FEMRLE00H2FOZP").code == 0
    contents = read_bag(bag)
    truth = TdmsFile.read(src)["Measured Data"]
    # J211 tension + -> catalogue compression +: the sign flips, kN -> N
    np.testing.assert_array_equal(contents.raw.channels["lumbar_fz"],
                                  -1e3 * truth["Amplitude sweep"][:])
    np.testing.assert_array_equal(contents.raw.channels["11FEMRLE00H2FOZP"],
                                  -truth["Phase sweep"][:])
    assert contents.raw.fs == 1000.0 and contents.raw.t0 == 0.0
    meta = json.loads(contents.custom[CONVENTIONS_KEY])
    assert meta["channels"]["lumbar_fz"]["code"] == LUMBAR and meta["accel_zeroed_at_rest"] is None
    # and out again as ISO-MME in J211 signs, under the codes the map gave (SI units)
    assert rigtwin("export", "isomme", bag, "--out", tmp_path / "iso").code == 0
    exported = {c.code: c for c in read_isomme(tmp_path / "iso").channels}
    np.testing.assert_array_equal(exported[LUMBAR].values, 1e3 * truth["Amplitude sweep"][:])
    assert exported[LUMBAR].unit == "N"
    np.testing.assert_array_equal(exported["11FEMRLE00H2FOZP"].values, truth["Phase sweep"][:])


def test_tdms_daqmx_raw_data_arrive_scaled(tmp_path, rigtwin):
    src = NPTDMS_DATA / "raw1.tdms"  # DAQmx raw int16 with a linear scale, 50 kHz, Volts
    channel = {c.name: c for c in read_tdms(src)}["Layer Data/First  Channel"]
    assert channel.fs == 50_000.0 and channel.unit == "Volts"
    raw = TdmsFile.read(src)["Layer Data"]["First  Channel"]
    slope = raw.properties["NI_Scale[1]_Linear_Slope"]
    np.testing.assert_allclose(channel.values, raw.read_data(scaled=False)[0] * slope, rtol=1e-12)
    assert rigtwin("import", "tdms", src, "--out", tmp_path / "b",
                   "--map", "First  Channel=10SEAT0000EAVO0P", "--convention", "rig").code == 0
    np.testing.assert_array_equal(read_bag(tmp_path / "b").raw.channels["10SEAT0000EAVO0P"],
                                  channel.values)


def test_mdf_sample_of_asammdf_through_a_channel_map(real_data, tmp_path, rigtwin):
    src = real_data / "asammdf_samples" / "test_batch.mf4"
    channels = {c.name: c for c in read_mdf(src)}
    assert set(channels) == {"BNXJPMAPAVZXPSX", "XMFJPKJRIVXIQNR", "JIYWKIEOINKVADJ"}
    first = channels["BNXJPMAPAVZXPSX"]
    assert (first.fs, first.t0, first.values.size) == (100.0, 0.0, 1051)
    assert rigtwin("import", "mdf", src, "--out", tmp_path / "b",
                   "--map", "BNXJPMAPAVZXPSX=seat_pan_az", "--unit", "BNXJPMAPAVZXPSX=g",
                   "--accel-zeroed", "no").code == 0
    with MDF(src) as mdf:
        truth = mdf.get("BNXJPMAPAVZXPSX").samples.astype(np.float64)
    np.testing.assert_array_equal(read_bag(tmp_path / "b").raw.channels["seat_pan_az"],
                                  -G0 * truth)


def test_mdf_with_irregular_time_stamps_is_refused(real_data, tmp_path, rigtwin):
    src = real_data / "asammdf_samples" / "test_batch_cut_0.mf4"
    rigtwin("import", "mdf", src, "--out", tmp_path / "b").assert_one_line_error("non-uniform")
    assert not (tmp_path / "b").exists()


def test_mdf_written_by_asammdf_imports_a_j211_drop(tmp_path, rigtwin):
    """An MDF4 as a lab's DAQ would write it (asammdf's writer API, MDF 4.10): J211 channels
    named by their ISO codes, accelerometers zeroed at rest."""
    fs, n = 12_500.0, 1250
    t = -0.01 + np.arange(n) / fs
    pulse = np.where((t > 0) & (t < 0.06), np.sin(np.pi * t / 0.06), 0.0)
    src = tmp_path / "drop.mf4"
    with MDF(version="4.10") as mdf:
        mdf.append([Signal(-6.9 * pulse, t, name=LUMBAR, unit="kN"),
                    Signal(-20.0 * pulse, t, name="11PELV0000H2ACZP", unit="g")])
        mdf.save(src, overwrite=True)
    rigtwin("import", "mdf", src, "--out", tmp_path / "b").assert_one_line_error("--accel-zeroed")
    assert rigtwin("import", "mdf", src, "--out", tmp_path / "b", "--accel-zeroed", "yes").code == 0
    raw = read_bag(tmp_path / "b").raw
    assert raw.fs == fs and raw.t0 == pytest.approx(-0.01, abs=1e-12)
    assert raw.channels["lumbar_fz"].max() == pytest.approx(6900.0, rel=1e-6)
    np.testing.assert_allclose(raw.channels["pelvis_az"], G0 * (1.0 + 20.0 * pulse), rtol=1e-12)
    code, out, _ = rigtwin("criteria", tmp_path / "b", "--json")
    lumbar = {c["name"]: c for c in json.loads(out)["criteria"]}["lumbar_compression_peak"]
    assert code == 0 and lumbar["pass"] is False


def test_damaged_daq_files_are_one_line_errors(tmp_path, rigtwin):
    bad = tmp_path / "bad.tdms"
    bad.write_bytes(b"TDSm garbage")
    rigtwin("import", "tdms", bad, "--out", tmp_path / "b").assert_one_line_error("bad.tdms")
    bad_mdf = tmp_path / "bad.mf4"
    bad_mdf.write_bytes(b"MDF     4.10    garbage")
    rigtwin("import", "mdf", bad_mdf, "--out", tmp_path / "b").assert_one_line_error("bad.mf4")
    rigtwin("import", "mdf", tmp_path / "none.mf4", "--out",
            tmp_path / "b").assert_one_line_error("none.mf4")
    assert not (tmp_path / "b").exists()


def test_tdms_with_an_explicit_time_channel(tmp_path, rigtwin):
    """A TDMS as DIAdem often writes it (here by nptdms's own TdmsWriter): no waveform timing,
    a time channel in s beside J211 channels named by their ISO codes."""
    from nptdms import ChannelObject, TdmsWriter

    fs, n = 12_500.0, 1000
    t = -0.01 + np.arange(n) / fs
    lumbar = -6.9 * np.where((t > 0) & (t < 0.05), np.sin(np.pi * t / 0.05), 0.0)
    src = tmp_path / "diadem.tdms"
    with TdmsWriter(src) as writer:
        writer.write_segment([ChannelObject("Drop", "Time", t, properties={"unit_string": "s"}),
                              ChannelObject("Drop", LUMBAR, lumbar,
                                            properties={"unit_string": "kN"})])
    rigtwin("import", "tdms", src, "--out", tmp_path / "b").assert_one_line_error(
        "wf_increment", "--time-channel")
    rigtwin("import", "tdms", src, "--out", tmp_path / "b", "--time-channel",
            "Clock").assert_one_line_error("Clock")
    assert rigtwin("import", "tdms", src, "--out", tmp_path / "b", "--time-channel",
                   "Time").code == 0
    raw = read_bag(tmp_path / "b").raw
    assert list(raw.channels) == ["lumbar_fz"]
    assert raw.fs == fs and raw.t0 == pytest.approx(-0.01, abs=1e-12)
    np.testing.assert_array_equal(raw.channels["lumbar_fz"], -1e3 * lumbar)
