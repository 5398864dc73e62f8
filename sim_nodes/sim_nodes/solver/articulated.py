"""The drop rig with an articulated dummy: ``drop-3m05``'s ground, subfloor, absorber and pan with
a planar dummy from a data file (``sim_nodes/dummies``) seated on them.

What is taken from where:

* the rig below the pan (carriage, floor, bucket, pan; ground, columns, absorber, pan spring),
  the cushion law, the buttock flesh's mass and spring, the belts' stiffness, damping,
  pretension and angles, the record and the DAQ: ``drop-3m05`` as shipped;
* the seat as the study's lumped model builds it (two rigid bodies with translational joints
  and one absorber): the bucket a planar body on vertical tracks on the floor, the pan a planar
  body on the bucket, each joint with a finite rotational stiffness; along each joint's axis
  only the 1-D element acts (the absorber through the bucket's CG, the pan spring through the
  pan's CG);
* the segments, hinges (points, ranges, rotational stiffness, friction, penalty) and contact
  shapes: the dummy's data file, every value with its tag there;
* the seated posture: the dummy's reference posture (upright torso on a flat horizontal pan
  against a vertical backrest: the drop rig's seat angles are not published, an upright seat
  is assumed), the forearms turned down at the elbows until they rest on the thighs, the feet
  on the floor (the floor surface at the dummy's heel height);
* what neither gives is assumed here, each with its reason (:data:`ASSUMED`).

Rig frame: x forward, z up; the origin at the floor's centre of mass in x (the floor's pitch
turns the feet's floor surface about it) and on the uncompressed cushion surface in z.  The
buttock ellipse touches the cushion surface at time zero.  It is a body of its own, the buttock
flesh (drop-3m05's 2 kg, taken out of the pelvis segment, which includes it), guided along the
pelvis's vertical and compressed by drop-3m05's buttock spring (the buttock tissue's published
values, taken for the dummy's flesh: assumed): the dummy's flesh in series with the cushion, as
drop-3m05 has it (the cushion law was frozen with that flesh under it; on a rigid ellipse the
buttocks bottom the cushion on its solid stop).

``python -m sim_nodes.solver.articulated`` writes ``scenarios/drop-3m05-articulated.yaml``; a
test checks that the shipped file is what this module builds.
"""
from __future__ import annotations

import math
import sys
from dataclasses import replace
from pathlib import Path

import yaml

from sim_nodes.solver.dummies import Dummy, Segment, load_dummy, lowest_point, pose, world_point
from sim_nodes.solver.scenario import SCENARIO_DIR, load_scenario

NAME = "drop-3m05-articulated"
BASE_SCENARIO = "drop-3m05"
DUMMY = "hybrid2_50th"
RIG_BODIES = ("carriage", "floor", "bucket", "pan")
RIG_ELEMENTS = ("ground", "column_fl", "column_fr", "column_rl", "column_rr", "seat_ea", "seat_pan")

# A seated dummy's values no dummy file gives, for any seat it sits in: (value, reason)
SEATED_DUMMY_ASSUMED = {
    "hinge_damping_nmsprad": (1.0, "light rotational damping of the dummy's joints (rubber "
                                   "and friction joints; the file gives stiffness and friction)"),
    "stop_stiffness_nmprad": (2000.0, "range-of-motion stop: a rubber bumper, ~1 deg at 35 N m"),
    "stop_damping_nmsprad": (20.0, "stop bumper damping, ~20 % of critical on the torso"),
    "thigh_cushion_npm": (5.0e4, "cushion front under both thighs: the soft initial slope of "
                                 "the foam over the thighs' smaller area"),
    "thigh_cushion_nspm": (500.0, "light foam damping"),
    "backrest_npm": (1.0e5, "backrest pad and shell under the upper torso"),
    "backrest_nspm": (500.0, "light"),
    "forearm_thigh_npm": (2.0e4, "forearm flesh on thigh flesh"),
    "forearm_thigh_nspm": (100.0, "light"),
}

# Values neither drop-3m05 nor the dummy file gives: (value, reason).  None is calibrated.
ASSUMED = {
    **SEATED_DUMMY_ASSUMED,
    "pelvis_over_absorber": (0.0, "the absorber's line of action under the pelvis CG (seat "
                                  "geometry not published)"),
    "foot_friction": (0.5, "rubber shoe sole on the floor plate"),
    "skin_friction": (0.3, "dummy skin/jacket on seat fabric (drop-3m05's backrest value)"),
    "shoulder_anchor_back_m": (0.30, "anchors well behind the backrest (published layout: "
                                     "straps to points behind the backrest), 0.3 m"),
    # the buttock flesh: compliant, in series with the cushion (the dummy file's pelvis is rigid)
    "flesh_mass_kg": (2.0, "drop-3m05's buttock flesh body, taken out of the pelvis segment "
                           "(which includes its flesh)"),
    "flesh_guide_npm": (2.0e7, "the flesh bonded to the pelvis casting: only compressible "
                               "along the pelvis's vertical (the dummy's hinge penalty)"),
    "flesh_guide_nspm": (2.0e3, "as the dummy's hinge penalty damping"),
    "flesh_guide_nmprad": (1.0e4, "the flesh pad turns with the pelvis (stiff next to the "
                                  "cushion's moments: ~1 deg at 170 N m)"),
    "flesh_guide_nmsprad": (2.0, "~10 % of critical of the flesh's pitch"),
    # the seat's bucket on its tracks and its pan on the bucket (published layout: the seat is
    # two rigid bodies with translational joints and one absorber; no dimensions published)
    "bucket_cg_height_m": (0.12, "the L-shaped bucket's CG: pan frame (~z -0.08) and backrest "
                                 "(centre ~z 0.30) about equal in mass"),
    "bucket_inertia_kgm2": (0.375, "8 kg bucket: a 0.45 m pan and a 0.60 m backrest, "
                                   "m (a^2 + b^2) / 12"),
    "track_height_m": (0.15, "the tracks' roller pairs centred 0.15 m above the cushion "
                             "surface, on the back line"),
    "track_npm": (1.0e7, "roller-on-rail contact across the tracks: ~1 mm at 10 kN (the "
                         "absorber's elastic slope)"),
    "track_nspm": (900.0, "~5 % of critical of the 8 kg bucket across its tracks"),
    "track_nmprad": (4.5e5, "two roller pairs 0.30 m apart along the tracks, each 1e7 N/m: "
                            "k d^2 / 2"),
    "track_nmsprad": (40.0, "~5 % of critical of the bucket's pitch on its tracks"),
    "pan_depth_m": (0.45, "the pan's depth from the back line (the thighs' ellipse reaches "
                          "0.57 m)"),
    "pan_plate_m": (0.010, "the pan's CG 10 mm under the cushion's base (a formed plate)"),
    "pan_inertia_kgm2": (0.034, "2 kg plate 0.45 m deep, m L^2 / 12"),
    "pan_mount_npm": (1.0e7, "pan bolted to the bucket: stiff across the pan's deflection, as "
                             "the tracks"),
    "pan_mount_nspm": (450.0, "~5 % of critical of the 2 kg pan across its mounts"),
    "pan_mount_arm_m": (0.20, "pan mounted front and rear, 0.20 m either side of its centre, "
                              "each with half its published stiffness: k_pan d^2"),
    "pan_mount_nmsprad": (16.0, "~20 % of critical of the pan's pitch on its mounts (as the "
                                "pan's vertical damping)"),
}


# The one calibrated value: the seat's absorber line behind the floor's CG (the seat's position
# on the floor section; not published).  drop-3m05's 48 mm came from a fit of the 1-D chain, whose
# occupant puts no load on the floor ahead of the seat; here the feet do, and the floor pitched
# front-down to the front columns' full 130 mm (130 / 73 mm against the test's 112 / 88).  Solved
# for the published front residual, 112 mm; the rear residual held out (published 88 mm, band
# 80-96): `python scripts/calibrate_articulated_seat.py` writes the record
# (scenarios/drop-3m05-articulated.calibration.json, a test checks it against this value).
SEAT_X_M = -0.1452
SEAT_X_BOUNDS_M = (-0.25, 0.25)  # between the column rows (0.25 m either side of the floor CG)
SEAT_X_NOTE = ("calibrated: the seat's absorber line behind the floor CG, solved for the front "
               "residual 112 mm (the rear held out; record: drop-3m05-articulated.calibration."
               "json)")

# the seated dummy settles under the belts' pretension for at most this long (drop-3m05's 0.3 s
# left its friction joints creeping); the kernel ends the settling where it is static
SETTLE_S = 1.0
# Two solver steps per DAQ sample, as drop-3m05, for the rig's 1-D structure: at one (80 us)
# the carriage's raw acceleration on its 2e8 N/m ground is 8.4 % off 8 substeps' (the issue
# allows 5 %).  The occupant and the seat (the planar elements and the 1-D elements on a planar
# body) converge at one step per sample (with every element at it, lumbar 0.65 % and pelvis
# 2.5 % off 8 substeps'), so they step once per sample (r-RESPA subcycling, record.subcycles;
# lumbar 0.7 % and pelvis 1.9 % off 8 substeps' at the same subcycles): the run evaluates the
# dummy 8126 times instead of 16 252.  Tests hold both
SUBSTEPS = 2
SUBSTEPS_NOTE = ("assumed: 25 kHz solver step for the structure (carriage, ground, subfloor "
                 "columns; at 12.5 kHz the carriage's raw acceleration peak is 8 % off 8 "
                 "substeps')")
SUBCYCLES = 2
SUBCYCLES_NOTE = ("assumed: the occupant and seat step at 12.5 kHz, every second structure "
                  "step (their peaks within 1.9 % of 8 substeps')")
# The absorber as the study's LS-DYNA model builds it: a perfectly elastic-plastic beam, which
# yields pulling as it does pushing.  drop-3m05's crush law only pushes: the bucket, unloaded
# at the end of its stroke, climbed its tracks ~20 mm above its start with the rebounding
# occupant and fell 92 mm back onto its crushed absorber at ~0.4 s.
SEAT_EA_TENSION_N = 11000.0
SEAT_EA_TENSION_NOTE = ("published: the study's absorber beams are perfectly elastic-plastic "
                        "(REFERENCE.md 9): its 11 kN sizing pulling as pushing, so the bucket "
                        "stays on its crushed absorber")
# The record runs until the floor is at rest on its columns (drop_figures.residuals_at_rest:
# under 10 mm/s over its last 20 ms), where a lab reads the residual strokes: with the absorber
# holding the bucket, the rebounding occupant lifts the seat and the floor off the columns,
# and they land again by ~0.55 s.
DURATION_S = 0.6
DURATION_NOTE = ("assumed: 600 ms after first ground contact, the floor at rest on its "
                 "columns where the residual strokes are read (at 300 ms it is still lifted "
                 "by the rebound)")


def _a(key: str) -> float:
    return ASSUMED[key][0]


def _forearm_angle(d: Dummy, pelvis: tuple[float, float]) -> float:
    """Elbow angle (rad, < 0: forearms turned down) at which the forearm ellipse rests on the
    top of the thigh ellipse, by bisection on the gap."""
    thigh = d.segments["thighs"].shapes["thigh"]
    top = (thigh.centre_m[0], thigh.centre_m[1] + thigh.semi_axes_m[1])
    arm = d.segments["forearms"]
    shape = arm.shapes["forearm"]

    def gap(angle: float) -> float:
        placed = pose(d, pelvis, 0.0, {"elbows": angle})
        thigh_top = world_point(d, placed, "thighs", top)[1]
        return lowest_point(shape, arm, placed["forearms"], math.pi / 2) - thigh_top

    lo, hi = math.radians(-60.0), 0.0
    if gap(hi) <= 0.0:
        return 0.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if gap(mid) < 0.0 else (lo, mid)
    return 0.5 * (lo + hi)


def _ellipse(d: Dummy, segment: str, shape: str) -> dict:
    """The contact ellipse ``shape`` of ``segment`` as a contact's shape section (on that body)."""
    seg = d.segments[segment]
    s = seg.shapes[shape]
    return {"body": segment, "type": "ellipse", "centre_m": _r(seg.body_point(s.centre_m)),
            "semi_axes_m": list(s.semi_axes_m), "angle_deg": s.angle_deg}


def _r(v):
    """A point's coordinates to the micrometre, as the scenario files give them."""
    return [round(float(x), 6) for x in v]


def _contact(surface_body: str, point, normal_deg: float, length: float, shape: dict,
             law: dict, friction: float, family: str) -> dict:
    return {"surface": {"body": surface_body, "point_m": [float(v) for v in point],
                        "normal_deg": normal_deg, "length_m": length},
            "shape": shape, **law, "friction": friction, "family": family}


def _flesh(d: Dummy) -> tuple[Dummy, Segment]:
    """The dummy with its buttock flesh as a segment of its own: the flesh's mass, with its CG at
    the buttock ellipse's centre, taken out of the pelvis (its CG and pitch inertia by the
    parallel axis theorem), the ellipse moved onto the flesh."""
    pelvis = d.segments["pelvis"]
    shape = pelvis.shapes["buttocks"]
    m, mf = pelvis.mass_kg, _a("flesh_mass_kg")
    a, b = shape.semi_axes_m
    flesh_inertia = mf * (a * a + b * b) / 4.0  # a flat ellipse of flesh
    cg = [(m * pelvis.cg_m[k] - mf * shape.centre_m[k]) / (m - mf) for k in (0, 1)]

    def sq(p, q):
        return (p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2

    inertia = (pelvis.pitch_inertia_kgm2 - flesh_inertia - mf * sq(shape.centre_m, pelvis.cg_m)
               - (m - mf) * sq(cg, pelvis.cg_m))
    rest = replace(pelvis, mass_kg=m - mf, cg_m=(cg[0], cg[1]), pitch_inertia_kgm2=inertia,
                   shapes={k: v for k, v in pelvis.shapes.items() if k != "buttocks"})
    flesh = Segment("flesh", mf, shape.centre_m, flesh_inertia, {"buttocks": shape})
    return replace(d, segments={**d.segments, "pelvis": rest}), flesh


def _seat(base: dict, back_x: float, absorber_x: float) -> dict:
    """The bucket on its tracks and the pan on the bucket as planar bodies: their placements,
    the absorber's and the pan spring's lines of action (levers from each body's CG), the two
    translational joints, and for each body a map of rig-frame points (time zero) to body
    points.

    The bucket's CG is over the absorber, so the absorber acts through it; the pan spring acts
    through the pan's CG.  Along each joint's axis (the rig's vertical) only the 1-D element
    acts: the absorber on the tracks, the pan's spring on its mounts."""
    bucket_at = (absorber_x, _a("bucket_cg_height_m"))
    thickness = base["elements"]["cushion"]["thickness_m"]
    pan_at = (back_x + 0.5 * _a("pan_depth_m"), -thickness - _a("pan_plate_m"))
    bodies = {
        "bucket": {"mass_kg": base["bodies"]["bucket"]["mass_kg"], "planar": {
            "inertia_kgm2": _a("bucket_inertia_kgm2"),
            "position_m": [round(v, 6) for v in bucket_at], "pitch_deg": 0.0}},
        "pan": {"mass_kg": base["bodies"]["pan"]["mass_kg"], "planar": {
            "inertia_kgm2": _a("pan_inertia_kgm2"),
            "position_m": [round(v, 6) for v in pan_at], "pitch_deg": 0.0}}}

    def on(at):
        return lambda point: [round(point[0] - at[0], 6), round(point[1] - at[1], 6)]

    track = (back_x, _a("track_height_m"))
    pan_k = base["elements"]["seat_pan"]["stiffness_npm"]
    joints = {
        "seat_track": {
            "type": "translational", "from": "floor", "from_point_m": [round(v, 6) for v in track],
            "to": "bucket", "to_point_m": on(bucket_at)(track), "axis_deg": 90.0,
            "stiffness_npm": _a("track_npm"), "damping_nspm": _a("track_nspm"),
            "rotation": {"stiffness_nmprad": _a("track_nmprad"),
                         "damping_nmsprad": _a("track_nmsprad")},
            "family": "seat_track"},
        "pan_mount": {
            "type": "translational", "from": "bucket", "from_point_m": on(bucket_at)(pan_at),
            "to": "pan", "to_point_m": [0.0, 0.0], "axis_deg": 90.0,
            "stiffness_npm": _a("pan_mount_npm"), "damping_nspm": _a("pan_mount_nspm"),
            "rotation": {"stiffness_nmprad": round(pan_k * _a("pan_mount_arm_m") ** 2, 6),
                         "damping_nmsprad": _a("pan_mount_nmsprad")},
            "family": "seat_pan"}}
    # the absorber acts through the bucket's CG (no lever); the pan spring through the pan's
    levers = {"seat_pan": {"from_x_m": round(pan_at[0] - bucket_at[0], 6)}}
    return {"bodies": bodies, "joints": joints, "levers": levers,
            "on": {"bucket": on(bucket_at), "pan": on(pan_at)}}


def build(dummy_name: str = DUMMY, seat_x_m: float = SEAT_X_M) -> dict:
    """The scenario's raw data (validated by :func:`~sim_nodes.solver.scenario.validate_scenario`
    when loaded), the seat's absorber line ``seat_x_m`` ahead of the floor's CG."""
    load_scenario(BASE_SCENARIO)  # checked as shipped; its raw keys taken (no law defaults)
    base = yaml.safe_load((SCENARIO_DIR / f"{BASE_SCENARIO}.yaml").read_text(encoding="utf-8"))
    whole = load_dummy(dummy_name)
    d, flesh = _flesh(whole)
    elements = {k: base["elements"][k] for k in RIG_ELEMENTS}
    elements["seat_ea"] = {**elements["seat_ea"], "from_x_m": seat_x_m,
                           "tension_yield_n": SEAT_EA_TENSION_N}
    bodies = {k: base["bodies"][k] for k in RIG_BODIES}
    # the absorber acts at from_x_m ahead of the floor CG (the origin): the pelvis CG above it
    absorber_x = elements["seat_ea"]["from_x_m"] + _a("pelvis_over_absorber")
    pelvis_cg = whole.segments["pelvis"].cg_m  # the whole pelvis's CG over the absorber
    back_x = absorber_x - pelvis_cg[0]  # the back line in the rig frame
    rest_cg = d.segments["pelvis"].cg_m  # the pelvis without its flesh
    pelvis = (back_x + rest_cg[0], rest_cg[1])
    elbow = _forearm_angle(d, pelvis)
    placed = pose(d, pelvis, 0.0, {"elbows": elbow})
    seat = _seat(base, back_x, absorber_x)
    bodies.update(seat["bodies"])
    elements["seat_pan"] = {**elements["seat_pan"], **seat["levers"]["seat_pan"]}
    for name, seg in d.segments.items():
        p = placed[name]
        bodies[name] = {"mass_kg": round(seg.mass_kg, 6), "planar": {
            "inertia_kgm2": round(seg.pitch_inertia_kgm2, 6),
            "position_m": [round(v, 6) for v in p.position_m],
            "pitch_deg": round(math.degrees(p.pitch_rad), 6)}}
    joints = dict(seat["joints"])
    # the flesh under the pelvis: guided along the pelvis's vertical, compressed by drop-3m05's
    # buttock spring (acting through the flesh's CG)
    flesh_at = world_point(d, placed, "pelvis", flesh.cg_m)
    pelvis_at = placed["pelvis"].position_m
    bodies["flesh"] = {"mass_kg": round(flesh.mass_kg, 6), "planar": {
        "inertia_kgm2": round(flesh.pitch_inertia_kgm2, 6),
        "position_m": [round(float(v), 6) for v in flesh_at], "pitch_deg": 0.0}}
    elements["buttock"] = {**base["elements"]["buttock"],
                           "to_x_m": round(float(flesh_at[0] - pelvis_at[0]), 6)}
    joints["flesh_guide"] = {
        "type": "translational", "from": "pelvis",
        "from_point_m": [round(float(flesh_at[k] - pelvis_at[k]), 6) for k in (0, 1)],
        "to": "flesh", "to_point_m": [0.0, 0.0], "axis_deg": 90.0,
        "stiffness_npm": _a("flesh_guide_npm"), "damping_nspm": _a("flesh_guide_nspm"),
        "rotation": {"stiffness_nmprad": _a("flesh_guide_nmprad"),
                     "damping_nmsprad": _a("flesh_guide_nmsprad")},
        "family": "atd"}
    for name, h in d.hinges.items():
        parent, child = d.segments[h.parent], d.segments[h.child]
        joints[name] = {
            "type": "revolute", "from": h.parent, "from_point_m": parent.body_point(h.point_m),
            "to": h.child, "to_point_m": child.body_point(h.point_m),
            "stiffness_npm": d.penalty_stiffness_npm, "damping_nspm": d.penalty_damping_nspm,
            "rotation": {"stiffness_nmprad": h.stiffness_nmprad,
                         "damping_nmsprad": _a("hinge_damping_nmsprad"),
                         "friction_nm": h.friction_nm, "range_deg": list(h.range_deg),
                         "stop_stiffness_nmprad": _a("stop_stiffness_nmprad"),
                         "stop_damping_nmsprad": _a("stop_damping_nmsprad")},
            "family": "atd"}
    cushion = dict(base["elements"]["cushion"])
    for key in ("from", "to", "from_x_m", "to_x_m", "family"):
        cushion.pop(key, None)
    seat_length = _a("pan_depth_m")
    on_pan, on_bucket = seat["on"]["pan"], seat["on"]["bucket"]
    contacts = {
        "cushion": _contact("pan", on_pan((back_x + 0.5 * seat_length, 0.0)), 90.0, seat_length,
                            {"body": "flesh", "type": "ellipse", "centre_m": [0.0, 0.0],
                             "semi_axes_m": list(flesh.shapes["buttocks"].semi_axes_m),
                             "angle_deg": flesh.shapes["buttocks"].angle_deg}, cushion,
                            _a("skin_friction"), "cushion"),
        "thigh_cushion": _contact("pan", on_pan((back_x + 0.5 * seat_length, 0.0)), 90.0,
                                  seat_length, _ellipse(d, "thighs", "thigh"),
                                  {"law": "contact", "stiffness_npm": _a("thigh_cushion_npm"),
                                   "damping_nspm": _a("thigh_cushion_nspm")},
                                  _a("skin_friction"), "cushion"),
        "backrest": _contact("bucket", on_bucket((back_x, 0.40)), 0.0, 0.60,
                             _ellipse(d, "upper_torso", "back"),
                             {"law": "contact", "stiffness_npm": _a("backrest_npm"),
                              "damping_nspm": _a("backrest_nspm")}, _a("skin_friction"),
                             "seat_back"),
        "feet": _contact("floor", (back_x + 0.60, d.floor_z_m), 90.0, 0.60,
                         _ellipse(d, "lower_legs", "foot"),
                         {"law": "contact",
                          "stiffness_npm": base["elements"]["feet"]["stiffness_npm"],
                          "damping_nspm": base["elements"]["feet"]["damping_nspm"]},
                         _a("foot_friction"), "atd"),
    }
    thigh = d.segments["thighs"].shapes["thigh"]
    contacts["forearms_on_thighs"] = _contact(
        "thighs", d.segments["thighs"].body_point((thigh.centre_m[0],
                                                   thigh.centre_m[1] + thigh.semi_axes_m[1])),
        90.0, 2.0 * thigh.semi_axes_m[0], _ellipse(d, "forearms", "forearm"),
        {"law": "contact", "stiffness_npm": _a("forearm_thigh_npm"),
         "damping_nspm": _a("forearm_thigh_nspm")}, _a("skin_friction"), "atd")
    # belts: drop-3m05's stiffness, damping, pretension and angles; the lap belt from the
    # H-point down and back to the pan's sides, the shoulder straps from the top of the
    # shoulders back and up to anchors behind the backrest
    lap, shoulder = base["elements"]["lap_belt"], base["elements"]["shoulder_belt"]
    hip = d.hinges["hips"].point_m
    drop = 0.12  # the lap belt anchors 0.12 m below the H-point on the pan's sides
    lap_anchor = (back_x + hip[0] - drop / math.tan(math.radians(lap["angle_deg"])),
                  hip[1] - drop)
    torso = d.segments["upper_torso"]
    shoulder_top = (back_x + torso.shapes["back"].centre_m[0],
                    torso.shapes["back"].centre_m[1] + torso.shapes["back"].semi_axes_m[1])
    back = _a("shoulder_anchor_back_m")
    run = shoulder_top[0] - back_x + back
    shoulder_anchor = (back_x - back,
                       shoulder_top[1] + run * math.tan(math.radians(shoulder["angle_deg"])))

    def belt(law: dict) -> dict:
        return {"stiffness_npm": law["stiffness_npm"], "damping_nspm": law["damping_nspm"],
                "slack_m": law["slack_m"], "pretension_n": law["pretension_n"],
                "family": "restraint"}

    cables = {
        "lap_belt": {"from": "pan", "from_point_m": [round(v, 6) for v in on_pan(lap_anchor)],
                     "to": "pelvis", "to_point_m": d.segments["pelvis"].body_point(hip),
                     **belt(lap)},
        "shoulder_belt": {"from": "bucket",
                          "from_point_m": [round(v, 6) for v in on_bucket(shoulder_anchor)],
                          "to": "upper_torso",
                          "to_point_m": torso.body_point((shoulder_top[0] - back_x,
                                                          shoulder_top[1])),
                          **belt(shoulder)},
    }
    sensors = {k: base["sensors"][k] for k in
               ("carriage_az", "floor_az", "seat_pan_az", "seat_ea_fz", "seat_stroke",
                "subfloor_fz_fl", "subfloor_fz_fr", "subfloor_fz_rl", "subfloor_fz_rr",
                "subfloor_stroke_front", "subfloor_stroke_rear")}
    # the floor's accelerometer under the seat, as drop-3m05's
    sensors["floor_az"] = {**sensors["floor_az"], "x_m": seat_x_m}
    sensors.update({
        "pelvis_az": {"body": "pelvis", "point_m": [0.0, 0.0], "axis": "z"},
        "chest_az": {"body": "upper_torso", "point_m": [0.0, 0.0], "axis": "z"},
        "head_az": {"body": "head", "point_m": [0.0, 0.0], "axis": "z"},
        "lumbar_fz": {"joint": "lumbar", "quantity": "force", "axis": "z"},
        "cushion_stroke": {"contact": "cushion", "quantity": "stroke"},
        "shoulder_belt_fz": {"cable": "shoulder_belt"},
        "lap_belt_fz": {"cable": "lap_belt"},
    })
    return _plain({"name": NAME, "family": "drop",
            "description": f"{base['description']}: the occupant as the articulated "
                           f"{d.name} ({len(d.segments)} planar segments and its buttock "
                           f"flesh, {len(d.hinges)} "
                           f"penalty hinges, cushion/backrest/floor contacts, lap belt and "
                           f"shoulder straps)",
            "base": base["base"], "bodies": bodies, "elements": elements, "joints": joints,
            "contacts": contacts, "cables": cables, "sensors": sensors,
            "record": {**base["record"], "settle_s": SETTLE_S, "duration_s": DURATION_S,
                       "substeps": SUBSTEPS, "subcycles": SUBCYCLES},
            "daq": base["daq"]})


def _plain(node):
    if isinstance(node, dict):
        return {k: _plain(v) for k, v in node.items()}
    if isinstance(node, (list, tuple)):
        return [_plain(v) for v in node]
    if isinstance(node, float):
        return round(node, 9)
    return node


# the seat's planar bodies: (ASSUMED key of the inertia, note on the placement)
SEAT_BODIES = {
    "bucket": ("bucket_inertia_kgm2", "assumed: the bucket's CG over the absorber, "
                                      + ASSUMED["bucket_cg_height_m"][1]),
    "pan": ("pan_inertia_kgm2", "assumed: the pan's centre, its depth from the back line; "
                                + ASSUMED["pan_plate_m"][1]),
}
LEVER_NOTES = {
    "seat_pan": {"from_x_m": "the pan's spring acts through the pan's CG (ahead of the "
                             "bucket's)"},
    "buttock": {"to_x_m": "the flesh's spring acts through the flesh's CG (ahead of the "
                          "pelvis's)"},
}
ADDED_JOINTS = {
    "seat_track": {
        "type": "the bucket on its tracks (published layout: translational joints)",
        "point": ASSUMED["track_height_m"][1], "axis": "vertical tracks (seat angles not "
        "published): the absorber strokes along them",
        "k": "track_npm", "c": "track_nspm", "cr": "track_nmsprad",
        "kr": "assumed: " + ASSUMED["track_nmprad"][1]},
    "pan_mount": {
        "type": "the pan on the bucket, free only along its deflection (its spring)",
        "point": "the pan's CG", "axis": "the pan deflects along the bucket's vertical",
        "k": "pan_mount_npm", "c": "pan_mount_nspm", "cr": "pan_mount_nmsprad",
        "kr": "assumed: " + ASSUMED["pan_mount_arm_m"][1] + " (seat_pan's, published)"},
    "flesh_guide": {
        "type": "the buttock flesh on the pelvis, free only along its compression (drop-3m05's "
                "buttock spring)",
        "point": "the flesh's CG", "axis": "the flesh compresses along the pelvis's vertical",
        "k": "flesh_guide_npm", "c": "flesh_guide_nspm", "cr": "flesh_guide_nmsprad",
        "kr": "assumed: " + ASSUMED["flesh_guide_nmprad"][1]},
}


HEADER = """\
# GENERATED by `python -m sim_nodes.solver.articulated` -- do not edit; edit the builder or its
# sources.  drop-3m05 with the articulated {dummy} (sim_nodes/dummies/{dummy}.yaml).  The rig
# below the pan, the cushion law, the buttock spring, the belts' webbing, the record and the DAQ
# are drop-3m05's, copied with their tags; the dummy's values carry the tags of its data file;
# the bucket on its tracks, the pan on the bucket and the flesh under the pelvis are assumed
# where no value is published.  One value is calibrated: the seat's position on the floor
# (seat_ea.from_x_m, on the front residual).  Not a replacement for drop-3m05:
# see the README for how it compares with the test.
"""


def _flow(value) -> str:
    """One value as YAML on one line (a scalar without the document-end marker)."""
    text = yaml.safe_dump(value, default_flow_style=True, width=10000).strip()
    return text.removesuffix("...").strip()


def _block(lines: list[str], top: str, sub: str | None = None) -> list[str]:
    """The lines of ``top:`` (or of its ``sub:`` entry) in a scenario file, comments kept."""
    out, inside, depth = [], False, 0 if sub is None else 2
    head = f"{top}:" if sub is None else f"  {sub}:"
    in_top = sub is None
    for line in lines:
        indent = len(line) - len(line.lstrip())
        if sub is not None and not line.startswith(" ") and line.strip():
            in_top = line.startswith(f"{top}:")
            if inside:
                break
            continue
        if inside:
            if line.strip() and not line.lstrip().startswith("#") and indent <= depth:
                break
            out.append(line)
        elif in_top and line.startswith(head):
            inside = True
            out.append(line)
    if not out:
        raise KeyError(f"{BASE_SCENARIO}: no {top}.{sub or ''}")
    return out


def _with_line(lines: list[str], key: str, line: str) -> list[str]:
    """``lines`` (copied from a base scenario) with its one ``key:`` line replaced by
    ``line``."""
    hits = [k for k, ln in enumerate(lines) if ln.strip().startswith(f"{key}:")]
    if len(hits) != 1:
        raise KeyError(f"the base scenario's {key!r} line found {len(hits)} times")
    return [line if k == hits[0] else ln for k, ln in enumerate(lines)]


def _text(data: dict, d: Dummy) -> str:
    """The scenario as YAML, each value with its tag."""
    base_lines = (SCENARIO_DIR / f"{BASE_SCENARIO}.yaml").read_text(encoding="utf-8").splitlines()
    prov = {p.key: p for p in d.provenance}
    base = yaml.safe_load((SCENARIO_DIR / f"{BASE_SCENARIO}.yaml").read_text(encoding="utf-8"))

    def tag(key: str) -> str:
        p = prov[key]
        return f"# {p.tag}: {p.note}"

    def assumed(key: str) -> str:
        return f"# assumed: {ASSUMED[key][1]}"

    out = [f"name: {data['name']}", f"family: {data['family']}",
           f"description: {_flow(data['description'])}"]
    out += _block(base_lines, "base")
    out.append("bodies:")
    for name in RIG_BODIES:
        if name not in SEAT_BODIES:
            out += _block(base_lines, "bodies", name)
            continue
        body, pl = data["bodies"][name], data["bodies"][name]["planar"]
        mass_note = _block(base_lines, "bodies", name)[0].split("#", 1)[1].strip()
        out += [f"  {name}:", f"    mass_kg: {body['mass_kg']}  # {mass_note}", "    planar:",
                f"      inertia_kgm2: {pl['inertia_kgm2']}  {assumed(SEAT_BODIES[name][0])}",
                f"      position_m: {_flow(pl['position_m'])}  # {SEAT_BODIES[name][1]}",
                f"      pitch_deg: {pl['pitch_deg']}  # assumed: the seat level at time zero"]
    for name, body in data["bodies"].items():
        if name in RIG_BODIES:
            continue
        pl = body["planar"]
        posture = ("assumed: seated posture: the reference posture with the pelvis over the "
                   "absorber" + ("; elbows turned until the forearms rest on the thighs"
                                 if name == "forearms" else ""))
        if name == "flesh":
            mass = f"# assumed: {ASSUMED['flesh_mass_kg'][1]}"
            inertia = "# assumed: a flat ellipse of flesh, m (a^2 + b^2) / 4"
            posture = "assumed: its CG at the buttock ellipse's centre, under the pelvis"
        else:
            less = (" (less the buttock flesh, a body of its own: CG and inertia by the "
                    "parallel axis theorem)" if name == "pelvis" else "")
            mass = tag(f"segments.{name}.mass_kg") + less
            inertia = tag(f"segments.{name}.pitch_inertia_kgm2") + less
        out += [f"  {name}:", f"    mass_kg: {body['mass_kg']}  {mass}",
                "    planar:",
                f"      inertia_kgm2: {pl['inertia_kgm2']}  {inertia}",
                f"      position_m: {_flow(pl['position_m'])}  # {posture}",
                f"      pitch_deg: {pl['pitch_deg']}  # {posture}"]
    out.append("elements:")
    for name in (*RIG_ELEMENTS, "buttock"):
        block = _block(base_lines, "elements", name)
        if name == "seat_ea":
            block = _with_line(block, "from_x_m", f"    from_x_m: "
                               f"{_flow(data['elements'][name]['from_x_m'])}  # {SEAT_X_NOTE}")
            tension = data["elements"][name]["tension_yield_n"]
            block.append(f"    tension_yield_n: {_flow(tension)}  # {SEAT_EA_TENSION_NOTE}")
        out += block
        for key, value in data["elements"][name].items():
            if key in ("from_x_m", "to_x_m") and name in LEVER_NOTES \
                    and key not in base["elements"][name]:
                out.append(f"    {key}: {_flow(value)}  # assumed: {LEVER_NOTES[name][key]}")
    out.append("joints:")
    for name in ADDED_JOINTS:
        j = data["joints"][name]
        r = j["rotation"]
        notes = ADDED_JOINTS[name]
        out += [f"  {name}:",
                f"    type: translational  # assumed: {notes['type']}",
                f"    from: {j['from']}", f"    to: {j['to']}",
                f"    from_point_m: {_flow(j['from_point_m'])}  # assumed: {notes['point']}",
                f"    to_point_m: {_flow(j['to_point_m'])}  # assumed: {notes['point']}",
                f"    axis_deg: {j['axis_deg']}  # assumed: {notes['axis']}",
                f"    stiffness_npm: {_flow(j['stiffness_npm'])}  {assumed(notes['k'])}",
                f"    damping_nspm: {j['damping_nspm']}  {assumed(notes['c'])}",
                f"    family: {j['family']}",
                "    rotation:",
                f"      stiffness_nmprad: {r['stiffness_nmprad']}  # {notes['kr']}",
                f"      damping_nmsprad: {r['damping_nmsprad']}  {assumed(notes['cr'])}"]
    for name, j in data["joints"].items():
        if name in ADDED_JOINTS:
            continue
        r = j["rotation"]
        out += [f"  {name}:",
                "    type: revolute  # assumed: a hinge of the dummy file",
                f"    from: {j['from']}", f"    to: {j['to']}",
                f"    from_point_m: {_flow(j['from_point_m'])}  {tag(f'joints.{name}.point_m')}",
                f"    to_point_m: {_flow(j['to_point_m'])}  {tag(f'joints.{name}.point_m')}",
                f"    stiffness_npm: {j['stiffness_npm']}  {tag('penalty.stiffness_npm')}",
                f"    damping_nspm: {j['damping_nspm']}  {tag('penalty.damping_nspm')}",
                f"    family: {j['family']}",
                "    rotation:",
                f"      stiffness_nmprad: {r['stiffness_nmprad']}  "
                f"{tag(f'joints.{name}.stiffness_nmprad')}",
                f"      damping_nmsprad: {r['damping_nmsprad']}  "
                f"{assumed('hinge_damping_nmsprad')}",
                f"      friction_nm: {r['friction_nm']}  {tag(f'joints.{name}.friction_nm')}",
                f"      range_deg: {_flow(r['range_deg'])}  {tag(f'joints.{name}.range_deg')}",
                f"      stop_stiffness_nmprad: {r['stop_stiffness_nmprad']}  "
                f"{assumed('stop_stiffness_nmprad')}",
                f"      stop_damping_nmsprad: {r['stop_damping_nmsprad']}  "
                f"{assumed('stop_damping_nmsprad')}"]
    shapes = {"cushion": "pelvis.shapes.buttocks", "thigh_cushion": "thighs.shapes.thigh",
              "backrest": "upper_torso.shapes.back", "feet": "lower_legs.shapes.foot",
              "forearms_on_thighs": "forearms.shapes.forearm"}
    surfaces = {
        "cushion": "assumed: flat horizontal pan (seat angles not published), the cushion's "
                   "uncompressed surface at z = 0, the pan's depth 0.45 m from the back line",
        "thigh_cushion": "assumed: as the cushion (the same pan surface)",
        "backrest": "assumed: upright backrest on the back line (seat angles not published)",
        "feet": "published: the dummy file's heel height (floor_z_m) on the floor",
        "forearms_on_thighs": "assumed: the top of the thigh ellipse"}
    out.append("contacts:")
    cushion_lines = {ln.split(":", 1)[0].strip(): ln
                     for ln in _block(base_lines, "elements", "cushion")[1:]}
    feet_lines = {ln.split(":", 1)[0].strip(): ln
                  for ln in _block(base_lines, "elements", "feet")[1:]}
    law_notes = {"thigh_cushion": ("thigh_cushion_npm", "thigh_cushion_nspm"),
                 "backrest": ("backrest_npm", "backrest_nspm"),
                 "forearms_on_thighs": ("forearm_thigh_npm", "forearm_thigh_nspm")}
    friction = {"feet": "foot_friction"}
    for name, c in data["contacts"].items():
        out += [f"  {name}:", f"    surface: {_flow(c['surface'])}  # {surfaces[name]}",
                f"    shape: {_flow(c['shape'])}  {tag('segments.' + shapes[name])}",
                f"    law: {c['law']}", f"    family: {c['family']}",
                f"    friction: {c['friction']}  "
                f"{assumed(friction.get(name, 'skin_friction'))}"]
        for key, value in c.items():
            if key in ("surface", "shape", "law", "family", "friction"):
                continue
            source = {"cushion": cushion_lines, "feet": feet_lines}.get(name)
            if source is not None and key not in source:
                continue  # a default of the law (drop-3m05 leaves it out too)
            if name == "cushion":
                note = cushion_lines[key].split("#", 1)[1].strip()
                out.append(f"    {key}: {_flow(value)}  # {note}")
            elif name == "feet":
                out.append(f"    {key}: {_flow(value)}  # {feet_lines[key].split('#', 1)[1].strip()}")
            else:
                which = law_notes[name][0 if key == "stiffness_npm" else 1]
                out.append(f"    {key}: {_flow(value)}  {assumed(which)}")
    out.append("cables:")
    belts = {"lap_belt": "lap_belt", "shoulder_belt": "shoulder_belt"}
    anchors = {"lap_belt": ("assumed: the pan's sides 0.12 m below the H-point at drop-3m05's "
                            "45 deg lap belt angle", "published: the H-point (lap belt nodes on "
                            "the pelvis); " + prov["joints.hips.point_m"].note),
               "shoulder_belt": ("assumed: " + ASSUMED["shoulder_anchor_back_m"][1] + ", rising "
                                 "at drop-3m05's 20 deg strap angle", "assumed: the top of the "
                                 "shoulders (top of the thorax profile on the back line)")}
    for name, c in data["cables"].items():
        lines = {ln.split(":", 1)[0].strip(): ln
                 for ln in _block(base_lines, "elements", belts[name])[1:]}
        out += [f"  {name}:", f"    from: {c['from']}", f"    to: {c['to']}",
                f"    from_point_m: {_flow(c['from_point_m'])}  # {anchors[name][0]}",
                f"    to_point_m: {_flow(c['to_point_m'])}  # {anchors[name][1]}",
                f"    family: {c['family']}"]
        for key in ("stiffness_npm", "damping_nspm", "slack_m", "pretension_n"):
            out.append(f"    {key}: {_flow(c[key])}  # {lines[key].split('#', 1)[1].strip()}")
    out.append("sensors:")
    out += [f"  {k}: {_flow(v)}" for k, v in data["sensors"].items()]
    record = _with_line(_block(base_lines, "record"), "duration_s",
                        f"  duration_s: {data['record']['duration_s']}  # {DURATION_NOTE}")
    substeps = f"  substeps: {data['record']['substeps']}  # {SUBSTEPS_NOTE}"
    record = _with_line(record, "substeps", substeps)
    record.insert(record.index(substeps) + 1,
                  f"  subcycles: {data['record']['subcycles']}  # {SUBCYCLES_NOTE}")
    record = _with_line(record, "settle_s",
                        f"  settle_s: {data['record']['settle_s']}  # assumed: the longest "
                        f"static settling under belt pretension before release; it ends where "
                        f"the seated dummy is static (the kernel's tolerance), ~0.5 s")
    out += record + _block(base_lines, "daq")
    return HEADER.format(dummy=d.name) + "\n".join(out) + "\n"


def write(path: Path | None = None) -> Path:
    path = path or SCENARIO_DIR / f"{NAME}.yaml"
    path.write_text(_text(build(), load_dummy(DUMMY)), encoding="utf-8")
    return path


if __name__ == "__main__":
    print(write(Path(sys.argv[1]) if len(sys.argv) > 1 else None))
