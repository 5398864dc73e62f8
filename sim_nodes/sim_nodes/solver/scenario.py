"""Scenario files: a rig as data, its validation and ``PATH=VALUE`` overrides.

A scenario is a nested YAML mapping in SI units (``sim_nodes/scenarios/*.yaml``):

* ``base``: the base motion, ``motion: drop`` (free fall from ``height_m`` onto a fixed ground),
  ``motion: pulse`` (the base, a carriage, free-falls and is then decelerated by ``pulse``) or
  ``motion: sled`` (the base, a sled travelling along ``pulse.direction_deg`` of the rig plane,
  is decelerated by ``pulse``; gravity points along ``base.gravity_deg``, angles from the rig's
  +x towards +z; the rig is run in the sled's frame);
* ``bodies``: name -> ``mass_kg`` (and ``pitch_inertia_kgm2`` for a body that also pitches);
* ``elements``: name -> ``law`` (one of :data:`laws.LAWS`), ``from`` / ``to`` (bodies or
  ``base``; ``from`` is the lower end), optional lever arms ``from_x_m`` / ``to_x_m`` on
  pitching bodies, and the law's parameters;
* ``sensors``: catalogue channel -> ``body`` (its accelerometer, optional ``x_m``; on a planar
  body ``point_m`` and ``axis: x | z``), ``element`` with ``quantity: force | stroke``, ``joint``
  (force on a body axis), ``cable`` (tension) or ``contact`` (``stroke``: penetration, or force);
* planar bodies (``bodies.NAME.planar``: x, z and pitch, large angles) and the planar sections
  ``joints`` (revolute, translational), ``contacts`` (a body-fixed ellipse or capsule on a flat
  body-fixed surface, the normal force from any law of :data:`laws.LAWS`) and ``cables`` (pull
  only): :mod:`planar`; a point on a body without ``planar`` is given in the rig frame at time
  zero (its x and pitch stay locked);
* components (:mod:`components`): sections such as ``occupant`` or ``cushion`` with a ``form``
  that expand into bodies, elements and sensors;
* ``record`` and ``daq``.

Any problem raises :class:`ScenarioError` with a one-line message naming the key.
"""
from __future__ import annotations

import copy
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

from msgs_py.catalogue import CATALOGUE
from msgs_py.files import load_yaml, load_yaml_file
from msgs_py.inputs import MAX_SAMPLE_RATE_HZ
from sim_nodes.solver import components
from sim_nodes.solver.components import COMPONENTS, CUSHION_FILE, apply_cushion_file, expand
from sim_nodes.solver.laws import LAWS
from sim_nodes.solver.schema import ScenarioError, check_section, check_value

__all__ = ["Scenario", "ScenarioError", "check_section", "check_value", "load_scenario"]

SCENARIO_DIR = Path(__file__).resolve().parent.parent / "scenarios"
BASE = "base"  # the pseudo-body of the base (ground, or the prescribed carriage)
# components that build planar parts (an occupant's joints, contacts, belts) name them here:
# ``expand_planar(checked) -> {"joints": {...}, "contacts": {...}, "cables": {...}}`` of raw
# sections, checked like a scenario's own
expand_planar = getattr(components, "expand_planar", None)


_DAQ_QUANTITY = {"noise_std": "nonnegative", "offset": "any", "bits": "int:positive",
                 "full_scale": "positive"}
RECORD = {"fs_hz": "positive", "substeps": "int:positive", "pretrigger_s": "nonnegative",
          "duration_s": "positive", "settle_s": "nonnegative", "subcycles": "int:positive"}
# What a scenario (or an override) may ask of a run: beyond these the arrays alone would not fit
# in memory (a run keeps every channel's samples; 2 million float64 samples of 30 channels are
# 0.5 GB) or the kernel would run for hours. The rate bound is the file readers' (1 MHz).
MAX_RECORD_FS_HZ = MAX_SAMPLE_RATE_HZ
MAX_RECORD_S = 60.0  # pretrigger_s + duration_s: an impact test records well under a second
MAX_SETTLE_S = 10.0
MAX_RECORD_SAMPLES = 2_000_000  # per channel
MAX_SOLVER_STEPS = 100_000_000  # samples x substeps
DAQ = {"enabled": "bool", "seed": "int:nonnegative", "acceleration": _DAQ_QUANTITY,
       "force": _DAQ_QUANTITY, "displacement": _DAQ_QUANTITY}
BASE_RULES = {"motion": "choice:drop|pulse|sled", "height_m": "nonnegative",
              "armed_lead_s": "nonnegative", "gravity_deg": "any"}
PULSE = {"shape": "choice:half-sine", "peak_g": "positive", "duration_s": "positive",
         "rise_s": "positive"}
# a sled's pulse: a triangle (or half-sine) of ``rise_s`` up and ``fall_s`` down, or of
# ``duration_s`` in all; Δv = ½·peak·duration for the triangle
SLED_PULSE = {"shape": "choice:half-sine|triangle", "peak_g": "positive", "rise_s": "positive",
              "fall_s": "positive", "duration_s": "positive", "direction_deg": "any"}
REPEATS = {"peak_g_cv": "nonnegative", "gap_m_max": "nonnegative"}
PLANAR_BODY = {"inertia_kgm2": "positive", "position_m": "floats", "pitch_deg": "any",
               "velocity_mps": "floats", "pitch_rate_dps": "any"}
# ``planar`` is checked on its own (its keys have defaults), after the components' bodies join
BODY = {"mass_kg": "positive", "pitch_inertia_kgm2": "positive", "planar": "mapping"}
ROTATION = {"stiffness_nmprad": "nonnegative", "damping_nmsprad": "nonnegative",
            "friction_nm": "nonnegative", "slip_speed_radps": "positive", "range_deg": "floats",
            "stop_stiffness_nmprad": "nonnegative", "stop_damping_nmsprad": "nonnegative",
            "presliding_rad": "positive"}
# presliding_rad: a clamped friction joint's elastic micro-slip before it slides (~10 µm at a
# ~10 mm friction radius), assumed
ROTATION_DEFAULTS = {"stiffness_nmprad": 0.0, "damping_nmsprad": 0.0, "friction_nm": 0.0,
                     "slip_speed_radps": 0.05, "range_deg": None, "stop_stiffness_nmprad": 0.0,
                     "stop_damping_nmsprad": 0.0, "presliding_rad": 1.0e-3}
JOINT = {"type": "choice:revolute|translational", "from": "str", "from_point_m": "floats",
         "to": "str", "to_point_m": "floats", "stiffness_npm": "positive",
         "damping_nspm": "nonnegative", "rotation": "mapping", "axis_deg": "any", "family": "str"}
CABLE = {"from": "str", "from_point_m": "floats", "to": "str", "to_point_m": "floats",
         "stiffness_npm": "positive", "damping_nspm": "nonnegative", "slack_m": "nonnegative",
         "pretension_n": "nonnegative", "family": "str"}
SURFACE = {"body": "str", "point_m": "floats", "normal_deg": "any", "length_m": "positive"}
SHAPES = {"ellipse": {"body": "str", "type": "str", "centre_m": "floats", "semi_axes_m": "floats",
                      "angle_deg": "any"},
          "capsule": {"body": "str", "type": "str", "from_m": "floats", "to_m": "floats",
                      "radius_m": "positive"}}
CONTACT_COMMON = {"surface": "mapping", "shape": "mapping", "law": "str", "friction": "nonnegative",
                  "slip_speed_mps": "positive", "presliding_m": "positive", "family": "str"}
ELEMENT_COMMON = {"law": "str", "from": "str", "to": "str", "from_x_m": "any", "to_x_m": "any",
                  "family": "str"}
SENSOR = {"body": "str", "x_m": "any", "point_m": "floats", "axis": "choice:x|z",
          "element": "str", "joint": "str", "cable": "str", "contact": "str",
          "quantity": "choice:force|stroke"}
SPECIMEN = {"cells": "positive"}  # what a component test's specimen is made of
TOP_LEVEL = ("name", "description", "family", "base", "pulse", "bodies", "elements", "sensors",
             "record", "daq", "repeats", "specimen", "joints", "contacts", "cables")


@dataclass(frozen=True)
class Planar:
    """A body's planar degrees of freedom: pitch inertia about the CG, CG and pitch at time zero,
    its own velocity at the start of the record (added to the fall's)."""

    inertia_kgm2: float
    position_m: tuple[float, float]
    pitch_deg: float
    velocity_mps: tuple[float, float] = (0.0, 0.0)
    pitch_rate_dps: float = 0.0


@dataclass(frozen=True)
class Body:
    name: str
    mass_kg: float
    pitch_inertia_kgm2: float | None = None
    planar: Planar | None = None


@dataclass(frozen=True)
class Joint:
    """A penalty joint from body ``lower`` to body ``upper`` (either may be the base).

    ``rotation`` holds the rotational keys (:data:`ROTATION`, every one present); ``range_deg``
    is ``None`` for a joint without stops."""

    name: str
    type: str  # "revolute" | "translational"
    lower: str
    lower_point_m: tuple[float, float]
    upper: str
    upper_point_m: tuple[float, float]
    stiffness_npm: float
    damping_nspm: float
    rotation: Mapping[str, Any]
    axis_deg: float
    family: str

    @property
    def bodies(self) -> tuple[str, str]:
        """The two bodies it joins, ``lower`` then ``upper``."""
        return self.lower, self.upper


@dataclass(frozen=True)
class Contact:
    """A shape on body ``shape_body`` against the flat surface segment of ``surface_body``."""

    name: str
    surface_body: str
    surface_point_m: tuple[float, float]
    normal_deg: float
    length_m: float
    shape_body: str
    shape: Mapping[str, Any]  # the checked shape section ("type" and its keys)
    law: str
    params: Mapping[str, Any]
    friction: float
    slip_speed_mps: float
    family: str
    presliding_m: float = 1.0e-3

    @property
    def bodies(self) -> tuple[str, str]:
        """The two bodies it acts between, the surface's then the shape's."""
        return self.surface_body, self.shape_body


@dataclass(frozen=True)
class Cable:
    name: str
    lower: str
    lower_point_m: tuple[float, float]
    upper: str
    upper_point_m: tuple[float, float]
    stiffness_npm: float
    damping_nspm: float
    slack_m: float
    pretension_n: float
    family: str

    @property
    def bodies(self) -> tuple[str, str]:
        """The two bodies it ties, ``lower`` then ``upper``."""
        return self.lower, self.upper


@dataclass(frozen=True)
class Element:
    name: str
    law: str
    lower: str  # body name or BASE
    upper: str
    lower_x_m: float
    upper_x_m: float
    family: str
    params: Mapping[str, Any]


@dataclass(frozen=True)
class Sensor:
    channel: str
    kind: str  # "acceleration" (of a body or the base) | "force" | "stroke" (of an element) |
    #            "joint_force" | "cable_force" | "contact_stroke" | "contact_force"
    target: str
    x_m: float = 0.0
    point_m: tuple[float, float] = (0.0, 0.0)  # planar body's accelerometer, body frame
    axis: str = "z"  # body axis of a planar accelerometer or a joint's force


@dataclass(frozen=True)
class Rig:
    """The expanded rig: what the kernel is assembled from."""

    bodies: tuple[Body, ...]
    elements: tuple[Element, ...]
    sensors: tuple[Sensor, ...]
    motion: str
    height_m: float
    pulse: Mapping[str, float] | None
    joints: tuple[Joint, ...] = ()
    contacts: tuple[Contact, ...] = ()
    cables: tuple[Cable, ...] = ()
    gravity_deg: float = -90.0  # direction of gravity in the rig plane (a sled's; else down z)

    def element(self, name: str) -> Element:
        return next(e for e in self.elements if e.name == name)

    def element_index(self, name: str) -> int:
        return [e.name for e in self.elements].index(name)

    def body_index(self, name: str) -> int:
        return [b.name for b in self.bodies].index(name)


# the concrete mapping types first: an isinstance test against the Mapping ABC costs several
# times more, and a design loop freezes and thaws a scenario per point
_MAPPINGS = (dict, MappingProxyType)
_LEAVES = (float, int, str, bool, type(None))


def _is_mapping(value: Any) -> bool:
    return type(value) in _MAPPINGS or (type(value) not in _LEAVES and isinstance(value, Mapping))


def _freeze(value: Any) -> Any:
    if _is_mapping(value):
        return MappingProxyType({k: _freeze(v) for k, v in value.items()})
    if isinstance(value, list):
        return tuple(value)
    return value


def _thaw(value: Any) -> Any:
    """A mutable deep copy: new dicts and lists all the way down (leaves other than plain
    numbers, text and None are copied too)."""
    if _is_mapping(value):
        return {k: _thaw(v) for k, v in value.items()}
    if type(value) in (tuple, list):
        return [_thaw(v) for v in value]
    if type(value) in _LEAVES:
        return value
    return copy.deepcopy(value)


@dataclass(frozen=True)
class Scenario:
    """A validated, read-only scenario: ``params`` is the nested mapping (SI units) as written,
    ``rig`` its expansion into bodies, elements and sensors."""

    name: str
    description: str
    params: Mapping[str, Any]
    rig: Rig = field(compare=False, repr=False)

    def get(self, path: str) -> Any:
        """Value at a dotted path, e.g. ``scenario.get("elements.seat_ea.plateau_n")``."""
        node: Any = self.params
        for part in path.split("."):
            if not isinstance(node, Mapping) or part not in node:
                raise ScenarioError(f"unknown key {path!r}")
            node = node[part]
        return node

    def __getitem__(self, path: str) -> Any:
        return self.get(path)

    def has(self, path: str) -> bool:
        try:
            self.get(path)
        except ScenarioError:
            return False
        return True

    def to_dict(self) -> dict[str, Any]:
        """Plain nested dict (lists for sequences), suitable for YAML/JSON."""
        return _thaw(self.params)

    def with_overrides(self, overrides: Sequence[str]) -> Scenario:
        """A new scenario with ``PATH=VALUE`` overrides applied and revalidated."""
        return validate_scenario(apply_overrides(self.params, overrides))


def _check_element(name: str, node: Any, known_bodies: set[str]) -> tuple[dict, Element]:
    prefix = f"elements.{name}."
    if not isinstance(node, Mapping):
        raise ScenarioError(f"elements.{name}: expected a mapping, got {node!r}")
    law_name = node.get("law")
    if law_name not in LAWS:
        raise ScenarioError(f"{prefix}law: unknown law {law_name!r} (known: {', '.join(LAWS)})")
    law = LAWS[law_name]
    rules = {**ELEMENT_COMMON, **law.keys}
    optional = {"from_x_m": 0.0, "to_x_m": 0.0, "family": name, **(law.optional or {})}
    checked = check_section(node, rules, prefix, optional)
    for end in ("from", "to"):
        if checked[end] != BASE and checked[end] not in known_bodies:
            raise ScenarioError(f"{prefix}{end}: unknown body {checked[end]!r}")
    if checked["from"] == checked["to"]:
        raise ScenarioError(f"elements.{name}: connects {checked['from']!r} to itself")
    problem = law.check(checked)
    if problem:
        raise ScenarioError(prefix + problem)
    params = {k: checked[k] for k in law.keys if k in checked}  # an optional key without a
    #                                                               default stays absent
    element = Element(name, law_name, checked["from"], checked["to"], checked["from_x_m"],
                      checked["to_x_m"], checked["family"], MappingProxyType(params))
    return checked, element


def _point(path: str, value: tuple) -> tuple[float, float]:
    if len(value) != 2:
        raise ScenarioError(f"{path}: expected [x, z], got {list(value)!r}")
    return float(value[0]), float(value[1])


def _body_ref(path: str, name: str, bodies: set[str]) -> str:
    if name != BASE and name not in bodies:
        raise ScenarioError(f"{path}: unknown body {name!r}")
    return name


def _two_bodies(prefix: str, lower: str, upper: str, bodies: set[str]) -> None:
    _body_ref(prefix + "from", lower, bodies)
    _body_ref(prefix + "to", upper, bodies)
    if lower == upper:
        raise ScenarioError(f"{prefix.rstrip('.')}: connects {lower!r} to itself")


def _check_joint(name: str, node: Any, bodies: set[str]) -> Joint:
    prefix = f"joints.{name}."
    c = check_section(node, JOINT, prefix, {"damping_nspm": 0.0, "rotation": {},
                                             "axis_deg": None, "family": "atd"})
    _two_bodies(prefix, c["from"], c["to"], bodies)
    rotation = {**ROTATION_DEFAULTS, **check_section(c["rotation"], ROTATION, prefix + "rotation.",
                                                     ROTATION_DEFAULTS)}
    if rotation["range_deg"] is not None:
        lo, hi = _point(prefix + "rotation.range_deg", rotation["range_deg"])
        if not lo < 0.0 < hi:
            raise ScenarioError(f"{prefix}rotation.range_deg: must hold 0 (the angle at time "
                                f"zero) strictly inside, got [{lo:g}, {hi:g}]")
        rotation["range_deg"] = (lo, hi)
    if (c["type"] == "translational") != ("axis_deg" in c):
        raise ScenarioError(f"{prefix}axis_deg: " + ("missing (a translational joint slides "
                                                       "along it)" if c["type"] ==
                                                      "translational" else "only for a "
                                                                           "translational joint"))
    return Joint(name, c["type"], c["from"], _point(prefix + "from_point_m", c["from_point_m"]),
                 c["to"], _point(prefix + "to_point_m", c["to_point_m"]), c["stiffness_npm"],
                 c["damping_nspm"], MappingProxyType(rotation), c.get("axis_deg", 0.0),
                 c["family"])


def _check_cable(name: str, node: Any, bodies: set[str]) -> Cable:
    prefix = f"cables.{name}."
    c = check_section(node, CABLE, prefix, {"damping_nspm": 0.0, "slack_m": 0.0,
                                             "pretension_n": 0.0, "family": "restraint"})
    _two_bodies(prefix, c["from"], c["to"], bodies)
    return Cable(name, c["from"], _point(prefix + "from_point_m", c["from_point_m"]), c["to"],
                 _point(prefix + "to_point_m", c["to_point_m"]), c["stiffness_npm"],
                 c["damping_nspm"], c["slack_m"], c["pretension_n"], c["family"])


def _check_contact(name: str, node: Any, bodies: set[str]) -> Contact:
    prefix = f"contacts.{name}."
    if not isinstance(node, Mapping):
        raise ScenarioError(f"contacts.{name}: expected a mapping, got {node!r}")
    law_name = node.get("law")
    if law_name not in LAWS:
        raise ScenarioError(f"{prefix}law: unknown law {law_name!r} (known: {', '.join(LAWS)})")
    law = LAWS[law_name]
    c = check_section(node, {**CONTACT_COMMON, **law.keys}, prefix,
                      # presliding_m: skin, fabric and foam shear ~1 mm under a sticking
                      # load before the surfaces slide, assumed
                      {"friction": 0.0, "slip_speed_mps": 0.01, "presliding_m": 1.0e-3,
                       "family": name,
                       **(law.optional or {})})
    problem = law.check(c)
    if problem:
        raise ScenarioError(prefix + problem)
    surface = check_section(c["surface"], SURFACE, prefix + "surface.")
    shape_node = c["shape"]
    kind = shape_node.get("type") if isinstance(shape_node, Mapping) else None
    if kind not in SHAPES:
        raise ScenarioError(f"{prefix}shape.type: expected one of {', '.join(SHAPES)}, got "
                            f"{kind!r}")
    shape = check_section(shape_node, SHAPES[kind], prefix + "shape.",
                          {"angle_deg": 0.0} if kind == "ellipse" else None)
    for key in ("centre_m", "semi_axes_m", "from_m", "to_m"):
        if key in shape:
            shape[key] = _point(f"{prefix}shape.{key}", shape[key])
    if kind == "ellipse" and not min(shape["semi_axes_m"]) > 0:
        raise ScenarioError(f"{prefix}shape.semi_axes_m: must be > 0")
    _body_ref(prefix + "surface.body", surface["body"], bodies)
    _body_ref(prefix + "shape.body", shape["body"], bodies)
    if surface["body"] == shape["body"]:
        raise ScenarioError(f"contacts.{name}: the shape and the surface are on one body")
    return Contact(name, surface["body"], _point(prefix + "surface.point_m", surface["point_m"]),
                   surface["normal_deg"], surface["length_m"], shape["body"],
                   MappingProxyType(shape), law_name,
                   MappingProxyType({k: c[k] for k in law.keys if k in c}), c["friction"],
                   c["slip_speed_mps"], c["family"], c["presliding_m"])


_SENSOR_TARGETS = ("body", "element", "joint", "cable", "contact")


def _check_sensor(channel: str, node: Any, bodies: set[str], elements: set[str],
                  planar: Mapping[str, set[str]] | None = None,
                  planar_bodies: set[str] = frozenset()) -> Sensor:
    prefix = f"sensors.{channel}"
    if channel not in CATALOGUE:
        raise ScenarioError(f"{prefix}: not a catalogue channel")
    quantity = CATALOGUE[channel].quantity
    if not isinstance(node, Mapping):
        raise ScenarioError(f"{prefix}: expected a mapping, got {node!r}")
    checked = check_section(node, SENSOR, prefix + ".",
                            {k: None for k in SENSOR} | {"x_m": 0.0, "axis": "z"})
    checked = {k: None for k in SENSOR} | checked
    named = [k for k in _SENSOR_TARGETS if checked[k] is not None]
    if len(named) != 1:
        raise ScenarioError(f"{prefix}: name exactly one of {', '.join(_SENSOR_TARGETS)}")
    target = named[0]
    point = _point(prefix + ".point_m", checked["point_m"]) if checked["point_m"] else (0.0, 0.0)
    if target == "body":
        if checked["body"] != BASE and checked["body"] not in bodies:
            raise ScenarioError(f"{prefix}.body: unknown body {checked['body']!r}")
        if quantity != "acceleration":
            raise ScenarioError(f"{prefix}: a body gives an acceleration, {channel} is a "
                                f"{quantity}")
        if checked["body"] not in planar_bodies:
            if checked["axis"] != "z":
                raise ScenarioError(f"{prefix}.axis: {checked['body']!r} moves along z only")
            x_m = point[0] if checked["point_m"] else checked["x_m"]
            return Sensor(channel, "acceleration", checked["body"], x_m)
        return Sensor(channel, "acceleration", checked["body"], 0.0, point, checked["axis"])
    if target == "element":
        if checked["element"] not in elements:
            raise ScenarioError(f"{prefix}.element: unknown element {checked['element']!r}")
        wanted = {"force": "force", "displacement": "stroke"}.get(quantity)
        if checked["quantity"] != wanted:
            raise ScenarioError(f"{prefix}.quantity: {channel} is a {quantity}, give quantity: "
                                f"{wanted}")
        return Sensor(channel, wanted, checked["element"])
    name = checked[target]
    if name not in (planar or {}).get(target, set()):
        raise ScenarioError(f"{prefix}.{target}: unknown {target} {name!r}")
    wanted = {"force": "force", "displacement": "stroke"}.get(quantity)
    allowed = {"joint": ("force",), "cable": ("force",), "contact": ("force", "stroke")}[target]
    if wanted not in allowed or checked["quantity"] not in (None, wanted):
        raise ScenarioError(f"{prefix}.quantity: a {target} gives {' or '.join(allowed)}, "
                            f"{channel} is a {quantity}")
    return Sensor(channel, f"{target}_{wanted}", name, 0.0, (0.0, 0.0), checked["axis"])


def _check_record_bounds(record: Mapping[str, float]) -> None:
    fs, span = record["fs_hz"], record["pretrigger_s"] + record["duration_s"]
    if fs > MAX_RECORD_FS_HZ:
        raise ScenarioError(f"record.fs_hz: at most {MAX_RECORD_FS_HZ:g} Hz, got {fs:g}")
    if span > MAX_RECORD_S:
        raise ScenarioError(f"record.pretrigger_s + record.duration_s: at most {MAX_RECORD_S:g} s, "
                            f"got {span:g}")
    if record["settle_s"] > MAX_SETTLE_S:
        raise ScenarioError(f"record.settle_s: at most {MAX_SETTLE_S:g} s, got {record['settle_s']:g}")
    samples = fs * span
    if samples > MAX_RECORD_SAMPLES:
        raise ScenarioError(f"record: {samples:.4g} samples per channel (fs_hz x (pretrigger_s + "
                            f"duration_s)), more than {MAX_RECORD_SAMPLES}")
    if record["substeps"] % record["subcycles"]:
        raise ScenarioError(f"record.subcycles ({record['subcycles']}) must divide "
                            f"record.substeps ({record['substeps']})")
    if samples * record["substeps"] > MAX_SOLVER_STEPS:
        raise ScenarioError(f"record: {samples * record['substeps']:.4g} solver steps (samples x "
                            f"substeps), more than {MAX_SOLVER_STEPS}")


def validate_scenario(data: Mapping[str, Any]) -> Scenario:
    """Check a nested mapping and expand it into a :class:`Rig`."""
    if not isinstance(data, Mapping):
        raise ScenarioError("scenario: expected a mapping")
    for key in data:
        if key not in TOP_LEVEL and key not in COMPONENTS:
            raise ScenarioError(f"unknown key {key!r}")
    for key in ("name", "base", "bodies", "elements", "sensors", "record", "daq"):
        if key not in data:
            raise ScenarioError(f"missing key {key!r}")
    checked: dict[str, Any] = {"name": check_value("name", "str", data["name"]),
                               "description": check_value("description", "str",
                                                          data.get("description", ""))}
    if "family" in data:
        checked["family"] = check_value("family", "str", data["family"])
    base = check_section(data["base"], BASE_RULES, "base.", {"height_m": 0.0, "armed_lead_s": 0.0,
                                                             "gravity_deg": None})
    if "gravity_deg" in base and base["motion"] != "sled":
        raise ScenarioError("base.gravity_deg: only with base.motion: sled")
    checked["base"] = base
    pulse = None
    if base["motion"] == "sled":
        if "pulse" not in data:
            raise ScenarioError("missing key 'pulse' (base.motion is sled)")
        pulse = check_section(data["pulse"], SLED_PULSE, "pulse.",
                              {"fall_s": None, "duration_s": None})
        if ("fall_s" in pulse) == ("duration_s" in pulse):
            raise ScenarioError("pulse: give one of fall_s and duration_s")
        if "fall_s" in pulse:
            pulse["duration_s"] = pulse["rise_s"] + pulse["fall_s"]
        elif not pulse["rise_s"] < pulse["duration_s"]:
            raise ScenarioError(f"pulse.rise_s: must be shorter than pulse.duration_s, got "
                                f"{pulse['rise_s']:g}")
        checked["pulse"] = {k: v for k, v in pulse.items() if k in data["pulse"]}
        base.setdefault("gravity_deg", -90.0)
    elif base["motion"] == "pulse":
        if "pulse" not in data:
            raise ScenarioError("missing key 'pulse' (base.motion is pulse)")
        pulse = check_section(data["pulse"], PULSE, "pulse.", {"shape": "half-sine", "rise_s": None})
        if pulse.get("rise_s") is None:
            pulse["rise_s"] = 0.5 * pulse["duration_s"]
        if not pulse["rise_s"] < pulse["duration_s"]:
            raise ScenarioError(f"pulse.rise_s: must be shorter than pulse.duration_s, got "
                                f"{pulse['rise_s']:g}")
        checked["pulse"] = pulse
    elif "pulse" in data:
        raise ScenarioError("pulse: only with base.motion: pulse or sled")
    if "repeats" in data:
        checked["repeats"] = check_section(data["repeats"], REPEATS, "repeats.")
    if "specimen" in data:
        checked["specimen"] = check_section(data["specimen"], SPECIMEN, "specimen.")
    checked["record"] = check_section(data["record"], RECORD, "record.",
                                      {"settle_s": 0.3, "subcycles": 1})
    _check_record_bounds(checked["record"])
    checked["daq"] = check_section(data["daq"], DAQ, "daq.")
    for quantity in ("acceleration", "force", "displacement"):
        if checked["daq"][quantity]["bits"] > 32:
            raise ScenarioError(f"daq.{quantity}.bits: at most 32")

    raw_bodies = data["bodies"]
    if not isinstance(raw_bodies, Mapping) or not raw_bodies:
        raise ScenarioError("bodies: expected a mapping of at least one body")
    bodies_checked = {name: check_section(node, BODY, f"bodies.{name}.",
                                          {"pitch_inertia_kgm2": None, "planar": None})
                      for name, node in raw_bodies.items()}
    for name in bodies_checked:
        if name == BASE or not isinstance(name, str):
            raise ScenarioError(f"bodies.{name}: reserved or invalid body name")
    checked["bodies"] = bodies_checked
    for name in COMPONENTS:
        if name in data:
            checked[name] = COMPONENTS[name].check(data[name])
    extra_bodies, extra_elements, extra_sensors, aliases = expand(checked)
    all_bodies = {**bodies_checked, **extra_bodies}
    planar_bodies: dict[str, Planar] = {}
    for name, b in all_bodies.items():
        if b.get("planar") is None:
            continue
        if b.get("pitch_inertia_kgm2") is not None:
            raise ScenarioError(f"bodies.{name}: give pitch_inertia_kgm2 or planar, not both "
                                f"(planar.inertia_kgm2 is the pitch inertia)")
        planar = check_section(b["planar"], PLANAR_BODY, f"bodies.{name}.planar.",
                               {"position_m": (0.0, 0.0), "pitch_deg": 0.0,
                                "velocity_mps": (0.0, 0.0), "pitch_rate_dps": 0.0})
        planar_bodies[name] = Planar(planar["inertia_kgm2"],
                                     _point(f"bodies.{name}.planar.position_m",
                                            planar["position_m"]), planar["pitch_deg"],
                                     _point(f"bodies.{name}.planar.velocity_mps",
                                            planar["velocity_mps"]), planar["pitch_rate_dps"])

    def resolve(node: Mapping, key: str) -> Mapping:
        if isinstance(node, Mapping) and isinstance(node.get(key), str) and node[key] in aliases:
            node = dict(node)
            node[key] = aliases[node[key]]
        return node

    raw_elements = data["elements"]
    if not isinstance(raw_elements, Mapping):
        raise ScenarioError("elements: expected a mapping")
    elements_checked: dict[str, Any] = {}
    elements: list[Element] = []
    for name, node in list(raw_elements.items()) + list(extra_elements.items()):
        node = resolve(resolve(node, "from"), "to")
        section, element = _check_element(name, node, set(all_bodies))
        if name in raw_elements:
            section.update({k: raw_elements[name][k] for k in ("from", "to")})
            elements_checked[name] = section
        elements.append(element)
    checked["elements"] = elements_checked
    extra_planar = expand_planar(checked) if expand_planar is not None else {}
    planar_parts: dict[str, list] = {}
    for section, check in (("joints", _check_joint), ("contacts", _check_contact),
                           ("cables", _check_cable)):
        raw = data.get(section, {})
        if not isinstance(raw, Mapping):
            raise ScenarioError(f"{section}: expected a mapping")
        parts = []
        for name, node in list(raw.items()) + list(extra_planar.get(section, {}).items()):
            if isinstance(node, Mapping) and section == "contacts":
                node = {**node, "surface": resolve(node.get("surface"), "body"),
                        "shape": resolve(node.get("shape"), "body")}
            else:
                node = resolve(resolve(node, "from"), "to")
            parts.append(check(name, node, set(all_bodies)))
        if raw:
            checked[section] = {k: _thaw(v) for k, v in raw.items()}
        planar_parts[section] = parts
    names = [p.name for group in planar_parts.values() for p in group] + [e.name for e in elements]
    if len(set(names)) != len(names):
        raise ScenarioError("elements, joints, contacts and cables: a name is used twice")
    connected = {e.lower for e in elements} | {e.upper for e in elements}
    connected |= {p.lower for p in planar_parts["joints"] + planar_parts["cables"]}
    connected |= {p.upper for p in planar_parts["joints"] + planar_parts["cables"]}
    connected |= {c.surface_body for c in planar_parts["contacts"]}
    connected |= {c.shape_body for c in planar_parts["contacts"]}
    for name in all_bodies:
        if name not in connected:
            raise ScenarioError(f"bodies.{name}: connected to nothing")
    if BASE not in connected:
        raise ScenarioError("elements: nothing connects the rig to the base")
    if base["motion"] == "drop" and not base["height_m"] >= 0:
        raise ScenarioError("base.height_m: must be >= 0")

    raw_sensors = data["sensors"]
    if not isinstance(raw_sensors, Mapping) or not (raw_sensors or extra_sensors):
        raise ScenarioError("sensors: expected a mapping of at least one channel")
    element_names = {e.name for e in elements}
    sensors = []
    for channel, node in list(raw_sensors.items()) + list(extra_sensors.items()):
        sensors.append(_check_sensor(channel, resolve(node, "body"), set(all_bodies),
                                     element_names,
                                     {"joint": {j.name for j in planar_parts["joints"]},
                                      "cable": {c.name for c in planar_parts["cables"]},
                                      "contact": {c.name for c in planar_parts["contacts"]}},
                                     set(planar_bodies)))
    if len({s.channel for s in sensors}) != len(sensors):
        raise ScenarioError("sensors: a channel is bound twice")
    checked["sensors"] = {k: dict(v) for k, v in raw_sensors.items()}
    rig = Rig(tuple(Body(n, b["mass_kg"], b.get("pitch_inertia_kgm2"), planar_bodies.get(n))
                    for n, b in all_bodies.items()),
              tuple(elements), tuple(sensors), base["motion"],
              base["height_m"], MappingProxyType(pulse) if pulse else None,
              tuple(planar_parts["joints"]), tuple(planar_parts["contacts"]),
              tuple(planar_parts["cables"]), base.get("gravity_deg", -90.0))
    return Scenario(checked["name"], checked["description"], _freeze(checked), rig)


# A YAML float with a decimal point (what repr writes) and a flow list of them: read as YAML
# reads them without its parser (a design loop writes thousands of such overrides)
_YAML_FLOAT = r"[-+]?[0-9]+\.[0-9]*(?:[eE][-+][0-9]+)?"
_FLOAT = re.compile(_YAML_FLOAT)
_FLOAT_LIST = re.compile(rf"\[\s*{_YAML_FLOAT}(?:\s*,\s*{_YAML_FLOAT})*\s*\]")


def _parse_value(text: str, path: str) -> Any:
    if _FLOAT.fullmatch(text):
        return float(text)
    if _FLOAT_LIST.fullmatch(text):
        return [float(x) for x in text[1:-1].split(",")]
    return load_yaml(text, path, ScenarioError)


def apply_overrides(data: Mapping[str, Any], overrides: Sequence[str]) -> dict[str, Any]:
    """Copy of ``data`` with each ``"dotted.path=value"`` applied (value parsed as YAML); the
    result still has to pass :func:`validate_scenario`, which names any bad key or value."""
    result = _thaw(data)
    for item in overrides:
        if "=" not in item:
            raise ScenarioError(f"malformed override {item!r}: expected PATH=VALUE")
        path, text = (s.strip() for s in item.split("=", 1))
        try:
            value = _parse_value(text, path) if text else None
        except ScenarioError:
            raise ScenarioError(f"{path}: cannot parse value {text[:80]!r}") from None
        if path == CUSHION_FILE:  # a fit-cushion parameter file: several keys at once
            apply_cushion_file(result, value)
            continue
        node: Any = result
        parts = path.split(".")
        for i, part in enumerate(parts[:-1]):
            if not isinstance(node, dict) or part not in node or not isinstance(node[part], dict):
                raise ScenarioError(f"unknown key {path!r}"
                                    if not isinstance(node, dict) or part not in node
                                    else f"{'.'.join(parts[:i + 1])!r} is a parameter, not a "
                                         f"section")
            node = node[part]
        leaf = parts[-1]
        if isinstance(node.get(leaf), dict):
            raise ScenarioError(f"{path!r} is a section, not a parameter")
        # an override changes a parameter; it never adds a section or an entry (an element, a
        # body, a sensor) the scenario does not have. A parameter the file leaves at its
        # default may be set: validation refuses any its section does not know.
        if leaf not in node and (isinstance(value, Mapping) or any(
                isinstance(v, Mapping) for v in (value if isinstance(value, list) else ()))):
            raise ScenarioError(f"unknown key {path!r}: --set changes what the scenario has, "
                                "it cannot add to it")
        if value is None:
            raise ScenarioError(f"{path}: missing value")
        node[leaf] = value
    return result


def hinges(scenario: Scenario) -> list[str]:
    """The names of the scenario's revolute joints, in file order."""
    return [name for name, joint in scenario.to_dict().get("joints", {}).items()
            if joint["type"] == "revolute"]


def scaled_overrides(scenario: Scenario, factors: Mapping[str, float]) -> list[str]:
    """Overrides setting each value path of ``factors`` to the scenario's own value times its
    factor (``with_overrides`` form; a numpy factor too: numpy 2 writes ``np.float64(...)``)."""
    return [f"{path}={float(scenario.get(path) * factor)!r}" for path, factor in factors.items()]


def hinge_penalty_overrides(scenario: Scenario, factor: float,
                            damping_factor: float | None = None) -> list[str]:
    """Overrides scaling every revolute joint's penalty (the stiffness on its separation) by
    ``factor`` and its damping by ``damping_factor``, by default √factor (the same fraction of
    critical): whether a figure has converged with the penalty, as it must with the step."""
    damping = math.sqrt(factor) if damping_factor is None else damping_factor
    return scaled_overrides(scenario, {f"joints.{name}.{key}": scale for name in hinges(scenario)
                                       for key, scale in (("stiffness_npm", factor),
                                                          ("damping_nspm", damping))})


def list_scenarios() -> list[str]:
    """Names of the scenarios shipped with the package."""
    return sorted(p.stem for p in SCENARIO_DIR.glob("*.yaml"))


def load_scenario(name_or_path: str, overrides: Sequence[str] = ()) -> Scenario:
    """Load a shipped scenario by name, or a YAML file by path, then apply overrides."""
    candidate = Path(name_or_path)
    if name_or_path in list_scenarios():
        path = SCENARIO_DIR / f"{name_or_path}.yaml"
    elif candidate.suffix in (".yaml", ".yml") and candidate.is_file():
        path = candidate
    else:
        raise ScenarioError(f"unknown scenario {name_or_path!r} "
                            f"(available: {', '.join(list_scenarios()) or 'none'})")
    data = load_yaml_file(path, ScenarioError, "a scenario file")
    if not isinstance(data, Mapping):
        raise ScenarioError(f"{path.name}: expected a mapping at the top level")
    return validate_scenario(apply_overrides(data, overrides))
