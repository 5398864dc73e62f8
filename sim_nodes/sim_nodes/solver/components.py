"""Components: scenario sections with a ``form`` that expand into bodies, elements and sensors.

``occupant`` (forms ``two-mass``, ``multi-segment``) and ``cushion`` (forms ``linear``, ``qlv``,
``foam``, ``control``: the generic control force, a piecewise-linear force-deflection law,
``low-density-foam``: LS-DYNA's MAT_057 at the contact area); a
section holds the keys of all its forms, so one override switches form.  An occupant names the
bodies other elements attach to through aliases: ``occupant.seat`` (what sits on the cushion),
``occupant.pelvis`` (lap belt) and ``occupant.shoulder`` (shoulder straps).  A cushion joins
``seat_body`` (default ``seat_pan``) to ``occupant.seat``.  Adding a
form: its keys and a build function in :data:`COMPONENTS`.
"""
from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from msgs_py.files import load_yaml_file
from sim_nodes.solver.laws import LOW_DENSITY_FOAM_KEYS
from sim_nodes.solver.schema import ScenarioError, check_section

SPRING = {"stiffness_npm": "nonnegative", "damping_nspm": "nonnegative"}


def _spring(lower: str, upper: str, section: Mapping, family: str) -> dict:
    return {"law": "spring_damper", "from": lower, "to": upper, "family": family,
            "stiffness_npm": section["stiffness_npm"], "damping_nspm": section["damping_nspm"]}


def _two_mass(s: Mapping) -> tuple[dict, dict, dict, dict]:
    """The study's component model: pelvis and upper body joined by one spine element."""
    bodies = {"pelvis": {"mass_kg": s["pelvis_kg"]}, "upper_body": {"mass_kg": s["upper_kg"]}}
    elements = {"spine": _spring("pelvis", "upper_body", s["spine"], "occupant")}
    sensors = {"lumbar_fz": {"element": "spine", "quantity": "force"},
               "chest_az": {"body": "upper_body"}, "pelvis_az": {"body": "pelvis"},
               "cushion_az": {"body": "pelvis"}}
    aliases = {"occupant.seat": "pelvis", "occupant.pelvis": "pelvis",
               "occupant.shoulder": "upper_body"}
    return bodies, elements, sensors, aliases


def _multi_segment(section: Mapping) -> tuple[dict, dict, dict, dict]:
    """Buttock flesh, pelvis, lumbar spine, thorax and head in a vertical chain; the lumbar load
    cell is the element between pelvis and lumbar spine."""
    s = section["multi_segment"]
    bodies = {"buttock": {"mass_kg": s["buttock_kg"]}, "pelvis": {"mass_kg": s["pelvis_kg"]},
              "lumbar": {"mass_kg": s["lumbar_kg"]}, "thorax": {"mass_kg": s["thorax_kg"]},
              "head": {"mass_kg": s["head_kg"]}}
    elements = {"buttock_tissue": _spring("buttock", "pelvis", s["buttock"], "occupant"),
                "lumbar_load_cell": _spring("pelvis", "lumbar", s["lumbar_joint"], "occupant"),
                "thoracic_spine": _spring("lumbar", "thorax", s["thoracic_spine"], "occupant"),
                "neck": _spring("thorax", "head", s["neck"], "occupant")}
    sensors = {"lumbar_fz": {"element": "lumbar_load_cell", "quantity": "force"},
               "lumbar_az": {"body": "lumbar"}, "chest_az": {"body": "thorax"},
               "head_az": {"body": "head"}, "pelvis_az": {"body": "pelvis"},
               "cushion_az": {"body": "buttock"}}
    aliases = {"occupant.seat": "buttock", "occupant.pelvis": "pelvis",
               "occupant.shoulder": "thorax"}
    return bodies, elements, sensors, aliases


# Foam families (QLV): elastic law A (e^(B δ/t·t_ref) − 1) stated for a t_ref = 2 in pad under
# the occupant's seat area, Prony series of its rate sensitivity.  ILLUSTRATIVE: shaped like the
# study's indenter results (stiffer and less rate-sensitive up the Confor grades; the 1-inch
# ACES II cushion firmer and thin), not fitted to its data.
FOAMS: dict[str, dict[str, Any]] = {
    "aces2-1in": {"a_n": 600.0, "b": 55.0, "g_inf": 0.55, "w": (0.30, 0.15), "tau": (0.004, 0.04)},
    "confor-c40": {"a_n": 150.0, "b": 60.0, "g_inf": 0.25, "w": (0.50, 0.25), "tau": (0.004, 0.04)},
    "confor-c42": {"a_n": 250.0, "b": 60.0, "g_inf": 0.28, "w": (0.48, 0.24), "tau": (0.004, 0.04)},
    "confor-c45": {"a_n": 420.0, "b": 60.0, "g_inf": 0.32, "w": (0.45, 0.23), "tau": (0.004, 0.04)},
    "confor-c47": {"a_n": 650.0, "b": 60.0, "g_inf": 0.36, "w": (0.42, 0.22), "tau": (0.004, 0.04)},
}
FOAM_REFERENCE_THICKNESS_M = 0.0508


def _cushion_element(s: Mapping, law: dict) -> tuple[dict, dict, dict, dict]:
    element = {"from": s["seat_body"], "to": "occupant.seat", "family": "cushion", **law}
    sensors = {"cushion_stroke": {"element": "cushion", "quantity": "stroke"}}
    return {}, {"cushion": element}, sensors, {}


def _linear_cushion(s: Mapping) -> tuple[dict, dict, dict, dict]:
    """One spring-damper; with a ``thickness_m`` the pad is solid past its thickness less its
    ``solid_thickness_m`` (the compacted foam adds ``bottoming_stiffness_npm``)."""
    law = {"law": "contact", "stiffness_npm": s["stiffness_npm"],
           "damping_nspm": s["damping_nspm"], "gap_m": s["gap_m"]}
    if "thickness_m" in s:
        law["travel_m"] = s["thickness_m"] - s["solid_thickness_m"]
        law["bottoming_stiffness_npm"] = s["bottoming_stiffness_npm"]
    return _cushion_element(s, law)


def _low_density_foam_cushion(s: Mapping) -> tuple[dict, dict, dict, dict]:
    if "low_density_foam" not in s:
        raise ScenarioError("cushion.low_density_foam: missing (the low-density-foam form needs "
                            "the MAT_057 keys of the foam law)")
    return _cushion_element(s, {"law": "low_density_foam", "gap_m": s["gap_m"],
                                **s["low_density_foam"]})


QLV_KEYS = ("thickness_m", "exponential_a_n", "exponential_b_per_m", "polynomial_coefficients",
            "densification_n", "strain_cap", "bottoming_stiffness_npm", "g_inf", "prony_weights",
            "prony_tau_s")


def _qlv_cushion(s: Mapping) -> tuple[dict, dict, dict, dict]:
    return _cushion_element(s, {"law": "qlv", "gap_m": s["gap_m"],
                                **{k: s["qlv"][k] for k in QLV_KEYS}})


def _foam_cushion(s: Mapping) -> tuple[dict, dict, dict, dict]:
    foam = FOAMS[s["foam"]["material"]]
    thickness = s["foam"]["thickness_m"]
    return _cushion_element(s, {
        "law": "qlv", "thickness_m": thickness, "exponential_a_n": foam["a_n"],
        "exponential_b_per_m": foam["b"] * FOAM_REFERENCE_THICKNESS_M / thickness,
        "polynomial_coefficients": [0.0, 0.0, 0.0], "densification_n": 2000.0,
        "strain_cap": 0.9, "bottoming_stiffness_npm": 5.0e7, "g_inf": foam["g_inf"],
        "prony_weights": list(foam["w"]), "prony_tau_s": list(foam["tau"]), "gap_m": s["gap_m"]})


def _control_cushion(s: Mapping) -> tuple[dict, dict, dict, dict]:
    if "control" not in s:
        raise ScenarioError("cushion.control: missing (the control form needs stroke_m, "
                            "forces_n, bottoming_stiffness_npm)")
    c = s["control"]
    return _cushion_element(s, {"law": "force_deflection", "gap_m": s["gap_m"],
                                "stroke_m": c["stroke_m"], "forces_n": list(c["forces_n"]),
                                "bottoming_stiffness_npm": c["bottoming_stiffness_npm"]})


# the foam law's keys but the gap (the cushion's own gap_m)
LOW_DENSITY_FOAM_RULES = {k: v for k, v in LOW_DENSITY_FOAM_KEYS.items() if k != "gap_m"}
CONTROL_RULES = {"stroke_m": "positive", "forces_n": "floats",
                 "bottoming_stiffness_npm": "nonnegative"}
QLV_RULES = {"thickness_m": "positive", "exponential_a_n": "nonnegative",
             "exponential_b_per_m": "nonnegative", "polynomial_coefficients": "floats",
             "densification_n": "nonnegative", "strain_cap": "fraction",
             "bottoming_stiffness_npm": "nonnegative", "g_inf": "nonnegative",
             "prony_weights": "floats", "prony_tau_s": "floats"}


@dataclass(frozen=True)
class Component:
    """A scenario section with a ``form``: ``rules`` hold the keys of every form (a scenario can
    switch form with one override), ``forms`` the build function of each."""

    name: str
    rules: Mapping[str, Any]
    forms: Mapping[str, Callable[[Mapping], tuple[dict, dict, dict, dict]]]
    optional: Mapping[str, Any]

    def check(self, node: Any) -> dict:
        if not isinstance(node, Mapping):
            raise ScenarioError(f"{self.name}: expected a mapping, got {node!r}")
        form = node.get("form")
        if form not in self.forms:
            raise ScenarioError(f"{self.name}.form: unknown form {form!r} "
                                f"(known: {', '.join(self.forms)})")
        return check_section(node, self.rules, self.name + ".", self.optional)


COMPONENTS: dict[str, Component] = {
    "occupant": Component(
        "occupant",
        {"form": "str", "pelvis_kg": "positive", "upper_kg": "positive", "spine": SPRING,
         "multi_segment": {"buttock_kg": "positive", "pelvis_kg": "positive",
                           "lumbar_kg": "positive", "thorax_kg": "positive",
                           "head_kg": "positive", "buttock": SPRING, "lumbar_joint": SPRING,
                           "thoracic_spine": SPRING, "neck": SPRING}},
        {"two-mass": _two_mass, "multi-segment": _multi_segment}, {}),
    "cushion": Component(
        "cushion",
        {"form": "str", "seat_body": "str", "gap_m": "nonnegative", "stiffness_npm": "positive",
         "damping_nspm": "nonnegative", "thickness_m": "positive",
         "solid_thickness_m": "positive", "bottoming_stiffness_npm": "nonnegative",
         "qlv": QLV_RULES,
         "foam": {"material": "choice:" + "|".join(FOAMS), "thickness_m": "positive"},
         "control": CONTROL_RULES, "low_density_foam": LOW_DENSITY_FOAM_RULES},
        {"linear": _linear_cushion, "qlv": _qlv_cushion, "foam": _foam_cushion,
         "control": _control_cushion, "low-density-foam": _low_density_foam_cushion},
        {"seat_body": "seat_pan", "gap_m": 0.0, "control": None, "thickness_m": None,
         "solid_thickness_m": None, "bottoming_stiffness_npm": None,
         "low_density_foam": None}),
}


CUSHION_FILE = "cushion.file"
CUSHION_FILE_FORMAT = "rigtwin-cushion/1"


FOAM_FILE_LAW = "low_density_foam"  # a fit-cushion file's cushion section of that law says so


def cushion_file_values(path: str) -> dict:
    """The law keys of a cushion parameter file (``rigtwin fit-cushion``'s ``cushion.yaml``: its
    ``cushion`` section is the law at the seat contact area): the QLV keys, or with ``law:
    low_density_foam`` that law's keys (and ``law`` itself)."""
    try:
        data = load_yaml_file(Path(path), ScenarioError, "a cushion file")
    except ScenarioError as err:
        raise ScenarioError(f"{CUSHION_FILE}: {err}") from None
    if not isinstance(data, Mapping) or data.get("format") != CUSHION_FILE_FORMAT:
        raise ScenarioError(f"{CUSHION_FILE}: {path} is not a {CUSHION_FILE_FORMAT} cushion file")
    try:
        c = data["cushion"]
        if isinstance(c, Mapping) and c.get("law") == FOAM_FILE_LAW:
            from sim_nodes.solver.laws import LOW_DENSITY_FOAM_KEYS

            return {"law": FOAM_FILE_LAW, **{k: c[k] for k in LOW_DENSITY_FOAM_KEYS
                                             if k != "gap_m"}}
        e, p = c["elastic"], c["prony"]
        return {"thickness_m": c["thickness_m"], "exponential_a_n": e["exponential_a_n"],
                "exponential_b_per_m": e["exponential_b_per_m"],
                "polynomial_coefficients": e["polynomial_coefficients"],
                "densification_n": e["densification_n"], "strain_cap": e["strain_cap"],
                "g_inf": p["g_inf"], "prony_weights": p["weights"], "prony_tau_s": p["tau_s"]}
    except (KeyError, TypeError) as err:
        raise ScenarioError(f"{CUSHION_FILE}: {path} lacks cushion key {err}") from None


def apply_cushion_file(data: dict, path: Any) -> None:
    """Put the law of a cushion parameter file into ``data``'s cushion: the ``cushion``
    component's QLV form (VDT; its low-density-foam form for a low-density-foam file), else the
    one QLV or low-density-foam element of family ``cushion`` (drop rig), which takes the file's
    law.  The scenario keeps its own bottoming stiffness (the file describes the foam, not its
    stop)."""
    if not isinstance(path, str):
        raise ScenarioError(f"{CUSHION_FILE}: expected a file path, got {path!r}")
    values = cushion_file_values(path)
    foam = values.pop("law", None) == FOAM_FILE_LAW
    cushion = data.get("cushion")
    if isinstance(cushion, dict):
        if foam:
            cushion["form"] = "low-density-foam"
            own = cushion.get("low_density_foam") or {}
            cushion["low_density_foam"] = {**values, **{
                k: own[k] for k in ("bottoming_stiffness_npm",) if k in own}}
            return
        cushion["form"] = "qlv"
        cushion.setdefault("qlv", {}).update(values)
        return
    elements = data.get("elements")
    targets = [n for n, e in (elements.items() if isinstance(elements, dict) else ())
               if isinstance(e, dict) and e.get("family") == "cushion"
               and e.get("law") in ("qlv", FOAM_FILE_LAW)]
    if len(targets) != 1:
        raise ScenarioError(f"{CUSHION_FILE}: the scenario has no single QLV or low-density-foam "
                            f"cushion element to take it")
    element = elements[targets[0]]
    if foam:  # the element's law becomes the file's: its own law keys go, its ends stay
        from sim_nodes.solver.laws import LAWS

        for key in LAWS[element["law"]].keys:
            if key not in ("gap_m", "bottoming_stiffness_npm"):
                element.pop(key, None)
        element["law"] = FOAM_FILE_LAW
        element.setdefault("bottoming_stiffness_npm", values["bottoming_stiffness_npm"])
        values = {k: v for k, v in values.items() if k != "bottoming_stiffness_npm"}
    element.update(values)


def expand(checked: Mapping) -> tuple[dict, dict, dict, dict]:
    """Bodies, elements, sensors and aliases that the components of a scenario add."""
    bodies: dict = {}
    elements: dict = {}
    sensors: dict = {}
    aliases: dict = {}
    for name in COMPONENTS:  # occupant before cushion: the cushion attaches to its aliases
        if name not in checked:
            continue
        section = checked[name]
        b, e, s, a = COMPONENTS[name].forms[section["form"]](section)
        for kind, new, into in (("body", b, bodies), ("element", e, elements)):
            clash = set(new) & (set(into) | set(checked["bodies"] if kind == "body" else ()))
            if clash:
                raise ScenarioError(f"{name}: {kind} {sorted(clash)[0]!r} defined twice")
            into.update(new)
        sensors.update(s)
        aliases.update(a)
    return bodies, elements, sensors, aliases
