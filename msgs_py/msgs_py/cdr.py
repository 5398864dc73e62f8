"""CDR encoding and decoding of SampleBlock and SampleFrame, the high-rate messages.

rclpy builds a Python message object (with per-field checks) for every message taken or sent,
which costs more than the filtering itself at 1500 blocks/s. The nodes therefore publish and
subscribe sample blocks and frames serialised, through rosbags' typestore: its serialiser is
generated from the same .msg files rosidl builds the live types from (msgs_py.interfaces), so a
field added to a .msg file needs no change here, and its bytes are rclpy's (checked in the
tests; rclpy sizes its buffer as if empty sequences were aligned too, so its bytes may end in a
few uninitialised ones that no field covers). The messages are built by msgs_py.messages, the
one place that spells their fields; this module only turns them into Blocks and back.
"""
from __future__ import annotations

import struct
from collections.abc import Sequence
from typing import Any

import numpy as np
from rosbags.serde import SerdeError

from msgs_py import interfaces, messages
from msgs_py.blocks import Block
from msgs_py.errors import InputError


class CdrError(InputError):
    """Bytes that are not the message they were read as."""


def _make(typename: str, **fields: Any):
    return interfaces.typestore().types[typename](**fields)


def encode(msg: Any, typename: str) -> bytes:
    """CDR bytes (little endian) of a message of the rigtwin typestore."""
    return bytes(interfaces.typestore().serialize_cdr(msg, typename, little_endian=True))


def decode(buf: bytes | memoryview, typename: str, has_run_id: bool = True) -> Any:
    """The message (of the rigtwin typestore) of CDR bytes; CdrError if they are not one.
    ``has_run_id=False``: the layout of recordings from before run ids (``run_id`` then "").

    The typestore's own deserialize_cdr refuses more than 3 bytes after the last field, and
    rclpy's serialize_message can leave up to 8 per empty sequence (its size bound): so its
    generated deserialiser is called here, and only bytes short of the fields are refused."""
    what = typename.rsplit("/", 1)[-1]
    if len(buf) < 4 or bytes(buf[:1]) != b"\x00" or buf[1] not in (0, 1):
        raise CdrError(f"unknown CDR encapsulation {bytes(buf[:4])!r} of a {what}")
    store = interfaces.typestore(before_run_ids=not has_run_id)
    msgdef = store.get_msgdef(typename)
    read = msgdef.deserialize_cdr_le if buf[1] else msgdef.deserialize_cdr_be
    try:
        msg, end = read(memoryview(buf)[4:], 0, msgdef.cls, store)
    except (SerdeError, struct.error, IndexError, ValueError, UnicodeDecodeError) as err:
        raise CdrError(f"truncated or malformed {what}: {err}") from None
    if end + 4 > len(buf):
        raise CdrError(f"truncated {what}: {end + 4} bytes of fields, {len(buf)} given")
    return msg


# A header stamp no real message carries (2020-06-20, 987654321 ns): a message encoded with it
# shows where its stamps lie in its bytes.
_SENTINEL_STAMP = (1_592_614_637, 987_654_321)


class Restampable:
    """The CDR bytes of a message built ahead of time whose header stamps are set as it is
    published (a scene frame): encoded once, its stamps' places overwritten per stamp, so that
    publishing costs a copy of bytes, not the conversion of a message object.

    ``build(stamp_ns)`` makes the message (a :mod:`msgs_py.messages` builder given this module's
    ``make``); ``n_stamps`` is how many header stamps it holds (checked). ``slots``: float64
    values ``build`` put in the message's fields, each once (checked), whose places :meth:`at`
    fills with a frame's own numbers: one encoded message then serves every frame of the same
    shape (:func:`slot_values` gives values no real field holds)."""

    def __init__(self, build, typename: str, n_stamps: int, slots=()) -> None:
        sec, nanosec = _SENTINEL_STAMP
        self._raw = encode(build(sec * 1_000_000_000 + nanosec), typename)
        self._offsets = self._places(struct.pack("<iI", sec, nanosec), n_stamps,
                                     f"{typename}: {{}} header stamps found, {n_stamps} expected")
        where = []
        for value in np.asarray(slots, dtype="<f8").tolist():
            where += self._places(struct.pack("<d", value), 1,
                                  f"{typename}: the value {value!r} found {{}} times, once expected")
        # the bytes of each slot, in slot order
        self._slot_bytes = (np.asarray(where, dtype=np.intp)[:, None] + np.arange(8)).ravel()

    def _places(self, needle: bytes, expected: int, error: str) -> list[int]:
        offsets, at = [], self._raw.find(needle)
        while at >= 0:
            offsets.append(at)
            at = self._raw.find(needle, at + 1)
        if len(offsets) != expected:
            raise CdrError(error.format(len(offsets)))
        return offsets

    def at(self, stamp_ns: int, values=None) -> bytes:
        """The message's bytes with every header stamp set to ``stamp_ns`` and, given
        ``values`` (one per slot, in their order), the slots' places holding them."""
        buf = bytearray(self._raw)
        packed = struct.pack("<iI", *divmod(int(stamp_ns), 1_000_000_000))
        for o in self._offsets:
            buf[o:o + 8] = packed
        if values is not None or self._slot_bytes.size:  # a slot's value is no frame's number
            numbers = np.ascontiguousarray(() if values is None else values, dtype="<f8").ravel()
            if numbers.size * 8 != self._slot_bytes.size:
                raise ValueError(f"{numbers.size} values for {self._slot_bytes.size // 8} slots")
            np.frombuffer(buf, dtype=np.uint8)[self._slot_bytes] = numbers.view(np.uint8)
        return bytes(buf)


def slot_values(n: int) -> np.ndarray:
    """``n`` distinct float64 values for :class:`Restampable`'s slots: finite, near the largest
    double (1.2e308 and up), so no measured quantity, pose or coordinate holds one."""
    return (np.arange(n, dtype="<u8") + np.uint64(0x7FE5_A5A5_0000_0000)).view("<f8")


def make(typename: str, **fields: Any):
    """A message of the rigtwin typestore (the ``make`` of :mod:`msgs_py.messages`' builders)."""
    return _make(typename, **fields)


def _stamp_ns(msg: Any) -> int:
    return msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec


def encode_sample_block(block: Block, stamp_ns: int, test_id: str, run_id: str = "",
                        **fields: Any) -> bytes:
    """CDR bytes of a SampleBlock (little endian), as rclpy's serialize_message makes them;
    ``fields``: more arguments of its builder, messages.sample_block."""
    return encode(messages.sample_block(_make, block, stamp_ns, test_id, run_id, **fields),
                  interfaces.SAMPLE_BLOCK)


def blocks_of_block(msg: Any) -> list[Block]:
    """The Block a SampleBlock message carries."""
    return [Block(msg.channel_id, msg.unit, msg.sample_rate, msg.first_sample_index, msg.data,
                  msg.filter_type, msg.cfc_class)]


def decode_sample_block(buf: bytes | memoryview, has_run_id: bool = True
                        ) -> tuple[Block, int, str, str]:
    """(block, header stamp in ns, test id, run id) from the CDR bytes of a SampleBlock
    (``has_run_id`` as for :func:`decode`)."""
    msg = decode(buf, interfaces.SAMPLE_BLOCK, has_run_id)
    return blocks_of_block(msg)[0], _stamp_ns(msg), msg.test_id, messages.run_id_of(msg)


def encode_sample_frame(blocks: Sequence[Block], stamp_ns: int, test_id: str, run_id: str = "",
                        **fields: Any) -> bytes:
    """CDR bytes of a SampleFrame holding ``blocks`` (one sample rate, any lengths);
    ``fields``: more arguments of its builder, messages.sample_frame."""
    return encode(messages.sample_frame(_make, blocks, stamp_ns, test_id, run_id, **fields),
                  interfaces.SAMPLE_FRAME)


def blocks_of_frame(msg: Any) -> list[Block]:
    """The Blocks a SampleFrame message carries, one per channel (CdrError if its per-channel
    fields disagree)."""
    ids, units, counts = msg.channel_ids, msg.units, msg.sample_counts
    n = len(ids)
    if not (len(units) == msg.first_sample_indices.size == counts.size == msg.filter_types.size
            == msg.cfc_classes.size == n):
        raise CdrError("SampleFrame: per-channel fields of different lengths")
    ends = np.cumsum(counts, dtype=np.int64)
    if n and ends[-1] != msg.data.size:
        raise CdrError(f"SampleFrame: sample counts add up to {ends[-1]}, data holds {msg.data.size}")
    starts = (ends - counts).tolist()
    ends, firsts = ends.tolist(), msg.first_sample_indices.tolist()
    ftypes, classes = msg.filter_types.tolist(), msg.cfc_classes.tolist()
    return [Block(ids[i], units[i], msg.sample_rate, firsts[i], msg.data[starts[i]:ends[i]],
                  ftypes[i], classes[i]) for i in range(n)]


def decode_sample_frame(buf: bytes | memoryview, has_run_id: bool = True
                        ) -> tuple[list[Block], int, str, str]:
    """(blocks, header stamp in ns, test id, run id) from the CDR bytes of a SampleFrame
    (``has_run_id`` as for :func:`decode`)."""
    msg = decode(buf, interfaces.SAMPLE_FRAME, has_run_id)
    return blocks_of_frame(msg), _stamp_ns(msg), msg.test_id, messages.run_id_of(msg)


def decode_blocks_message(buf: bytes | memoryview, frame: bool, has_run_id: bool = True
                          ) -> tuple[list[Block], Any]:
    """The blocks of a SampleFrame (``frame``) or a SampleBlock, and the message itself (every
    field of its .msg file; ``has_run_id`` as for :func:`decode`)."""
    msg = decode(buf, interfaces.SAMPLE_FRAME if frame else interfaces.SAMPLE_BLOCK, has_run_id)
    return (blocks_of_frame if frame else blocks_of_block)(msg), msg


def decode_blocks(buf: bytes | memoryview, frame: bool, has_run_id: bool = True
                  ) -> tuple[list[Block], int, str, str]:
    """(blocks, header stamp in ns, test id, run id) of a SampleFrame (``frame``) or a
    SampleBlock (``has_run_id`` as for :func:`decode`)."""
    blocks, msg = decode_blocks_message(buf, frame, has_run_id)
    return blocks, _stamp_ns(msg), msg.test_id, messages.run_id_of(msg)


def _generate() -> None:
    """Build the typestore and the serialisers it generates for the high-rate messages now, at
    import (a node's start-up), not inside a stream's first message: the first build takes
    most of a second, which in a running stream is a stall."""
    store = interfaces.typestore()
    for typename in (interfaces.SAMPLE_BLOCK, interfaces.SAMPLE_FRAME):
        store.get_msgdef(typename)


_generate()
