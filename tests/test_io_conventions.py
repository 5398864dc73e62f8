"""SAE J211 / ISO-MME polarity into the catalogue convention and back, channel by channel."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from msgs_py.bags import read_bag
from msgs_py.catalogue import CATALOGUE, G0
from msgs_py.channelset import ChannelSet
from rig_nodes.core.io.conventions import CONVENTIONS_KEY, ChannelConversion, code_sign, conversion
from rig_nodes.core.io.isomme import read_isomme, write_isomme

FS = 10_000.0
LUMBAR, PELVIS, SEAT_EA = "11LUSP0000H2FOZP", "11PELV0000H2ACZP", "10SEAT0000EAFOZP"


@pytest.mark.parametrize(("code", "sign"), [
    ("11LUSP0000H2FOZP", -1),  # dummy lumbar Fz: J211 tension + -> compression +
    ("11LUSP0000H2FOXP", 1),
    ("11NECKUP00H3MOYP", -1),
    ("11HEAD0000H3ACZA", -1),  # accelerometer z: +z down -> +z up
    ("11HEAD0000H3ACYA", -1),  # +y right -> +y left
    ("11HEAD0000H3ACXA", 1),
    ("11HEAD0000H3ACRA", 1),  # resultant
    ("10SLED000000ACZP", -1),  # vehicle axes likewise
    ("11SEBE0000B3FO0P", 1),  # belt force: no axis
    ("11CHST0000H3DSXC", 1),  # dummy chest deflection x
    ("10SEAT0000EAFOZP", None),  # a lab's structural load cell: the code does not tell
    ("10SEAT0000EADSZP", None),  # a stroke potentiometer likewise
    ("lumbar", None),  # not an ISO code
])
def test_sign_from_the_code(code, sign):
    told = code_sign(code)
    assert (told and told[0]) == sign


def test_zeroed_accelerometer_gets_1g_and_back():
    c = conversion("pelvis_az", PELVIS, accel_zeroed=True)
    assert (c.sign, c.offset) == (-1, G0)
    file_values = np.array([0.0, -20.0 * G0, 3.0])
    rig = c.to_catalogue(file_values)
    np.testing.assert_allclose(rig, [G0, 21.0 * G0, G0 - 3.0], rtol=1e-15)
    np.testing.assert_allclose(c.to_file(rig), file_values, rtol=0, atol=1e-13)
    assert conversion("pelvis_az", PELVIS, accel_zeroed=False).offset == 0.0
    with pytest.raises(ValueError, match="--accel-zeroed"):
        conversion("pelvis_az", PELVIS)
    with pytest.raises(ValueError, match="--polarity 10SEAT0000EAFOZP"):
        conversion("seat_ea_fz", SEAT_EA, accel_zeroed=False)
    assert conversion("seat_ea_fz", SEAT_EA, polarity={"seat_ea_fz": -1}).sign == -1
    assert conversion("seat_ea_fz", SEAT_EA, convention="rig") == ChannelConversion(
        SEAT_EA, 1, 0.0, "file already in the rig convention")


def _j211_drop(tmp_path: Path) -> Path:
    """A J211 ISO-MME drop test: lumbar compression peaks at -6.9 kN, pelvis zeroed at rest
    (headward impact acceleration negative), a seat EA load cell mounted compression-negative."""
    t = np.arange(2000) / FS - 0.05
    pulse = np.where((t > 0) & (t < 0.06), np.sin(np.pi * t / 0.06), 0.0)
    chset = ChannelSet(FS, -0.05, {"lumbar": -6.9 * pulse + 0.05 * np.sin(300 * t),
                                   "pelvis": -25.0 * pulse, "ea": -12.3 * pulse},
                       {"lumbar": "kN", "pelvis": "g", "ea": "kN"})
    return write_isomme(tmp_path / "drop", chset, {"lumbar": LUMBAR, "pelvis": PELVIS,
                                                    "ea": SEAT_EA},
                        {"Data format edition number": "1.6", "Title": "J211 drop"})


def test_j211_lumbar_compression_imports_positive_and_fails_the_limit(tmp_path, rigtwin):
    src, bag = _j211_drop(tmp_path), tmp_path / "bag"
    imported = ("import", "isomme", src, "--out", bag)
    rigtwin(*imported, "--polarity", f"{SEAT_EA}=-1").assert_one_line_error(
        "pelvis_az", "--accel-zeroed")
    rigtwin(*imported, "--accel-zeroed", "yes").assert_one_line_error(SEAT_EA, "--polarity")
    rigtwin(*imported, "--accel-zeroed", "yes", "--polarity", f"{SEAT_EA}=-1",
            "--polarity", "11WARP0000H2FOZP=-1").assert_one_line_error("11WARP0000H2FOZP")
    assert not bag.exists()
    code, _, err = rigtwin(*imported, "--accel-zeroed", "yes", "--polarity", f"{SEAT_EA}=-1")
    assert code == 0 and "zeroed at rest" in err
    contents = read_bag(bag)
    raw = contents.raw
    assert raw.channels["lumbar_fz"].max() == pytest.approx(6900.0, abs=60.0)
    assert raw.channels["lumbar_fz"].min() > -100.0
    assert raw.channels["pelvis_az"][0] == G0  # at rest: +1 g, as the catalogue reads it
    assert raw.channels["pelvis_az"].max() == pytest.approx(26.0 * G0, rel=1e-6)
    assert raw.channels["seat_ea_fz"].max() == pytest.approx(12300.0, rel=1e-6)
    meta = json.loads(contents.custom[CONVENTIONS_KEY])
    assert meta["source_convention"] == "sae-j211" and meta["accel_zeroed_at_rest"] is True
    assert meta["channels"]["lumbar_fz"]["sign"] == -1
    assert meta["channels"]["seat_ea_fz"]["reason"].startswith("given by the user")
    code, out, _ = rigtwin("criteria", bag, "--json")
    lumbar = {c["name"]: c for c in json.loads(out)["criteria"]}["lumbar_compression_peak"]
    assert code == 0 and lumbar["value"] > CATALOGUE_LIMIT_N and lumbar["pass"] is False
    assert lumbar["limit"] == CATALOGUE_LIMIT_N


CATALOGUE_LIMIT_N = 6672.0


def test_isomme_export_import_round_trips_in_both_conventions(tmp_path, rigtwin):
    src = _j211_drop(tmp_path)
    args = ["--accel-zeroed", "yes", "--polarity", f"{SEAT_EA}=-1"]
    assert rigtwin("import", "isomme", src, "--out", tmp_path / "bag", *args).code == 0
    # the signs and zeroing the import recorded are reused: the J211 file comes back
    assert rigtwin("export", "isomme", tmp_path / "bag", "--out", tmp_path / "j211").code == 0
    original, back = read_isomme(src), read_isomme(tmp_path / "j211")
    for a, b in zip(original.channels, back.channels, strict=True):
        assert a.code == b.code
        scale = {"kN": 1e3, "g": G0}[a.unit]
        np.testing.assert_allclose(b.values, a.values * scale, rtol=1e-15, atol=1e-12 * G0)
        if a.code != PELVIS:  # sign alone: bit-identical in SI
            np.testing.assert_array_equal(b.values, a.values * scale)
    bag = read_bag(tmp_path / "bag").raw
    for convention in ("sae-j211", "rig"):
        exported, again = tmp_path / f"out-{convention}", tmp_path / f"again-{convention}"
        conv = ["--convention", convention, "--accel-zeroed", "no"]
        assert rigtwin("export", "isomme", tmp_path / "bag", "--out", exported, *conv).code == 0
        # the lab's own load cell keeps the sign the user gave; the rig convention needs none
        said = ["--polarity", f"{SEAT_EA}=-1"] if convention == "sae-j211" else []
        assert rigtwin("import", "isomme", exported, "--out", again, *conv, *said).code == 0
        again_raw = read_bag(again).raw
        for name, values in bag.channels.items():
            np.testing.assert_array_equal(again_raw.channels[name], values, err_msg=name)
        file_lumbar = {c.code: c for c in read_isomme(exported).channels}[LUMBAR].values
        assert (file_lumbar.min() < -6000) == (convention == "sae-j211")


def test_export_of_a_twin_bag_needs_the_structural_polarities(tmp_path, rigtwin):
    chset = ChannelSet(1000.0, 0.0, {"lumbar_fz": np.linspace(0, 5000, 50),
                                     "seat_ea_fz": np.linspace(0, 11000, 50)})
    from msgs_py.bags import write_channelset_bag

    bag = write_channelset_bag(tmp_path / "twin", chset, test_id="twin")
    rigtwin("export", "isomme", bag, "--out", tmp_path / "x").assert_one_line_error(
        "seat_ea_fz", "--polarity")
    assert not (tmp_path / "x").exists()
    assert rigtwin("export", "isomme", bag, "--out", tmp_path / "x", "--polarity",
               "seat_ea_fz=+1").code == 0
    by_code = {c.code: c.values for c in read_isomme(tmp_path / "x").channels}
    np.testing.assert_array_equal(by_code[CATALOGUE["lumbar_fz"].iso_code], -chset.channels["lumbar_fz"])
    np.testing.assert_array_equal(by_code[SEAT_EA], chset.channels["seat_ea_fz"])


def test_csv_takes_no_convention_options(tmp_path, rigtwin):
    rigtwin("import", "csv", tmp_path / "a.csv", "--out", tmp_path / "b",
            "--polarity", "x=+1").assert_one_line_error("CSV")
