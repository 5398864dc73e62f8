"""The VDT with the articulated Hybrid III (vdt-Ng-articulated, vdt-Ng-articulated-rigid): the
shipped files are what their builder makes, the rigid seat's DRI is the pulse's, and the cushion
against the rigid seat is a result the physics holds to (finite, step-independent, energy
balanced), not a number fitted to pass."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from msgs_py.catalogue import G0, VDT_CHANNELS
from rig_nodes.core.criteria import dri
from sim_nodes.solver import articulated_vdt, load_scenario, simulate
from sim_nodes.solver.energy import energy_history
from sim_nodes.solver.model import integrate
from sim_nodes.solver.scenario import SCENARIO_DIR, validate_scenario

# the Stech & Payne model's response to a 10 g, 100 ms half-sine, computed here in closed form
OMEGA, ZETA = 52.9, 0.224


def _half_sine_dri(peak_g: float, duration: float) -> float:
    """max ω²x/g of x'' + 2ζωx' + ω²x = a(t) for a half-sine a(t), integrated to 1e-10
    (independent of the criteria module's discretisation)."""
    def rhs(t, y):
        a = peak_g * math.sin(math.pi * t / duration) if t < duration else 0.0
        return [y[1], a - 2 * ZETA * OMEGA * y[1] - OMEGA ** 2 * y[0]]

    sol = solve_ivp(rhs, (0.0, 0.3), [0.0, 0.0], rtol=1e-10, atol=1e-12, max_step=1e-4,
                    dense_output=True)
    t = np.linspace(0.0, 0.3, 300001)
    return float(OMEGA ** 2 * sol.sol(t)[0].max())


@pytest.mark.parametrize("name", articulated_vdt.names())
def test_the_shipped_files_are_what_the_builder_makes(name):
    g, rigid = int(name.split("-")[1][:-1]), name.endswith("-rigid")
    assert (SCENARIO_DIR / f"{name}.yaml").read_text(encoding="utf-8") == \
        articulated_vdt.text(g, rigid)
    assert load_scenario(name).to_dict() == \
        validate_scenario(articulated_vdt.build(g, rigid)).to_dict()


def test_the_dummy_wears_its_helmet_and_the_cushion_is_the_1d_scenarios():
    scenario = load_scenario("vdt-10g-articulated")
    dummy = articulated_vdt.dummy()
    bodies = {b.name: b for b in scenario.rig.bodies}
    segments = sum(bodies[s].mass_kg for s in articulated_vdt.SEGMENTS)
    assert segments == pytest.approx(dummy.mass_kg, abs=1e-5)
    assert bodies["head"].mass_kg == pytest.approx(4.54 + 1.36, abs=1e-6)
    one_d = load_scenario("vdt-10g").rig.element("cushion")
    cushion = next(c for c in scenario.rig.contacts if c.name == "cushion")
    assert cushion.law == one_d.law
    assert dict(cushion.params) == dict(one_d.params)
    assert set(VDT_CHANNELS) <= {s.channel for s in scenario.rig.sensors}


@pytest.fixture(scope="module")
def rigid10():
    return simulate(load_scenario("vdt-10g-articulated-rigid"))


def test_the_rigid_seats_dri_at_10g_is_the_pulses(rigid10):
    ch, fs = rigid10.channels.channels, rigid10.channels.fs
    expected = _half_sine_dri(10.0, 0.1)
    assert expected == pytest.approx(13.37, abs=0.01)
    assert dri(ch["carriage_az"], fs)[0] == pytest.approx(expected, abs=0.01)
    # the pan rides on its seat structure (5 MN/m, 125 Hz): the occupant's ~10 Hz reaction on
    # the buttock flesh deflects it ~1 mm, which the DRI's 8.4 Hz model sees (+2 %, as the 1-D
    # vdt-10g's pan: 13.56); on a structure 100x stiffer the pan is the pulse, and so is its DRI
    stiff = simulate(load_scenario("vdt-10g-articulated-rigid",
                                   ["elements.seat_structure.stiffness_npm=5.0e8"]))
    assert dri(stiff.channels.channels["seat_pan_az"], fs)[0] == pytest.approx(expected, rel=2e-3)
    shipped = dri(ch["seat_pan_az"], fs)[0]
    assert expected < shipped < expected * 1.03


@pytest.fixture(scope="module", params=["vdt-10g-articulated", "vdt-10g-articulated-rigid"])
def runs(request):
    scenario = load_scenario(request.param)
    return {n: integrate(scenario, substeps=n) for n in (2, 8)}


def test_nothing_works_in_the_free_fall_before_the_pulse(runs):
    # seated unloaded and settled under the harness's pretension, the dummy falls with the
    # carriage: no hinge, contact or belt does work before the pulse starts (to within what
    # the settling left moving)
    raw = runs[2]
    before = raw.t0 + np.arange(raw.planar_work.shape[0]) / raw.fs < -1e-3
    drift = np.abs(raw.planar_work[before] - raw.planar_work[0]).max(axis=0)
    # a few mJ (what the settling's damping left moving) against ~0.1 kJ in the pulse
    absorbed = float(raw.planar_work[-1].sum())
    assert drift.sum() < 1e-3 * absorbed, dict(zip(raw.model.topology.planar_names, drift,
                                                  strict=True))


def test_lumbar_and_raw_accelerations_do_not_depend_on_the_step(runs):
    reference, fine = runs[2], runs[8]
    names = reference.model.topology.channels
    k = names.index("lumbar_fz")
    assert fine.sensors[:, k].max() == pytest.approx(reference.sensors[:, k].max(), rel=0.02)
    for channel in ("seat_pan_az", "pelvis_az", "chest_az", "head_az"):
        k = names.index(channel)
        assert np.abs(fine.sensors[:, k]).max() == \
            pytest.approx(np.abs(reference.sensors[:, k]).max(), rel=0.05), channel


def test_the_energy_balance_closes_against_every_parts_own_work(runs):
    errors = [float(np.abs(energy_history(runs[n]).energy_error).max()) for n in (2, 8)]
    assert errors[0] < 2e-3
    assert errors[1] < errors[0]  # the integrator's error, shrinking with the step


def test_the_peaks_are_finite_grow_with_the_pulse_and_the_soft_cushion_amplifies_them():
    peaks = {}
    for rigid in (False, True):
        for g in articulated_vdt.PEAKS_G:
            ch = simulate(load_scenario(articulated_vdt.name_of(g, rigid))).channels.channels
            assert all(np.isfinite(v).all() for v in ch.values())
            peaks[rigid, g] = ch["lumbar_fz"].max(), ch["chest_az"].max()
    upper = articulated_vdt.dummy().mass_above("lumbar")
    for rigid in (False, True):
        lumbar = [peaks[rigid, g][0] for g in articulated_vdt.PEAKS_G]
        chest = [peaks[rigid, g][1] for g in articulated_vdt.PEAKS_G]
        assert lumbar == sorted(lumbar) and chest == sorted(chest)
    for g in articulated_vdt.PEAKS_G:
        # on the rigid seat the occupant's mode on its flesh (~10 Hz, ~half critical) is faster
        # than the 5 Hz pulse: the cell carries about the mass above it times the pulse, short
        # of the 1.77 an undamped oscillator's shock spectrum peaks at for a half-sine
        ratio = peaks[True, g][0] / (upper * g * G0)
        assert 0.9 < ratio < 1.77, (g, ratio)
        # the 1-inch cushion puts the occupant's mode near the pulse's and ends on its solid
        # stop: both peaks rise over the rigid seat's (the ratio itself is the model's result)
        assert peaks[False, g][0] > peaks[True, g][0] and peaks[False, g][1] > peaks[True, g][1]


def test_an_unstable_run_that_stays_finite_is_refused():
    """Every hinge's penalty x64 at 4 substeps: a mode grows geometrically through the record yet
    no sample overflows, so only the energy balance shows that it is no solution."""
    from sim_nodes.solver.model import UNSTABLE_ENERGY_ERROR
    from sim_nodes.solver.scenario import hinge_penalty_overrides
    from sim_nodes.solver.simulate import SolverDivergedError

    overrides = hinge_penalty_overrides(load_scenario("vdt-10g-articulated"), 64.0)
    assert len(overrides) == 18  # 9 hinges' stiffness and damping
    stiff = load_scenario("vdt-10g-articulated", [*overrides, "record.substeps=4"])
    raw = integrate(stiff)
    assert np.isfinite(raw.sensors).all() and np.isfinite(raw.energy).all()
    assert np.abs(energy_history(raw).energy_error).max() > 1e3 * UNSTABLE_ENERGY_ERROR
    with pytest.raises(SolverDivergedError, match=r"diverged at t = -?\d+\.\d+ ms: .*substeps 4"):
        simulate(stiff)
    # the same penalty at 8 substeps is a solution
    assert integrate(load_scenario("vdt-10g-articulated", [*overrides, "record.substeps=8"])).divergence == ""
