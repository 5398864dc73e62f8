"""rosbag2 (MCAP, metadata version 9) writing and reading with rosbags, no ROS runtime needed.

Bags carry the message definitions (the .msg text of rigtwin_interfaces) embedded, so any
reader (rosbags' AnyReader, Foxglove, the mcap libraries) can decode them without this package.
"""
from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rosbags.highlevel import AnyReader
from rosbags.rosbag2 import StoragePlugin, Writer

from msgs_py import interfaces, messages, topics
from msgs_py.assembly import Gap, StreamAssembly
from msgs_py.cdr import decode_blocks
from msgs_py.channelset import ChannelSet


class BagError(ValueError):
    """A bag that cannot be read or written as asked (one-line message)."""


class BagWriter:
    """Writes a bag into a temporary folder beside ``path``; ``close()`` renames it into place.

    Nothing appears at ``path`` until the bag is complete; ``abort()`` leaves no trace.
    """

    def __init__(self, path: str | os.PathLike, overwrite: bool = False) -> None:
        self.path = Path(path)
        if self.path.exists() and not overwrite:
            raise BagError(f"refusing to overwrite existing {self.path}")
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._tmp_root = Path(tempfile.mkdtemp(prefix=f".{self.path.name}.", dir=self.path.parent))
        self._overwrite = overwrite
        self.store = interfaces.typestore()
        self._writer = Writer(self._tmp_root / self.path.name, version=9,
                              storage_plugin=StoragePlugin.MCAP)
        self._writer.open()
        self._connections: dict[str, Any] = {}
        self.messages = 0

    def connection(self, topic: str, msgtype: str) -> Any:
        conn = self._connections.get(topic)
        if conn is None:
            conn = self._writer.add_connection(topic, msgtype, typestore=self.store)
            self._connections[topic] = conn
        return conn

    def write_cdr(self, topic: str, msgtype: str, stamp_ns: int, cdr: bytes | memoryview) -> None:
        """Write an already serialised (CDR) message, as a live subscription delivers it raw."""
        self._writer.write(self.connection(topic, msgtype), stamp_ns, cdr)
        self.messages += 1

    def set_custom_data(self, key: str, value: str) -> None:
        """A key of metadata.yaml's custom_data (e.g. provenance of an imported file)."""
        self._writer.set_custom_data(key, value)

    def make(self, typename: str, **fields: Any):
        """``make`` for :mod:`msgs_py.messages`: a message of this bag's typestore."""
        return self.store.types[typename](**fields)

    def write(self, topic: str, msgtype: str, stamp_ns: int, msg: Any) -> None:
        self.write_cdr(topic, msgtype, stamp_ns, self.store.serialize_cdr(msg, msgtype))

    def close(self) -> Path:
        self._writer.close()
        if self.path.exists() and self._overwrite:
            shutil.rmtree(self.path)
        os.replace(self._tmp_root / self.path.name, self.path)
        self._tmp_root.rmdir()
        return self.path

    def abort(self) -> None:
        # the bag is being thrown away; its close state no longer matters
        with contextlib.suppress(Exception):
            self._writer.close()
        shutil.rmtree(self._tmp_root, ignore_errors=True)

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.close()
        else:
            self.abort()


# -- reading ------------------------------------------------------------------------------------

@dataclass
class BagContents:
    """What a rigtwin bag holds, reassembled: channels per stage, events, last criteria."""

    raw: ChannelSet | None = None
    filtered: ChannelSet | None = None
    events: dict[str, float] = field(default_factory=dict)
    test_id: str = ""
    scenario: str = ""
    criteria: list[dict] = field(default_factory=list)
    criteria_final: bool = False
    gaps: list[Gap] = field(default_factory=list)
    topics: dict[str, int] = field(default_factory=dict)
    custom: dict[str, str] = field(default_factory=dict)

    def channels(self, prefer: str = "raw") -> ChannelSet:
        other = "filtered" if prefer == "raw" else "raw"
        chset = getattr(self, prefer) or getattr(self, other)
        if chset is None:
            raise BagError("bag holds no sample blocks")
        return chset


@contextmanager
def open_bag(path: str | os.PathLike) -> Iterator[AnyReader]:
    """An AnyReader on a bag (folder, .mcap or .db3); whatever goes wrong while it is read
    becomes one BagError line."""
    path = Path(path)
    if not path.exists():
        raise BagError(f"bag not found: {path}")
    try:
        with AnyReader([path]) as reader:
            yield reader
    except BagError:
        raise
    except Exception as err:  # rosbags raises many types for damaged files; report one line
        reason = str(err).splitlines()[0] if str(err) else type(err).__name__
        raise BagError(f"cannot read bag {path}: {reason}") from None


def read_bag(path: str | os.PathLike, namespace: str = "") -> BagContents:
    """Read a rigtwin bag (folder with metadata.yaml, or one .mcap file) under ``namespace``."""
    path = Path(path)
    stages = {"raw": StreamAssembly(), "filtered": StreamAssembly()}
    out = BagContents()
    prefix = "/" + namespace.strip("/") if namespace.strip("/") else ""
    with open_bag(path) as reader:
        for sub in reader.readers:  # a bag folder's metadata.yaml custom_data, if any
            meta = getattr(getattr(sub, "storage", sub), "metadata", None)
            out.custom.update(getattr(meta, "custom", None) or {})
        wanted = [c for c in reader.connections if c.topic.startswith(prefix + "/rig/")]
        for conn, _stamp_ns, raw in reader.messages(connections=wanted):
            out.topics[conn.topic] = out.topics.get(conn.topic, 0) + 1
            if conn.msgtype in (interfaces.SAMPLE_BLOCK, interfaces.SAMPLE_FRAME):
                stage = topics.stage_of(conn.topic)
                if stage is None:
                    continue
                # the sample messages are read with the nodes' own CDR codec
                blocks, _, _ = decode_blocks(raw, conn.msgtype == interfaces.SAMPLE_FRAME)
                out.gaps += stages[stage].add_blocks(blocks)
                continue
            msg = reader.deserialize(raw, conn.msgtype)
            if conn.msgtype == interfaces.TEST_EVENT:
                out.events[messages.event_name(msg)] = float(msg.test_time)
                out.test_id, out.scenario = msg.test_id, msg.scenario
            elif conn.msgtype == interfaces.CRITERIA_REPORT and (msg.final or not out.criteria_final):
                out.criteria = [messages.criterion_from_message(c) for c in msg.criteria]
                out.criteria_final = bool(msg.final)
                out.test_id = out.test_id or msg.test_id
    out.raw = _to_channelset(stages["raw"], path)
    out.filtered = _to_channelset(stages["filtered"], path)
    return out


def _to_channelset(stage: StreamAssembly, path: Path) -> ChannelSet | None:
    try:
        chset = stage.overlapping()
    except ValueError as err:
        raise BagError(f"bag {path}: {err} within one stage") from None
    if stage.next_index and chset is None:
        raise BagError(f"bag {path}: channels do not overlap in time")
    return chset


def write_channelset_bag(path: str | os.PathLike, chset: ChannelSet, *, test_id: str,
                         scenario: str = "", events: dict[str, float] | None = None,
                         stage: str = "raw", filter_type: int = 0, cfc_class: int = 0,
                         criteria: list[dict] | None = None, block_period_s: float = 0.010,
                         overwrite: bool = False, stamp0_ns: int = 0,
                         custom_data: dict[str, str] | None = None,
                         filtered: ChannelSet | None = None) -> Path:
    """Write a channel set as sample-block topics (+ events, + a final criteria report).

    ``filtered`` (same time base) adds the filtered stage beside ``chset``'s, as a recording
    of the live graph has it; its blocks carry ``filter_type`` and ``cfc_class``.
    """
    from msgs_py.blocks import block_size_for, iter_blocks

    topic_of = topics.raw_topic if stage == "raw" else topics.filtered_topic
    with BagWriter(path, overwrite=overwrite) as bag:
        for key, value in (custom_data or {}).items():
            bag.set_custom_data(key, value)
        block_size = block_size_for(chset.fs, block_period_s)
        events = events or {}

        def stamp(t: float) -> int:
            return stamp0_ns + int(round((t - chset.t0) * 1e9)) if t >= chset.t0 else stamp0_ns

        for name in ("armed", "release", "impact"):
            if name in events:
                bag.write(topics.events_topic(), interfaces.TEST_EVENT, stamp(events[name]),
                          messages.test_event(bag.make, name, stamp(events[name]), test_id, scenario,
                                        events[name], chset.fs))
        stages = [(chset, topic_of, filter_type if filtered is None else 0,
                   cfc_class if filtered is None else 0)]
        if filtered is not None:
            stages.append((filtered, topics.filtered_topic, filter_type, cfc_class))
        for data, topic_fn, ftype, fclass in stages:
            for first_index, blocks in iter_blocks(data, block_size, ftype, fclass):
                t_ns = stamp(first_index / data.fs)
                for block in blocks:
                    bag.write(topic_fn(block.channel_id), interfaces.SAMPLE_BLOCK, t_ns,
                              messages.sample_block(bag.make, block, t_ns, test_id))
        t_end = chset.t0 + chset.n_samples / chset.fs
        if "end" in events:
            bag.write(topics.events_topic(), interfaces.TEST_EVENT, stamp(t_end),
                      messages.test_event(bag.make, "end", stamp(t_end), test_id, scenario, events["end"],
                                    chset.fs))
        if criteria is not None:
            bag.write(topics.criteria_topic(), interfaces.CRITERIA_REPORT, stamp(t_end),
                      messages.criteria_report(bag.make, criteria, stamp(t_end), test_id, True, t_end))
    return Path(path)
