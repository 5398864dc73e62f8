"""Scenario loading, overrides and validation errors."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import yaml

from msgs_py.catalogue import CATALOGUE
from sim_nodes.solver.scenario import (
    Scenario,
    ScenarioError,
    list_scenarios,
    load_scenario,
    scaled_overrides,
)


def test_shipped_scenario_loads_with_published_values():
    assert "drop-3m05" in list_scenarios()
    s = load_scenario("drop-3m05")
    assert isinstance(s, Scenario)
    assert s.name == "drop-3m05"
    assert s.get("base.height_m") == 3.05
    assert s.get("elements.seat_ea.densification_onset_m") == 0.130
    assert s.get("elements.seat_ea.plateau_n") == 11000.0
    assert s.get("elements.column_fl.plateau_n") == 5500.0
    assert s.get("record.fs_hz") == 12500.0
    upper_body = s.get("bodies.torso.mass_kg") + s.get("bodies.head.mass_kg")
    assert 35.0 <= upper_body <= 40.0


# keys that say what connects to what, not values
STRUCTURE = {"name", "description", "family", "motion", "law", "from", "to", "form", "shape",
             "material", "seat_body"}


def test_every_shipped_parameter_says_where_it_comes_from():
    from sim_nodes.solver.scenario import SCENARIO_DIR
    for name in list_scenarios():
        for line in (SCENARIO_DIR / f"{name}.yaml").read_text().splitlines():
            body = line.split("#", 1)[0]
            key = body.strip().split(":", 1)[0]
            if ":" in body and not body.rstrip().endswith(":") and key not in STRUCTURE:
                if body.strip().startswith(tuple(f"{c}:" for c in CATALOGUE)):
                    continue  # a sensor binding
                assert any(tag in line for tag in ("# published:", "# calibrated:",
                                                   "# assumed:", "# measured:")), line


def test_scenario_is_frozen_and_round_trips(tmp_path):
    s = load_scenario("drop-3m05")
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.name = "other"  # type: ignore[misc]
    with pytest.raises(TypeError):
        s.params["base"]["height_m"] = 1.0  # type: ignore[index]
    path = tmp_path / "copy.yaml"
    path.write_text(yaml.safe_dump(s.to_dict()))
    assert load_scenario(str(path)).to_dict() == s.to_dict()


def test_overrides_apply_and_are_typed():
    ea = "elements.seat_ea.plateau_n"
    s = load_scenario("drop-3m05", [f"{ea}=12000", "base.height_m=1e0",
                                    "elements.cushion.prony_tau_s=[0.003, 0.06]",
                                    "daq.enabled=true", "record.substeps=8"])
    assert s.get(ea) == 12000.0
    assert s.get("base.height_m") == 1.0
    assert s.get("elements.cushion.prony_tau_s") == (0.003, 0.06)
    assert s.get("daq.enabled") is True
    assert s.get("record.substeps") == 8
    assert load_scenario("drop-3m05").get(ea) == 11000.0  # base untouched
    assert s.with_overrides([f"{ea}=11500"]).get(ea) == 11500.0
    assert s.rig.element("seat_ea").params["plateau_n"] == 12000.0


E = "elements."
@pytest.mark.parametrize("overrides, names", [
    ([E + "seat_ea.plateau_nn=1"], E + "seat_ea.plateau_nn"),  # unknown key
    ([E + "seat_ea=1"], E + "seat_ea"),  # a section, not a parameter
    ([E + "seat_ea.plateau_n"], E + "seat_ea.plateau_n"),  # malformed: no '='
    ([E + "seat_ea.plateau_n=soft"], E + "seat_ea.plateau_n"),  # non-numeric
    (["bodies.pelvis.mass_kg=0"], "bodies.pelvis.mass_kg"),
    (["bodies.bucket.mass_kg=-2"], "bodies.bucket.mass_kg"),
    ([E + "seat_ea.densification_onset_m=0"], E + "seat_ea.densification_onset_m"),
    ([E + "lumbar.damping_nspm=-1"], E + "lumbar.damping_nspm"),
    ([E + "shoulder_belt.slack_m=-0.01"], E + "shoulder_belt.slack_m"),  # would pre-load it
    ([E + "shoulder_belt.slack_m=0.01"], E + "shoulder_belt.pretension_n"),  # slack and tight
    (["base.height_m=-0.1"], "base.height_m"),
    (["base.motion=fly"], "base.motion"),
    ([E + "cushion.g_inf=0.5"], E + "cushion.g_inf"),  # weights no longer sum to 1
    ([E + "cushion.prony_tau_s=[0.002, 0]"], E + "cushion.prony_tau_s"),
    ([E + "cushion.prony_tau_s=[0.002]"], E + "cushion.prony_weights"),
    ([E + "cushion.strain_cap=1.2"], E + "cushion.strain_cap"),
    ([E + "seat_ea.peak_n=9000"], E + "seat_ea.peak_n"),  # below the plateau
    ([E + "lumbar.law=glue"], E + "lumbar.law"),
    ([E + "lumbar.to=nobody"], E + "lumbar.to"),  # missing body
    ([E + "lumbar.to=pelvis"], E + "lumbar"),  # connects a body to itself
    ([E + "neck.to=pelvis"], "bodies.head"),  # the head is then connected to nothing
    (["sensors.lumbar_fz.quantity=stroke"], "sensors.lumbar_fz.quantity"),
    (["sensors.chest_az.body=spleen"], "sensors.chest_az.body"),
    (["record.substeps=2.5"], "record.substeps"),
    (["daq.enabled=3"], "daq.enabled"),
])
def test_bad_values_raise_one_line_errors_naming_the_key(overrides, names):
    with pytest.raises(ScenarioError) as info:
        load_scenario("drop-3m05", overrides)
    message = str(info.value)
    assert names in message
    assert "\n" not in message
    assert isinstance(info.value, ValueError)


def test_unknown_scenario_and_unknown_file_key(tmp_path):
    with pytest.raises(ScenarioError, match="unknown scenario 'nope'"):
        load_scenario("nope")
    data = load_scenario("drop-3m05").to_dict()
    data["elements"]["seat_ea"]["colour"] = "red"
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ScenarioError, match="unknown key 'elements.seat_ea.colour'"):
        load_scenario(str(path))
    del data["elements"]["seat_ea"]["colour"]
    del data["elements"]["lumbar"]["stiffness_npm"]
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ScenarioError, match="missing key 'elements.lumbar.stiffness_npm'"):
        load_scenario(str(path))
    data["sensors"]["spleen_az"] = {"body": "torso"}
    del data["elements"]["lumbar"]
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ScenarioError):
        load_scenario(str(path))


def test_scaled_overrides_take_a_numpy_factor():
    # numpy 2 writes a numpy scalar as np.float64(...), which an override cannot parse
    scenario = load_scenario("drop-3m05")
    path = "elements.seat_ea.plateau_n"
    scaled = scenario.with_overrides(scaled_overrides(scenario, {path: np.float64(0.9)}))
    assert scaled.get(path) == pytest.approx(0.9 * scenario.get(path), rel=1e-15)
