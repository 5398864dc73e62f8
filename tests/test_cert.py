"""The sled base motion and the 27.562(b)(1) certification scenarios: the pulse as its channel
measures it against its closed form, the field on the bodies in the sled's frame against its
closed form, and the shipped rigid and stroking seats against the study's quasi-static estimate."""
from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from msgs_py.catalogue import G0
from rig_nodes.core.cfc import filter_channelset
from rig_nodes.core.sled import dynamic_factor, pulse_figures, quasi_static_lumbar_load
from rig_nodes.report.json_report import criteria_of
from sim_nodes.solver import cert, load_scenario, simulate
from sim_nodes.solver.scenario import SCENARIO_DIR, ScenarioError, validate_scenario

RECORD = {"fs_hz": 10000.0, "substeps": 2, "pretrigger_s": 0.5, "duration_s": 0.1,
          "settle_s": 0.0}
DAQ = {"enabled": False, "seed": 0,
       "acceleration": {"noise_std": 0.0, "offset": 0.0, "bits": 16, "full_scale": 1e4},
       "force": {"noise_std": 0.0, "offset": 0.0, "bits": 16, "full_scale": 1e5},
       "displacement": {"noise_std": 0.0, "offset": 0.0, "bits": 16, "full_scale": 1.0}}
GRAVITY_DEG, TRAVEL_DEG = -150.0, -60.0
PULSE = {"shape": "triangle", "peak_g": 20.0, "rise_s": 0.01, "fall_s": 0.03,
         "direction_deg": TRAVEL_DEG}


def unit(deg: float) -> np.ndarray:
    return np.array([math.cos(math.radians(deg)), math.sin(math.radians(deg))])


def triangle(t: np.ndarray, peak: float, rise: float, fall: float) -> np.ndarray:
    return np.where(t <= 0, 0.0, np.where(t <= rise, peak * t / rise,
                                          np.clip(peak * (rise + fall - t) / fall, 0.0, None)))


def sled_rig(bodies: dict, elements: dict, sensors: dict, **extra) -> dict:
    return {"name": "sled-test", "base": {"motion": "sled", "gravity_deg": GRAVITY_DEG},
            "pulse": dict(PULSE), "bodies": bodies, "elements": elements, "sensors": sensors,
            "record": dict(RECORD), "daq": copy.deepcopy(DAQ), **extra}


def test_a_free_body_falls_in_the_sled_frame_at_gravity_plus_the_pulse_load():
    # a planar body held by nothing (a cable far slacker than the record's travel): its
    # acceleration is the field g_vec + a(t) d, and its accelerometers read zero specific force
    data = sled_rig({"block": {"mass_kg": 3.0, "planar": {"inertia_kgm2": 0.01,
                                                         "position_m": [0.0, 0.0]}}}, {},
                    {"sled_ax": {"body": "base"},
                     "pelvis_az": {"body": "block", "point_m": [0.1, 0.05], "axis": "z"},
                     "head_ax": {"body": "block", "point_m": [0.0, 0.0], "axis": "x"}},
                    cables={"tether": {"from": "base", "from_point_m": [0.0, 1.0], "to": "block",
                                       "to_point_m": [0.0, 0.0], "stiffness_npm": 1.0,
                                       "damping_nspm": 0.0, "slack_m": 100.0,
                                       "pretension_n": 0.0}})
    result = simulate(validate_scenario(data))
    raw = result.raw
    t = raw.t0 + np.arange(raw.sensors.shape[0]) / raw.fs
    a = triangle(t, PULSE["peak_g"] * G0, PULSE["rise_s"], PULSE["fall_s"])
    field = G0 * unit(GRAVITY_DEG)[None, :] + a[:, None] * unit(TRAVEL_DEG)[None, :]
    topo = raw.model.topology
    x_dof, z_dof = topo.body_x[0], topo.body_dof[0]
    np.testing.assert_allclose(raw.acceleration[:, x_dof], field[:, 0], atol=1e-9)
    np.testing.assert_allclose(raw.acceleration[:, z_dof], field[:, 1], atol=1e-9)
    channels = result.channels.channels
    np.testing.assert_allclose(channels["pelvis_az"], 0.0, atol=1e-9)
    np.testing.assert_allclose(channels["head_ax"], 0.0, atol=1e-9)
    # the sled reads its deceleration along its travel (gravity here across it)
    np.testing.assert_allclose(channels["sled_ax"], a + G0 * unit(GRAVITY_DEG) @ unit(TRAVEL_DEG),
                               atol=1e-9)
    # the pulse's work is booked as the base's: the energy balance closes
    assert np.abs(result.energy.balance_error).max() < 1e-9


def test_a_mass_on_a_spring_deflects_by_the_field_along_the_spring():
    # a 1-D body moves along the rig's z: at rest before the pulse (critically damped over a
    # 0.5 s pretrigger) its spring carries m g sin 30 deg, the component of the pitched gravity
    mass, k = 2.0, 2.0e4
    c = 2.0 * math.sqrt(k * mass)
    data = sled_rig({"block": {"mass_kg": mass}},
                    {"mount": {"law": "spring_damper", "from": "base", "to": "block",
                               "stiffness_npm": k, "damping_nspm": c}},
                    {"seat_ea_fz": {"element": "mount", "quantity": "force"},
                     "seat_stroke": {"element": "mount", "quantity": "stroke"}})
    result = simulate(validate_scenario(data))
    channels = result.channels.channels
    at_zero = int(round(-result.channels.t0 * result.channels.fs))
    g_along_z = -G0 * unit(GRAVITY_DEG)[1]
    assert channels["seat_ea_fz"][at_zero] == pytest.approx(mass * g_along_z, rel=1e-6)
    assert channels["seat_stroke"][at_zero] == pytest.approx(mass * g_along_z / k, rel=1e-6)


def test_sled_pulses_are_checked():
    base = sled_rig({"block": {"mass_kg": 1.0}},
                    {"mount": {"law": "spring_damper", "from": "base", "to": "block",
                               "stiffness_npm": 1e4, "damping_nspm": 1.0}},
                    {"seat_ea_fz": {"element": "mount", "quantity": "force"}})
    both = copy.deepcopy(base)
    both["pulse"]["duration_s"] = 0.04
    with pytest.raises(ScenarioError, match="one of fall_s and duration_s"):
        validate_scenario(both)
    missing = copy.deepcopy(base)
    del missing["pulse"]
    with pytest.raises(ScenarioError, match="missing key 'pulse'"):
        validate_scenario(missing)
    dropped = copy.deepcopy(base)
    dropped["base"]["motion"] = "drop"
    del dropped["pulse"]
    with pytest.raises(ScenarioError, match="gravity_deg: only with base.motion: sled"):
        validate_scenario(dropped)


def test_the_shipped_cert_scenarios_are_what_the_builder_writes():
    for stroking in (False, True):
        name = cert.NAME + ("-stroking" if stroking else "")
        assert (SCENARIO_DIR / f"{name}.yaml").read_text(encoding="utf-8") == cert.text(stroking)


@pytest.fixture(scope="module")
def cert_runs():
    return {name: simulate(load_scenario(name))
            for name in (cert.NAME, cert.NAME + "-stroking")}


def lumbar_peak(result) -> float:
    crit = {c["name"]: c for c in criteria_of(filter_channelset(result.channels))}
    return crit["lumbar_compression_peak"]["value"]


def test_the_sled_channel_measures_the_rules_pulse(cert_runs):
    result = cert_runs[cert.NAME]
    scenario = load_scenario(cert.NAME)
    pulse = scenario.get("pulse")
    figures = pulse_figures(result.channels.channels["sled_ax"], result.channels.fs,
                            result.channels.t0)
    fs = result.channels.fs
    # the apex at 31 ms falls between samples: the sampled peak is within one sample's slope
    slope = pulse["peak_g"] / pulse["fall_s"] / fs
    assert pulse["peak_g"] - slope <= figures.peak_g <= pulse["peak_g"]
    assert abs(figures.time_to_peak_s - pulse["rise_s"]) <= 1.0 / fs
    # the triangle's velocity change: 1/2 peak (rise + fall), the trapezoid exact on its lines
    dv = 0.5 * pulse["peak_g"] * G0 * (pulse["rise_s"] + pulse["fall_s"])
    assert figures.delta_v_mps == pytest.approx(dv, rel=2e-3)
    assert figures.meets()["delta_v_mps"]
    assert figures.start_s == pytest.approx(0.0, abs=1.0 / fs)


def test_the_rigid_seat_is_of_the_order_of_the_quasi_static_estimate(cert_runs):
    estimate = quasi_static_lumbar_load(40.0, 30.0, 30.0, 10.0)
    rigid = lumbar_peak(cert_runs[cert.NAME])
    # the spine's dynamics amplify a 31 ms rise; nothing makes it below the quasi-static
    # load nor several times it
    assert 0.8 < dynamic_factor(rigid, estimate) < 3.0
    stroking = lumbar_peak(cert_runs[cert.NAME + "-stroking"])
    assert stroking < rigid
    stroke = cert_runs[cert.NAME + "-stroking"].channels.channels["seat_stroke"].max()
    assert 0.01 < stroke
    for result in cert_runs.values():
        assert np.abs(result.energy.energy_error).max() < 1e-3


def test_the_stroking_seats_absorber_holds_the_bucket_on_its_stroke(cert_runs):
    # elastic-plastic pulling as pushing, as the study builds its absorbers: after its stroke
    # the bucket comes back at most by the elastic stretch from its largest push to the yield
    # pulling (2.1 mm; 1.1 measured; push-only, the rebounding occupant drew it 56 mm back up
    # its tracks by 200 ms), and the pull stays short of the yield
    scenario = load_scenario(cert.NAME + "-stroking")
    channels = cert_runs[cert.NAME + "-stroking"].channels.channels
    stroke, force = channels["seat_stroke"], channels["seat_ea_fz"]
    deepest = int(np.argmax(stroke))
    yield_n = scenario.get("elements.seat_ea.tension_yield_n")
    stiffness = scenario.get("elements.seat_ea.stiffness_npm")
    assert stroke[deepest] > 0.05
    assert stroke[deepest:].min() > stroke[deepest] - (force.max() + yield_n) / stiffness
    assert -yield_n < force.min() < 0.0
    push_only = simulate(scenario.with_overrides(["elements.seat_ea.tension_yield_n=0.0"]))
    assert push_only.channels.channels["seat_stroke"][-1] < stroke[deepest] - 0.03
