"""The SampleBlock and SampleFrame CDR codec (rosbags' typestore, from the .msg files) agrees
with rclpy's own (de)serialisation."""
from __future__ import annotations

import array

import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message
from rigtwin_interfaces.msg import SampleBlock, SampleFrame

from msgs_py.blocks import Block
from msgs_py.cdr import (
    CdrError,
    decode_sample_block,
    decode_sample_frame,
    encode_sample_block,
    encode_sample_frame,
)
from msgs_py.messages import sample_block, stamp
from msgs_py.ros.messages import live

STAMP = 1_797_136_322_172_802_824


@pytest.mark.parametrize("n", [0, 1, 3, 125, 1000])
@pytest.mark.parametrize("channel", ["a", "lumbar_fz", "subfloor_stroke_front", "xxxxxxx"])
def test_codec_matches_rclpy(n, channel):
    rng = np.random.default_rng(n)
    block = Block(channel, "m/s^2" if n % 2 else "N", 12500.0, -625 + n, rng.normal(size=n),
                  1, 180)
    ours = encode_sample_block(block, STAMP, "test-id-1", "run-1")
    theirs = serialize_message(sample_block(live, block, STAMP, "test-id-1", "run-1"))
    assert len(theirs) - 8 <= len(ours) <= len(theirs)
    msg = deserialize_message(ours, SampleBlock)
    assert (msg.channel_id, msg.unit, msg.test_id, msg.run_id) == (channel, block.unit,
                                                                    "test-id-1", "run-1")
    assert (msg.first_sample_index, msg.filter_type, msg.cfc_class) == (-625 + n, 1, 180)
    assert msg.sample_rate == 12500.0 and msg.header.frame_id == "rig"
    assert msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec == STAMP
    np.testing.assert_array_equal(np.frombuffer(msg.data), block.data)
    decoded, stamp, test_id, run_id = decode_sample_block(theirs)
    assert (stamp, test_id, run_id) == (STAMP, "test-id-1", "run-1")
    assert decoded.channel_id == channel and decoded.first_index == block.first_index
    np.testing.assert_array_equal(decoded.data, block.data)


def test_truncated_block_is_rejected():
    cdr = encode_sample_block(Block("x", "N", 1.0, 0, np.ones(10)), 0, "t")
    with pytest.raises(CdrError):
        decode_sample_block(cdr[:-9])
    with pytest.raises(CdrError):
        decode_sample_block(b"\x07\x07\x00\x00" + cdr[4:])


def _frame_msg(blocks, stamp_ns, test_id, run_id=""):
    """The same frame built field by field through rclpy's message class."""
    msg = SampleFrame()
    msg.header.stamp = stamp(live, stamp_ns)
    msg.header.frame_id = "rig"
    msg.test_id = test_id
    msg.run_id = run_id
    msg.sample_rate = float(blocks[0].sample_rate) if blocks else 0.0
    msg.channel_ids = [b.channel_id for b in blocks]
    msg.units = [b.unit for b in blocks]
    msg.first_sample_indices = [int(b.first_index) for b in blocks]
    msg.sample_counts = [int(b.data.size) for b in blocks]
    msg.filter_types = [int(b.filter_type) for b in blocks]
    msg.cfc_classes = [int(b.cfc_class) for b in blocks]
    msg.data = array.array("d", np.concatenate([b.data for b in blocks]).tobytes()
                           if blocks else b"")
    return msg


@pytest.mark.parametrize("counts", [[], [0], [125] * 15, [1, 0, 7, 300], [3, 125, 125]])
def test_frame_codec_matches_rclpy(counts):
    rng = np.random.default_rng(len(counts))
    blocks = [Block(f"ch{i}" * (i + 1), ["N", "m", "m/s^2"][i % 3], 12500.0, -625 + 17 * i,
                    rng.normal(size=n), i % 3, (0, 180, 1000)[i % 3])
              for i, n in enumerate(counts)]
    ours = encode_sample_frame(blocks, STAMP, "test-id-2", "run-22")
    theirs = serialize_message(_frame_msg(blocks, STAMP, "test-id-2", "run-22"))
    assert len(theirs) - 8 * len(blocks) - 16 <= len(ours) <= len(theirs)
    msg = deserialize_message(ours, SampleFrame)
    assert list(msg.channel_ids) == [b.channel_id for b in blocks]
    assert list(msg.sample_counts) == counts and msg.test_id == "test-id-2"
    assert msg.run_id == "run-22"
    assert msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec == STAMP
    decoded, stamp, test_id, run_id = decode_sample_frame(theirs)
    assert (stamp, test_id, run_id) == (STAMP, "test-id-2", "run-22")
    assert len(decoded) == len(blocks)
    for got, want in zip(decoded, blocks, strict=True):
        assert (got.channel_id, got.unit, got.first_index, got.filter_type, got.cfc_class) == (
            want.channel_id, want.unit, want.first_index, want.filter_type, want.cfc_class)
        assert got.sample_rate == 12500.0
        np.testing.assert_array_equal(got.data, want.data)


def test_bad_frames_are_rejected():
    blocks = [Block("a", "N", 100.0, 0, np.ones(4)), Block("b", "N", 100.0, 0, np.ones(3))]
    cdr = encode_sample_frame(blocks, 0, "t")
    with pytest.raises(CdrError):
        decode_sample_frame(cdr[:-9])
    with pytest.raises(CdrError):  # a block's bytes are not a frame
        decode_sample_frame(encode_sample_block(blocks[0], 0, "t"))
    with pytest.raises(ValueError, match="one sample rate"):
        encode_sample_frame([blocks[0], Block("c", "N", 50.0, 0, np.ones(2))], 0, "t")


@pytest.mark.parametrize("test_id", ["", "t", "tt", "ttt", "tttt", "ttttt"])
@pytest.mark.parametrize("counts", [[], [0], [0, 2], [2, 0]])
def test_empty_sequences_decode_from_rclpy(test_id, counts):
    """Fast CDR aligns a sequence's elements only when it has any (every offset shifted here)."""
    blocks = [Block(f"c{i}", "N", 1.0, i, np.arange(n, dtype=float)) for i, n in enumerate(counts)]
    decoded, _, got_id, got_run = decode_sample_frame(serialize_message(
        _frame_msg(blocks, 0, test_id, test_id[::-1] + "r")))
    assert got_id == test_id and got_run == test_id[::-1] + "r" and [b.data.tolist() for b in decoded] == [
        b.data.tolist() for b in blocks]
    block = Block("x", "N", 1.0, 0, np.empty(0))
    decoded_block, _, _, _ = decode_sample_block(serialize_message(sample_block(live, block, 0, test_id)))
    assert decoded_block.data.size == 0 and decoded_block.channel_id == "x"
    assert deserialize_message(encode_sample_frame(blocks, 0, test_id),
                               SampleFrame).test_id == test_id


def test_each_frame_decodes_its_own_channel_names():
    """Frames of one stream whose names differ by a letter, or in number, decode apart."""
    def frame(names):
        return encode_sample_frame([Block(n, "N", 1.0, 0, np.ones(2)) for n in names], 0, "t")

    for names in (["ab", "cd"], ["ab", "ce"], ["ab", "cd"], ["ab"], ["ab", "cd", "ef"]):
        assert [b.channel_id for b in decode_sample_frame(frame(names))[0]] == names


def test_the_layout_before_run_ids_still_decodes():
    """Recordings from before messages named their run: the same fields without run_id."""
    from msgs_py import interfaces, messages

    old = interfaces.typestore(before_run_ids=True)
    assert "run_id" not in [name for name, _ in old.fielddefs[interfaces.SAMPLE_BLOCK][1]]

    def old_block(block, test_id):
        def make(typename, **fields):
            fields.pop("run_id", None)
            return old.types[typename](**fields)
        msg = messages.sample_block(make, block, STAMP, test_id)
        return bytes(old.serialize_cdr(msg, interfaces.SAMPLE_BLOCK, little_endian=True))

    block = Block("lumbar_fz", "N", 12500.0, -625, np.arange(5.0), 1, 180)
    decoded, stamp_ns, test_id, run_id = decode_sample_block(old_block(block, "old"), has_run_id=False)
    assert (stamp_ns, test_id, run_id, decoded.first_index) == (STAMP, "old", "", -625)
    np.testing.assert_array_equal(decoded.data, block.data)
    with pytest.raises(CdrError):  # read as today's layout, the old bytes are not a block
        decode_sample_block(old_block(block, "old"))


def test_a_restampable_frame_is_the_message_encoded_at_its_stamp():
    """A scene frame encoded once and restamped gives the bytes of the frame built at that
    stamp, for every marker's header."""
    from msgs_py import interfaces
    from msgs_py.cdr import Restampable, encode, make
    from msgs_py.messages import marker_array

    shapes = [{"id": k, "ns": "body", "kind": "line_strip", "pose": (0.1 * k, 0.5, 0.2),
               "points": np.array([[0.0, 0.0], [0.1, 0.2], [0.0, 0.3]]), "rgba": (1, 0, 0, 1),
               "width": 0.01} for k in range(3)]
    frame = Restampable(lambda s: marker_array(make, s, shapes), interfaces.MARKER_ARRAY, 3)
    for stamp_ns in (0, 1_797_907_795_447_153_138, 12_345):
        assert frame.at(stamp_ns) == encode(marker_array(make, stamp_ns, shapes),
                                            interfaces.MARKER_ARRAY)
    with pytest.raises(CdrError, match="2 expected"):
        Restampable(lambda s: marker_array(make, s, shapes), interfaces.MARKER_ARRAY, 2)


def test_a_restampable_frame_takes_its_numbers_into_its_slots():
    """The slots' places hold the values given to ``at``: the message built with those values
    in the slots' fields; a slot value the message holds twice, or none, is refused."""
    from msgs_py import interfaces
    from msgs_py.cdr import Restampable, encode, make, slot_values
    from msgs_py.messages import marker_array

    def shapes(x, z, ends):
        return [{"id": 0, "ns": "body", "kind": "line_strip", "pose": (x, z, 0.0),
                 "points": np.array([[0.0, 0.0], [0.1, 0.2]]), "rgba": (1, 0, 0, 1),
                 "width": 0.01},
                {"id": 1, "ns": "link", "kind": "line_list", "pose": (0.0, 0.0, 0.0),
                 "points": np.asarray(ends).reshape(2, 2), "rgba": (0, 0, 1, 1), "width": 0.01}]

    slots = slot_values(6)
    assert np.unique(slots).size == 6 and np.all(np.isfinite(slots)) and slots.min() > 1e308
    frame = Restampable(lambda s: marker_array(make, s, shapes(slots[0], slots[1], slots[2:])),
                        interfaces.MARKER_ARRAY, 2, slots)
    for values in ([0.25, -1.5, 0.0, 0.1, 0.2, 0.3], [1e-9, 7.0, -0.0, 5.5, -2.25, 1.0]):
        assert frame.at(42, values) == encode(
            marker_array(make, 42, shapes(values[0], values[1], values[2:])),
            interfaces.MARKER_ARRAY)
    with pytest.raises(ValueError, match="5 values for 6 slots"):
        frame.at(42, np.zeros(5))
    with pytest.raises(ValueError, match="0 values for 6 slots"):
        frame.at(42)
    with pytest.raises(CdrError, match="found 2 times, once expected"):
        Restampable(lambda s: marker_array(make, s, shapes(slots[0], slots[0], slots[2:])),
                    interfaces.MARKER_ARRAY, 2, slots[:1])
    with pytest.raises(CdrError, match="found 0 times, once expected"):
        Restampable(lambda s: marker_array(make, s, shapes(0.0, 0.0, np.zeros(4))),
                    interfaces.MARKER_ARRAY, 2, slots[:1])
