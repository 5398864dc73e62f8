"""The VDT with an articulated dummy: ``vdt-8g``/``10g``/``12g``'s carriage, pulse, seat pan and
seat back with the Hybrid III 50th of ``sim_nodes/dummies/hybrid3_50th.yaml`` (its HGU-55/P
helmet lumped into the head) seated on them, on the baseline cushion or on a rigid seat.

What is taken from where:

* the carriage's pulse, the seat pan and seat back bodies and their structure springs, the
  belts' webbing and pretension (20 +/- 5 lb, published) and angles, the record and the DAQ:
  the 1-D scenario of the same peak (``vdt-Ng``) as shipped, lines copied with their tags;
* the cushion law (``-articulated``): the 1-D scenario's baseline cushion (``cushion.form``
  ``foam``, the 1-inch ``aces2-1in`` family: illustrative, not fitted) as
  :mod:`~sim_nodes.solver.components` expands it, now the normal law of the contact between the
  pan and the buttock ellipse (ATB's cushion contact plane: the dummy is rigid, so the buttock
  flesh's resilience is in the contact's law);
* the rigid seat (``-articulated-rigid``): no cushion; the buttocks and thighs on the pan with
  the buttock tissue's published stiffness and damping, taken for the dummy's flesh (assumed;
  the flesh is then the only compliance between the pan and the pelvis);
* the segments, hinges and contact shapes: the dummy's data file, every value with its tag;
* the seated posture: the dummy's reference posture (upright torso on a flat horizontal pan
  against a vertical backrest: the ACES II's seat-back and pan angles are not in the sources at
  hand, an upright seat is assumed), the forearms turned down at the elbows until they rest on
  the thighs, the feet on the carriage's footrest at the dummy's heel height;
* what none gives is assumed here, each with its reason (:data:`ASSUMED`).  The flight suit is
  not modelled: its mass is not published in the sources at hand.

Rig frame: x forward of the back line, z up from the pan's (uncompressed cushion's) surface.
The seat's bodies move along z only (as in the 1-D scenarios); the dummy's segments move in x, z
and pitch.  Channels keep the 1-D scenarios' names (``lumbar_fz`` the pelvis-lumbar hinge,
``chest_az``, ``head_az``, ``seat_pan_az`` the DRI input), so the evaluator reads both alike.

``python -m sim_nodes.solver.articulated_vdt`` writes the six files; a test checks that the
shipped files are what this module builds.
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

import yaml

from sim_nodes.solver.articulated import (
    SEATED_DUMMY_ASSUMED,
    _block,
    _ellipse,
    _flow,
    _forearm_angle,
    _r,
    _with_line,
)
from sim_nodes.solver.dummies import Dummy, load_dummy, pose, world_point
from sim_nodes.solver.scenario import SCENARIO_DIR, load_scenario

DUMMY = "hybrid3_50th"
PEAKS_G = (8, 10, 12)
SEAT_BODIES = ("seat_pan", "seat_back")
SEAT_ELEMENTS = ("seat_structure", "back_structure")
SEGMENTS = ("head", "neck", "upper_torso", "lower_torso", "lumbar_spine", "pelvis",
            "upper_arms", "forearms", "thighs", "lower_legs")

# Values neither the 1-D scenario nor the dummy file gives: (value, reason).  None is calibrated.
ASSUMED = {
    **SEATED_DUMMY_ASSUMED,
    "pan_depth_m": (0.45, "ACES II-like pan depth from the back line (not published here); "
                          "the thighs' ellipse reaches 0.57 m"),
    "headrest_npm": (1.0e5, "headrest pad under the helmet, as the backrest"),
    "headrest_nspm": (500.0, "light"),
    "feet_npm": (2.0e5, "heel/shoe contact on the footrest (drop-3m05's feet value)"),
    "feet_nspm": (1500.0, "heel padding (drop-3m05's feet value)"),
    "foot_friction": (0.5, "rubber shoe sole on the footrest"),
    "skin_friction": (0.3, "dummy skin/flight suit on seat fabric (drop-3m05's backrest value)"),
    "lap_anchor_drop_m": (0.12, "the lap belt anchors 0.12 m below the H-point on the pan's "
                                "sides"),
    "shoulder_anchor_back_m": (0.15, "the harness reel in the seat back, 0.15 m behind the "
                                     "back line"),
    "limb_strap_npm": (2.0e4, "limb restraint strap (webbing loop, ~0.2 m of it)"),
    "limb_strap_nspm": (50.0, "light"),
}
# The rigid seat's pan contact: the buttock tissue as the 1-D multi-segment occupant has it.  The
# values are a tissue measurement, not the dummy's: no source at hand gives the Hybrid II's or
# III's pelvis flesh, so taking the tissue's for it is an assumption.
FLESH_NOTE = ("assumed: the dummy's flesh as buttock tissue (published for the tissue: {}, "
              "Van Toen 2012; no dummy flesh value at hand)")
FLESH = {"stiffness_npm": (180000.0, FLESH_NOTE.format("180 kN/m")),
         "damping_nspm": (3100.0, FLESH_NOTE.format("3.1 kN s/m"))}


def _a(key: str) -> float:
    return ASSUMED[key][0]


def name_of(peak_g: int, rigid: bool) -> str:
    return f"vdt-{peak_g}g-articulated" + ("-rigid" if rigid else "")


def names() -> list[str]:
    return [name_of(g, rigid) for g in PEAKS_G for rigid in (False, True)]


def dummy() -> Dummy:
    return load_dummy(DUMMY).with_helmet()


def _cushion_law(base: str) -> dict:
    """The 1-D scenario's cushion element as the components expand it (law and its keys)."""
    element = load_scenario(base).rig.element("cushion")
    return {"law": element.law, **{k: (list(v) if isinstance(v, tuple) else v)
                                   for k, v in element.params.items()}}


class _Out:
    """Scenario lines with their tags."""

    def __init__(self, d: Dummy, base_lines: list[str]):
        self.lines: list[str] = []
        self.base_lines = base_lines
        self.prov = {p.key: p for p in d.provenance}

    def add(self, *lines: str) -> None:
        self.lines.extend(lines)

    def tag(self, key: str) -> str:
        p = self.prov[key]
        return f"# {p.tag}: {p.note}"

    def copy(self, top: str, sub: str | None = None) -> None:
        self.lines.extend(_block(self.base_lines, top, sub))

    def base_note(self, section: str, key: str) -> str:
        lines = {ln.split(":", 1)[0].strip(): ln for ln in _block(self.base_lines, "elements",
                                                                   section)[1:]}
        return "# " + lines[key].split("#", 1)[1].strip()


def _assumed(key: str) -> str:
    return f"# assumed: {ASSUMED[key][1]}"


def _head_note(d0: Dummy) -> tuple[str, str]:
    prov = {p.key: p for p in d0.provenance}
    mass = (f"# published: head {d0.segments['head'].mass_kg:g} kg "
            f"({prov['segments.head.mass_kg'].note}) + HGU-55/P helmet "
            f"{d0.helmet.mass_kg:g} kg ({prov['helmet.mass_kg'].note}), lumped")
    inertia = ("# assumed: head and helmet pitch inertias about the common CG (parallel axes; "
               "head " + prov["segments.head.pitch_inertia_kgm2"].tag + ", helmet "
               + prov["helmet.pitch_inertia_kgm2"].tag + ")")
    return mass, inertia


def text(peak_g: int, rigid: bool) -> str:
    """One scenario file."""
    base = f"vdt-{peak_g}g"
    load_scenario(base)  # checked as shipped
    base_lines = (SCENARIO_DIR / f"{base}.yaml").read_text(encoding="utf-8").splitlines()
    base_raw = yaml.safe_load("\n".join(base_lines))
    d0 = load_dummy(DUMMY)
    d = d0.with_helmet()
    out = _Out(d, base_lines)
    name = name_of(peak_g, rigid)
    seat = "a rigid seat (no cushion)" if rigid else "the baseline 1-inch cushion"
    out.add(f"name: {name}", "family: vdt",
            f"description: 'VDT, {peak_g} g / 100 ms half-sine: the articulated Hybrid III 50th "
            f"with the HGU-55/P helmet ({len(d.segments)} planar segments, {len(d.hinges)} "
            f"penalty hinges) on an ACES II-like seat, {seat}; four-point harness, limb "
            f"restraints'")
    out.copy("base")
    out.copy("pulse")

    # posture: the reference posture (back line x = 0, seat surface z = 0), forearms on thighs
    pelvis = d.segments["pelvis"].cg_m
    elbow = _forearm_angle(d, pelvis)
    placed = pose(d, pelvis, 0.0, {"elbows": elbow})
    head_mass, head_inertia = _head_note(d0)
    out.add("bodies:")
    for body in SEAT_BODIES:
        out.copy("bodies", body)
    posture = ("assumed: seated posture: the dummy's reference posture on the flat pan against "
               "the upright back (ACES II angles not in the sources at hand)")
    for seg_name in SEGMENTS:
        seg, p = d.segments[seg_name], placed[seg_name]
        note = posture + ("; elbows turned until the forearms rest on the thighs"
                          if seg_name == "forearms" else "")
        mass_tag = head_mass if seg_name == "head" else out.tag(f"segments.{seg_name}.mass_kg")
        inertia_tag = head_inertia if seg_name == "head" else \
            out.tag(f"segments.{seg_name}.pitch_inertia_kgm2")
        out.add(f"  {seg_name}:", f"    mass_kg: {round(seg.mass_kg, 6)}  {mass_tag}",
                "    planar:",
                f"      inertia_kgm2: {round(seg.pitch_inertia_kgm2, 6)}  {inertia_tag}",
                f"      position_m: {_flow(_r(p.position_m))}  # {note}",
                f"      pitch_deg: {round(math.degrees(p.pitch_rad), 6)}  # {note}")

    out.add("elements:")
    for element in SEAT_ELEMENTS:
        out.copy("elements", element)

    out.add("joints:")
    for hname, h in d.hinges.items():
        parent, child = d.segments[h.parent], d.segments[h.child]
        k = f"joints.{hname}"
        out.add(f"  {hname}:", "    type: revolute  # assumed: a hinge of the dummy file",
                f"    from: {h.parent}", f"    to: {h.child}",
                f"    from_point_m: {_flow(_r(parent.body_point(h.point_m)))}  "
                f"{out.tag(k + '.point_m')}",
                f"    to_point_m: {_flow(_r(child.body_point(h.point_m)))}  "
                f"{out.tag(k + '.point_m')}",
                f"    stiffness_npm: {d.penalty_stiffness_npm}  "
                f"{out.tag('penalty.stiffness_npm')}",
                f"    damping_nspm: {d.penalty_damping_nspm}  {out.tag('penalty.damping_nspm')}",
                "    family: atd", "    rotation:",
                f"      stiffness_nmprad: {h.stiffness_nmprad}  "
                f"{out.tag(k + '.stiffness_nmprad')}",
                f"      damping_nmsprad: {_a('hinge_damping_nmsprad')}  "
                f"{_assumed('hinge_damping_nmsprad')}",
                f"      friction_nm: {h.friction_nm}  {out.tag(k + '.friction_nm')}",
                f"      range_deg: {_flow(list(h.range_deg))}  {out.tag(k + '.range_deg')}",
                f"      stop_stiffness_nmprad: {_a('stop_stiffness_nmprad')}  "
                f"{_assumed('stop_stiffness_nmprad')}",
                f"      stop_damping_nmsprad: {_a('stop_damping_nmsprad')}  "
                f"{_assumed('stop_damping_nmsprad')}")

    depth = _a("pan_depth_m")
    pan = {"body": "seat_pan", "point_m": [0.5 * depth, 0.0], "normal_deg": 90.0,
           "length_m": depth}
    pan_note = (f"# assumed: flat horizontal pan (ACES II angles not in the sources at hand), "
                f"its surface at z = 0, {depth:g} m deep from the back line")

    def contact(cname: str, surface: dict, surface_note: str, shape: tuple[str, str],
                law: list[str], friction: str, family: str) -> None:
        out.add(f"  {cname}:", f"    surface: {_flow(surface)}  {surface_note}",
                f"    shape: {_flow(_ellipse(d, *shape))}  "
                f"{out.tag(f'segments.{shape[0]}.shapes.{shape[1]}')}",
                *law, f"    family: {family}",
                f"    friction: {_a(friction)}  {_assumed(friction)}")

    def linear(key: str) -> list[str]:
        return ["    law: contact",
                f"    stiffness_npm: {_a(key + '_npm')}  {_assumed(key + '_npm')}",
                f"    damping_nspm: {_a(key + '_nspm')}  {_assumed(key + '_nspm')}"]

    flesh = ["    law: contact"] + [f"    {k}: {v}  # {note}" for k, (v, note) in FLESH.items()]
    out.add("contacts:")
    if rigid:
        contact("buttocks_on_pan", pan, pan_note + " (no cushion: the rigid seat)",
                ("pelvis", "buttocks"), flesh, "skin_friction", "seat_pan")
        thigh_flesh = [line.replace("the dummy's flesh", "the thigh flesh") for line in flesh]
        contact("thighs_on_pan", pan, "# assumed: as buttocks_on_pan (the same pan surface)",
                ("thighs", "thigh"), thigh_flesh, "skin_friction", "seat_pan")
    else:
        law = _cushion_law(base)
        note = (f"# assumed: {base}'s baseline cushion ({base_raw['cushion']['form']} form, "
                f"{base_raw['cushion']['foam']['material']} "
                f"{base_raw['cushion']['foam']['thickness_m']} m: illustrative, not fitted) as "
                f"the components expand it")
        cushion_lines = [f"    law: {law.pop('law')}"] + [
            f"    {k}: {_flow(v)}  {note}" for k, v in law.items()]
        contact("cushion", pan, pan_note + ", the cushion's uncompressed surface",
                ("pelvis", "buttocks"), cushion_lines, "skin_friction", "cushion")
        contact("thigh_cushion", pan, "# assumed: as the cushion (the same pan surface)",
                ("thighs", "thigh"), linear("thigh_cushion"), "skin_friction", "cushion")
    contact("backrest", {"body": "seat_back", "point_m": [0.0, 0.40], "normal_deg": 0.0,
                         "length_m": 0.60},
            "# assumed: upright backrest on the back line, z 0.10-0.70 m",
            ("upper_torso", "back"), linear("backrest"), "skin_friction", "seat_back")
    contact("headrest", {"body": "seat_back", "point_m": [0.0, 0.80], "normal_deg": 0.0,
                         "length_m": 0.20},
            "# assumed: headrest on the back line, z 0.70-0.90 m (the head 17 mm ahead of it)",
            ("head", "head"), linear("headrest"), "skin_friction", "seat_back")
    contact("feet", {"body": "base", "point_m": [0.60, d.floor_z_m], "normal_deg": 90.0,
                     "length_m": 0.60},
            f"{out.tag('floor_z_m')} (the footrest on the carriage at the heel height)",
            ("lower_legs", "foot"),
            ["    law: contact",
             f"    stiffness_npm: {_a('feet_npm')}  {_assumed('feet_npm')}",
             f"    damping_nspm: {_a('feet_nspm')}  {_assumed('feet_nspm')}"],
            "foot_friction", "atd")
    thigh = d.segments["thighs"].shapes["thigh"]
    thigh_top = (thigh.centre_m[0], thigh.centre_m[1] + thigh.semi_axes_m[1])
    contact("forearms_on_thighs", {"body": "thighs",
                                   "point_m": _r(d.segments["thighs"].body_point(thigh_top)),
                                   "normal_deg": 90.0, "length_m": 2.0 * thigh.semi_axes_m[0]},
            "# assumed: the top of the thigh ellipse", ("forearms", "forearm"),
            linear("forearm_thigh"), "skin_friction", "atd")

    # four-point harness: the 1-D scenario's webbing, pretension and angles; the lap belt from
    # the H-point down and back to the pan's sides, the shoulder straps from the top of the
    # shoulders back and up to the reel in the seat back
    lap, shoulder = base_raw["elements"]["lap_belt"], base_raw["elements"]["shoulder_belt"]
    hip = d.hinges["hips"].point_m
    drop = _a("lap_anchor_drop_m")
    lap_anchor = (hip[0] - drop / math.tan(math.radians(lap["angle_deg"])), hip[1] - drop)
    torso = d.segments["upper_torso"]
    back = torso.shapes["back"]
    shoulder_top = (back.centre_m[0], back.centre_m[1] + back.semi_axes_m[1])
    behind = _a("shoulder_anchor_back_m")
    shoulder_anchor = (-behind, shoulder_top[1] + (shoulder_top[0] + behind)
                       * math.tan(math.radians(shoulder["angle_deg"])))
    out.add("cables:")

    def belt(cname: str, lower: str, lower_point, upper: str, upper_point, lower_note: str,
             upper_note: str, section: str) -> None:
        out.add(f"  {cname}:", f"    from: {lower}", f"    to: {upper}",
                f"    from_point_m: {_flow(_r(lower_point))}  # {lower_note}",
                f"    to_point_m: {_flow(_r(upper_point))}  # {upper_note}",
                "    family: restraint")
        for key in ("stiffness_npm", "damping_nspm", "pretension_n"):
            out.add(f"    {key}: {_flow(base_raw['elements'][section][key])}  "
                    f"{out.base_note(section, key)}")
        out.add("    slack_m: 0.0  # assumed: the harness snug under its pretension")

    belt("lap_belt", "seat_pan", lap_anchor, "pelvis", d.segments["pelvis"].body_point(hip),
         f"assumed: {ASSUMED['lap_anchor_drop_m'][1]} at {base}'s {lap['angle_deg']:g} deg lap "
         f"belt angle", "published: the H-point; " + out.prov["joints.hips.point_m"].note,
         "lap_belt")
    belt("shoulder_belt", "seat_back", shoulder_anchor, "upper_torso",
         torso.body_point(shoulder_top),
         f"assumed: {ASSUMED['shoulder_anchor_back_m'][1]}, rising at {base}'s "
         f"{shoulder['angle_deg']:g} deg strap angle",
         "assumed: the top of the shoulders (top of the thorax profile)", "shoulder_belt")

    # limb restraints: the hands tied down to the thighs, the shins to the footrest, so that
    # the limbs cannot fly up off the thighs and the footrest on the rebound
    forearm = d.segments["forearms"]
    fshape = forearm.shapes["forearm"]
    wrist_ref = (fshape.centre_m[0] + 0.5 * fshape.semi_axes_m[0],
                 fshape.centre_m[1] - fshape.semi_axes_m[1])
    wrist_world = world_point(d, placed, "forearms", wrist_ref)
    thigh_under = (float(wrist_world[0]), thigh.centre_m[1] - thigh.semi_axes_m[1])
    legs = d.segments["lower_legs"]
    shin = (d.hinges["knees"].point_m[0], d.floor_z_m + 0.15)
    strap_note = ("assumed: limb restraints of a VDT test (the study's layout is not in the "
                  "sources at hand)")

    def strap(cname: str, lower: str, lower_point, upper: str, upper_point, lower_note: str,
              upper_note: str) -> None:
        out.add(f"  {cname}:", f"    from: {lower}", f"    to: {upper}",
                f"    from_point_m: {_flow(_r(lower_point))}  # {lower_note}",
                f"    to_point_m: {_flow(_r(upper_point))}  # {upper_note}",
                "    family: restraint",
                f"    stiffness_npm: {_a('limb_strap_npm')}  {_assumed('limb_strap_npm')}",
                f"    damping_nspm: {_a('limb_strap_nspm')}  {_assumed('limb_strap_nspm')}",
                "    pretension_n: 0.0  # " + strap_note + ": snug, not pretensioned",
                "    slack_m: 0.0  # " + strap_note + ": snug")

    strap("arm_straps", "thighs", d.segments["thighs"].body_point(thigh_under), "forearms",
          forearm.body_point(wrist_ref), strap_note + ": a loop under the thighs",
          strap_note + ": round the wrists (the forearm profile's front half, underside)")
    strap("leg_straps", "base", (shin[0], d.floor_z_m), "lower_legs", legs.body_point(shin),
          strap_note + ": the footrest under the shins",
          strap_note + ": round the shins 0.15 m above the heel")

    out.add("sensors:")
    buttocks = d.segments["pelvis"].shapes["buttocks"]
    seat_point = (buttocks.centre_m[0], buttocks.centre_m[1] - buttocks.semi_axes_m[1])
    sensors = {"carriage_az": {"body": "base"}, "seat_pan_az": {"body": "seat_pan"},
               "seat_pan_fz": {"element": "seat_structure", "quantity": "force"}}
    if not rigid:
        sensors["cushion_az"] = {"body": "pelvis", "point_m": _r(d.segments["pelvis"]
                                                                 .body_point(seat_point)),
                                 "axis": "z"}
    sensors.update({
        "lumbar_fz": {"joint": "lumbar", "quantity": "force", "axis": "z"},
        "lumbar_az": {"body": "lumbar_spine", "point_m": [0.0, 0.0], "axis": "z"},
        "chest_az": {"body": "upper_torso", "point_m": [0.0, 0.0], "axis": "z"},
        "head_az": {"body": "head", "point_m": [0.0, 0.0], "axis": "z"},
        "pelvis_az": {"body": "pelvis", "point_m": [0.0, 0.0], "axis": "z"},
        "shoulder_belt_fz": {"cable": "shoulder_belt"},
        "lap_belt_fz": {"cable": "lap_belt"}})
    if not rigid:
        sensors["cushion_stroke"] = {"contact": "cushion", "quantity": "stroke"}
    out.add(*(f"  {k}: {_flow(v)}" for k, v in sensors.items()))
    out.copy("record")
    # the seated dummy's settling: at most 1 s, ended by the kernel where it is static (~0.6 s;
    # the base's 0.3 s left it moving)
    out.lines[:] = _with_line(out.lines, "settle_s", "  settle_s: 1.0              # assumed: "
                              "the longest static settling under the belt pretension before "
                              "release; it ends where the seated dummy is static (the kernel's "
                              "tolerance), ~0.6 s")
    out.copy("daq")
    return HEADER.format(base=base) + "\n".join(out.lines) + "\n"


HEADER = """\
# GENERATED by `python -m sim_nodes.solver.articulated_vdt` -- do not edit; edit the builder or
# its sources.  {base} with the articulated hybrid3_50th and its HGU-55/P helmet
# (sim_nodes/dummies/hybrid3_50th.yaml).  The pulse, the seat's bodies and structure, the
# harness's webbing and pretension, the record and the DAQ are {base}'s, copied with their tags;
# the dummy's values carry the tags of its data file.  Nothing here is calibrated.
"""


def build(peak_g: int, rigid: bool) -> dict:
    """The scenario's raw data (validated when loaded)."""
    return yaml.safe_load(text(peak_g, rigid))


def write(folder: Path | None = None) -> list[Path]:
    folder = folder or SCENARIO_DIR
    paths = []
    for g in PEAKS_G:
        for rigid in (False, True):
            path = folder / f"{name_of(g, rigid)}.yaml"
            path.write_text(text(g, rigid), encoding="utf-8")
            paths.append(path)
    return paths


if __name__ == "__main__":
    for p in write(Path(sys.argv[1]) if len(sys.argv) > 1 else None):
        print(p)
