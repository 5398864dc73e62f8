"""The rig kernel: any scenario's bodies and elements, one compiled integrator, N variants at once.

Bodies move vertically (rig z up); a body with a pitch inertia also pitches (small angles: a
point ``x`` metres ahead of its centre of mass moves by ``u + x·θ``).  Displacements ``u`` are
measured from the configuration at time zero with every element unloaded (first ground contact
of a drop; start of the pulse of a prescribed base), so gravitational potential energy is
``Σ m g u``.

Base motion: ``drop``, a fixed ground at u = 0 that the rig falls onto from ``height_m``; or
``pulse``, a prescribed carriage that free-falls and is then decelerated by the pulse (its
accelerometer reads the pulse: specific force), coming to rest at the pulse's end; or
``sled``, a base that travels along a direction ``d`` of the rig plane and is decelerated by the
pulse, run in the sled's own frame: the base stays at rest and every body feels the uniform
field ``g_vec + a(t)·d`` (gravity, given as a vector of the rig plane, and the inertial load of
the deceleration ``a(t)``); the pulse's work is the base's.  Accelerometers read specific force
in that frame's terms (``a_rel − field``), the base's the sled's deceleration along ``−d``.

Integrator: kick-drift-kick leapfrog at ``1 / (fs · substeps)``, exact for the free fall (time
zero falls on a step), second order elsewhere; element forces use positions at the step's end
and rates at mid-step.  Element work is accumulated by the trapezoid rule, which makes the
discrete energy balance exact up to the leapfrog's kinetic-energy term ``Σ m h² a² / 8``
(reported apart: :mod:`energy`).  With ``record.subcycles`` n > 1 (r-RESPA multiple time
stepping, Tuckerman, Berne & Martyna 1992): the planar elements and the 1-D elements on a planar
body step at ``n`` times the step, their forces kicking half of it before and after the ``n``
leapfrog steps of the rest (the rig's 1-D structure and the field), at the positions of its end
and the mean rates over it; still explicit, fixed-step and second order (its energy error
shrinks ×4 per halving).  A rig with neither steps every element every step.

Variants: :func:`run_kernel` integrates ``V`` parameter sets of one rig (same bodies, elements
and sensors; any numbers), a batch on a few threads at once; a single run is the case ``V = 1``
of the same compiled code, so a variant gives the same samples in a batch as alone.
"""
from __future__ import annotations

import collections
import functools
import math
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numba
import numpy as np
from numba import njit

from msgs_py.catalogue import G0
from sim_nodes.solver import elements, laws, planar
from sim_nodes.solver.energy import EnergyHistory, energy_history
from sim_nodes.solver.kernel_cache import drop_stale_cache
from sim_nodes.solver.scenario import BASE, Cable, Contact, Joint, Scenario

FIXED, PULSE, SLED = 0, 1, 2
MOTIONS = {"drop": FIXED, "pulse": PULSE, "sled": SLED}
PULSE_SHAPES = {"half-sine": 0, "triangle": 1}
SENSE_BODY, SENSE_FORCE, SENSE_STROKE, SENSE_BASE = range(4)
SENSE_PLANAR_BODY, SENSE_JOINT, SENSE_CABLE, SENSE_CONTACT_STROKE, SENSE_CONTACT_FORCE = \
    range(4, 9)
PLANAR_SENSOR = {"joint_force": SENSE_JOINT, "cable_force": SENSE_CABLE,
                 "contact_stroke": SENSE_CONTACT_STROKE, "contact_force": SENSE_CONTACT_FORCE}
N_ENERGY = 6  # kinetic, leapfrog term Σ m h² a²/8, potential, stored, element work, base work
# an energy balance off by this share of the energy at stake is no solution: an explicit step
# too long for a stiffness can grow a mode geometrically and stay finite to the record's end
# (the shipped rigs stay below 6e-4; a run at half the record substeps below 3e-3)
UNSTABLE_ENERGY_ERROR = 0.1
SETTLE_DAMPING_PER_S = 90.0  # velocity damping of the static settling under belt pretension (~2 x the slowest mode)
SETTLE_SUBSTEPS = 4  # settling step = SETTLE_SUBSTEPS x the integration step (1-D rigs)
# a planar rig settles at four times the integration step, on fictitious masses where its
# penalty joints need them (:func:`_settle_mass`; the frictions' bounds are taken at the
# settling's step and on those masses), and at most at SETTLE_STEP_MAX_S: the settling's time
# is the rig's slowest modes' on those masses, which grow with its step (the drop's seated
# Hybrid II settled in 0.75 s at 160 µs, 0.91 s at 240 µs, and not within 1 s at 320 µs, to
# 1e-4 m/s)
SETTLE_SUBSTEPS_PLANAR = 4
SETTLE_STEP_MAX_S = 160e-6
# the largest ω h of any DOF's own stiffness over its settling mass (√(k / m) h, the joints and
# cables on the body).  Measured on the shipped planar rigs at four times the step: from 0.35 to
# 0.6 every one settles static in 0.77-1.3 s; at 0.7 the drop's seated Hybrid II does not
# within 1 s, nor on its real masses at three times the step (its lumbar spine's pitch 1.0 there)
SETTLE_OMEGA_STEP = 0.5
# a planar rig's settling ends where it is static (settle_s is then its longest): every body's
# speed below this (m/s, rad/s; what is left to move, at the slowest modes' ~8/s decay, ~0.1 mm)
# and its acceleration below it times the settling's damping rate.  Converged: at 1e-4 the
# shipped planar rigs take 32-55 % more settling steps, and their lumbar peaks move by 0.009 %
# at most, their pelvis's accelerations by 0.04 % (tests/test_articulated_drop.py)
SETTLE_STATIC_SPEED = 1.0e-3
# near-critical for the seated dummy's slowest modes (the torso's and neck's pitch on their
# hinges, ~8 rad/s): 90/s overdamps them to a ~0.7/s decay; faster modes decay at 8/s
SETTLE_DAMPING_PER_S_PLANAR = 16.0


@dataclass(frozen=True)
class Topology:
    """What all variants of a rig share (:func:`topology_key`): degrees of freedom, element
    ends, sensors."""

    body_names: tuple[str, ...]
    element_names: tuple[str, ...]
    element_laws: tuple[str, ...]
    element_families: tuple[str, ...]
    channels: tuple[str, ...]
    translational: np.ndarray  # (n_dof,) 1.0 for a z DOF, 0.0 for a pitch
    body_dof: np.ndarray  # (n_body,) z DOF of each body
    body_pitch: np.ndarray  # (n_body,) pitch DOF or -1
    law: np.ndarray  # (E,)
    # (E,) 1 where the element steps every step (subcycled: the 1-D structure, both ends off the
    # planar bodies), 0 where with the planar elements (record.subcycles)
    line_subcycled: np.ndarray
    ends: np.ndarray  # (E, 4) int: lower z DOF, lower pitch DOF, upper z, upper pitch (-1: none; z -1: base)
    sensor_kind: np.ndarray  # (K,)
    sensor_index: np.ndarray  # (K, 2) int: z DOF / element, pitch DOF
    sensor_x: np.ndarray  # (K,)
    motion: int
    # planar part (empty for a rig without planar parts): bodies are every body, then the base
    body_x: np.ndarray  # (n_body,) x DOF or -1
    planar_slots: np.ndarray  # (NB, 3) int: x, z, pitch slot of the extended state (locked: zero)
    planar_kind: np.ndarray  # (P,) planar.REVOLUTE ... CABLE
    planar_body: np.ndarray  # (P, 2) int: rows of planar_slots (joint from/to, contact
    #                          surface/shape, cable from/to)
    planar_law: np.ndarray  # (P,) law id of a contact (0 otherwise)
    planar_names: tuple[str, ...]
    planar_families: tuple[str, ...]
    sensor_point: np.ndarray  # (K, 2) body-fixed point of a planar accelerometer


@dataclass(frozen=True)
class Variant:
    """The numbers of one variant."""

    mass: np.ndarray  # (n_dof,) kg or kg m²
    params: np.ndarray  # (E, N_PARAM)
    levers: np.ndarray  # (E, 2) lower x, upper x of each element's ends, m
    base: np.ndarray  # (10,) pulse: peak specific force, duration, rise, v0, release time,
    #                   shape; a sled's gravity vector (x, z) and direction of travel (x, z)
    start: np.ndarray  # (6,) start u, start v, held u, hold steps, settling step / step, the
    #                    speed under which the settling is static (m/s, rad/s)
    settle_steps: int
    pose0: np.ndarray  # (NB, 3) x, z, pitch (rad) of each planar body at time zero
    planar_params: np.ndarray  # (P * planar.N_PP,)
    planar_law_params: np.ndarray  # (P * laws.N_PARAM,) a contact's law row
    planar_state: np.ndarray  # (P, planar.N_PS) initial history (a cable's reference length)
    velocity0: np.ndarray  # (n_dof,) a planar body's own velocity at the start (on the fall's)
    settle_mass: np.ndarray  # (n_dof,) the settling's masses (:func:`_settle_mass`)


@dataclass(frozen=True)
class ModelArrays:
    topology: Topology
    variants: tuple[Variant, ...]
    gravity: float
    step_s: float
    substeps: int
    subcycles: int  # 1-D elements' steps per planar elements' step (record.subcycles)
    n_samples: int
    t0: float
    fs: float
    height_m: tuple[float, ...]  # release height above the time-zero position, per variant

    @property
    def mass(self) -> np.ndarray:
        return self.variants[0].mass


def impact_speed(height_m: float, gravity: float = G0) -> float:
    """Free-fall speed after ``height_m``, m/s (v = √(2 g h))."""
    return math.sqrt(2.0 * gravity * height_m)


def pulse_speed(peak_sf: float, duration: float, gravity: float = G0) -> float:
    """Speed at the pulse's start that the pulse brings to rest: ∫(specific force − g) dt."""
    return peak_sf * 2.0 * duration / math.pi - gravity * duration


def _planar_parts(rig) -> list:
    """The planar elements in kernel order: joints, contacts, cables."""
    return [*rig.joints, *rig.contacts, *rig.cables]


def _is_planar_rig(rig) -> bool:
    return bool(_planar_parts(rig)) or any(b.planar is not None for b in rig.bodies)


def _topology(scenario: Scenario) -> Topology:
    rig = scenario.rig
    body_dof, body_pitch, body_x, translational = [], [], [], []
    for body in rig.bodies:
        body_dof.append(len(translational))
        translational.append(1.0)
        if body.pitch_inertia_kgm2 is not None or body.planar is not None:
            body_pitch.append(len(translational))
            translational.append(0.0)
        else:
            body_pitch.append(-1)
        if body.planar is not None:
            body_x.append(len(translational))
            translational.append(0.0)  # no gravity along x, no start offset
        else:
            body_x.append(-1)
    n_dof = len(translational)
    index = {b.name: i for i, b in enumerate(rig.bodies)}

    def end(name: str) -> tuple[int, int]:
        if name == BASE:
            return -1, -1
        return body_dof[index[name]], body_pitch[index[name]]

    ends = np.array([[*end(e.lower), *end(e.upper)] for e in rig.elements],
                    dtype=np.int64).reshape(-1, 4)
    law = np.array([laws.LAWS[e.law].id for e in rig.elements], dtype=np.int64)
    on_planar = {b.name for b in rig.bodies if b.planar is not None}
    subcycled = np.array([e.lower not in on_planar and e.upper not in on_planar
                          for e in rig.elements], dtype=np.int64)
    names = [e.name for e in rig.elements]
    parts = _planar_parts(rig)
    part_names = [p.name for p in parts]
    planar_rig = _is_planar_rig(rig)
    zero, base = n_dof + 1, n_dof
    slots = [(x if x >= 0 else zero, z, p if p >= 0 else zero)
             for x, z, p in zip(body_x, body_dof, body_pitch, strict=True)] + [(zero, base, zero)]
    slots = np.array(slots if planar_rig else [], dtype=np.int64).reshape(-1, 3)
    row = {**index, BASE: len(rig.bodies)}
    kinds = {"revolute": planar.REVOLUTE, "translational": planar.TRANSLATIONAL}
    planar_kind = np.array([kinds[p.type] if isinstance(p, Joint) else
                            planar.CONTACT if isinstance(p, Contact) else planar.CABLE
                            for p in parts], dtype=np.int64)
    planar_body = np.array([[row[n] for n in p.bodies] for p in parts],
                           dtype=np.int64).reshape(-1, 2)
    planar_law = np.array([laws.LAWS[p.law].id if isinstance(p, Contact) else 0
                           for p in parts], dtype=np.int64)
    s_kinds, idx, xs, points = [], [], [], []
    for s in rig.sensors:
        if s.kind == "acceleration" and s.target == BASE:
            s_kinds.append(SENSE_BASE)
            idx.append((-1, -1))
        elif s.kind == "acceleration" and rig.bodies[index[s.target]].planar is not None:
            s_kinds.append(SENSE_PLANAR_BODY)
            idx.append((index[s.target], 1 if s.axis == "z" else 0))
        elif s.kind == "acceleration":
            s_kinds.append(SENSE_BODY)
            idx.append(end(s.target))
        elif s.kind in PLANAR_SENSOR:
            s_kinds.append(PLANAR_SENSOR[s.kind])
            idx.append((part_names.index(s.target), 1 if s.axis == "z" else 0))
        else:
            s_kinds.append(SENSE_FORCE if s.kind == "force" else SENSE_STROKE)
            idx.append((names.index(s.target), -1))
        xs.append(s.x_m)
        points.append(s.point_m)
    return Topology(tuple(b.name for b in rig.bodies), tuple(names),
                    tuple(e.law for e in rig.elements), tuple(e.family for e in rig.elements),
                    tuple(s.channel for s in rig.sensors), np.array(translational),
                    np.array(body_dof, dtype=np.int64), np.array(body_pitch, dtype=np.int64),
                    law, subcycled, ends, np.array(s_kinds, dtype=np.int64),
                    np.array(idx, dtype=np.int64).reshape(-1, 2), np.array(xs, dtype=np.float64),
                    MOTIONS[rig.motion],
                    np.array(body_x, dtype=np.int64), slots, planar_kind, planar_body,
                    planar_law, tuple(part_names), tuple(p.family for p in parts),
                    np.array(points, dtype=np.float64).reshape(-1, 2))


def topology_key(scenario: Scenario) -> tuple:
    """What variants of one batch must share ("the same rig"): everything :class:`Topology` is
    built from (bodies and whether they pitch, element names, laws, ends and families, sensors,
    the motion) and the record section.  Numbers of a body or an element, lever arms included,
    may differ: they are per variant."""
    rig = scenario.rig
    return (tuple((b.name, b.pitch_inertia_kgm2 is None, b.planar is None) for b in rig.bodies),
            tuple((e.name, e.law, e.lower, e.upper, e.family) for e in rig.elements),
            rig.sensors, rig.motion, tuple(sorted(scenario.get("record").items())),
            tuple((type(p).__name__, p.name,
                   p.type if isinstance(p, Joint) else p.law if isinstance(p, Contact) else "",
                   *p.bodies, p.family) for p in _planar_parts(rig)))


def _rotate(theta: float, point) -> tuple[float, float]:
    c, s = math.cos(theta), math.sin(theta)
    return c * point[0] - s * point[1], s * point[0] + c * point[1]


def _planar_numbers(rig, pose0: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Parameter rows, contact law rows and initial histories of the planar elements.

    A joint assembles unloaded: its ``from`` point is taken where the ``to`` point is at time
    zero (a translational joint: across its axis only), as every 1-D element starts unloaded;
    a cable's reference length is its length at time zero (after settling: its settled one).
    (Rows built as lists and stored once: per variant of a batch, small numpy writes were most
    of its assembly.)"""
    row = {b.name: i for i, b in enumerate(rig.bodies)} | {BASE: len(rig.bodies)}
    parts = _planar_parts(rig)
    pp = np.zeros((len(parts), planar.N_PP))
    lp = np.zeros((len(parts), laws.N_PARAM))
    ps = np.zeros((len(parts), planar.N_PS))
    poses = pose0.tolist()

    def world(body: str, point) -> tuple[float, float]:
        x, z, theta = poses[row[body]]
        rx, rz = _rotate(theta, point)
        return x + rx, z + rz

    for e, part in enumerate(parts):
        p = [0.0] * planar.N_PP
        if isinstance(part, Contact):
            p[planar.C_POINT:planar.C_POINT + 2] = part.surface_point_m
            angle = math.radians(part.normal_deg)
            p[planar.C_NORMAL:planar.C_NORMAL + 2] = math.cos(angle), math.sin(angle)
            p[planar.C_HALF] = 0.5 * part.length_m
            shape = part.shape
            if shape["type"] == "ellipse":
                beta = math.radians(shape["angle_deg"])
                p[planar.C_SHAPE] = planar.ELLIPSE
                p[planar.C_A:planar.C_A + 6] = (*shape["centre_m"], *shape["semi_axes_m"],
                                                math.cos(beta), math.sin(beta))
            else:
                p[planar.C_SHAPE] = planar.CAPSULE
                p[planar.C_A:planar.C_A + 5] = (*shape["from_m"], *shape["to_m"],
                                                shape["radius_m"])
            p[planar.C_MU], p[planar.C_SLIP] = part.friction, part.slip_speed_mps
            p[planar.C_PRESLIDE] = part.presliding_m
            pp[e] = p
            lp[e] = laws.LAWS[part.law].row(part.params)
            continue
        a, b = row[part.lower], row[part.upper]
        target = world(part.upper, part.upper_point_m)
        if isinstance(part, Cable):
            p[planar.K_FROM:planar.K_FROM + 2] = part.lower_point_m
            p[planar.K_TO:planar.K_TO + 2] = part.upper_point_m
            p[planar.K_K], p[planar.K_C] = part.stiffness_npm, part.damping_nspm
            p[planar.K_SLACK], p[planar.K_T0] = part.slack_m, part.pretension_n
            p[planar.K_L0] = ps[e, 2] = float(np.linalg.norm(
                np.subtract(target, world(part.lower, part.lower_point_m))))
            pp[e] = p
            continue
        xa, za, theta_a = poses[a]
        # the to point in the from body's frame
        local = _rotate(-theta_a, (target[0] - xa, target[1] - za))
        if part.type == "translational":
            axis = math.radians(part.axis_deg)
            across = np.array([-math.sin(axis), math.cos(axis)])
            given = np.array(part.lower_point_m)
            local = given + across * float(np.dot(np.subtract(local, given), across))
            p[planar.J_AXIS:planar.J_AXIS + 2] = math.cos(axis), math.sin(axis)
        p[planar.J_FROM:planar.J_FROM + 2] = local
        p[planar.J_TO:planar.J_TO + 2] = part.upper_point_m
        p[planar.J_K], p[planar.J_C] = part.stiffness_npm, part.damping_nspm
        r = part.rotation
        p[planar.J_KR], p[planar.J_CR] = r["stiffness_nmprad"], r["damping_nmsprad"]
        p[planar.J_FRICTION], p[planar.J_SLIP] = r["friction_nm"], r["slip_speed_radps"]
        p[planar.J_PRESLIDE] = r["presliding_rad"]
        lo, hi = (math.radians(v) for v in r["range_deg"]) if r["range_deg"] is not None \
            else (-planar.NO_STOP, planar.NO_STOP)
        p[planar.J_LO], p[planar.J_HI] = lo, hi
        p[planar.J_KS], p[planar.J_CS] = r["stop_stiffness_nmprad"], r["stop_damping_nmsprad"]
        p[planar.J_PHI0] = poses[b][2] - theta_a
        pp[e] = p
    return pp.ravel(), lp.ravel(), ps


def _settle_mass(topo: Topology, mass: np.ndarray, planar_params: np.ndarray,
                 step: float) -> np.ndarray:
    """The masses a planar rig settles on at the settling's ``step``: dynamic relaxation's mass
    scaling.  The settling looks for the static pose, which its masses do not change (the field
    still acts on the real ones: :func:`_integrate`); a light segment between stiff penalty
    joints (a 1 kg lumbar spine on two 2e7 N/m hinges) would need a step several times shorter
    than the rest of the rig.  So each DOF's mass (inertia) is raised, where it must be, to
    the one at which its own stiffness, the penalty, rotational and cable stiffnesses on its
    body (their points' levers squared on the pitch; from the assembled ``planar_params``),
    gives ``ω h = SETTLE_OMEGA_STEP``, and its dampers as many ``c h / m``.  Contacts and the
    1-D elements are left out: under the
    belts' pretension they are soft next to the penalty joints (the cushion's solid stop is
    far)."""
    rows = planar_params.reshape(-1, planar.N_PP)
    joint = topo.planar_kind <= planar.TRANSLATIONAL
    cable = topo.planar_kind == planar.CABLE

    # each end of every joint and cable: its body's x, z and pitch slots, its point's lever²
    ends = []
    for end, (at_joint, at_cable) in enumerate(((planar.J_FROM, planar.K_FROM),
                                                (planar.J_TO, planar.K_TO))):
        point = np.where(joint[:, None], rows[:, at_joint:at_joint + 2],
                         rows[:, at_cable:at_cable + 2])
        ends.append((*topo.planar_slots[topo.planar_body[:, end]].T, (point ** 2).sum(axis=1)))

    def on_dofs(k_joint: int, k_cable: int, k_rotational: int) -> np.ndarray:
        """A coefficient of the joints and cables (their penalty or cable one, and their
        rotation's) summed on the DOFs of their bodies, on the extended state vector (the
        base's and the zero slot take what falls on them)."""
        k = np.where(joint, rows[:, k_joint], 0.0) + np.where(cable, rows[:, k_cable], 0.0)
        rotational = np.where(joint, rows[:, k_rotational], 0.0)
        total = np.zeros(mass.size + 2)
        for x_slot, z_slot, pitch_slot, lever2 in ends:
            np.add.at(total, x_slot, k)
            np.add.at(total, z_slot, k)
            np.add.at(total, pitch_slot, k * lever2 + rotational)
        return total[:mass.size]

    stiffness = on_dofs(planar.J_K, planar.K_K, planar.J_KR)
    # a damper is taken at the step's mid velocity: it multiplies a DOF's rate by 1 - c h / m
    # a step, so it is held to c h / m = SETTLE_OMEGA_STEP as the stiffness is (a penalty
    # damped near critical would otherwise make the settling diverge where the record does not)
    damping = on_dofs(planar.J_C, planar.K_C, planar.J_CR)
    return np.maximum(mass, np.maximum(stiffness * (step / SETTLE_OMEGA_STEP) ** 2,
                                       damping * (step / SETTLE_OMEGA_STEP)))


def _variant(scenario: Scenario, topo: Topology, gravity: float, step: float, pretrigger: float,
             settle_s: float, settle_speed: float, subcycles: int = 1) -> tuple[Variant, float]:
    rig = scenario.rig
    mass = np.empty(topo.translational.size)
    pose0 = np.zeros((topo.planar_slots.shape[0], 3))
    velocity0 = np.zeros(topo.translational.size)
    for i, body in enumerate(rig.bodies):
        mass[topo.body_dof[i]] = body.mass_kg
        if body.planar is not None:
            mass[topo.body_pitch[i]] = body.planar.inertia_kgm2
            mass[topo.body_x[i]] = body.mass_kg
            pose0[i] = (*body.planar.position_m, math.radians(body.planar.pitch_deg))
            velocity0[[topo.body_x[i], topo.body_dof[i], topo.body_pitch[i]]] = \
                (*body.planar.velocity_mps, math.radians(body.planar.pitch_rate_dps))
        elif topo.body_pitch[i] >= 0:
            mass[topo.body_pitch[i]] = body.pitch_inertia_kgm2
    pp, lp, ps = _planar_numbers(rig, pose0)
    params = np.stack([laws.LAWS[e.law].row(e.params) for e in rig.elements]) if rig.elements \
        else np.zeros((0, laws.N_PARAM))
    levers = np.array([[e.lower_x_m, e.upper_x_m] for e in rig.elements],
                      dtype=np.float64).reshape(-1, 2)
    base = np.zeros(10)
    if rig.motion == "drop":
        height = rig.height_m
    elif rig.motion == "sled":
        height = 0.0
        pulse = rig.pulse
        base[:3] = pulse["peak_g"] * G0, pulse["duration_s"], pulse["rise_s"]
        base[5] = PULSE_SHAPES[pulse["shape"]]
        for at, deg in ((6, rig.gravity_deg), (8, pulse["direction_deg"])):
            base[at:at + 2] = math.cos(math.radians(deg)), math.sin(math.radians(deg))
        base[6:8] *= gravity
    else:
        pulse = rig.pulse
        peak = pulse["peak_g"] * G0
        v0 = pulse_speed(peak, pulse["duration_s"], gravity)
        height = v0 * v0 / (2.0 * gravity)
        base[:4] = peak, pulse["duration_s"], pulse["rise_s"], v0
    fall_time = math.sqrt(2.0 * height / gravity)
    base[4] = -fall_time
    if rig.motion == "sled":  # at rest on the sled from the start of the record
        hold_steps, start_u, start_v = 0, 0.0, 0.0
    elif fall_time >= pretrigger:
        hold_steps = 0
        start_u = impact_speed(height, gravity) * pretrigger - 0.5 * gravity * pretrigger ** 2
        start_v = -(impact_speed(height, gravity) - gravity * pretrigger)
    else:
        # released inside the record: held still until the first step after release, started
        # there on the analytic fall so that time zero still falls exactly on a step (a
        # planar elements' step: :func:`_integrate` holds whole ones)
        planar_step = step * subcycles
        hold_steps = int(math.ceil((pretrigger - fall_time) / planar_step - 1e-9))
        since_release = hold_steps * planar_step - (pretrigger - fall_time)
        hold_steps *= subcycles
        start_u = height - 0.5 * gravity * since_release ** 2
        start_v = -gravity * since_release
    pretensioned = any(e.law == "belt" and e.params["pretension_n"] > 0 for e in rig.elements) \
        or any(c.pretension_n > 0 for c in rig.cables)
    settle_factor = SETTLE_SUBSTEPS
    if topo.planar_slots.shape[0]:
        # exactly four where four steps are within the bound (within the rounding of 4 x step)
        settle_factor = SETTLE_SUBSTEPS_PLANAR \
            if SETTLE_SUBSTEPS_PLANAR * step <= SETTLE_STEP_MAX_S * (1.0 + 1e-9) \
            else SETTLE_STEP_MAX_S / step
    settle_steps = int(round(settle_s / (settle_factor * step))) if pretensioned else 0
    settle_mass = _settle_mass(topo, mass, pp, settle_factor * step) \
        if topo.planar_slots.shape[0] else mass
    return Variant(mass, params, levers, base,
                   np.array([start_u, start_v, height, hold_steps, settle_factor,
                             settle_speed]),
                   settle_steps, pose0, pp, lp, ps, velocity0, settle_mass), height


def assemble(scenario: Scenario, substeps: int | None = None,
             settle_speed: float = SETTLE_STATIC_SPEED,
             subcycles: int | None = None) -> ModelArrays:
    """Kernel arrays of a scenario; ``substeps`` overrides ``record.substeps``, ``subcycles``
    ``record.subcycles`` and ``settle_speed`` the speed under which a planar rig's settling is
    static (convergence)."""
    return assemble_variants([scenario], substeps, settle_speed, subcycles)


def assemble_variants(scenarios, substeps: int | None = None,
                      settle_speed: float = SETTLE_STATIC_SPEED,
                      subcycles: int | None = None, key: tuple | None = None) -> ModelArrays:
    """Kernel arrays of variants of one rig (same topology and record; any numbers): the
    :func:`topology_key` ``key`` (default: the first's)."""
    scenarios = list(scenarios)
    first = scenarios[0]
    topo = _topology(first)
    record = first.get("record")
    n_sub = int(substeps if substeps is not None else record["substeps"])
    n_cycle = int(subcycles if subcycles is not None else record["subcycles"])
    if n_cycle < 1 or n_sub % n_cycle:
        raise ValueError(f"record.subcycles ({n_cycle}) must divide record.substeps ({n_sub})")
    if not (topo.planar_kind.size or (topo.line_subcycled == 0).any()):
        n_cycle = 1  # nothing steps apart from the rest
    fs = record["fs_hz"]
    step = 1.0 / (fs * n_sub)
    n_samples = int(round((record["pretrigger_s"] + record["duration_s"]) * fs)) + 1
    pretrigger = round(record["pretrigger_s"] * fs) / fs
    variants, heights = [], []
    key = topology_key(first) if key is None else key
    for s in scenarios:
        if topology_key(s) != key:
            raise ValueError("variants must share the rig's topology (bodies, elements, their "
                             "ends and laws, sensors) and the record section")
        v, h = _variant(s, topo, G0, step, pretrigger, record["settle_s"], settle_speed,
                        n_cycle)
        variants.append(v)
        heights.append(h)
    return ModelArrays(topo, tuple(variants), G0, step, n_sub, n_cycle, n_samples, -pretrigger, fs,
                       tuple(heights))


# --- the kernel ----------------------------------------------------------------------------------
@njit(cache=True, error_model="numpy")
def sled_deceleration(bp, t):
    """A sled's deceleration at ``t`` (0 outside the pulse): two quarter-sines (half-sine
    shape) or two straight lines (triangle) up to the peak at ``rise`` and down to zero at
    ``duration``."""
    peak, duration, rise = bp[0], bp[1], bp[2]
    if t <= 0.0 or t >= duration:
        return 0.0
    if bp[5] == 1.0:
        return peak * t / rise if t <= rise else peak * (duration - t) / (duration - rise)
    if t <= rise:
        return peak * math.sin(0.5 * math.pi * t / rise)
    return peak * math.cos(0.5 * math.pi * (t - rise) / (duration - rise))


@njit(cache=True, error_model="numpy")
def body_field(kind, bp, t, gravity):
    """(x, z) of the uniform field on every body at ``t``, m/s²: gravity down the rig's z, or a
    sled's gravity vector plus the inertial load of its deceleration along its travel."""
    if kind != SLED:
        return 0.0, -gravity
    a = sled_deceleration(bp, t)
    return bp[6] + a * bp[8], bp[7] + a * bp[9]


@njit(cache=True, error_model="numpy")
def base_motion(kind, bp, t, gravity):
    """(u, v, kinematic a, specific force) of the base at time ``t``."""
    if kind == FIXED:
        return 0.0, 0.0, 0.0, gravity
    if kind == SLED:  # at rest in its own frame; reads its deceleration along its travel
        return 0.0, 0.0, 0.0, sled_deceleration(bp, t) + bp[6] * bp[8] + bp[7] * bp[9]
    peak, duration, rise, v0, release = bp[0], bp[1], bp[2], bp[3], bp[4]
    if t <= 0.0:
        if t < release:  # held on its hooks before release
            return v0 * v0 / (2.0 * gravity), 0.0, 0.0, gravity
        return -v0 * t - 0.5 * gravity * t * t, -v0 - gravity * t, -gravity, 0.0
    # first quarter-sine up to the peak at ``rise``, second down to zero at ``duration``
    tt = t if t < duration else duration
    w1 = 0.5 * math.pi / rise
    t1 = tt if tt < rise else rise
    sf = 0.0
    dv = peak * (1.0 - math.cos(w1 * t1)) / w1
    du = peak * (t1 - math.sin(w1 * t1) / w1) / w1
    if tt <= rise:
        sf = peak * math.sin(w1 * tt)
    else:
        w2 = 0.5 * math.pi / (duration - rise)
        t2 = tt - rise
        sf = peak * math.cos(w2 * t2)
        dv1 = peak / w1
        du += dv1 * t2 + peak * (1.0 - math.cos(w2 * t2)) / (w2 * w2)
        dv += peak * math.sin(w2 * t2) / w2
    v = -v0 + dv - gravity * tt
    u = -v0 * tt + du - 0.5 * gravity * tt * tt
    if t >= duration:  # arrested at the pulse's end: at rest, reads 1 g
        return u, 0.0, 0.0, gravity
    return u, v, sf - gravity, sf


@njit(cache=True, error_model="numpy", inline="always")
def _line_forces(x, hx, ends, levers, law, params, state, aux, d, f, acc, n_el, n_dof, work,
                 dbu, cycled, which):
    """The 1-D elements' forces into ``acc`` (zeroed first; extended state vectors, before the
    division by the masses): every element, or (``which`` 1 / 0) those ``cycled`` marks 1 / 0;
    each one's trapezoid work added to ``work`` (when given one); returns the work the base did
    over the step (it moved by ``dbu``)."""
    for i in range(n_dof + 2):
        acc[i] = 0.0
    base_work = 0.0
    for e in range(n_el):
        if which >= 0 and cycled[e] != which:
            continue
        lo_z, lo_p, hi_z, hi_p = ends[e, 0], ends[e, 1], ends[e, 2], ends[e, 3]
        xl, xu = levers[e, 0], levers[e, 1]
        delta = x[lo_z] + xl * x[lo_p] - x[hi_z] - xu * x[hi_p]
        rate = hx[lo_z] + xl * hx[lo_p] - hx[hi_z] - xu * hx[hi_p]
        force = laws.law_force(law[e], params, e * laws.N_PARAM, delta, rate, state,
                               e * laws.N_STATE, aux, e * laws.N_AUX)
        if work.size:
            mean = 0.5 * (force + f[e])
            work[e] += mean * (delta - d[e])
            if lo_z == n_dof:
                base_work += mean * dbu
            elif hi_z == n_dof:
                base_work -= mean * dbu
        d[e] = delta
        f[e] = force
        acc[lo_z] -= force
        acc[lo_p] -= xl * force
        acc[hi_z] += force
        acc[hi_p] += xu * force
    return base_work


@njit(cache=True, error_model="numpy", inline="always")
def _accelerations(acc, weights, g, gx, n_dof, slots):
    """Forces ``acc`` to accelerations in place, with the field: ``g`` down the rig's z, ``gx``
    along its x on the planar bodies (``weights``: :func:`_forces`')."""
    inv, z_field, x_field = weights
    for i in range(n_dof):
        acc[i] = acc[i] * inv[i] - g * z_field[i]
    if gx != 0.0:  # a sled's field across the rig's z
        for b in range(slots.shape[0] - 1):
            if slots[b, 0] < n_dof:
                acc[slots[b, 0]] += gx * x_field[slots[b, 0]]


@njit(cache=True, error_model="numpy", inline="always")
def _forces(x, hx, ends, levers, law, params, state, aux, d, f, acc, weights, g, n_el, n_dof,
            work, dbu, pk, pw, settling, h, book, cycled, gx=0.0):
    """Element forces and body accelerations (``g``: the field down the rig's z, ``gx``: along
    its x, on the planar bodies); ``weights``: the inverse masses on the extended state vector
    (zero at the base and the zero slot, which the planar frictions' slips read) and the
    field's weight on each z and x DOF (1, 0 for a pitch, and the real mass over the
    settling's where the settling's differs); adds each element's trapezoid work to ``work``
    (when given one) and returns the work the base did over the step (it moved by ``dbu``).
    ``x``/``hx``/``acc`` are extended state vectors: slot ``n_dof`` holds the base, slot
    ``n_dof + 1`` stays 0 (the pitch of a body that does not pitch), so every element end is
    ``x[z] + lever·x[p]`` without branches.  ``book``: the planar elements book their work (a
    step of the record; not the settling nor the start state)."""
    base_work = _line_forces(x, hx, ends, levers, law, params, state, aux, d, f, acc, n_el,
                             n_dof, work, dbu, cycled, -1)
    # the planar elements: ``pk`` their topology, ``pw`` the variant's numbers and scratch
    base_work += planar.planar_forces(x, hx, pk[0], pw[0], pk[1], pk[2], pk[3], pw[1], pw[2],
                                      pw[3], pw[4], pw[5], pw[6], pw[7], pw[8], acc, book,
                                      settling, dbu, h, weights[0])
    _accelerations(acc, weights, g, gx, n_dof, pk[0])
    return base_work


@njit(cache=True, error_model="numpy", inline="always")
def _planar_sensor(kind, k, s_index, s_point, slots, geo, pout, a, v, held, fx_field,
                   fz_field):
    """Reading of a planar sensor: a planar body's accelerometer (specific force along a body
    axis at a body-fixed point, against the field on the bodies), a joint's force on its
    ``from`` body along that body's axis (compression +), a cable's tension, a contact's
    penetration or normal force."""
    i, axis = s_index[k, 0], s_index[k, 1]
    if kind == SENSE_PLANAR_BODY:
        cos_i, sin_i = geo[i, 2], geo[i, 3]
        px, pz = s_point[k, 0], s_point[k, 1]
        rx, rz = cos_i * px - sin_i * pz, sin_i * px + cos_i * pz
        ax, az, alpha, omega = 0.0, 0.0, 0.0, 0.0
        if not held:
            ax, az = a[slots[i, 0]], a[slots[i, 1]]
            alpha, omega = a[slots[i, 2]], v[slots[i, 2]]
        fx = ax - alpha * rz - omega * omega * rx - fx_field
        fz = az + alpha * rx - omega * omega * rz - fz_field
        return fx * cos_i + fz * sin_i if axis == 0 else fz * cos_i - fx * sin_i
    if kind == SENSE_JOINT:
        return 0.0  # resolved by the caller (it needs the from body's row)
    if kind == SENSE_CABLE:
        return pout[i, 0]
    if kind == SENSE_CONTACT_STROKE:
        return pout[i, 0]
    return pout[i, 1]


# Compiled without the runtime's reference counting: numba cannot prune the atomic incref/decref
# pairs of the arrays handed to the inlined, branchy element laws, and they cost ~60 % of the
# run (11 -> 4.4 ms per drop-3m05).  So this function allocates nothing: its caller owns every
# array (scratch included) for the whole call.
@njit(cache=True, error_model="numpy", _nrt=False)
def _integrate(mass, params, bp, start, settle_steps, trans, ends_raw, levers, law, cycled,
               s_kind, s_index,
               s_x, motion, gravity, h, substeps, subcycles, n_samples, t0, full, out_sense,
               out_energy,
               out_u, out_v, out_a, out_d, out_f, out_w, out_st, out_state, out_pw, out_pst,
               out_settle, weights, settle_weights, state, aux, d, f, work, no_work, stored0, u, v,
               a, hv, slow, hm, a_total, ends, pk, pw):
    n_dof = mass.size
    n_el = law.size
    slots, pkind, pbody, plaw, s_point = pk
    lp, laux, geo, ps, pout, pwork = pw[2], pw[4], pw[5], pw[6], pw[7], pw[8]
    n_p = pkind.size
    planar.start_geometry(slots.shape[0], pw[0], geo)
    for e in range(n_el):
        for c in range(4):
            if ends_raw[e, c] < 0:
                ends[e, c] = n_dof if c % 2 == 0 else n_dof + 1

    # settling under belt pretension, in the free-falling frame (no gravity, base at rest);
    # on a sled, at rest under its gravity before the pulse
    settle_g, settle_gx = (-bp[7], bp[6]) if motion == SLED else (0.0, 0.0)
    out_settle[0] = 0.0
    out_settle[1] = 1.0
    if settle_steps > 0:
        hs = h * start[4]
        for e in range(n_el):
            laws.law_aux(law[e], params, e * laws.N_PARAM, hs, aux, e * laws.N_AUX)
            if law[e] == laws.BELT:
                aux[e * laws.N_AUX] = 1.0  # belts pull with their pretension while settling
        planar.step_coefficients(pkind, plaw, pbody, slots, pw[1], lp, hs, settle_weights[0],
                                 laux)
        keep = 1.0 - (SETTLE_DAMPING_PER_S_PLANAR if n_p > 0 else SETTLE_DAMPING_PER_S) * hs
        # pass 0: the forces of the start pose at the start velocities; then the steps (one
        # force evaluation in the code: each inlined copy of it costs compile time)
        for i in range(n_dof + 2):
            hv[i] = v[i]
        moving = True
        taken = 0
        for it in range(settle_steps + 1):
            if it > 0:
                for i in range(n_dof):
                    hv[i] = (v[i] + 0.5 * hs * a[i]) * keep
                    u[i] += hs * hv[i]
            _forces(u, hv, ends, levers, law, params, state, aux, d, f, a, settle_weights,
                    settle_g, n_el, n_dof, no_work, 0.0, pk, pw, True, hs, False, cycled,
                    settle_gx)
            if it > 0:
                taken = it
                moving = False
                for i in range(n_dof):
                    v[i] = hv[i] + 0.5 * hs * a[i]
                    if abs(v[i]) > start[5] or \
                            abs(a[i]) > start[5] * SETTLE_DAMPING_PER_S_PLANAR:
                        moving = True
                if n_p > 0 and not moving:
                    break
        out_settle[0] = taken
        out_settle[1] = 0.0 if moving else 1.0
        for e in range(n_el):
            if law[e] == laws.BELT:
                state[e * laws.N_STATE] = d[e]  # the settled belt: tension T0 here
            stored0[e] = laws.law_stored(law[e], params, e * laws.N_PARAM, d[e], f[e], state,
                                         e * laws.N_STATE)
        planar.contact_stored(pkind, plaw, lp, pw[3], pout)
        for e in range(n_p):
            if pkind[e] == planar.CABLE and pw[1][e * planar.N_PP + planar.K_T0] > 0.0:
                ps[e, 2] = pout[e, 1]  # the settled cable: tension T0 at this length
                pout[e, 3] = planar.cable_stored(pw[1][e * planar.N_PP + planar.K_K],
                                                 pw[1][e * planar.N_PP + planar.K_T0],
                                                 -pw[1][e * planar.N_PP + planar.K_SLACK])
            pwork[e] = pout[e, 3]
    # the planar elements, and the 1-D elements on a planar body, step every ``subcycles`` steps
    # of the rest (``hp``); a rig without either steps every element every step
    hp = h * subcycles
    split = n_p > 0
    for e in range(n_el):
        if cycled[e] == 0:
            split = True
    subcycled = 1 if split else -1
    for e in range(n_el):
        laws.law_aux(law[e], params, e * laws.N_PARAM, hp if split and cycled[e] == 0 else h,
                     aux, e * laws.N_AUX)
    planar.step_coefficients(pkind, plaw, pbody, slots, pw[1], lp, hp, weights[0], laux)
    start_u, start_v, held_u, hold_steps = start[0], start[1], start[2], int(start[3])
    for i in range(n_dof):
        if trans[i] > 0.0:
            u[i] += start_u
            v[i] = start_v + pw[9][i]
            a[i] = -gravity
        else:
            v[i] = pw[9][i]
            a[i] = 0.0
    bu, bv, ba, bsf = base_motion(motion, bp, t0 + hold_steps * h, gravity)
    u[n_dof] = bu
    v[n_dof] = bv
    fx, fz = body_field(motion, bp, t0 + hold_steps * h, gravity)
    # gravity's potential: along the rig's z, or a sled's gravity vector
    pot_z, pot_x = (-bp[7], -bp[6]) if motion == SLED else (gravity, 0.0)
    base_work = 0.0
    step = 0
    # the bodies' accelerations at a sample: the 1-D elements' and the field's (``a``) and the
    # planar elements' (``slow``), summed (``a`` alone on a rig without planar elements)
    a_out = a if not split else a_total
    for s in range(n_samples):
        # sample 0: the forces of the start state (non-zero only under pretension), no step.
        # Then r-RESPA (multiple time stepping): the planar elements' forces kick half a
        # planar step, the 1-D elements and the field take ``subcycles`` leapfrog steps, the
        # planar elements' forces at the end kick the other half.  At one subcycle the
        # kick-drift-kick leapfrog of every force
        for _ in range(substeps // subcycles if s > 0 else 1):
            bu_planar = bu
            if s > 0:
                if step + subcycles <= hold_steps:
                    step += subcycles
                    continue
                if split:
                    for i in range(n_dof):
                        v[i] += 0.5 * hp * slow[i]
            if split:
                for i in range(n_dof + 1):
                    hm[i] = 0.0
            taken = subcycles if s > 0 else 1
            for _ in range(taken):
                bu_old = bu
                if s > 0:
                    step += 1
                    t = t0 + step * h
                    if motion != FIXED:
                        bu, bv, ba, bsf = base_motion(motion, bp, t, gravity)
                        u[n_dof] = bu
                        hv[n_dof] = base_motion(motion, bp, t - 0.5 * h, gravity)[1]
                    for i in range(n_dof):
                        hv[i] = v[i] + 0.5 * h * a[i]
                        u[i] += h * hv[i]
                    fx, fz = body_field(motion, bp, t, gravity)
                else:
                    for i in range(n_dof + 2):
                        hv[i] = v[i]
                base_work += _line_forces(u, hv, ends, levers, law, params, state, aux, d, f, a,
                                          n_el, n_dof, work if s > 0 else no_work,
                                          bu - bu_old, cycled, subcycled)
                _accelerations(a, weights, -fz, fx, n_dof, slots)
                if s > 0:
                    if motion == SLED:  # the pulse's inertial load, trapezoid over the step
                        load = 0.5 * h * (sled_deceleration(bp, t - h) + sled_deceleration(bp, t))
                        for i in range(n_dof):
                            base_work += load * bp[9] * mass[i] * hv[i] * trans[i]
                        for b in range(slots.shape[0] - 1):
                            if slots[b, 0] < n_dof:
                                base_work += load * bp[8] * mass[slots[b, 0]] * hv[slots[b, 0]]
                    for i in range(n_dof):
                        v[i] = hv[i] + 0.5 * h * a[i]
                if split:
                    for i in range(n_dof + 1):
                        hm[i] += hv[i]
            # the planar elements' rates: the mean over their step (its displacement / hp); a
            # rig that steps everything together takes one step a block, at its own rates
            if split:
                for i in range(n_dof + 1):
                    hm[i] /= taken
            rates = hm if split else hv
            dbu_planar = bu - bu_planar
            if split:
                base_work += _line_forces(u, hm, ends, levers, law, params, state, aux, d, f,
                                          slow, n_el, n_dof, work if s > 0 else no_work,
                                          dbu_planar, cycled, 0)
            # (every planar body's row also without planar elements: its accelerometers read it)
            base_work += planar.planar_forces(u, rates, slots, pw[0], pkind, pbody, plaw, pw[1], lp,
                                              pw[3], laux, geo, ps, pout, pwork, slow, s > 0,
                                              False, dbu_planar, hp, weights[0])
            if split:
                for i in range(n_dof):
                    slow[i] *= weights[0][i]
                    if s > 0:
                        v[i] += 0.5 * hp * slow[i]
        if split:
            for i in range(n_dof):
                a_total[i] = a[i] + slow[i]
        held = step < hold_steps
        if held:
            bsf = gravity
        kinetic = 0.0
        leapfrog = 0.0
        potential = 0.0
        for i in range(n_dof):
            # held at the release height: where the settling left it, lifted from the fall's
            # start (start_u) to the height (held_u)
            ui = (held_u * trans[i] + (u[i] - start_u * trans[i])) if held else u[i]
            vi = 0.0 if held else v[i]
            ai = 0.0 if held else a_out[i]
            kinetic += 0.5 * mass[i] * vi * vi
            ak = 0.0 if held else a[i] + subcycles * slow[i]
            leapfrog += 0.125 * mass[i] * h * h * ak * ak
            potential += pot_z * mass[i] * ui * trans[i]
            if full:
                out_u[s, i] = ui
                out_v[s, i] = vi
                out_a[s, i] = ai
        stored = 0.0
        total_work = 0.0
        for e in range(n_el):
            st = laws.law_stored(law[e], params, e * laws.N_PARAM, d[e], f[e], state,
                                 e * laws.N_STATE)
            stored += st
            total_work += work[e] + stored0[e]
            if full:
                out_d[s, e] = d[e]
                out_f[s, e] = f[e]
                out_w[s, e] = work[e] + stored0[e]
                out_st[s, e] = st
                out_state[s, e] = state[e * laws.N_STATE]
        if n_p:
            planar.contact_stored(pkind, plaw, lp, pw[3], pout)
        for e in range(n_p):
            stored += pout[e, 3]
            total_work += pwork[e]
            if full:
                out_pw[s, e] = pwork[e]
                out_pst[s, e] = pout[e, 3]
        if motion == SLED:
            for b in range(slots.shape[0] - 1):
                if slots[b, 0] < n_dof:
                    potential += pot_x * mass[slots[b, 0]] * u[slots[b, 0]]
        out_energy[s, 0] = kinetic
        out_energy[s, 1] = leapfrog
        out_energy[s, 2] = potential
        out_energy[s, 3] = stored
        out_energy[s, 4] = total_work
        out_energy[s, 5] = base_work
        field_x, field_z = body_field(motion, bp, t0 + step * h, gravity)
        for k in range(s_kind.size):
            kind = s_kind[k]
            if kind == SENSE_BODY:
                z, p = s_index[k, 0], s_index[k, 1]
                acc = 0.0 if held else a_out[z] + (s_x[k] * a_out[p] if p >= 0 else 0.0)
                out_sense[k, s] = acc - field_z
            elif kind == SENSE_FORCE:
                out_sense[k, s] = f[s_index[k, 0]]
            elif kind == SENSE_STROKE:
                out_sense[k, s] = d[s_index[k, 0]]
            elif kind == SENSE_BASE:
                out_sense[k, s] = bsf
            elif kind == SENSE_JOINT:
                j = s_index[k, 0]
                b = pbody[j, 0]
                cos_b, sin_b = geo[b, 2], geo[b, 3]
                fx, fz = pout[j, 0], pout[j, 1]
                # (fx, fz): the force of the to body on the from body; compression +
                out_sense[k, s] = -(fx * cos_b + fz * sin_b) if s_index[k, 1] == 0 \
                    else fx * sin_b - fz * cos_b
            else:
                out_sense[k, s] = _planar_sensor(kind, k, s_index, s_point, slots, geo, pout, a_out,
                                                 v, held, field_x, field_z)


@njit(cache=True, error_model="numpy")
def _weights(mass, moved, trans):
    """:func:`_forces`' ``weights`` of bodies of real masses ``mass`` moving on the masses
    ``moved`` (the settling's, or the same): ``1 / moved`` on the extended state vector, zero
    at the base's slot and the zero slot (the planar frictions' effective mass of a slip); the
    field's weight on each z DOF (``trans``, times ``mass / moved`` where they differ) and on
    each x DOF (``mass / moved``, or 1)."""
    extended = np.zeros(mass.size + 2)
    z_field = trans.copy()
    x_field = np.ones(mass.size + 2)
    for i in range(mass.size):
        extended[i] = 1.0 / moved[i]
        if moved[i] != mass[i]:
            z_field[i] = trans[i] * (mass[i] / moved[i])
            x_field[i] = mass[i] / moved[i]
    return extended, z_field, x_field


# One compiled entry for a single run and a batch: a batch runs it on a few threads at once
# (``nogil``; :func:`run_model`).  A numba function is compiled again, with everything it calls,
# into every function that calls it: a separate serial and parallel (prange) kernel on top of
# per-variant wrappers cost the integration loop's compile several times over.
@njit(cache=True, error_model="numpy", nogil=True)
def run_kernel(first, stop, mass, settle_mass, params, bp, start, settle_steps, trans, ends,
               levers, law, cycled, s_kind, s_index, s_x, motion, gravity, h, substeps,
               subcycles, n_samples, t0, full, out, pk, pv):
    """Integrate variants ``first`` to ``stop - 1`` (leading axis of ``mass``, ``settle_mass``,
    ``params``, ``levers``, ``bp``, ``start``, ``settle_steps`` and of the planar numbers ``pv``)
    one after the other into ``out`` (:func:`_outputs`): sensors, energy terms, the settling
    and, when ``full``, the state per sample.  ``pk``: the planar topology (slots, kinds,
    bodies, contact laws, sensor points)."""
    n_dof = mass.shape[1]
    n_el = law.size
    n_p = pk[1].size
    for j in range(first, stop):
        # planar scratch: contact law state and step coefficients, body geometry, histories,
        # per-step outputs, work
        pw = (pv[0][j], pv[1][j], pv[2][j], np.zeros(n_p * laws.N_STATE),
              np.zeros(n_p * laws.N_AUX), np.zeros((pk[0].shape[0], planar.N_GEO)),
              pv[3][j].copy(), np.zeros((n_p, planar.N_PO)), np.zeros(n_p), pv[4][j])
        # extended state vectors (see _forces); element ends index them through ``ends``
        _integrate(mass[j], params[j], bp[j], start[j], settle_steps[j], trans, ends, levers[j],
                   law, cycled, s_kind, s_index, s_x, motion, gravity, h, substeps, subcycles,
                   n_samples, t0, full,
                   out[0][j], out[1][j], out[2][j], out[3][j], out[4][j], out[5][j], out[6][j],
                   out[7][j], out[8][j], out[9][j], out[10][j], out[11][j], out[12][j],
                   _weights(mass[j], mass[j], trans), _weights(mass[j], settle_mass[j], trans),
                   np.zeros(n_el * laws.N_STATE), np.zeros(n_el * laws.N_AUX), np.zeros(n_el),
                   np.zeros(n_el), np.zeros(n_el), np.zeros(0), np.zeros(n_el),
                   np.zeros(n_dof + 2), np.zeros(n_dof + 2), np.zeros(n_dof + 2),
                   np.zeros(n_dof + 2), np.zeros(n_dof + 2), np.zeros(n_dof + 2),
                   np.zeros(n_dof + 2), ends.copy(), pk, pw)


def _outputs(n_var: int, n_samples: int, n_dof: int, n_el: int, n_sense: int, full: bool,
             n_planar: int = 0) -> tuple:
    """Output arrays of :func:`run_kernel`: sensors channel by channel (V, K, S), so each channel
    is a contiguous row handed on uncopied; energy (V, S, N_ENERGY); the state (empty unless
    ``full``; then the planar elements' work and stored energy); the settling's steps and
    whether it ended static (V, 2).  All are segments of one block:
    a block freed and requested again at the same size is reused by the allocator, where
    separate arrays are mapped and zeroed afresh by the kernel on every run (~1000 page faults,
    a third of a full drop-3m05 run)."""
    rows = n_samples if full else 0
    shapes = [(n_var, n_sense, n_samples), (n_var, n_samples, N_ENERGY)] \
        + [(n_var, rows, n_dof)] * 3 + [(n_var, rows, n_el)] * 5 + [(n_var, rows, n_planar)] * 2 \
        + [(n_var, 2)]
    block = np.empty(sum(math.prod(shape) for shape in shapes))
    out, at = [], 0
    for shape in shapes:
        size = math.prod(shape)
        out.append(block[at:at + size].reshape(shape))
        at += size
    return tuple(out)


PARALLEL_FROM = 8  # variants; fewer run on one core (no thread start-up)
PARALLEL_CHUNK = 4  # variants a thread takes at a time
BATCH_GROUP = 16  # variants :func:`run_variants` assembles and starts at a time
_POOL: list[ThreadPoolExecutor] = []


def _pool() -> ThreadPoolExecutor:
    """The batch's threads (``NUMBA_NUM_THREADS`` of them, as numba's own parallel code)."""
    if not _POOL:
        _POOL.append(ThreadPoolExecutor(max(1, numba.config.NUMBA_NUM_THREADS),
                                        thread_name_prefix="rig-kernel"))
    return _POOL[0]


drop_stale_cache(run_kernel, "model", (laws, elements, planar))


@dataclass(frozen=True)
class RawResult:
    """Per-sample model state of one variant: rows are samples at ``t0 + k/fs``.

    ``sensors`` (S, K) in the order of ``model.topology.channels``; ``energy`` (S, N_ENERGY);
    with ``full``: ``displacement``/``velocity``/``acceleration`` (S, n_dof; kinematic, m/s²,
    rad/s² for a pitch), ``delta``/``force``/``work``/``stored``/``plastic`` (S, E) per element
    (``plastic`` the first state value: plastic set of a crush element), ``planar_work`` /
    ``planar_stored`` (S, P) per planar element (``model.topology.planar_names``);
    ``settling``: the steps the settling under the belts' pretension took (at its own step,
    ``start[4]`` integration steps) and 1.0 where it ended static, 0.0 where it ran its
    ``record.settle_s`` out still moving (a rig without pretension: 0 steps, 1.0; a 1-D rig
    settles for its whole ``settle_s``, static or not)."""

    t0: float
    fs: float
    sensors: np.ndarray
    energy: np.ndarray
    displacement: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    delta: np.ndarray
    force: np.ndarray
    work: np.ndarray
    stored: np.ndarray
    plastic: np.ndarray
    planar_work: np.ndarray
    planar_stored: np.ndarray
    settling: np.ndarray
    model: ModelArrays
    variant: int = 0

    def element(self, name: str) -> int:
        return self.model.topology.element_names.index(name)

    def end_set(self, channel: str) -> float:
        """The plastic set at the record's end of the element stroke ``channel`` reads, m: a
        crush element's permanent crush, what a lab measures with the rig at rest (the channel's
        last sample reads less while what it spans is still lifted off it)."""
        topo = self.model.topology
        k = topo.channels.index(channel)
        if topo.sensor_kind[k] != SENSE_STROKE:
            raise ValueError(f"{channel} is not an element's stroke")
        return float(self.plastic[-1, topo.sensor_index[k, 0]])

    @property
    def settling_s(self) -> float:
        """How long the settling under the belts' pretension ran, s (0: none)."""
        return float(self.settling[0] * self.model.variants[self.variant].start[4]
                     * self.model.step_s)

    @property
    def unsettled(self) -> bool:
        """A planar rig whose settling ran its ``record.settle_s`` out still moving: its record
        starts from a pose that is not static (a 1-D rig settles for its whole ``settle_s``)."""
        return self.model.topology.planar_slots.shape[0] > 0 and self.settling[1] == 0.0

    @property
    def settling_warning(self) -> str:
        """What a run says when it is :attr:`unsettled` (empty otherwise)."""
        if not self.unsettled:
            return ""
        return (f"the settling under the belts' pretension was still moving after "
                f"record.settle_s = {self.settling_s:g} s: the record starts from a pose that "
                f"is not static (raise record.settle_s)")

    @functools.cached_property
    def energy_history(self) -> EnergyHistory:
        """The run's :class:`~sim_nodes.solver.energy.EnergyHistory`, built once (the
        divergence check and the result both read it)."""
        return energy_history(self)

    @functools.cached_property
    def divergence(self) -> str:
        """Where the run stopped being a solution (empty where every sensor and energy term
        is finite and the energy balance holds to UNSTABLE_ENERGY_ERROR): an explicit step too
        long for a stiffness grows without bound within a few steps, or, damped, grows a mode
        that stays finite, so the first sample that is not finite, or whose energy balance
        fails, says where, not which element.  Scanned once per run, whichever caller asks
        first."""
        solution = np.isfinite(self.sensors).all(axis=1) & np.isfinite(self.energy).all(axis=1)
        if solution.all():
            solution = np.abs(self.energy_history.energy_error) <= UNSTABLE_ENERGY_ERROR
            if solution.all():
                return ""
        k = int(np.argmin(solution))
        step_us, substeps = self.model.step_s * 1e6, self.model.substeps
        if k == 0 and self.settling[0] > 0:
            factor = self.model.variants[self.variant].start[4]
            where = (f"in the settling under the belts' pretension: a stiffness too high for its "
                     f"step of {factor * step_us:.3g} µs ({factor:g} x the integration step, "
                     f"record.substeps {substeps})")
        else:
            cycles = self.model.subcycles
            steps = (f"integration step of {step_us:.3g} µs (record.substeps {substeps})"
                     if cycles == 1 else
                     f"integration steps of {step_us:.3g} µs and, for the planar elements and "
                     f"the 1-D elements on a planar body, {cycles * step_us:.3g} µs "
                     f"(record.substeps {substeps}, record.subcycles {cycles})")
            where = (f"at t = {1e3 * (self.t0 + k / self.fs):.2f} ms: a stiffness too high for the "
                     f"{steps}")
        return f"the solution diverged {where}; raise record.substeps or lower it"

    def body(self, name: str) -> int:
        """z DOF of body ``name``."""
        topo = self.model.topology
        return int(topo.body_dof[topo.body_names.index(name)])


def run_model(m: ModelArrays, full: bool = True) -> list[RawResult]:
    """Run every variant of ``m``; one :class:`RawResult` each."""
    return start_model(m, full)()


def start_model(m: ModelArrays, full: bool = True, last: bool = True) -> _StartedRun:
    """Start every variant of ``m`` (from :data:`PARALLEL_FROM` of them on the batch's threads,
    returning at once; fewer run here and now) and return what waits for them and gives one
    :class:`RawResult` each.  ``last``: no work is queued behind them, so the last few go to
    the threads one at a time and the threads finish together."""
    t = m.topology
    v = m.variants
    out = _outputs(len(v), m.n_samples, t.translational.size, t.law.size, t.sensor_kind.size, full,
                   t.planar_kind.size)
    pk = (t.planar_slots, t.planar_kind, t.planar_body, t.planar_law, t.sensor_point)
    pv = (np.stack([x.pose0 for x in v]), np.stack([x.planar_params for x in v]),
          np.stack([x.planar_law_params for x in v]), np.stack([x.planar_state for x in v]),
          np.stack([x.velocity0 for x in v]))
    args = (np.stack([x.mass for x in v]), np.stack([x.settle_mass for x in v]),
            np.stack([x.params.ravel() for x in v]),
            np.stack([x.base for x in v]), np.stack([x.start for x in v]),
            np.array([x.settle_steps for x in v], dtype=np.int64), t.translational, t.ends,
            np.stack([x.levers for x in v]), t.law, t.line_subcycled, t.sensor_kind,
            t.sensor_index, t.sensor_x, t.motion, m.gravity, m.step_s, m.substeps, m.subcycles,
            m.n_samples, m.t0, full, out, pk, pv)
    chunks = []
    if len(v) < PARALLEL_FROM:
        run_kernel(0, len(v), *args)
    else:
        # variants handed to the threads a few at a time: on a shared machine the thread on the
        # busier core takes fewer (a static split waits for the slower half)
        bulk = len(v) - numba.config.NUMBA_NUM_THREADS * PARALLEL_CHUNK if last else len(v)
        spans = [(j, min(j + PARALLEL_CHUNK, bulk)) for j in range(0, bulk, PARALLEL_CHUNK)] \
            + [(j, j + 1) for j in range(max(bulk, 0), len(v))]
        chunks = [_pool().submit(run_kernel, first, stop, *args) for first, stop in spans]

    return _StartedRun(m, out, chunks)


@dataclass(frozen=True)
class _StartedRun:
    """:func:`start_model`'s variants: called, it waits for them and gives their results."""

    model: ModelArrays
    out: tuple
    chunks: list

    def __call__(self) -> list[RawResult]:
        for chunk in self.chunks:
            chunk.result()
        m, out = self.model, self.out
        return [RawResult(m.t0, m.fs, out[0][j].T, *(arr[j] for arr in out[1:]), m, j)
                for j in range(len(m.variants))]

    def cancel(self) -> None:
        """Drop the chunks no thread has started (a caller that stopped waiting for them)."""
        for chunk in self.chunks:
            chunk.cancel()


def run_variants(scenarios, full: bool = False) -> Iterator[RawResult]:
    """Run variants of one rig (as :func:`assemble_variants` takes them) group by group of
    :data:`BATCH_GROUP`, two groups in flight: while the batch's threads integrate, the next
    group is assembled and the caller takes the finished one's results, work that would
    otherwise leave the threads idle.  One :class:`RawResult` each, in order, the samples of
    one :func:`run_model` of them all."""
    scenarios = list(scenarios)
    key = topology_key(scenarios[0])
    in_flight = collections.deque()
    try:
        for at in range(0, len(scenarios), BATCH_GROUP):
            in_flight.append(start_model(assemble_variants(scenarios[at:at + BATCH_GROUP],
                                                           key=key), full,
                                         last=at + BATCH_GROUP >= len(scenarios)))
            if len(in_flight) == 2:
                yield from in_flight.popleft()()
        while in_flight:
            yield from in_flight.popleft()()
    finally:  # stopped early (a rig that is not the batch's, a caller that left)
        for started in in_flight:
            started.cancel()


def integrate(scenario: Scenario, substeps: int | None = None, full: bool = True,
              settle_speed: float = SETTLE_STATIC_SPEED,
              subcycles: int | None = None) -> RawResult:
    """Run the model of ``scenario`` over its record window (no DAQ); ``substeps``,
    ``settle_speed`` and ``subcycles`` as :func:`assemble`'s."""
    return run_model(assemble(scenario, substeps, settle_speed, subcycles), full)[0]
