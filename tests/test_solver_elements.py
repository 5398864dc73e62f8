"""Element laws of the impact solver against analytic answers (REFERENCE §5)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from sim_nodes.solver import elements as el

G = 9.80665


def _constant_force_absorber(force_n: float) -> np.ndarray:
    # peak = plateau, no rate effect, near-rigid elastic part: the ideal absorber of §5
    return el.crush_params(stiffness_npm=1e9, peak_n=force_n, plateau_n=force_n,
                           peak_decay_m=0.003, rate_factor=1.0, rate_speed_mps=0.5,
                           densification_onset_m=10.0, densification_stiffness_npm=1e7)


@pytest.mark.parametrize("mass, speed, force", [(80.0, 7.734, 12000.0), (41.5, 4.0, 3000.0)])
def test_constant_force_absorber_stroke_and_time(mass, speed, force):
    t, delta, f, rate = el.run_single_dof(el.LAW_CRUSH, _constant_force_absorber(force), mass,
                                          speed, duration_s=0.2, dt_s=1e-5)
    stroke = mass * speed ** 2 / (2.0 * (force - mass * G))
    stop_time = mass * speed / (force - mass * G)
    assert delta.max() == pytest.approx(stroke, rel=5e-3)
    first_stop = t[np.argmax(rate <= 0.0)]
    assert first_stop == pytest.approx(stop_time, rel=5e-3)
    # energy balance of §5: ½ m v0² + m g S = F S
    assert 0.5 * mass * speed ** 2 + mass * G * delta.max() == pytest.approx(force * delta.max(),
                                                                              rel=5e-3)


@pytest.mark.parametrize("mass, stiffness, speed", [(50.0, 2e5, 5.0), (10.0, 1e6, 7.734)])
def test_mass_dropped_on_linear_spring(mass, stiffness, speed):
    _, delta, _, _ = el.run_single_dof(el.LAW_CONTACT, np.array([stiffness, 0.0]), mass, speed,
                                       duration_s=0.1, dt_s=1e-5)
    expected = (mass * G / stiffness) * (1.0 + math.sqrt(1.0 + stiffness * speed ** 2
                                                         / (mass * G ** 2)))
    assert delta.max() == pytest.approx(expected, rel=5e-3)


def test_crush_element_unloads_elastically_keeping_the_plastic_set():
    p = el.crush_params(5e6, 7000.0, 5500.0, 0.005, 1.0, 0.5, 0.13, 2e7)
    force, plastic = el.crush_force(0.050, 0.0, 0.0, p)  # one big step: returns to the plateau
    assert force == pytest.approx(5500.0, rel=1e-9)
    assert plastic == pytest.approx(0.050 - 5500.0 / 5e6, rel=1e-9)
    # unloading: elastic with the loading stiffness, zero force exactly at the plastic set
    force_back, plastic_back = el.crush_force(plastic + 0.0005, -1.0, plastic, p)
    assert plastic_back == plastic
    assert force_back == pytest.approx(5e6 * 0.0005)
    assert el.crush_force(plastic - 0.001, -1.0, plastic, p) == (0.0, plastic)  # pushes only


def test_a_crush_element_with_a_tension_yield_pulls_elastically_then_yields():
    # an elastic-perfectly-plastic absorber beam: stretched below its set it pulls on the same
    # stiffness up to its tension yield (times the force scale), then yields, its set drawn back
    p = el.crush_params(5e6, 7000.0, 5500.0, 0.005, 1.0, 0.5, 0.13, 2e7, force_scale=1.2,
                        tension_n=5000.0)
    plastic = 0.040
    force, kept = el.crush_force(plastic - 0.0005, -1.0, plastic, p)
    assert (force, kept) == (pytest.approx(-5e6 * 0.0005), plastic)
    force, drawn = el.crush_force(plastic - 0.010, -1.0, plastic, p)
    assert force == pytest.approx(-6000.0)  # 5000 N x 1.2
    assert drawn == pytest.approx(plastic - 0.010 + 6000.0 / 5e6)
    # back towards the new set: elastic again, on it
    assert el.crush_force(drawn - 0.0002, 1.0, drawn, p)[0] == pytest.approx(-5e6 * 0.0002)
    assert el.crush_stored_energy(-6000.0, p) == pytest.approx(0.5 * 6000.0 ** 2 / 5e6)


def test_crush_yield_force_peak_plateau_rate_and_densification():
    p = el.crush_params(5e6, 7000.0, 5500.0, 0.005, 1.1, 0.5, 0.13, 2e7)
    assert el.crush_yield_force(0.0, 0.0, p) == pytest.approx(7000.0)  # initiation peak
    assert el.crush_yield_force(0.05, 0.0, p) == pytest.approx(5500.0)  # static plateau
    assert el.crush_yield_force(0.05, 0.5, p) == pytest.approx(5500.0 * 1.05)  # half the effect
    assert el.crush_yield_force(0.05, 1e4, p) == pytest.approx(5500.0 * 1.1, rel=1e-4)
    assert el.crush_yield_force(0.15, 0.0, p) == pytest.approx(5500.0 + 2e7 * 0.02)  # bottoming


QLV = el.qlv_params(a_n=1000.0, b_per_m=60.0, thickness_m=0.08, densification_n=2000.0,
                    strain_cap=0.95, g_inf=0.4)
WEIGHTS = np.array([0.35, 0.25])
TAUS = np.array([0.002, 0.05])


def _relaxation(t: np.ndarray) -> np.ndarray:
    return 0.4 + (WEIGHTS[None, :] * np.exp(-t[:, None] / TAUS[None, :])).sum(axis=1)


def test_qlv_step_response_is_relaxation_times_elastic_force():
    dt = 1e-5
    delta0 = 0.03
    force = el.qlv_force_history(np.full(20000, delta0), dt, QLV, WEIGHTS, TAUS)
    t = np.arange(force.size) * dt
    expected = _relaxation(t) * el.qlv_elastic_force(delta0, QLV)
    np.testing.assert_allclose(force, expected, rtol=2e-3)


def test_qlv_ramp_response_matches_direct_convolution():
    dt = 1e-5
    rate = 2.0  # m/s, held after 15 ms
    n = 4000
    t = np.arange(1, n + 1) * dt
    delta = np.minimum(rate * t, rate * 0.015)
    force = el.qlv_force_history(delta, dt, QLV, WEIGHTS, TAUS)
    # F(t) = ∫0^t G(t − s) dFe/ds ds on a 4x finer grid, trapezoid rule
    fine = np.linspace(0.0, t[-1], 4 * n + 1)
    fe = np.array([el.qlv_elastic_force(d, QLV) for d in np.minimum(rate * fine, rate * 0.015)])
    dfe = np.gradient(fe, fine)
    check = np.arange(200, n, 200)
    direct = []
    for k in check:
        s = fine[fine <= t[k] + 1e-15]
        direct.append(np.trapezoid(_relaxation(t[k] - s) * dfe[:s.size], s))
    np.testing.assert_allclose(force[check], direct, rtol=5e-3, atol=5e-3 * force.max())


def test_qlv_is_compression_only():
    dt = 1e-5
    compress = np.linspace(0.0, 0.03, 300)
    release = np.linspace(0.03, -0.01, 100)  # fast pull-off: relaxed QLV force would go tensile
    force = el.qlv_force_history(np.concatenate([compress, release]), dt, QLV, WEIGHTS, TAUS)
    assert force.min() == 0.0
    assert force[-1] == 0.0
    assert el.qlv_elastic_force(-0.01, QLV) == 0.0


def test_qlv_elastic_energy_is_the_integral_of_the_elastic_force():
    for delta in (0.01, 0.05, 0.079):  # last one is beyond the strain cap
        s = np.linspace(0.0, delta, 20001)
        direct = np.trapezoid([el.qlv_elastic_force(x, QLV) for x in s], s)
        assert el.qlv_elastic_energy(delta, QLV) == pytest.approx(direct, rel=1e-5)


def test_contact_never_pulls():
    assert el.contact_force(-0.001, -5.0, 1e6, 1e3) == 0.0
    assert el.contact_force(0.001, -5.0, 1e6, 1e3) == 0.0  # separating fast: damper ≤ spring
    assert el.contact_force(0.001, 1.0, 1e6, 1e3) == pytest.approx(2000.0)
