"""What a run looks like: body poses over time and the outlines to draw them with.

The scene is a side view of the rig in its sagittal plane (rig frame: x forward, z up; pitch θ
rotates +x towards +z). Each body carries outlines fixed in its own frame (x forward, z up,
origin at its centre of mass), drawn at the body's pose ``(x, z, θ)``; links (elements,
cables, joints) are drawn as straight lines between two body-fixed points.

Where the scenario gives geometry (planar bodies: ``planar.position_m``, contact shapes and
surfaces, joint and cable points) the scene uses it. A body without geometry (a lumped mass of a
vertical rig) is drawn as a box whose area grows with its mass, stacked above the bodies it
stands on: a schematic of the lumped chain, as a lumped-mass diagram draws it, and moved by the
run's own displacements.

Pure numpy: no ROS types; :func:`markers` gives each frame as plain marker descriptions that
:func:`msgs_py.messages.marker_array` turns into a ``visualization_msgs/MarkerArray``
(sim_nodes.scene_messages: every frame's bytes from one such message).
"""
from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from sim_nodes.solver.model import RawResult
from sim_nodes.solver.scenario import BASE, Scenario

SCENE_RATE_HZ = 1000.0  # frames per second of sample time (the display rate)
SCHEMATIC_SPACING_M = 0.12  # vertical gap between stacked lumped bodies
SCHEMATIC_BOX_M = 0.10  # side of the box of a 10 kg lumped body (area scales with mass)
ELLIPSE_POINTS = 24
COLORS = {  # RGBA by role
    "rig": (0.55, 0.57, 0.60, 1.0),
    "seat": (0.20, 0.45, 0.80, 1.0),
    "occupant": (0.95, 0.65, 0.15, 1.0),
    "surface": (0.30, 0.30, 0.30, 1.0),
    "link": (0.60, 0.60, 0.60, 1.0),
    "belt": (0.85, 0.15, 0.15, 1.0),
}
OCCUPANT_WORDS = ("head", "neck", "torso", "thorax", "lumbar", "pelvis", "buttock", "flesh",
                  "upper_body", "arm", "leg", "thigh", "foot", "feet", "hand", "chest", "spine")
SEAT_WORDS = ("seat", "bucket", "pan", "cushion", "backrest")


@dataclass(frozen=True)
class Outline:
    """A polyline fixed in a body's frame: ``points`` (P, 2) as (x, z) in m."""

    name: str
    body: int
    points: np.ndarray
    closed: bool
    role: str


@dataclass(frozen=True)
class Link:
    """A straight line between a point of one body and a point of another (or of the base)."""

    name: str
    bodies: tuple[int, int]  # -1: the base
    points: tuple[tuple[float, float], tuple[float, float]]  # body-frame (x, z) of each end
    role: str


@dataclass(frozen=True)
class Scene:
    """Frames of a run: ``times`` (F,) s of test time, ``poses`` (F, n_body, 3) as x, z in m
    and θ in rad (rig frame), ``base`` (F, 2) the base's x, z; and what to draw."""

    body_names: tuple[str, ...]
    times: np.ndarray
    sample_index: np.ndarray  # (F,) index of each frame's sample since the test's time zero
    poses: np.ndarray
    base: np.ndarray
    outlines: tuple[Outline, ...]
    links: tuple[Link, ...]

    def world(self, frame, body: int, points: np.ndarray) -> np.ndarray:
        """Rig-frame (x, z) of body-frame ``points`` (P, 2) at ``frame`` (body -1: the base):
        (P, 2), or (F, P, 2) for an index array or a slice of frames."""
        points = np.asarray(points, dtype=float).reshape(-1, 2)
        if body < 0:
            base = self.base[frame]
            return points + (base[:, None, :] if base.ndim == 2 else base)
        pose = self.poses[frame, body]
        x, z, theta = (pose[..., i, None] for i in range(3))
        c, s = np.cos(theta), np.sin(theta)
        return np.stack((x + c * points[:, 0] - s * points[:, 1],
                         z + s * points[:, 0] + c * points[:, 1]), axis=-1)

    def segment(self, frame: int, link: Link) -> np.ndarray:
        """(2, 2) rig-frame ends of ``link`` at ``frame``."""
        return np.vstack([self.world(frame, b, p) for b, p in zip(link.bodies, link.points,
                                                                   strict=True)])


def _role(name: str) -> str:
    low = name.lower()
    if any(w in low for w in SEAT_WORDS):
        return "seat"
    if any(w in low for w in OCCUPANT_WORDS):
        return "occupant"
    return "rig"


def _ellipse(centre: Sequence[float], axes: Sequence[float], angle_deg: float) -> np.ndarray:
    phi = np.linspace(0.0, 2.0 * math.pi, ELLIPSE_POINTS, endpoint=False)
    a, b = axes
    c, s = math.cos(math.radians(angle_deg)), math.sin(math.radians(angle_deg))
    x, z = a * np.cos(phi), b * np.sin(phi)
    return np.column_stack((centre[0] + c * x - s * z, centre[1] + s * x + c * z))


def _capsule(start: Sequence[float], end: Sequence[float], radius: float) -> np.ndarray:
    p0, p1 = np.asarray(start, float), np.asarray(end, float)
    axis = p1 - p0
    angle = math.atan2(axis[1], axis[0])
    half = np.linspace(-math.pi / 2, math.pi / 2, ELLIPSE_POINTS // 2)
    cap1 = p1 + radius * np.column_stack((np.cos(angle + half), np.sin(angle + half)))
    cap0 = p0 + radius * np.column_stack((np.cos(angle + math.pi + half),
                                          np.sin(angle + math.pi + half)))
    return np.vstack((cap1, cap0))


def _box(width: float, height: float) -> np.ndarray:
    w, h = 0.5 * width, 0.5 * height
    return np.array([[-w, -h], [w, -h], [w, h], [-w, h]])


def _shape_points(shape: Mapping) -> np.ndarray:
    if shape.get("type") == "capsule":
        return _capsule(shape["from_m"], shape["to_m"], shape["radius_m"])
    return _ellipse(shape.get("centre_m", (0.0, 0.0)), shape["semi_axes_m"],
                    shape.get("angle_deg", 0.0))


def _surface_points(surface: Mapping) -> np.ndarray:
    normal = math.radians(surface.get("normal_deg", 90.0))
    tangent = np.array([math.sin(normal), -math.cos(normal)])
    half = 0.5 * surface.get("length_m", 0.4)
    point = np.asarray(surface.get("point_m", (0.0, 0.0)), float)
    return np.vstack((point - half * tangent, point + half * tangent))


def _home_positions(scenario: Scenario) -> dict[str, tuple[float, float]]:
    """Time-zero (x, z) of every body: its planar position, or a schematic place in the stack
    of lumped bodies (above the highest body it stands on through an element)."""
    params = scenario.params
    home: dict[str, tuple[float, float]] = {}
    for name, node in params["bodies"].items():
        planar = node.get("planar") if isinstance(node, Mapping) else None
        if planar is not None:
            home[name] = (float(planar["position_m"][0]), float(planar["position_m"][1]))
    if home:
        # in a rig with planar bodies, points on the other bodies (contact surfaces, cable
        # anchors) are given in the rig frame at time zero: those bodies' frames sit at its origin
        for part in (*scenario.rig.contacts, *scenario.rig.cables):
            for body in part.bodies:
                if body != BASE and body not in home:
                    home[body] = (0.0, 0.0)
    below: dict[str, list[str]] = {}
    for e in scenario.rig.elements:
        if e.law != "belt":  # a belt holds a body back, it does not carry it
            below.setdefault(e.upper, []).append(e.lower)
    height = {BASE: 0.0}
    visiting: set[str] = set()

    def place(name: str) -> float:
        if name in height:
            return height[name]
        if name in home:
            height[name] = home[name][1]
            return height[name]
        if name in visiting:  # a loop of elements: that path does not stack
            return 0.0
        visiting.add(name)
        under = [place(lower) for lower in below.get(name, ())]
        height[name] = (max(under) if under else 0.0) + SCHEMATIC_SPACING_M
        return height[name]

    for body in scenario.rig.bodies:
        if body.name not in home:
            home[body.name] = (0.0, place(body.name))
    return home


def geometry(scenario: Scenario) -> tuple[dict[str, tuple[float, float]], tuple[Outline, ...],
                                          tuple[Link, ...]]:
    """Home positions, outlines and links of a scenario's rig."""
    rig = scenario.rig
    params = scenario.params
    index = {b.name: i for i, b in enumerate(rig.bodies)}
    home = _home_positions(scenario)
    outlines: list[Outline] = []
    links: list[Link] = []
    drawn = set()
    for name, contact in (params.get("contacts") or {}).items():
        shape, surface = contact["shape"], contact["surface"]
        if shape["body"] in index:
            outlines.append(Outline(f"{name}.shape", index[shape["body"]], _shape_points(shape),
                                    True, _role(shape["body"])))
            drawn.add(shape["body"])
        if surface["body"] in index:
            outlines.append(Outline(f"{name}.surface", index[surface["body"]],
                                    _surface_points(surface), False, "surface"))
    for name, joint in (params.get("joints") or {}).items():
        for end in ("from", "to"):
            body = joint[end]
            if body in index:  # a bone from the body's centre to its joint point
                outlines.append(Outline(f"{name}.{end}", index[body],
                                        np.array([[0.0, 0.0], list(joint[f"{end}_point_m"])]),
                                        False, _role(body)))
                drawn.add(body)
    for body in rig.bodies:
        if body.name in drawn:
            continue
        side = SCHEMATIC_BOX_M * math.sqrt(body.mass_kg / 10.0)
        outlines.append(Outline(body.name, index[body.name],
                                _box(min(max(2.0 * side, 0.08), 0.6), min(max(side, 0.03), 0.09)),
                                True, _role(body.name)))
    for e in rig.elements:
        lower = -1 if e.lower == BASE else index[e.lower]
        upper = -1 if e.upper == BASE else index[e.upper]
        # schematic ends: the lever x on each body, at its centre height
        links.append(Link(e.name, (lower, upper), ((e.lower_x_m, 0.0), (e.upper_x_m, 0.0)),
                          "belt" if e.law == "belt" else "link"))
    for name, cable in (params.get("cables") or {}).items():
        ends = tuple(-1 if cable[k] == BASE else index[cable[k]] for k in ("from", "to"))
        links.append(Link(name, ends, (tuple(cable["from_point_m"]), tuple(cable["to_point_m"])),
                          "belt"))
    return home, tuple(outlines), tuple(links)


def body_poses(raw: RawResult, home: Mapping[str, tuple[float, float]]) -> np.ndarray:
    """(S, n_body, 3): each body's x, z (m) and θ (rad) in the rig frame at every sample."""
    topo = raw.model.topology
    n = len(topo.body_names)
    poses = np.zeros((raw.displacement.shape[0], n, 3))
    pose0 = raw.model.variants[raw.variant].pose0
    for i, name in enumerate(topo.body_names):
        x0, z0 = home[name]
        planar = topo.body_x[i] >= 0
        poses[:, i, 0] = x0 + (raw.displacement[:, topo.body_x[i]] if planar else 0.0)
        poses[:, i, 1] = z0 + raw.displacement[:, topo.body_dof[i]]
        if topo.body_pitch[i] >= 0:
            poses[:, i, 2] = raw.displacement[:, topo.body_pitch[i]]
            if planar:  # a planar body's pitch at time zero
                poses[:, i, 2] += pose0[i, 2]
    return poses


def scene_of(scenario: Scenario, raw: RawResult, rate_hz: float = SCENE_RATE_HZ) -> Scene:
    """The scene of a run kept with its full state (``simulate(..., full=True)``), one frame
    every ``round(fs / rate_hz)`` samples from the record's first sample."""
    if raw.displacement.shape[0] == 0:
        raise ValueError("the run kept no state (simulate with full=True)")
    if not rate_hz > 0:
        raise ValueError(f"scene rate must be > 0, got {rate_hz!r}")
    home, outlines, links = geometry(scenario)
    step = max(1, int(round(raw.fs / rate_hz)))
    rows = np.arange(0, raw.displacement.shape[0], step)
    first = int(round(raw.t0 * raw.fs))
    poses = body_poses(raw, home)[rows]
    base = np.zeros((rows.size, 2))
    if raw.model.topology.motion != 0:  # a prescribed base: it moves as the run's base sensor
        from sim_nodes.solver.model import base_motion

        bp = raw.model.variants[raw.variant].base
        base[:, 1] = [base_motion(raw.model.topology.motion, bp, raw.t0 + r / raw.fs,
                                  raw.model.gravity)[0] for r in rows]
    return Scene(tuple(raw.model.topology.body_names), raw.t0 + rows / raw.fs, first + rows,
                 poses, base, outlines, links)


def outline_poses(scene: Scene, frames=slice(None)) -> np.ndarray:
    """(F, n_outlines, 3): the pose (x, z, θ) each outline is drawn at in ``frames`` (an index
    array or a slice of the scene's frames): its body's, or the base's position with θ 0."""
    poses = scene.poses[frames]
    out = np.zeros((poses.shape[0], len(scene.outlines), 3))
    for k, o in enumerate(scene.outlines):
        if o.body >= 0:
            out[:, k] = poses[:, o.body]
        else:
            out[:, k, :2] = scene.base[frames]
    return out


def link_ends(scene: Scene, frames=slice(None)) -> np.ndarray:
    """(F, n_links, 2, 2): the rig-frame (x, z) of each link's two ends in ``frames``
    (:meth:`Scene.segment` for many frames at once)."""
    out = np.zeros((scene.poses[frames].shape[0], len(scene.links), 2, 2))
    for k, link in enumerate(scene.links):
        for end, (body, point) in enumerate(zip(link.bodies, link.points, strict=True)):
            out[:, k, end] = scene.world(frames, body, point)[:, 0]
    return out


def markers(scene: Scene, frame: int) -> list[dict]:
    """Plain marker descriptions of one frame (rig frame, y = 0 is the sagittal plane): each a
    dict with ``id``, ``ns``, ``kind`` ('line_strip' | 'line_list'), ``pose`` (x, z, θ),
    ``points`` (P, 2) in the marker's frame, ``rgba`` and ``width`` (m). The outlines come
    first, then the links; only the outlines' poses (:func:`outline_poses`) and the links'
    points (:func:`link_ends`) change from frame to frame."""
    poses, ends = outline_poses(scene, [frame])[0], link_ends(scene, [frame])[0]
    out = []
    for k, o in enumerate(scene.outlines):
        pts = np.vstack((o.points, o.points[:1])) if o.closed else o.points
        out.append({"id": k, "ns": o.name, "kind": "line_strip", "pose": tuple(poses[k]),
                    "points": pts, "rgba": COLORS[o.role],
                    "width": 0.012 if o.role == "occupant" else 0.008})
    for k, link in enumerate(scene.links):
        out.append({"id": len(scene.outlines) + k, "ns": link.name, "kind": "line_list",
                    "pose": (0.0, 0.0, 0.0), "points": ends[k], "rgba": COLORS[link.role],
                    "width": 0.006})
    return out

