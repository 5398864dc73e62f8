"""The full drop-3m05 model: conventions, energy balance, determinism, convergence, calibration."""
from __future__ import annotations

import math

import numpy as np
import pytest

from msgs_py.catalogue import CATALOGUE, DROP_RIG_CHANNELS, G0
from rig_nodes.core.calibration import bottoming_miss, double_peak_miss
from sim_nodes.solver import load_scenario, simulate
from sim_nodes.solver.daq import acquire, sensor_models
from sim_nodes.solver.model import LUMBAR, SHOULDER_BELT, integrate


@pytest.fixture(scope="module")
def nominal():
    return simulate(load_scenario("drop-3m05"))


def test_free_fall_speed_and_events(nominal):
    assert nominal.impact_speed_mps == pytest.approx(7.734, abs=5e-4)
    events = nominal.events
    assert events["release"] == pytest.approx(-math.sqrt(2 * 3.05 / G0), rel=1e-12)
    assert events["armed"] < events["release"] < events["impact"] == 0.0 < events["end"]
    assert events["end"] == pytest.approx(0.30, abs=1e-9)


def test_channel_set_layout_and_conventions(nominal):
    ch = nominal.channels
    assert tuple(ch.channels) == DROP_RIG_CHANNELS
    assert ch.fs == 12500.0
    assert ch.t0 == pytest.approx(-0.05)
    assert ch.first_index == -625
    assert ch.n_samples == 625 + 3750 + 1
    assert all(ch.units[n] == CATALOGUE[n].unit for n in DROP_RIG_CHANNELS)
    free_fall = ch.time < 0
    for name in DROP_RIG_CHANNELS:
        # nothing touches before t = 0: accelerometers read 0 (specific force), no load, no stroke
        np.testing.assert_allclose(ch.channels[name][free_fall], 0.0, atol=1e-6)
    # impact deceleration is positive (headward), loads are compressive, strokes shorten
    assert ch.channels["pelvis_az"].max() > 10 * G0
    assert ch.channels["lumbar_fz"].max() > 0 and ch.channels["seat_ea_fz"].min() >= 0
    assert ch.channels["seat_stroke"].max() > 0.02
    assert ch.channels["subfloor_stroke_front"][-1] > 0.05


def test_energy_balance_within_one_percent(nominal):
    e = nominal.energy
    mass = sum(nominal.raw.model.mass[[0, 1, 3, 4, 5, 6, 7, 8, 9]])
    assert e.released == pytest.approx(mass * G0 * 3.05)
    assert e.potential[0] + e.kinetic[0] == pytest.approx(e.released, rel=1e-9)
    assert np.abs(e.balance_error).max() < 0.01
    # the energy really went somewhere: most of it is dissipated by the absorbers at the end
    absorbed = e.dissipated["subfloor"][-1] + e.dissipated["seat_ea"][-1]
    assert absorbed > 0.6 * e.released
    assert e.kinetic[-1] < 0.01 * e.released


def test_subfloor_energy_is_plateau_times_crush(nominal):
    raw = nominal.raw
    columns = raw.model.crush[:4]
    dissipated = nominal.energy.dissipated["subfloor"][-1]
    sets = raw.plastic[-1, :4]
    low = sum(c[2] * s for c, s in zip(columns, sets, strict=True))  # static plateau x crush
    high = sum(c[1] * c[4] * s + c[9] * s ** 2 for c, s in zip(columns, sets, strict=True))  # peak, rate, rise
    assert low < dissipated < high


def test_deterministic_and_seeded_daq():
    base = load_scenario("drop-3m05")
    a, b = simulate(base), simulate(base)
    for name in DROP_RIG_CHANNELS:
        assert np.array_equal(a.channels.channels[name], b.channels.channels[name])
    noisy = base.with_overrides(["daq.enabled=true"])
    n1, n2, n3 = simulate(noisy, seed=7), simulate(noisy, seed=7), simulate(noisy, seed=8)
    for name in DROP_RIG_CHANNELS:
        assert np.array_equal(n1.channels.channels[name], n2.channels.channels[name])
    assert not np.array_equal(n1.channels.channels["lumbar_fz"], n3.channels.channels["lumbar_fz"])
    models = sensor_models(noisy.to_dict()["daq"])
    error = n1.channels.channels["lumbar_fz"] - a.channels.channels["lumbar_fz"]
    assert np.std(error) == pytest.approx(models["force"].noise_std, rel=0.1)
    counts = n1.channels.channels["chest_az"] / models["acceleration"].resolution
    np.testing.assert_allclose(counts, np.round(counts), atol=1e-6)


def test_daq_offset_quantisation_and_clipping():
    daq = load_scenario("drop-3m05").to_dict()["daq"]
    daq["force"].update(noise_std=0.0, offset=100.0, bits=8, full_scale=1000.0)
    models = sensor_models(daq)
    out = acquire({"lumbar_fz": np.array([0.0, 3.0, 5000.0, -5000.0])}, models, seed=0)
    step = 2000.0 / 256
    np.testing.assert_allclose(out["lumbar_fz"], [round(100 / step) * step,
                                                  round(103 / step) * step, 127 * step,
                                                  -128 * step])


def test_halving_the_step_changes_the_lumbar_peak_by_less_than_half_a_percent():
    scenario = load_scenario("drop-3m05")
    n = scenario.get("record.substeps")
    coarse = integrate(scenario, substeps=n).force[:, LUMBAR].max()
    fine = integrate(scenario, substeps=2 * n).force[:, LUMBAR].max()
    assert abs(coarse - fine) / fine < 0.005


def test_shoulder_belt_only_pulls_and_relieves_the_lumbar_spine(nominal):
    raw = nominal.raw
    slack = nominal.raw.model.belt_slack_m
    belt, stretch = raw.force[:, SHOULDER_BELT], raw.delta[:, SHOULDER_BELT]
    assert belt.min() >= 0.0
    assert np.all(belt[stretch <= slack] == 0.0)  # slack straps carry nothing
    assert belt.max() > 0.0
    # without the straps the whole upper-body deceleration goes through the lumbar load cell
    loose = integrate(load_scenario("drop-3m05", ["seat.shoulder_belt.slack_m=1.0"]))
    assert loose.force[:, SHOULDER_BELT].max() == 0.0
    assert loose.force[:, LUMBAR].max() > 1.05 * raw.force[:, LUMBAR].max()


def test_calibration_grades_the_double_peak_and_column_bottoming(nominal):
    t = np.linspace(0.0, 0.1, 1001)

    def bump(t0: float, height: float) -> np.ndarray:
        return height * np.exp(-0.5 * ((t - t0) / 0.004) ** 2)

    assert double_peak_miss(bump(0.03, 1.0) + bump(0.05, 0.8)) == 0.0
    single = double_peak_miss(bump(0.03, 1.0))
    low_second = double_peak_miss(bump(0.03, 1.0) + bump(0.05, 0.4))
    assert single > low_second > 0.0  # a smaller second peak is closer than none
    assert double_peak_miss(bump(0.03, 1.0) + bump(0.05, 0.8) + bump(0.07, 0.8)) > 0.0
    assert bottoming_miss(nominal.raw) == 0.0
    bottomed = integrate(load_scenario("drop-3m05", ["subfloor.columns.rate_factor=1.0",
                                                    "subfloor.columns.plateau_rise_n=0"]))
    assert bottomed.plastic[-1, :4].max() > 0.130  # past the densification onset
    assert bottoming_miss(bottomed) > 1.0


def test_physical_plausibility_of_the_calibrated_masses():
    s = load_scenario("drop-3m05")
    total = (s.get("carriage.mass_kg") + s.get("floor.mass_kg") + s.get("seat.bucket_mass_kg")
             + s.get("seat.pan_mass_kg") + s.get("atd.mass_kg"))
    assert 110.0 <= total <= 150.0
    assert 35.0 <= s.get("atd.upper_torso_kg") + s.get("atd.head_kg") <= 40.0


def test_short_drop_is_held_until_release_and_stiffer_absorber_strokes_less():
    short = simulate(load_scenario("drop-3m05", ["drop.height_m=0.005"]))
    ch = short.channels
    held = ch.time < short.events["release"] - 1e-4
    np.testing.assert_allclose(ch.channels["carriage_az"][held], G0)  # hanging: reads +1 g
    assert short.impact_speed_mps == pytest.approx(math.sqrt(2 * G0 * 0.005), rel=0.02)
    base = load_scenario("drop-3m05")
    stiff = simulate(base.with_overrides(["seat.ea.plateau_n=14000", "seat.ea.peak_n=16000"]))
    nominal = simulate(base)
    stroke = "seat_stroke"
    assert stiff.channels.channels[stroke].max() < 0.9 * nominal.channels.channels[stroke].max()
