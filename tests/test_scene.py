"""The scene: the rig in side view over a run, in the bag of `rigtwin simulate`, as a
stick-figure animation, and (tests/test_graph_processes.py, tests/test_foxglove_view.py) live."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from msgs_py import interfaces, topics
from sim_nodes.solver import load_scenario, simulate
from sim_nodes.solver.scene import SCENE_RATE_HZ, Outline, Scene, markers, scene_of


def scene_tracks(bag: Path) -> dict[str, np.ndarray]:
    """Each marker's pose (x, z, θ) over the scene frames of a bag, by marker ns."""
    from rosbags.highlevel import AnyReader

    tracks: dict[str, list] = {}
    stamps = []
    with AnyReader([bag], default_typestore=interfaces.typestore()) as reader:
        conns = [c for c in reader.connections if c.topic == topics.scene_topic()]
        assert conns and conns[0].msgtype == interfaces.MARKER_ARRAY
        for conn, _, raw in reader.messages(connections=conns):
            msg = reader.deserialize(raw, conn.msgtype)
            assert {m.header.frame_id for m in msg.markers} == {"rig"}
            stamps.append(msg.markers[0].header.stamp.sec * 10**9 + msg.markers[0].header.stamp.nanosec)
            for m in msg.markers:
                q = m.pose.orientation
                theta = -2.0 * math.atan2(q.y, q.w)
                tracks.setdefault(m.ns, []).append((m.pose.position.x, m.pose.position.z, theta))
    assert np.all(np.diff(stamps) > 0), "scene frames out of order"
    return {ns: np.array(v) for ns, v in tracks.items()}


def test_a_body_point_turns_with_its_pitch():
    """θ > 0 turns the body's +x towards the rig's +z."""
    scene = Scene(("b",), np.zeros(1), np.zeros(1, int), np.array([[[1.0, 2.0, math.pi / 2]]]),
                  np.zeros((1, 2)), (Outline("b", 0, np.array([[1.0, 0.0]]), False, "rig"),), ())
    assert np.allclose(scene.world(0, 0, [[1.0, 0.0]]), [[1.0, 3.0]])
    assert np.allclose(scene.world(0, 0, [[0.0, 1.0]]), [[0.0, 2.0]])
    assert np.allclose(scene.world(0, -1, [[0.5, 0.5]]), [[0.5, 0.5]])


def test_the_scene_follows_the_run():
    scenario = load_scenario("drop-3m05")
    result = simulate(scenario)
    scene = scene_of(scenario, result.raw)
    raw = result.raw
    step = round(raw.fs / SCENE_RATE_HZ)
    assert np.allclose(np.diff(scene.times), step / raw.fs)
    assert scene.times[0] == pytest.approx(raw.t0) and scene.times.size == math.ceil(
        raw.displacement.shape[0] / step)
    pelvis = scene.body_names.index("pelvis")
    z = scene.poses[:, pelvis, 1]
    # moved by the run's own displacement of the pelvis, sampled every `step` samples
    assert np.allclose(z - z[0], raw.displacement[::step, raw.body("pelvis")]
                       - raw.displacement[0, raw.body("pelvis")])
    floor = scene.body_names.index("floor")
    assert np.ptp(scene.poses[:, floor, 2]) > 0  # the floor pitches (unequal residual strokes)
    frame = markers(scene, 100)
    assert len(frame) == len(scene.outlines) + len(scene.links)
    assert {m["kind"] for m in frame} <= {"line_strip", "line_list"}
    assert len({m["id"] for m in frame}) == len(frame)


def test_simulate_writes_the_scene_and_the_animation(rigtwin, tmp_path):
    out = tmp_path / "run"
    result = rigtwin("simulate", "drop-3m05", "--animate", "--out", str(out))
    assert result.code == 0, result.err
    tracks = scene_tracks(out / "drop-3m05")
    pelvis = tracks["pelvis"]
    assert pelvis.shape[0] > 300  # ~1 kHz over 0.35 s
    # the occupant falls onto the seat and is stopped: down by the impact speed's worth
    assert pelvis[0, 1] - pelvis[:, 1].min() > 0.3
    assert np.ptp(tracks["floor"][:, 2]) > 0
    from PIL import Image

    gif = Image.open(out / "animation.gif")
    assert gif.format == "GIF" and gif.n_frames > 100
    first = np.asarray(gif.convert("RGB"))
    gif.seek(gif.n_frames // 4)
    assert np.any(first != np.asarray(gif.convert("RGB"))), "the figure does not move"


def test_animate_draws_one_run(rigtwin, tmp_path):
    rigtwin("simulate", "vdt-8g", "--animate", "--repeats", "2", "--out",
            str(tmp_path / "x")).assert_one_line_error("--animate")
    assert not (tmp_path / "x").exists()


@pytest.mark.parametrize("name", ["drop-3m05", "drop-3m05-articulated", "vdt-10g-articulated"])
def test_the_scene_frames_from_one_template_are_the_messages_built_per_frame(name, monkeypatch):
    """Each frame's bytes, its template refilled, are those of its MarkerArray built and encoded
    on its own, across the chunks the frames' numbers are worked out in."""
    from msgs_py import interfaces
    from msgs_py.cdr import encode, make
    from msgs_py.messages import marker_array
    from sim_nodes import scene_messages

    monkeypatch.setattr(scene_messages, "CHUNK_FRAMES", 100)
    scenario = load_scenario(name)
    scene = scene_of(scenario, simulate(scenario).raw)
    frames = scene_messages.SceneFrames(scene)
    n = len(frames)
    assert n == scene.times.size > 200
    for f in (0, 1, 99, 100, 101, n // 2, n - 1, 3):  # forward across chunks, then back
        stamp_ns = 1_797_907_795_000_000_000 + f * 1_000_000
        assert frames.at(f, stamp_ns) == encode(marker_array(make, stamp_ns, markers(scene, f)),
                                                interfaces.MARKER_ARRAY), f
