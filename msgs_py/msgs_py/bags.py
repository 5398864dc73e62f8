"""rosbag2 (MCAP, metadata version 9) writing and reading with rosbags, no ROS runtime needed.

Bags carry the message definitions (the .msg text of rigtwin_interfaces) embedded, so any
reader (rosbags' AnyReader, Foxglove, the mcap libraries) can decode them without this package.
"""
from __future__ import annotations

import contextlib
import os
import shutil
import struct
import tempfile
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from rosbags.highlevel import AnyReader
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.rosbag2.storage_mcap import McapWriter

from msgs_py import interfaces, messages, topics
from msgs_py.assembly import Gap, StreamAssembly, StreamStatus
from msgs_py.cdr import decode_blocks
from msgs_py.channelset import ChannelSet
from msgs_py.errors import InputError
from msgs_py.files import check_regular_file
from msgs_py.inputs import block_problem
from msgs_py.runs import Admission, Run, RunGate

# metadata.yaml custom_data keys the recorder sets when a bag closes without its test's END
COMPLETE_KEY = "rigtwin.complete"
INCOMPLETE_REASON_KEY = "rigtwin.incomplete_reason"
# the stages a recorder was told to expect, "namespace:stage" comma-separated (namespace without
# slashes, empty for the root): a stage that never came is then read as wholly missing
EXPECTED_STAGES_KEY = "rigtwin.expected_stages"
# other runs' traffic a recorder heard and did not write, in words (one note per run)
FOREIGN_TRAFFIC_KEY = "rigtwin.foreign_traffic"


class BagError(InputError):
    """A bag that cannot be read or written as asked (one-line message)."""


class _ChunkedMcapWriter(McapWriter):
    """rosbags' MCAP storage with small chunks that reach the disk as they close.

    A chunk closes at ``CHUNK_BYTES`` or when :meth:`sync` is called (the recorder does every
    100 ms); each closed chunk is flushed to the operating system at once (it survives a
    killed process) and :meth:`sync` also fsyncs the file (it survives a power cut up to
    the last sync). Schemas and channels travel inside the chunks, so every closed chunk can
    be read back (``rigtwin bag recover``) without the summary a crash never wrote.
    """

    CHUNK_BYTES = 64 * 1024

    def write(self, connection, timestamp: int, data: bytes | memoryview) -> None:
        super().write(connection, timestamp, data)
        if self.chunk.bio.tell() > self.CHUNK_BYTES:
            self.close_chunk()
            self.bio.flush()

    def sync(self) -> None:
        if self.chunk.msgs:
            self.close_chunk()
        self.bio.flush()
        os.fsync(self.bio.fileno())


class _LiveWriter(Writer):
    STORAGE_PLUGINS = {**Writer.STORAGE_PLUGINS, StoragePlugin.MCAP: _ChunkedMcapWriter}


class BagWriter:
    """Writes a bag (rosbag2, MCAP storage, metadata version 9).

    By default into a temporary folder beside ``path``; ``close()`` renames it into place, so
    nothing appears at ``path`` until the bag is complete and ``abort()`` leaves no trace.
    ``live=True`` (a recorder) writes under the final name as it goes, in chunks of at most
    64 KiB that reach the disk as they close (:meth:`sync` closes one early and fsyncs):
    after a crash everything up to the last closed chunk is kept for :func:`recover_bag`.
    """

    def __init__(self, path: str | os.PathLike, overwrite: bool = False, live: bool = False) -> None:
        self.path = Path(path)
        # lexists: a dangling symlink is there too (a rename onto it would fail at close)
        if os.path.lexists(self.path) and not overwrite:
            raise BagError(f"refusing to overwrite existing {self.path}")
        if self.path.is_symlink():
            raise BagError(f"{self.path}: is a symlink; a bag is written as a new folder")
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._overwrite = overwrite
        self.live = live
        self.store = interfaces.typestore()
        self._tmp_root = None
        try:
            if live:
                if self.path.exists():
                    shutil.rmtree(self.path)
                self._writer = _LiveWriter(self.path, version=9, storage_plugin=StoragePlugin.MCAP)
            else:
                self._tmp_root = Path(tempfile.mkdtemp(prefix=f".{self.path.name}.",
                                                       dir=self.path.parent))
                self._writer = Writer(self._tmp_root / self.path.name, version=9,
                                      storage_plugin=StoragePlugin.MCAP)
            self._writer.open()
        except OSError as err:
            shutil.rmtree(self._tmp_root or self.path, ignore_errors=True)
            raise BagError(f"cannot write bag {self.path}: {disk_error_text(err)}") from None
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

    def sync(self) -> None:
        """A live bag: close the pending chunk and fsync the file (no-op otherwise)."""
        storage = self._writer.storage
        if self.live and isinstance(storage, _ChunkedMcapWriter):
            storage.sync()

    def write_metadata(self, values: dict[str, str]) -> None:
        """An MCAP metadata record named ``rigtwin`` in the file itself, at this point of it
        (a recorder writes what it expects before the first message, so that
        :func:`recover_bag` knows it without the metadata.yaml a crash never wrote)."""
        from io import BytesIO

        from rosbags.rosbag2.storage_mcap import write_record, write_string, write_uint32

        storage = self._writer.storage
        if not isinstance(storage, McapWriter):
            return
        if storage.chunk.msgs:
            storage.close_chunk()
        entries = BytesIO()
        for key, value in values.items():
            write_string(entries, key)
            write_string(entries, value)
        record = BytesIO()
        write_string(record, METADATA_RECORD)
        write_uint32(record, entries.tell())
        record.write(entries.getbuffer())
        write_record(storage.bio, 0x0C, record)
        storage.bio.flush()

    def set_custom_data(self, key: str, value: str) -> None:
        """A key of metadata.yaml's custom_data (e.g. provenance of an imported file)."""
        self._writer.set_custom_data(key, value)

    def make(self, typename: str, **fields: Any):
        """``make`` for :mod:`msgs_py.messages`: a message of this bag's typestore."""
        return self.store.types[typename](**fields)

    def write(self, topic: str, msgtype: str, stamp_ns: int, msg: Any) -> None:
        self.write_cdr(topic, msgtype, stamp_ns, self.store.serialize_cdr(msg, msgtype))

    def close(self) -> Path:
        try:
            self._writer.close()
            if self._tmp_root is None:
                return self.path
            if self.path.exists() and self._overwrite:
                shutil.rmtree(self.path)
            os.replace(self._tmp_root / self.path.name, self.path)
        except OSError as err:
            if self._tmp_root is not None:  # nothing half-written stays behind
                shutil.rmtree(self._tmp_root, ignore_errors=True)
            raise BagError(f"cannot write bag {self.path}: {disk_error_text(err)}") from None
        self._tmp_root.rmdir()
        return self.path

    def abort(self) -> None:
        # the bag is being thrown away; its close state no longer matters
        with contextlib.suppress(Exception):
            self._writer.close()
        shutil.rmtree(self._tmp_root or self.path, ignore_errors=True)

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.close()
        else:
            self.abort()


# -- recovering a bag whose writer was killed -------------------------------------------------

RECOVERED_KEY = "rigtwin.recovered"
# the MCAP metadata record a live bag starts with: what the recording expects (the expected
# stages), so that a bag recovered after its recorder died still knows it
METADATA_RECORD = "rigtwin"


@dataclass
class Recovered:
    path: Path  # the bag folder, now readable
    messages: int  # messages kept
    truncated_bytes: int  # bytes past the last whole record (a chunk being written at the crash)
    duration_s: float  # log time from the first to the last message kept
    kept_original: Path | None  # the damaged file, moved aside


def recover_bag(path: str | os.PathLike, out: str | os.PathLike | None = None) -> Recovered:
    """Rebuild a bag whose writer died (no summary, no metadata.yaml): every message of every
    whole chunk is read with the ``mcap`` library's stream reader (CRCs checked), written
    again with its writer (schemas, channels, chunk indexes, statistics, summary) and
    metadata.yaml is written for rosbag2 readers.

    In place (``out`` None) the damaged file is kept beside it as ``<name>.mcap.damaged``;
    with ``out`` the recovered bag is a new folder there and the damaged one is left as it
    is (a full disk: recover it onto another). What the recording expected (its
    ``rigtwin`` metadata record, written at its start) is kept, and the recovered bag is
    complete only when its END event and every expected stage, whole, are in it.
    Nothing half-written stays behind on failure (BagError, one line)."""
    from mcap.exceptions import McapError
    from mcap.records import Channel, Message, Metadata, Schema
    from mcap.stream_reader import StreamReader

    path = Path(path)
    if not path.exists():
        raise BagError(f"bag not found: {path}")
    folder = path if path.is_dir() else path.parent
    files = sorted(folder.glob("*.mcap")) if path.is_dir() else [path]
    if not files:
        raise BagError(f"{path}: no .mcap file to recover")
    src = files[0]
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    kept: list[Message] = []
    metadata: dict[str, dict[str, str]] = {}
    good_bytes = 0
    with open(src, "rb") as f:
        size = os.fstat(f.fileno()).st_size
        reader = StreamReader(f, skip_magic=False, emit_chunks=False, validate_crcs=True)
        try:
            for record in reader.records:
                if isinstance(record, Schema):
                    schemas[record.id] = record
                elif isinstance(record, Channel):
                    channels[record.id] = record
                elif isinstance(record, Message):
                    kept.append(record)
                elif isinstance(record, Metadata) and record.name == METADATA_RECORD:
                    metadata[record.name] = dict(record.metadata)
                good_bytes = f.tell()
        except (McapError, EOFError, ValueError, struct.error, OSError):
            pass  # the first record that is not whole: what the crash cut off
    kept = [m for m in kept if m.channel_id in channels and channels[m.channel_id].schema_id in schemas]
    if not channels:
        raise BagError(f"{src}: nothing recoverable (no whole chunk was written)")
    custom = _read_custom(folder / "metadata.yaml")
    custom.pop(COMPLETE_KEY, None)  # decided again from what was recovered
    for values in metadata.values():
        for key, value in values.items():
            custom.setdefault(key, value)
    custom.update({RECOVERED_KEY: "true",
                   INCOMPLETE_REASON_KEY: custom.get(INCOMPLETE_REASON_KEY)
                   or f"recovered after its recorder died: {len(kept)} messages of whole chunks kept"})
    dest = Path(out) if out is not None else folder
    if out is not None and os.path.lexists(dest):
        raise BagError(f"refusing to overwrite existing {dest}")
    work = Path(tempfile.mkdtemp(prefix=f".{dest.name}.", suffix=".recovering",
                                 dir=dest.parent)) if out is not None else None
    name = src.name if out is None else f"{dest.name}.mcap"
    tmp = (work / name) if work is not None else src.with_name(f".{src.name}.recovering")
    try:
        start, stop = _write_recovered(tmp, schemas, channels, kept, metadata)
        info_for = _recovered_info(name, schemas, channels, kept, start, stop)
        meta_dir = work if work is not None else folder
        _write_metadata_yaml(meta_dir, info_for(custom))
        if work is not None:
            contents = read_bag(work)
        else:  # read the rebuilt file where it is before the damaged one is moved aside
            contents = _read_rebuilt(tmp, meta_dir, name)
        problems = _recovery_problems(contents, custom)
        custom[COMPLETE_KEY] = "false" if problems else "true"
        if problems:
            custom[INCOMPLETE_REASON_KEY] = "; ".join([custom[INCOMPLETE_REASON_KEY], *problems])
        _write_metadata_yaml(meta_dir, info_for(custom))
        damaged = None
        if work is not None:
            os.rename(work, dest)
        else:
            damaged = src.with_name(src.name + ".damaged")
            os.replace(src, damaged)
            os.replace(tmp, src)
    except OSError as err:
        if work is not None:
            shutil.rmtree(work, ignore_errors=True)
        else:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)
        hint = "" if out is not None else "; recover it onto another disk with --out DIR"
        raise BagError(f"cannot recover {src}: {disk_error_text(err)}{hint}") from None
    return Recovered(dest, len(kept), size - good_bytes, (stop - start) / 1e9, damaged)


def _write_recovered(tmp: Path, schemas, channels, kept, metadata) -> tuple[int, int]:
    from mcap.writer import CompressionType
    from mcap.writer import Writer as McapLibWriter

    with open(tmp, "xb") as out:
        writer = McapLibWriter(out, compression=CompressionType.NONE)
        writer.start(profile="ros2", library="rigtwin bag recover")
        for name, values in metadata.items():
            writer.add_metadata(name, values)
        schema_ids = {sid: writer.register_schema(s.name, s.encoding, s.data) for sid, s in schemas.items()}
        channel_ids = {cid: writer.register_channel(c.topic, c.message_encoding, schema_ids[c.schema_id],
                                                    c.metadata)
                       for cid, c in channels.items() if c.schema_id in schema_ids}
        for m in kept:
            writer.add_message(channel_ids[m.channel_id], m.log_time, m.data, m.publish_time, m.sequence)
        writer.finish()
        out.flush()
        os.fsync(out.fileno())
    return min((m.log_time for m in kept), default=0), max((m.log_time for m in kept), default=0)


def _recovered_info(name: str, schemas, channels, kept, start: int, stop: int):
    counts: dict[int, int] = {}
    for m in kept:
        counts[m.channel_id] = counts.get(m.channel_id, 0) + 1

    def info(custom: dict[str, str]) -> dict:
        return {"version": 9, "storage_identifier": "mcap", "relative_file_paths": [name],
                "duration": {"nanoseconds": stop - start},
                "starting_time": {"nanoseconds_since_epoch": start},
                "message_count": len(kept),
                "topics_with_message_count": [
                    {"topic_metadata": {"name": c.topic, "type": schemas[c.schema_id].name,
                                        "serialization_format": c.message_encoding,
                                        "offered_qos_profiles": c.metadata.get("offered_qos_profiles", ""),
                                        "type_description_hash": ""},
                     "message_count": counts.get(cid, 0)}
                    for cid, c in channels.items() if c.schema_id in schemas],
                "compression_format": "", "compression_mode": "",
                "files": [{"path": name, "starting_time": {"nanoseconds_since_epoch": start},
                           "duration": {"nanoseconds": stop - start}, "message_count": len(kept)}],
                "custom_data": dict(custom), "ros_distro": "rosbags"}
    return info


def _write_metadata_yaml(folder: Path, info: dict) -> None:
    meta_path = folder / "metadata.yaml"
    tmp_meta = meta_path.with_name(".metadata.yaml.tmp")
    try:
        with open(tmp_meta, "w") as f:
            f.write(yaml.safe_dump({"rosbag2_bagfile_information": info}, sort_keys=False))
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp_meta, meta_path)
    except OSError:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp_meta)
        raise


def _read_rebuilt(tmp: Path, folder: Path, name: str) -> BagContents:
    """read_bag of the rebuilt file ``tmp`` (its metadata.yaml naming ``name`` in ``folder``),
    through a folder of links, before it replaces the damaged file."""
    view = Path(tempfile.mkdtemp(prefix=".recovered.", dir=folder))
    try:
        os.link(tmp, view / name)
        os.link(folder / "metadata.yaml", view / "metadata.yaml")
        return read_bag(view)
    finally:
        shutil.rmtree(view, ignore_errors=True)


def _recovery_problems(contents: BagContents, custom: dict[str, str]) -> list[str]:
    """Why a recovered recording is not whole: its END event, or an expected stage, missing."""
    out = []
    if "end" not in contents.events:
        out.append("no END event recovered")
    for stage, st in contents.status.items():
        if not st.complete:
            out.append(f"{stage}: {st.lost_samples} samples missing")
    expected = [e for e in custom.get(EXPECTED_STAGES_KEY, "").split(",") if e]
    for entry in expected:
        ns, _, stage = entry.partition(":")
        if not ns and stage not in contents.status:
            out.append(f"{stage}: expected, never recorded")
    return out


def disk_error_text(err: OSError) -> str:
    """One line for an OSError of writing: a full disk named as such, with the file."""
    import errno

    where = f" ({err.filename})" if getattr(err, "filename", None) else ""
    if err.errno in (errno.ENOSPC, errno.EDQUOT):
        return f"the disk is full (no space left on device){where}"
    return f"{err.strerror or err}{where}"


def _read_custom(meta_path: Path) -> dict[str, str]:
    if not meta_path.is_file():
        return {}
    try:
        info = yaml.safe_load(meta_path.read_text()) or {}
    except yaml.YAMLError:
        return {}
    return dict((info.get("rosbag2_bagfile_information") or {}).get("custom_data") or {})


# -- reading ------------------------------------------------------------------------------------

@dataclass
class BagContents:
    """What a rigtwin bag holds, reassembled: channels per stage, events, last criteria and
    comparison reports."""

    raw: ChannelSet | None = None
    filtered: ChannelSet | None = None
    events: dict[str, float] = field(default_factory=dict)
    test_id: str = ""
    scenario: str = ""
    criteria: list[dict] = field(default_factory=list)
    criteria_final: bool = False
    criteria_completeness: messages.Completeness | None = None  # as the final report states it
    comparison: list[messages.ChannelScores] = field(default_factory=list)  # last (final) comparison
    comparison_final: bool = False
    gaps: list[Gap] = field(default_factory=list)
    topics: dict[str, int] = field(default_factory=dict)
    custom: dict[str, str] = field(default_factory=dict)
    status: dict[str, StreamStatus] = field(default_factory=dict)  # per stage present
    run_id: str = ""  # the run the bag's test belongs to ("" for a recording from before run ids)
    foreign: list[str] = field(default_factory=list)  # other runs' traffic found, in words

    @property
    def start_unknown(self) -> bool:
        """A recording of a test (it has test events, or its recorder's metadata) without its
        ARMED event: samples before its first block may be missing, uncounted."""
        recorded = bool(self.events) or COMPLETE_KEY in self.custom or EXPECTED_STAGES_KEY in self.custom
        return recorded and "armed" not in self.events

    @property
    def complete(self) -> bool:
        """Every stage reached the test's END with no sample missing (a bag with no test
        events at all, e.g. an imported file, is judged by its streams alone), the test's
        start is known, and the recorder did not mark the bag incomplete."""
        return (bool(self.status) and all(s.complete for s in self.status.values())
                and not self.start_unknown and self.custom.get(COMPLETE_KEY, "true") != "false"
                and not self.foreign)

    def problems(self) -> list[str]:
        """Why the bag is incomplete, in words (empty when it is complete)."""
        out = list(self.foreign)
        if self.custom.get(COMPLETE_KEY) == "false":
            out.append(self.custom.get(INCOMPLETE_REASON_KEY) or "marked incomplete by its recorder")
        if self.events and "end" not in self.events:
            out.append("no END event")
        if self.start_unknown:
            out.append("no ARMED event: where the test starts is unknown, so samples before "
                       "the first block may be missing")
        for stage, st in self.status.items():
            if not st.start_known and not self.start_unknown:  # (said once above)
                out.append(f"{stage}: the test's start (ARMED) is not in the bag")
            if st.lost_samples:
                out.append(f"{stage}: {st.lost_samples} samples missing (" + ", ".join(
                    f"{c} {n}" for c, n in st.lost.items() if n) + ")")
        if not self.status:
            out.append("no sample blocks")
        return out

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
    recover = f"rebuild it with `rigtwin bag recover {path}` (or `--out DIR` onto another disk)"
    # a device or a FIFO in a bag's place would be read forever or block
    for member in ([path / "metadata.yaml", *path.glob("*.mcap"), *path.glob("*.db3")]
                   if path.is_dir() else [path]):
        if os.path.lexists(member):
            check_regular_file(member, BagError, "a bag file")
    if path.is_dir() and not (path / "metadata.yaml").exists() and any(path.glob("*.mcap")):
        raise BagError(f"{path}: damaged bag: no metadata.yaml (its recorder was killed or its "
                       f"disk was full before it closed the bag); {recover}")
    try:
        with AnyReader([path]) as reader:
            yield reader
    except BagError:
        raise
    except Exception as err:  # rosbags raises many types for damaged files; report one line
        reason = str(err).splitlines()[0] if str(err) else type(err).__name__
        raise BagError(f"cannot read bag {path}: damaged ({reason}); {recover}") from None


def has_run_id(conn: Any) -> bool:
    """Whether a bag connection's message type has the run_id field (recordings from before run
    ids lack it; their sample messages have the older CDR layout)."""
    msgdef = getattr(conn, "msgdef", None)
    text = str(getattr(msgdef, "data", msgdef) or "")
    return not text or "run_id" in text


def bag_run(reader: AnyReader, connections: list) -> Run | None:
    """The run a bag's test belongs to: the one its first ARMED names, else its first event's,
    else its first criteria report's; None when it has neither (an imported file: the run of
    its first block)."""
    for types, armed_only in (([interfaces.TEST_EVENT], True), ([interfaces.TEST_EVENT], False),
                              ([interfaces.CRITERIA_REPORT], False)):
        conns = [c for c in connections if c.msgtype in types]
        if not conns:  # (no connections would read every message)
            continue
        for conn, _stamp_ns, raw in reader.messages(connections=conns):
            msg = reader.deserialize(raw, conn.msgtype)
            if not armed_only or messages.event_name(msg) == "armed":
                return Run(msg.test_id, messages.run_id_of(msg))
    return None


def read_bag(path: str | os.PathLike, namespace: str = "") -> BagContents:
    """Read a rigtwin bag (folder with metadata.yaml, or one .mcap file) under ``namespace``.

    Only the bag's own run (:func:`bag_run`) is read: blocks, events and reports of any other
    test or run are foreign traffic, named in ``foreign``, and a bag holding any is not
    complete. The test's start is the one its ARMED (or END) names, never guessed from the
    blocks (a bag from before ARMED named it: its earliest block, as it was then read)."""
    path = Path(path)
    stages = {"raw": StreamAssembly(), "filtered": StreamAssembly()}
    out = BagContents()
    end_index = first_index = None
    legacy = False
    prefix = "/" + namespace.strip("/") if namespace.strip("/") else ""
    with open_bag(path) as reader:
        for sub in reader.readers:  # a bag folder's metadata.yaml custom_data, if any
            meta = getattr(getattr(sub, "storage", sub), "metadata", None)
            out.custom.update(getattr(meta, "custom", None) or {})
        wanted = [c for c in reader.connections if c.topic.startswith(prefix + "/rig/")]
        # the bag's run first (else its first block's); every other test or run is foreign
        gate = RunGate(one_test=True)
        if (run := bag_run(reader, wanted)) is not None:
            gate.admit(run.test_id, run.run_id)

        def mine(test_id: str, run_id: str, samples: int = 0) -> bool:
            return gate.admit(test_id, run_id, samples) is not Admission.FOREIGN
        for conn, _stamp_ns, raw in reader.messages(connections=wanted):
            out.topics[conn.topic] = out.topics.get(conn.topic, 0) + 1
            if conn.msgtype in (interfaces.SAMPLE_BLOCK, interfaces.SAMPLE_FRAME):
                stage = topics.stage_of(conn.topic)
                if stage is None:
                    continue
                # the sample messages are read with the nodes' own CDR codec
                legacy = legacy or not has_run_id(conn)
                blocks, _, test_id, run_id = decode_blocks(
                    raw, conn.msgtype == interfaces.SAMPLE_FRAME, has_run_id(conn))
                for block in blocks:
                    if problem := block_problem(block):
                        raise BagError(f"bag {path}: {conn.topic}: block at sample "
                                       f"{block.first_index}: {problem}")
                if mine(test_id, run_id, sum(b.data.size for b in blocks)):
                    out.gaps += stages[stage].add_blocks(blocks)
                continue
            if conn.msgtype not in (interfaces.TEST_EVENT, interfaces.CRITERIA_REPORT,
                                    interfaces.COMPARISON_REPORT):
                continue  # counted only (the scene, diagnostics)
            msg = reader.deserialize(raw, conn.msgtype)
            if not mine(msg.test_id, messages.run_id_of(msg)):
                continue
            if conn.msgtype == interfaces.TEST_EVENT:
                out.events[messages.event_name(msg)] = float(msg.test_time)
                out.test_id, out.scenario = msg.test_id, msg.scenario
                if messages.event_name(msg) == "end":
                    end_index = int(msg.sample_index)
                first_index = messages.first_sample_of(msg) if first_index is None else first_index
            elif conn.msgtype == interfaces.CRITERIA_REPORT and (msg.final or not out.criteria_final):
                out.criteria = [messages.criterion_from_message(c) for c in msg.criteria]
                out.criteria_final = bool(msg.final)
                out.criteria_completeness = messages.completeness_of(msg)
                out.test_id = out.test_id or msg.test_id
            elif conn.msgtype == interfaces.COMPARISON_REPORT and (msg.final or not out.comparison_final):
                out.comparison = [messages.channel_scores_of(c) for c in msg.channels]
                out.comparison_final = bool(msg.final)
        out.run_id = gate.run_id
        out.test_id = out.test_id or gate.test_id
        out.foreign = gate.notes()
    out.raw = _to_channelset(stages["raw"], path)
    out.filtered = _to_channelset(stages["filtered"], path)
    # every stage must carry every channel the bag has, over the whole test
    channels = sorted({c for stage in stages.values() for c in stage.next_index})
    stop = max((i for stage in stages.values() for i in stage.next_index.values()), default=None)
    expected = {e.split(":", 1)[1] for e in out.custom.get(EXPECTED_STAGES_KEY, "").split(",")
                if e.count(":") == 1 and e.split(":", 1)[0] == namespace.strip("/")}
    earliest = min((i for stage in stages.values() for i in stage.first_index.values()), default=None)
    if first_index is None and (not out.events or legacy):
        # no test events (an imported file), or a recording from before ARMED named the
        # streams' start: the streams' own start is all there is
        first_index = earliest
    for name, stage in stages.items():
        if not stage.next_index and not (name in expected and channels):
            continue
        stage.channels = tuple(channels)
        if first_index is not None:  # count what is missing before the streams' first blocks
            stage.start(first_index)
        if end_index is not None:
            stage.end(end_index)
        elif not out.events and stop is not None:
            stage.end(stop)  # no test events (an imported file): the streams' own end
        out.status[name] = stage.status(foreign=tuple(out.foreign))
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
                         filtered: ChannelSet | None = None,
                         first_sample_index: int | None = None,
                         scene: Sequence[tuple[float, Callable[[int], bytes]]] = ()) -> Path:
    """Write a channel set as sample-block topics (+ events, + a final criteria report).

    ``filtered`` (same time base) adds the filtered stage beside ``chset``'s, as a recording
    of the live graph has it; its blocks carry ``filter_type`` and ``cfc_class``.
    ``first_sample_index``: the index the ARMED event announces for the test's streams (a
    recording whose streams start later than that lacks their beginning); by default the
    channel set's own first sample.
    ``scene``: (test time s, frame) of the side view, ``frame(stamp_ns)`` the CDR bytes of its
    ``visualization_msgs/MarkerArray`` at that stamp (sim_nodes.scene_messages.SceneFrames),
    written to the scene topic.
    """
    from msgs_py.blocks import block_size_for, iter_blocks

    topic_of = topics.raw_topic if stage == "raw" else topics.filtered_topic
    if first_sample_index is None:
        first_sample_index = chset.first_index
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
                                              events[name], chset.fs,
                                              first_sample_index if name == "armed" else None))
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
        for t, frame in scene:
            bag.write_cdr(topics.scene_topic(), interfaces.MARKER_ARRAY, stamp(t), frame(stamp(t)))
        t_end = chset.t0 + chset.n_samples / chset.fs
        if "end" in events:
            bag.write(topics.events_topic(), interfaces.TEST_EVENT, stamp(t_end),
                      messages.test_event(bag.make, "end", stamp(t_end), test_id, scenario, events["end"],
                                    chset.fs))
        if criteria is not None:
            bag.write(topics.criteria_topic(), interfaces.CRITERIA_REPORT, stamp(t_end),
                      messages.criteria_report(bag.make, criteria, stamp(t_end), test_id, True, t_end))
    return Path(path)
