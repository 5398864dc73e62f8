"""The hand-written SampleBlock / SampleFrame CDR codec that msgs_py.cdr replaced by rosbags'
typestore serialiser, kept as bench_codec's baseline (nothing else imports it).

It writes and reads the plain-CDR (XCDR1) layout rosidl gives the .msg files: each primitive
aligned to its size relative to the start of the payload (after the 4-byte encapsulation
header), a sequence a uint32 count and then its elements, aligned only when there are any.
"""
from __future__ import annotations

import struct
from collections.abc import Sequence

import numpy as np

from msgs_py.blocks import Block

_CDR_LE = b"\x00\x01\x00\x00"
_CDR_BE = b"\x00\x00\x00\x00"
_MEMO_SIZE = 8  # streams a process decodes at once (stages x namespaces), with room to spare
_frame_names_memo: list = []


class CdrError(ValueError):
    """Bytes that are not the message they were read as."""


class _Writer:
    """Little-endian CDR body, built from parts."""

    def __init__(self) -> None:
        self.parts: list[bytes] = []
        self.pos = 0

    def _put(self, align: int, raw: bytes) -> None:
        pad = (-self.pos) % align
        if pad:
            self.parts.append(b"\x00" * pad)
        self.parts.append(raw)
        self.pos += pad + len(raw)

    def pack(self, fmt: str, *values) -> None:
        """Primitives of one size class (the alignment is that of the first)."""
        self._put(struct.calcsize("<" + fmt[0]), struct.pack("<" + fmt, *values))

    def string(self, text: str) -> None:
        raw = text.encode("utf-8") + b"\x00"
        self._put(4, struct.pack("<I", len(raw)) + raw)

    def strings(self, texts: Sequence[str]) -> None:
        self.pack("I", len(texts))
        for text in texts:
            self.string(text)

    def array(self, values: np.ndarray, dtype: str) -> None:
        data = np.ascontiguousarray(values, dtype="<" + dtype)
        self.pack("I", data.size)
        if data.size:  # Fast CDR aligns the elements only when there are any
            self._put(data.itemsize, data.tobytes())

    def header(self, stamp_ns: int, frame_id: str) -> None:
        self.pack("iI", int(stamp_ns // 1_000_000_000), int(stamp_ns % 1_000_000_000))
        self.string(frame_id)

    def bytes(self) -> bytes:
        return _CDR_LE + b"".join(self.parts)


class _Reader:
    def __init__(self, buf: bytes | memoryview, what: str) -> None:
        self.buf = bytes(buf)
        enc = self.buf[:4]
        if enc == _CDR_LE:
            self.e = "<"
        elif enc == _CDR_BE:
            self.e = ">"
        else:
            raise CdrError(f"unknown CDR encapsulation {enc!r} of a {what}")
        self._u32 = struct.Struct(self.e + "I")
        self.pos = 4  # offsets are aligned relative to the payload, which starts here

    def _align(self, n: int) -> None:
        self.pos += (4 - self.pos) % n

    def unpack(self, fmt: str) -> tuple:
        self._align(struct.calcsize(self.e + fmt[0]))
        values = struct.unpack_from(self.e + fmt, self.buf, self.pos)
        self.pos += struct.calcsize(self.e + fmt)
        return values

    def _count(self) -> int:
        self.pos += (4 - self.pos) % 4
        (n,) = self._u32.unpack_from(self.buf, self.pos)
        self.pos += 4
        return n

    def string(self) -> str:
        n = self._count()
        end = self.pos + n
        if n < 1 or end > len(self.buf):
            raise ValueError("string runs past the end")
        text = self.buf[self.pos:end - 1].decode("utf-8")
        self.pos = end
        return text

    def strings(self) -> list[str]:
        return [self.string() for _ in range(self._count())]

    def recalled(self, memo: list, parse):
        """``parse()`` of the bytes at the current position, recalled when the same bytes were
        parsed at the same position lately (a stream's channel names come in every message)."""
        start = self.pos
        for i, (at, raw, value, end) in enumerate(memo):
            if at == start and self.buf.startswith(raw, start):
                self.pos = end
                if i:
                    memo.insert(0, memo.pop(i))
                return value
        value = parse()
        memo.insert(0, (start, self.buf[start:self.pos], value, self.pos))
        del memo[_MEMO_SIZE:]
        return value

    def array(self, dtype: str) -> np.ndarray:
        n = self._count()
        if n == 0:  # Fast CDR aligns the elements only when there are any
            return np.empty(0, dtype=dtype)
        itemsize = np.dtype(dtype).itemsize
        self._align(itemsize)
        data = np.frombuffer(self.buf, dtype=self.e + dtype, count=n, offset=self.pos)
        self.pos += n * itemsize
        return data if self.e == "<" else data.astype("<" + dtype)

    def header_stamp(self) -> int:
        sec, nanosec = self.unpack("iI")
        self.string()  # frame_id
        return sec * 1_000_000_000 + nanosec


def encode_sample_block(block: Block, stamp_ns: int, test_id: str, run_id: str = "",
                        frame_id: str = "rig") -> bytes:
    """CDR bytes of a SampleBlock (little endian), as rclpy's serialize_message makes them."""
    w = _Writer()
    w.header(stamp_ns, frame_id)
    for text in (test_id, run_id, block.channel_id, block.unit):
        w.string(text)
    w.pack("dqB", float(block.sample_rate), int(block.first_index), int(block.filter_type))
    w.pack("H", int(block.cfc_class))
    w.array(block.data, "f8")
    return w.bytes()


def decode_sample_block(buf: bytes | memoryview) -> tuple[Block, int, str, str]:
    """(block, header stamp in ns, test id, run id) from the CDR bytes of a SampleBlock."""
    r = _Reader(buf, "SampleBlock")
    try:
        stamp_ns = r.header_stamp()
        test_id, run_id, channel_id, unit = r.string(), r.string(), r.string(), r.string()
        rate, first, ftype = r.unpack("dqB")
        (cfc,) = r.unpack("H")
        data = r.array("f8")
    except (struct.error, ValueError, UnicodeDecodeError) as err:
        raise CdrError(f"truncated or malformed SampleBlock: {err}") from None
    return Block(channel_id, unit, rate, first, data, ftype, cfc), stamp_ns, test_id, run_id


def decode_blocks(buf: bytes | memoryview, frame: bool) -> tuple[list[Block], int, str, str]:
    """(blocks, header stamp in ns, test id, run id) of a SampleFrame (``frame``) or a
    SampleBlock."""
    if frame:
        return decode_sample_frame(buf)
    block, stamp_ns, test_id, run_id = decode_sample_block(buf)
    return [block], stamp_ns, test_id, run_id


def encode_sample_frame(blocks: Sequence[Block], stamp_ns: int, test_id: str, run_id: str = "",
                        frame_id: str = "rig") -> bytes:
    """CDR bytes of a SampleFrame holding ``blocks`` (one sample rate, any lengths)."""
    rates = {float(b.sample_rate) for b in blocks}
    if len(rates) > 1:
        raise ValueError(f"a SampleFrame has one sample rate, got {sorted(rates)}")
    w = _Writer()
    w.header(stamp_ns, frame_id)
    w.string(test_id)
    w.string(run_id)
    w.pack("d", rates.pop() if rates else 0.0)
    w.strings([b.channel_id for b in blocks])
    w.strings([b.unit for b in blocks])
    w.array(np.array([b.first_index for b in blocks], dtype=np.int64), "i8")
    w.array(np.array([b.data.size for b in blocks], dtype=np.uint32), "u4")
    w.array(np.array([b.filter_type for b in blocks], dtype=np.uint8), "u1")
    w.array(np.array([b.cfc_class for b in blocks], dtype=np.uint16), "u2")
    w.array(np.concatenate([b.data for b in blocks]) if blocks else np.empty(0), "f8")
    return w.bytes()


def decode_sample_frame(buf: bytes | memoryview) -> tuple[list[Block], int, str, str]:
    """(blocks, header stamp in ns, test id, run id) from the CDR bytes of a SampleFrame."""
    r = _Reader(buf, "SampleFrame")
    try:
        stamp_ns = r.header_stamp()
        test_id, run_id = r.string(), r.string()
        (rate,) = r.unpack("d")
        ids, units = r.recalled(_frame_names_memo, lambda: (r.strings(), r.strings()))
        firsts, counts = r.array("i8"), r.array("u4")
        ftypes, classes = r.array("u1"), r.array("u2")
        data = r.array("f8")
    except (struct.error, ValueError, UnicodeDecodeError) as err:
        raise CdrError(f"truncated or malformed SampleFrame: {err}") from None
    n = len(ids)
    if not (len(units) == firsts.size == counts.size == ftypes.size == classes.size == n):
        raise CdrError("SampleFrame: per-channel fields of different lengths")
    ends = np.cumsum(counts, dtype=np.int64)
    if n and ends[-1] != data.size:
        raise CdrError(f"SampleFrame: sample counts add up to {ends[-1]}, data holds {data.size}")
    starts = ends - counts
    return ([Block(ids[i], units[i], rate, int(firsts[i]), data[starts[i]:ends[i]],
                   int(ftypes[i]), int(classes[i])) for i in range(n)], stamp_ns, test_id, run_id)
