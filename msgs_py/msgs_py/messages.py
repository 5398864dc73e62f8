"""One builder per rigtwin message type, for live rclpy messages and rosbags messages alike.

Each builder takes ``make(typename, **fields)``, the constructor of the message types at hand:
:func:`msgs_py.ros.messages.live` for rclpy, :meth:`msgs_py.bags.BagWriter.make` for a bag's
rosbags typestore. The fields of each message are spelled here and nowhere else.
"""
from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from msgs_py import interfaces
from msgs_py.assembly import StreamStatus
from msgs_py.blocks import EVENT_NAMES, Block

Make = Callable[..., Any]

TIME = "builtin_interfaces/msg/Time"
HEADER = "std_msgs/msg/Header"
CRITERION = f"{interfaces.PACKAGE}/msg/Criterion"
CHANNEL_SCORE = f"{interfaces.PACKAGE}/msg/ChannelScore"
# A ChannelScore of a bag written before scores were named values had one field per score: what
# each of those fields is called now
OLD_SCORE_FIELDS = {"iso_r": "iso18571.R", "iso_z": "iso18571.Z", "iso_ep": "iso18571.EP",
                    "iso_em": "iso18571.EM", "iso_es": "iso18571.ES",
                    "sprague_geers_m": "sprague_geers.M", "sprague_geers_p": "sprague_geers.P",
                    "sprague_geers_c": "sprague_geers.C", "russell_m": "russell.M",
                    "russell_p": "russell.P", "russell_c": "russell.C",
                    "wavelet_score": "wavelet.weighted_correlation",
                    "whole_correlation": "wavelet.signal_correlation",
                    "reference_peak": "peak.max.reference", "test_peak": "peak.max.test"}


def stamp(make: Make, stamp_ns: int):
    return make(TIME, sec=int(stamp_ns // 1_000_000_000), nanosec=int(stamp_ns % 1_000_000_000))


def header(make: Make, stamp_ns: int, frame_id: str = "rig"):
    return make(HEADER, stamp=stamp(make, stamp_ns), frame_id=frame_id)


def sample_block(make: Make, block: Block, stamp_ns: int, test_id: str, run_id: str = ""):
    return make(interfaces.SAMPLE_BLOCK, header=header(make, stamp_ns), test_id=test_id,
                run_id=run_id,
                channel_id=block.channel_id, unit=block.unit, sample_rate=float(block.sample_rate),
                first_sample_index=int(block.first_index), filter_type=int(block.filter_type),
                cfc_class=int(block.cfc_class),
                data=np.ascontiguousarray(block.data, dtype=np.float64))


def sample_frame(make: Make, blocks: Sequence[Block], stamp_ns: int, test_id: str,
                 run_id: str = ""):
    """A SampleFrame of ``blocks`` (one sample rate, any lengths; ValueError otherwise)."""
    rates = {float(b.sample_rate) for b in blocks}
    if len(rates) > 1:
        raise ValueError(f"a SampleFrame has one sample rate, got {sorted(rates)}")
    return make(interfaces.SAMPLE_FRAME, header=header(make, stamp_ns), test_id=test_id,
                run_id=run_id,
                sample_rate=rates.pop() if rates else 0.0,
                channel_ids=[b.channel_id for b in blocks], units=[b.unit for b in blocks],
                first_sample_indices=np.array([b.first_index for b in blocks], dtype=np.int64),
                sample_counts=np.array([b.data.size for b in blocks], dtype=np.uint32),
                filter_types=np.array([b.filter_type for b in blocks], dtype=np.uint8),
                cfc_classes=np.array([b.cfc_class for b in blocks], dtype=np.uint16),
                data=np.concatenate([b.data for b in blocks]).astype(np.float64, copy=False)
                if blocks else np.empty(0))


def test_event(make: Make, event: str, stamp_ns: int, test_id: str, scenario: str,
               test_time: float, sample_rate: float, first_sample_index: int | None = None,
               run_id: str = ""):
    """A TestEvent; its sample index is the test time on the sample grid. ``first_sample_index``
    (ARMED, and END for a consumer that missed ARMED): the index every stream of the test
    starts at, when known."""
    return make(interfaces.TEST_EVENT, header=header(make, stamp_ns),
                event=EVENT_NAMES.index(event), test_id=test_id, run_id=run_id, scenario=scenario,
                test_time=float(test_time), sample_index=int(round(test_time * sample_rate)),
                sample_rate=float(sample_rate), first_sample_known=first_sample_index is not None,
                first_sample_index=int(first_sample_index or 0))


def first_sample_of(msg) -> int | None:
    """The streams' first sample index an ARMED (or END) event announces (None: not given, or
    a recording from before the field existed)."""
    if event_name(msg) not in ("armed", "end") or not getattr(msg, "first_sample_known", False):
        return None
    return int(msg.first_sample_index)


def run_id_of(msg: Any) -> str:
    """The run id a message names ("" for one recorded before messages named their run)."""
    return str(getattr(msg, "run_id", ""))


def _verdict(c: Mapping[str, Any]) -> str:
    if "verdict" in c:
        return str(c["verdict"])
    return "" if c["pass"] is None else ("pass" if c["pass"] else "fail")


def criterion(make: Make, c: Mapping[str, Any]):
    """A Criterion from the command line's JSON dict (name, value, unit, limit, pass, time_s,
    verdict); ``passed`` is true only for a pass (or, without a limit, a judged value)."""
    verdict = _verdict(c)
    return make(CRITERION, name=c["name"],
                value=float(c["value"]) if c["value"] is not None else math.nan, unit=c["unit"],
                has_limit=c["limit"] is not None,
                limit=float(c["limit"]) if c["limit"] is not None else 0.0,
                passed=verdict in ("pass", ""), verdict=verdict,
                time_of_peak=float(c["time_s"]) if c["time_s"] is not None else math.nan,
                cfc_class=int(c.get("cfc") or 0))


@dataclass(frozen=True)
class Completeness:
    """What a report says of its data (msgs_py.assembly.StreamStatus, in message form)."""

    complete: bool = False
    verdict: str = "running"
    lost: Mapping[str, int] = field(default_factory=dict)  # channel -> samples missing
    duplicate_samples: int = 0
    repaired_samples: int = 0
    notes: Sequence[str] = ()

    @classmethod
    def of(cls, status: StreamStatus, verdict: str) -> Completeness:
        return cls(status.complete, verdict, status.lost, status.duplicate_samples,
                   status.repaired_samples, status.notes())

    def fields(self) -> dict[str, Any]:
        lost = {c: int(n) for c, n in self.lost.items() if n}
        return {"complete": bool(self.complete), "verdict": self.verdict,
                "lost_channels": list(lost), "lost_samples": np.asarray(list(lost.values()), dtype=np.int64),
                "duplicate_samples": int(self.duplicate_samples),
                "repaired_samples": int(self.repaired_samples), "notes": list(self.notes)}


def criteria_report(make: Make, criteria: Sequence[Mapping[str, Any]], stamp_ns: int,
                    test_id: str, final: bool, evaluated_until: float,
                    completeness: Completeness | None = None, run_id: str = ""):
    done = completeness or Completeness()
    return make(interfaces.CRITERIA_REPORT, header=header(make, stamp_ns), test_id=test_id,
                run_id=run_id,
                final=bool(final), evaluated_until=float(evaluated_until),
                criteria=[criterion(make, c) for c in criteria], **done.fields())


def completeness_of(msg: Any) -> Completeness | None:
    """The completeness a report message states; None for a report written before reports
    stated it (an old bag)."""
    if not hasattr(msg, "complete"):
        return None
    return Completeness(bool(msg.complete), msg.verdict,
                        dict(zip(msg.lost_channels, (int(n) for n in msg.lost_samples), strict=True)),
                        int(getattr(msg, "duplicate_samples", 0)),
                        int(getattr(msg, "repaired_samples", 0)), list(msg.notes))


def event_name(msg: Any) -> str:
    """The name (armed, release, impact, end) of a TestEvent message."""
    return EVENT_NAMES[msg.event]


def criterion_from_message(c: Any) -> dict:
    """A Criterion message (live or rosbags, also one written before criteria had a verdict)
    back as the command line's JSON dict."""
    verdict = getattr(c, "verdict", None)
    if verdict is None:  # an old bag: passed was the whole verdict
        verdict = ("pass" if c.passed else "fail") if c.has_limit else ""
    return {"name": c.name, "value": None if np.isnan(c.value) else float(c.value), "unit": c.unit,
            "limit": float(c.limit) if c.has_limit else None,
            "pass": (verdict == "pass") if verdict in ("pass", "fail") else None,
            "time_s": None if np.isnan(c.time_of_peak) else float(c.time_of_peak),
            "verdict": verdict, "cfc": int(getattr(c, "cfc_class", 0)) or None}


@dataclass(frozen=True)
class ChannelScores:
    """One channel's scores as a ChannelScore carries them: named numbers (NaN where undefined),
    named words, and why the channel has none (``error``, empty when it was scored)."""

    channel_id: str
    lag: float = math.nan
    values: Mapping[str, float] = field(default_factory=dict)
    texts: Mapping[str, str] = field(default_factory=dict)
    error: str = ""


def channel_score(make: Make, scores: ChannelScores):
    """A ChannelScore from one channel's named scores."""
    return make(CHANNEL_SCORE, channel_id=scores.channel_id, lag=float(scores.lag),
                names=list(scores.values),
                values=np.asarray([float(v) for v in scores.values.values()], dtype=np.float64),
                text_names=list(scores.texts), texts=[str(t) for t in scores.texts.values()],
                error=scores.error)


def channel_scores_of(msg: Any) -> ChannelScores:
    """A ChannelScore message (live or rosbags) back as named scores; one from a bag written
    before scores were named values reads with today's names (its NaN fields left out, its
    grade ``undefined`` read as the channel having no scores)."""
    if hasattr(msg, "names"):
        return ChannelScores(msg.channel_id, float(msg.lag),
                             dict(zip(msg.names, (float(v) for v in msg.values), strict=True)),
                             dict(zip(msg.text_names, msg.texts, strict=True)), msg.error)
    values = {new: float(getattr(msg, old)) for old, new in OLD_SCORE_FIELDS.items()
              if not math.isnan(getattr(msg, old))}
    if msg.iso_grade == "undefined":
        return ChannelScores(msg.channel_id, float(msg.lag), values, {}, "undefined")
    return ChannelScores(msg.channel_id, float(msg.lag), values, {"iso18571.grade": msg.iso_grade})


def comparison_report(make: Make, scores: Sequence[ChannelScores], stamp_ns: int,
                      test_id: str, reference_id: str, final: bool, evaluated_until: float,
                      completeness: Completeness | None = None, run_id: str = ""):
    done = completeness or Completeness()
    return make(interfaces.COMPARISON_REPORT, header=header(make, stamp_ns), test_id=test_id,
                run_id=run_id,
                reference_id=reference_id, final=bool(final),
                evaluated_until=float(evaluated_until),
                channels=[channel_score(make, s) for s in scores], **done.fields())


MARKER = "visualization_msgs/msg/Marker"
MARKER_KINDS = {"line_strip": 4, "line_list": 5}  # visualization_msgs/Marker type constants


def pitch_quaternion(theta):
    """(y, w) of the unit quaternion of a pitch ``theta`` in the x-z plane (θ > 0 turns +x
    towards +z: a rotation of −θ about +y; its x and z are 0); a float or an array."""
    half = -0.5 * np.asarray(theta, dtype=float)
    return np.sin(half), np.cos(half)


def marker_array(make: Make, stamp_ns: int, markers: Sequence[Mapping[str, Any]],
                 frame_id: str = "rig"):
    """A ``visualization_msgs/MarkerArray`` of a side view in the x-z plane (y = 0).

    Each of ``markers`` has ``id``, ``ns``, ``kind`` (``line_strip`` | ``line_list``),
    ``pose`` (x, z, θ: θ > 0 turns +x towards +z, a rotation of −θ about +y), ``points``
    ((P, 2) x, z in the marker's frame), ``rgba`` and ``width`` (m, the line width)."""
    head = header(make, stamp_ns, frame_id)
    out = []
    for m in markers:
        x, z, theta = (float(v) for v in m["pose"])
        qy, qw = (float(q) for q in pitch_quaternion(theta))
        pose = make("geometry_msgs/msg/Pose",
                    position=make("geometry_msgs/msg/Point", x=x, y=0.0, z=z),
                    orientation=make("geometry_msgs/msg/Quaternion", x=0.0, y=qy, z=0.0, w=qw))
        points = [make("geometry_msgs/msg/Point", x=float(px), y=0.0, z=float(pz))
                  for px, pz in np.asarray(m["points"], dtype=float)]
        r, g, b, a = (float(v) for v in m["rgba"])
        out.append(make(
            MARKER, header=head, ns=str(m["ns"]), id=int(m["id"]),
            type=MARKER_KINDS[m["kind"]], action=0, pose=pose,
            scale=make("geometry_msgs/msg/Vector3", x=float(m["width"]), y=0.0, z=0.0),
            color=make("std_msgs/msg/ColorRGBA", r=r, g=g, b=b, a=a),
            lifetime=make("builtin_interfaces/msg/Duration", sec=0, nanosec=0),
            frame_locked=False, points=points, colors=[], texture_resource="",
            texture=make("sensor_msgs/msg/CompressedImage", header=header(make, 0, ""),
                         format="", data=np.zeros(0, dtype=np.uint8)),
            uv_coordinates=[], text="", mesh_resource="",
            mesh_file=make("visualization_msgs/msg/MeshFile", filename="",
                           data=np.zeros(0, dtype=np.uint8)),
            mesh_use_embedded_materials=False))
    return make(interfaces.MARKER_ARRAY, markers=out)
