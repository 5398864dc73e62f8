"""Scenario files: loading, validation and ``PATH=VALUE`` overrides.

A scenario is a nested YAML mapping in SI units (see ``sim_nodes/scenarios/drop-3m05.yaml``).
Every key is checked against :data:`SCHEMA`; any problem raises :class:`ScenarioError` with a
one-line message naming the key.
"""
from __future__ import annotations

import copy
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Any

import yaml

SCENARIO_DIR = Path(__file__).resolve().parent.parent / "scenarios"
PRONY_SUM_TOLERANCE = 1e-6


class ScenarioError(ValueError):
    """A scenario cannot be loaded: unknown name or key, malformed override, bad value."""


def _yaml11_number(value: Any) -> Any:
    """YAML 1.1 reads ``1e5`` (no dot, no sign) as text; accept it as the number it spells."""
    if isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            return value
    return value


@dataclass(frozen=True)
class Rule:
    """Type and admissible range of one leaf parameter."""

    kind: str  # "float" | "int" | "bool" | "str" | "floats"
    bound: str = "any"  # "any" | "positive" | "nonnegative" | "fraction" (open interval 0..1)

    def check(self, path: str, value: Any) -> Any:
        if self.kind == "str":
            if not isinstance(value, str):
                raise ScenarioError(f"{path}: expected text, got {value!r}")
            return value
        if self.kind == "bool":
            if not isinstance(value, bool):
                raise ScenarioError(f"{path}: expected true/false, got {value!r}")
            return value
        if self.kind == "floats":
            if not isinstance(value, (list, tuple)) or not value:
                raise ScenarioError(f"{path}: expected a non-empty list of numbers, got {value!r}")
            return tuple(self._number(f"{path}[{i}]", v) for i, v in enumerate(value))
        if self.kind == "int":
            value = _yaml11_number(value)
            if isinstance(value, bool) or not isinstance(value, (int, float)) \
                    or float(value) != int(value):
                raise ScenarioError(f"{path}: expected an integer, got {value!r}")
            number = int(value)
            self._bounded(path, number)
            return number
        return self._number(path, value)

    def _number(self, path: str, value: Any) -> float:
        value = _yaml11_number(value)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ScenarioError(f"{path}: expected a number, got {value!r}")
        number = float(value)
        if not math.isfinite(number):
            raise ScenarioError(f"{path}: expected a finite number, got {value!r}")
        self._bounded(path, number)
        return number

    def _bounded(self, path: str, number: float) -> None:
        if self.bound == "positive" and not number > 0:
            raise ScenarioError(f"{path}: must be > 0, got {number:g}")
        if self.bound == "nonnegative" and not number >= 0:
            raise ScenarioError(f"{path}: must be >= 0, got {number:g}")
        if self.bound == "fraction" and not 0 < number < 1:
            raise ScenarioError(f"{path}: must lie strictly between 0 and 1, got {number:g}")


POS = Rule("float", "positive")
NONNEG = Rule("float", "nonnegative")
FRAC = Rule("float", "fraction")
ANY = Rule("float")
INT_POS = Rule("int", "positive")

_CRUSH = {"stiffness_npm": POS, "peak_n": POS, "plateau_n": POS, "plateau_rise_n": NONNEG,
          "peak_decay_m": POS,
          "rate_factor": Rule("float", "positive"), "rate_speed_mps": POS,
          "densification_stiffness_npm": POS}
_SPRING = {"stiffness_npm": POS, "damping_nspm": NONNEG}
_DAQ_QUANTITY = {"noise_std": NONNEG, "offset": ANY, "bits": INT_POS, "full_scale": POS}

SCHEMA: dict[str, Any] = {
    "name": Rule("str"),
    "description": Rule("str"),
    "drop": {"height_m": NONNEG, "armed_lead_s": NONNEG},
    "ground": dict(_SPRING),
    "carriage": {"mass_kg": POS},
    "subfloor": {
        "front_x_m": ANY, "rear_x_m": ANY,
        "columns": {**_CRUSH, "height_m": POS, "densification_fraction": FRAC},
        "force_scale": {"fl": POS, "fr": POS, "rl": POS, "rr": POS},
    },
    "floor": {"mass_kg": POS, "pitch_inertia_kgm2": POS, "seat_x_m": ANY, "feet_x_m": ANY},
    "seat": {
        "bucket_mass_kg": POS, "pan_mass_kg": POS,
        "pan": dict(_SPRING),
        "ea": {**_CRUSH, "stroke_m": POS},
        "shoulder_belt": {**_SPRING, "slack_m": NONNEG},
    },
    "cushion": {
        "thickness_m": POS,
        "elastic": {"exponential_a_n": NONNEG, "exponential_b_per_m": NONNEG,
                    "polynomial_coefficients": Rule("floats"), "densification_n": NONNEG,
                    "strain_cap": FRAC},
        "prony": {"g_inf": Rule("float", "nonnegative"), "weights": Rule("floats"),
                  "tau_s": Rule("floats")},
    },
    "atd": {
        "mass_kg": POS, "upper_torso_kg": POS, "head_kg": POS, "legs_kg": POS,
        "buttock_flesh_kg": POS,
        "buttock": dict(_SPRING), "lumbar": dict(_SPRING), "neck": dict(_SPRING),
        "hip": dict(_SPRING), "feet": dict(_SPRING),
    },
    "record": {"fs_hz": POS, "substeps": INT_POS, "pretrigger_s": NONNEG, "duration_s": POS},
    "daq": {"enabled": Rule("bool"), "seed": Rule("int", "nonnegative"),
            "acceleration": dict(_DAQ_QUANTITY), "force": dict(_DAQ_QUANTITY),
            "displacement": dict(_DAQ_QUANTITY)},
}


def _freeze(value: Any) -> Any:
    if isinstance(value, Mapping):
        return MappingProxyType({k: _freeze(v) for k, v in value.items()})
    if isinstance(value, list):
        return tuple(value)
    return value


def _thaw(value: Any) -> Any:
    if isinstance(value, Mapping):
        return {k: _thaw(v) for k, v in value.items()}
    if isinstance(value, tuple):
        return list(value)
    return value


@dataclass(frozen=True)
class Scenario:
    """A validated, read-only scenario.  ``params`` is the nested mapping (SI units)."""

    name: str
    description: str
    params: Mapping[str, Any]

    def get(self, path: str) -> Any:
        """Value at a dotted path, e.g. ``scenario.get("seat.ea.plateau_n")``."""
        node: Any = self.params
        for part in path.split("."):
            if not isinstance(node, Mapping) or part not in node:
                raise ScenarioError(f"unknown key {path!r}")
            node = node[part]
        return node

    def __getitem__(self, path: str) -> Any:
        return self.get(path)

    def to_dict(self) -> dict[str, Any]:
        """Plain nested dict (lists for sequences), suitable for YAML/JSON."""
        return _thaw(self.params)

    def with_overrides(self, overrides: Sequence[str]) -> Scenario:
        """A new scenario with ``PATH=VALUE`` overrides applied and revalidated."""
        return validate_scenario(apply_overrides(self.to_dict(), overrides))


def _check(node: Any, schema: Mapping[str, Any], prefix: str) -> dict[str, Any]:
    if not isinstance(node, Mapping):
        raise ScenarioError(f"{prefix or 'scenario'}: expected a mapping, got {node!r}")
    for key in node:
        if key not in schema:
            raise ScenarioError(f"unknown key {prefix + str(key)!r}")
    checked: dict[str, Any] = {}
    for key, rule in schema.items():
        path = prefix + key
        if key not in node:
            raise ScenarioError(f"missing key {path!r}")
        if isinstance(rule, Rule):
            checked[key] = rule.check(path, node[key])
        else:
            checked[key] = _check(node[key], rule, path + ".")
    return checked


def _check_consistency(p: dict[str, Any]) -> None:
    prony = p["cushion"]["prony"]
    if len(prony["weights"]) != len(prony["tau_s"]):
        raise ScenarioError("cushion.prony: weights and tau_s differ in length")
    if any(w < 0 for w in prony["weights"]):
        raise ScenarioError("cushion.prony.weights: must be >= 0")
    if any(t <= 0 for t in prony["tau_s"]):
        raise ScenarioError("cushion.prony.tau_s: every time constant must be > 0")
    total = prony["g_inf"] + sum(prony["weights"])
    if abs(total - 1.0) > PRONY_SUM_TOLERANCE:
        raise ScenarioError(f"cushion.prony: g_inf + sum(weights) must be 1, got {total:.6g}")
    if len(p["cushion"]["elastic"]["polynomial_coefficients"]) != 3:
        raise ScenarioError("cushion.elastic.polynomial_coefficients: expected 3 values (c1, c2, c3)")
    if any(c < 0 for c in p["cushion"]["elastic"]["polynomial_coefficients"]):
        raise ScenarioError("cushion.elastic.polynomial_coefficients: must be >= 0")
    elastic = p["cushion"]["elastic"]
    if elastic["exponential_a_n"] * elastic["exponential_b_per_m"] == 0 \
            and elastic["polynomial_coefficients"][0] == 0:
        raise ScenarioError("cushion.elastic: the law has no initial stiffness "
                            "(set exponential_a_n and _b_per_m, or polynomial c1)")
    atd = p["atd"]
    segments = atd["upper_torso_kg"] + atd["head_kg"] + atd["legs_kg"] + atd["buttock_flesh_kg"]
    if segments >= atd["mass_kg"]:
        raise ScenarioError(f"atd.mass_kg: {atd['mass_kg']:g} kg leaves no pelvis mass after the "
                            f"other segments ({segments:g} kg)")
    for part in ("subfloor.columns", "seat.ea"):
        section = p[part.split(".")[0]][part.split(".")[1]]
        if section["peak_n"] < section["plateau_n"]:
            raise ScenarioError(f"{part}.peak_n: initiation peak below the plateau")
        if section["peak_n"] - section["plateau_n"] >= section["stiffness_npm"] * section["peak_decay_m"]:
            raise ScenarioError(f"{part}.peak_decay_m: the drop from peak to plateau is steeper "
                                f"than the elastic stiffness (unstable softening)")
        if section["rate_factor"] < 1.0:
            raise ScenarioError(f"{part}.rate_factor: must be >= 1 (dynamic over static)")
    if p["subfloor"]["front_x_m"] <= p["subfloor"]["rear_x_m"]:
        raise ScenarioError("subfloor.front_x_m: must lie ahead of subfloor.rear_x_m")
    for quantity in ("acceleration", "force", "displacement"):
        if p["daq"][quantity]["bits"] > 32:
            raise ScenarioError(f"daq.{quantity}.bits: at most 32")


def validate_scenario(data: Mapping[str, Any]) -> Scenario:
    """Check a nested mapping against :data:`SCHEMA` and the cross-field rules."""
    checked = _check(data, SCHEMA, "")
    _check_consistency(checked)
    return Scenario(checked["name"], checked["description"], _freeze(checked))


def _leaf_rule(path: str) -> Rule:
    node: Any = SCHEMA
    for part in path.split("."):
        if not isinstance(node, dict) or part not in node:
            raise ScenarioError(f"unknown key {path!r}")
        node = node[part]
    if not isinstance(node, Rule):
        raise ScenarioError(f"{path!r} is a section, not a parameter")
    return node


def apply_overrides(data: Mapping[str, Any], overrides: Sequence[str]) -> dict[str, Any]:
    """Copy of ``data`` with each ``"dotted.path=value"`` applied (value parsed as YAML)."""
    result = copy.deepcopy(_thaw(data))
    for item in overrides:
        if "=" not in item:
            raise ScenarioError(f"malformed override {item!r}: expected PATH=VALUE")
        path, text = (s.strip() for s in item.split("=", 1))
        rule = _leaf_rule(path)
        try:
            value = yaml.safe_load(text) if text else None
        except yaml.YAMLError:
            raise ScenarioError(f"{path}: cannot parse value {text!r}") from None
        value = rule.check(path, value)
        node = result
        parts = path.split(".")
        for part in parts[:-1]:
            node = node.setdefault(part, {})
        node[parts[-1]] = value
    return result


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
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except yaml.YAMLError as exc:
        raise ScenarioError(f"{path.name}: not valid YAML ({str(exc).splitlines()[0]})") from None
    if not isinstance(data, Mapping):
        raise ScenarioError(f"{path.name}: expected a mapping at the top level")
    return validate_scenario(apply_overrides(data, overrides))
