"""Planar bodies with analytic answers: a free body's momentum and energy, a pendulum's period
at a large amplitude, a joint stop, a belt's pull along its current direction, a contact."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.special import ellipk

from msgs_py.catalogue import CATALOGUE, G0
from sim_nodes.solver import load_scenario
from sim_nodes.solver.model import (
    SETTLE_OMEGA_STEP,
    SETTLE_STEP_MAX_S,
    SETTLE_SUBSTEPS_PLANAR,
    assemble,
    integrate,
    run_model,
)
from sim_nodes.solver.scenario import ScenarioError, hinge_penalty_overrides, list_scenarios, validate_scenario

PLANAR_RIGS = [n for n in list_scenarios() if load_scenario(n).rig.joints]
RECORD = {"fs_hz": 10000.0, "substeps": 4, "pretrigger_s": 0.0, "duration_s": 1.0}
DAQ = {"enabled": False, "seed": 0,
       **{q: {"noise_std": 0.0, "offset": 0.0, "bits": 16, "full_scale": 1.0}
          for q in ("acceleration", "force", "displacement")}}


def rig(bodies, joints=None, cables=None, contacts=None, elements=None, sensors=None,
        record=None, height=0.0):
    """A drop rig released at time zero (``height`` 0: it starts at rest there)."""
    data = {"name": "planar-test", "base": {"motion": "drop", "height_m": height},
            "bodies": bodies, "elements": elements or {}, "joints": joints or {},
            "cables": cables or {}, "contacts": contacts or {},
            "sensors": sensors or {"head_az": {"body": next(iter(bodies))}},
            "record": {**RECORD, **(record or {})}, "daq": DAQ}
    return validate_scenario(data)


def run(scenario, substeps=None):
    return run_model(assemble(scenario, substeps))[0]


def dofs(raw, body):
    topo = raw.model.topology
    i = topo.body_names.index(body)
    return topo.body_x[i], topo.body_dof[i], topo.body_pitch[i]


INERTIA = 0.02  # the bob's own pitch inertia, kg m²


def pendulum(amplitude_deg, length=0.5, stiffness=1e7, range_deg=None, stop=0.0):
    """A compound pendulum: a 1 kg bob (pitch inertia INERTIA) on a revolute joint to the base at
    the origin, its CG ``length`` from the hinge, turned out by ``amplitude_deg``."""
    a = math.radians(amplitude_deg)
    rotation = {}
    if range_deg is not None:
        rotation = {"range_deg": range_deg, "stop_stiffness_nmprad": stop}
    return rig({"bob": {"mass_kg": 1.0, "planar": {
                   "inertia_kgm2": INERTIA, "position_m": [length * math.sin(a), -length * math.cos(a)],
                   "pitch_deg": amplitude_deg}}},
               joints={"pivot": {"type": "revolute", "from": "base", "from_point_m": [0.0, 0.0],
                                 "to": "bob", "to_point_m": [0.0, length],
                                 "stiffness_npm": stiffness, "damping_nspm": 0.0,
                                 "rotation": rotation}},
               record={"duration_s": 4.0})


def crossings(t, x):
    """Times of the upward zero crossings of ``x`` (linear interpolation)."""
    i = np.nonzero((x[:-1] < 0) & (x[1:] >= 0))[0]
    return t[i] - x[i] * (t[i + 1] - t[i]) / (x[i + 1] - x[i])


def test_a_pendulum_at_90_degrees_swings_with_the_elliptic_period():
    length = 0.5
    raw = run(pendulum(90.0, length))
    ix, iz, ip = dofs(raw, "bob")
    x = length + raw.displacement[:, ix]  # the bob starts at x = L
    t = raw.t0 + np.arange(x.size) / raw.fs
    period = np.diff(crossings(t, -x)).mean()
    # T = 4 √(I_pivot / (m g L)) K(sin(θ0/2)), scipy's ellipk taking the parameter m = k²
    pivot = INERTIA + 1.0 * length ** 2
    expected = 4.0 * math.sqrt(pivot / (G0 * length)) * ellipk(math.sin(math.radians(45.0)) ** 2)
    assert period == pytest.approx(expected, rel=2e-4)
    # the small-angle period is 15 % shorter at this amplitude: the test tells them apart
    assert abs(period - 2 * math.pi * math.sqrt(pivot / (G0 * length))) > 0.1 * expected
    # the joint holds the bob on its circle (penalty stiffness 1e7 N/m: µm); it starts level
    # with the hinge (z = 0)
    radius = np.hypot(x, raw.displacement[:, iz])
    assert np.abs(radius - length).max() < 1e-5


def test_a_pendulum_conserves_energy_and_the_balance_sees_the_joint_work():
    raw = run(pendulum(90.0))
    e = raw.energy
    total = e[:, 0] + e[:, 2] + e[:, 3]
    assert np.abs(total - total[0]).max() < 2e-4 * 0.5 * G0


def test_a_free_body_flies_and_spins_with_constant_momentum_and_energy():
    # thrown up and forward, spinning fast through several turns; tied to the base by a cable
    # whose slack never runs out (a rig needs a link to its base)
    mass, inertia, vx, vz, rate = 3.0, 0.04, 2.0, 4.0, 720.0
    scenario = rig({"box": {"mass_kg": mass, "planar": {
                       "inertia_kgm2": inertia, "position_m": [0.0, 0.0], "pitch_deg": 30.0,
                       "velocity_mps": [vx, vz], "pitch_rate_dps": rate}}},
                   cables={"tether": {"from": "base", "from_point_m": [0.0, 0.0], "to": "box",
                                      "to_point_m": [0.1, 0.0], "stiffness_npm": 1e3,
                                      "slack_m": 100.0}},
                   sensors={"head_az": {"body": "box", "point_m": [0.1, 0.0], "axis": "z"},
                            "head_ax": {"body": "box", "point_m": [0.1, 0.0], "axis": "x"}},
                   record={"duration_s": 0.5})
    raw = run(scenario)
    ix, iz, ip = dofs(raw, "box")
    t = raw.t0 + np.arange(raw.displacement.shape[0]) / raw.fs
    w = math.radians(rate)
    np.testing.assert_allclose(raw.velocity[:, ix], vx, rtol=0, atol=1e-12)  # x momentum
    np.testing.assert_allclose(raw.velocity[:, iz], vz - G0 * t, rtol=0, atol=1e-9)
    np.testing.assert_allclose(raw.velocity[:, ip], w, rtol=0, atol=1e-12)  # angular momentum
    np.testing.assert_allclose(raw.displacement[:, ip], w * t, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(raw.displacement[:, iz], vz * t - 0.5 * G0 * t ** 2, atol=1e-9)
    e = raw.energy
    kinetic = 0.5 * mass * (vx ** 2 + (vz - G0 * t) ** 2) + 0.5 * inertia * w ** 2
    np.testing.assert_allclose(e[:, 0], kinetic, rtol=1e-9)
    np.testing.assert_allclose(e[:, 0] + e[:, 2], e[0, 0], rtol=1e-9)
    # a body-fixed accelerometer in free flight reads the centripetal specific force only:
    # −ω² r, r = 0.1 m along the body's x; nothing along its z
    sensors = dict(zip(raw.model.topology.channels, raw.sensors.T, strict=True))
    np.testing.assert_allclose(sensors["head_ax"], -w * w * 0.1, rtol=1e-9)
    np.testing.assert_allclose(sensors["head_az"], 0.0, atol=1e-9)


def test_a_joint_stop_turns_the_pendulum_back_with_the_penetration_its_stiffness_gives():
    # released at 60°: the stop at φ = −60° is the bottom of the swing, where the bob arrives
    # with m g L (1 − cos 60°); an elastic stop of k_s takes it in √(2 E / k_s)
    stop = 2000.0
    raw = run(pendulum(60.0, range_deg=[-60.0, 10.0], stop=stop))
    ix, iz, ip = dofs(raw, "bob")
    phi = raw.displacement[:, ip]  # the base does not turn: φ is the bob's pitch change
    energy = 1.0 * G0 * 0.5 * (1.0 - math.cos(math.radians(60.0)))
    expected = math.radians(-60.0) - math.sqrt(2.0 * energy / stop)
    assert phi.min() == pytest.approx(expected, abs=0.02 * abs(expected - math.radians(-60.0)))
    # elastic and undamped: it swings back up to where it was released (φ = 0)
    after = phi[np.argmin(phi):]
    assert after.max() == pytest.approx(0.0, abs=2e-3)


def test_a_cable_pulls_only_along_its_current_direction():
    # a 2 kg body on a 0.3 m cable from a base anchor, released beside it: it swings on the
    # cable, whose pull on the body (its specific force at the CG) points at the anchor
    scenario = rig({"weight": {"mass_kg": 2.0, "planar": {"inertia_kgm2": 0.01,
                                                          "position_m": [0.3, 0.0]}}},
                   cables={"strap": {"from": "base", "from_point_m": [0.0, 0.0], "to": "weight",
                                     "to_point_m": [0.0, 0.0], "stiffness_npm": 2e5,
                                     "damping_nspm": 0.0}},
                   sensors={"lap_belt_fz": {"cable": "strap", "quantity": "force"},
                            "head_az": {"body": "weight", "point_m": [0.0, 0.0]}},
                   record={"duration_s": 0.6})
    raw = run(scenario)
    ix, iz, ip = dofs(raw, "weight")
    x, z = 0.3 + raw.displacement[:, ix], raw.displacement[:, iz]
    fx, fz = raw.acceleration[:, ix], raw.acceleration[:, iz] + G0  # specific force
    tension = dict(zip(raw.model.topology.channels, raw.sensors.T, strict=True))["lap_belt_fz"]
    assert tension.min() >= 0.0 and tension.max() > 2.0 * 2.0 * G0  # it swings through
    taut = tension > 1.0
    length = np.hypot(x, z)
    cross = (fx * -z - fz * -x)[taut] / (np.hypot(fx, fz) * length)[taut]
    assert np.abs(cross).max() < 1e-9  # along the cable
    along = (fx * -x + fz * -z)[taut] / length[taut]
    np.testing.assert_allclose(2.0 * along, tension[taut], rtol=1e-9)  # towards the anchor


def test_a_cable_with_slack_carries_nothing_until_it_is_taut():
    scenario = rig({"weight": {"mass_kg": 2.0, "planar": {"inertia_kgm2": 0.01,
                                                          "position_m": [0.0, -0.3]}}},
                   cables={"strap": {"from": "base", "from_point_m": [0.0, 0.0], "to": "weight",
                                     "to_point_m": [0.0, 0.0], "stiffness_npm": 2e5,
                                     "slack_m": 0.05}},
                   sensors={"lap_belt_fz": {"cable": "strap"}}, record={"duration_s": 0.3})
    raw = run(scenario)
    tension = raw.sensors[:, 0]
    t = raw.t0 + np.arange(tension.size) / raw.fs
    first = t[np.argmax(tension > 0)]
    assert first == pytest.approx(math.sqrt(2 * 0.05 / G0), abs=2e-4)  # free fall over the slack
    assert tension[t < first - 1e-4].max() == 0.0


def sliding_block(mu=0.3, speed=1.0, substeps=None, duration=0.6):
    """A capsule lying on the floor (a base surface), pushed along it at ``speed``."""
    k = 2e6
    scenario = rig({"block": {"mass_kg": 5.0, "planar": {
                       "inertia_kgm2": 0.05, "position_m": [0.0, 0.02 - 5.0 * G0 / k],
                       "velocity_mps": [speed, 0.0]}}},
                   contacts={"floor": {
                       "surface": {"body": "base", "point_m": [0.0, 0.0], "normal_deg": 90.0,
                                   "length_m": 10.0},
                       "shape": {"body": "block", "type": "capsule", "from_m": [-0.1, 0.0],
                                 "to_m": [0.1, 0.0], "radius_m": 0.02},
                       "law": "contact", "stiffness_npm": k, "damping_nspm": 2000.0, "gap_m": 0.0,
                       "travel_m": 1.0, "bottoming_stiffness_npm": 0.0,
                       # a stiff stick (10 µm) so that the stop's stick spring, relaxing at
                       # slip speed / presliding, is at rest by the end
                       "friction": mu, "slip_speed_mps": 0.001, "presliding_m": 1e-5}},
                   sensors={"cushion_stroke": {"contact": "floor", "quantity": "stroke"}},
                   record={"duration_s": duration})
    return run(scenario, substeps)


def test_a_block_slides_to_rest_in_the_coulomb_distance_and_rests_at_its_static_penetration():
    mu, speed = 0.3, 1.0
    # stopped, the block sticks and rocks on its stuck edge a while (decaying at ~2/s)
    raw = sliding_block(mu, speed, duration=3.0)
    ix, iz, ip = dofs(raw, "block")
    travel = raw.displacement[-1, ix]
    assert travel == pytest.approx(speed ** 2 / (2 * mu * G0), rel=0.01)
    assert abs(raw.velocity[-1, ix]) < 1e-3
    stroke = raw.sensors[-1, 0]
    assert stroke == pytest.approx(5.0 * G0 / 2e6, rel=1e-3)  # m g / k
    assert abs(raw.displacement[-1, ip]) < 1e-3  # it does not tip over


@pytest.mark.parametrize("substeps", [2, 8])
def test_the_sliding_block_does_not_depend_on_the_step(substeps):
    reference = sliding_block(substeps=4)
    other = sliding_block(substeps=substeps)
    ix = dofs(reference, "block")[0]
    assert other.displacement[-1, ix] == pytest.approx(reference.displacement[-1, ix], rel=0.02)
    assert np.abs(other.sensors[:, 0]).max() == pytest.approx(np.abs(reference.sensors[:, 0]).max(),
                                                              rel=0.02)


def test_the_energy_balance_against_the_integrated_work_closes_at_the_step_squared():
    # the block's friction and contact damping dissipate everything it had; the balance of
    # ½ m v² + potential against every element's own work closes as the step shrinks
    from sim_nodes.solver.energy import energy_history

    errors = []
    for substeps in (2, 4):
        raw = sliding_block(substeps=substeps)
        history = energy_history(raw)
        assert history.absorbed["floor"][-1] == pytest.approx(0.5 * 5.0 * 1.0 ** 2, rel=0.02)
        errors.append(np.abs(history.energy_error).max())
    assert errors[1] < 1e-3
    assert errors[1] <= errors[0]  # it converges with the step


def test_a_load_cell_joint_reads_the_weight_above_it_in_compression():
    # a 2 kg segment balanced upright on a hinge to the base (rotational stiffness holds it):
    # at rest the hinge carries its weight, compression +, and no shear
    scenario = rig({"spine": {"mass_kg": 2.0, "planar": {"inertia_kgm2": 0.01,
                                                         "position_m": [0.0, 0.1]}}},
                   joints={"lumbar": {"type": "revolute", "from": "base", "from_point_m": [0.0, 0.0],
                                      "to": "spine", "to_point_m": [0.0, -0.1],
                                      "stiffness_npm": 1e7, "damping_nspm": 2e3,
                                      "rotation": {"stiffness_nmprad": 1e3,
                                                   "damping_nmsprad": 5.0}}},
                   sensors={"lumbar_fz": {"joint": "lumbar", "quantity": "force", "axis": "z"},
                            "seat_pan_fz": {"joint": "lumbar", "quantity": "force", "axis": "x"},
                            "chest_az": {"body": "spine", "point_m": [0.0, 0.1]}},
                   record={"duration_s": 0.2})
    raw = run(scenario)
    read = dict(zip(raw.model.topology.channels, raw.sensors.T, strict=True))
    assert read["lumbar_fz"][-1] == pytest.approx(2.0 * G0, rel=1e-4)
    assert abs(read["seat_pan_fz"][-1]) < 1e-6
    assert read["chest_az"][-1] == pytest.approx(G0, rel=1e-4)  # at rest: +1 g


def test_a_translational_joint_guides_along_its_axis_and_carries_nothing_along_it():
    # a carriage on a vertical track (axis 90° in the base), thrown sideways and spinning: the
    # track takes the sideways motion and the spin, the fall along the axis stays free
    scenario = rig({"bucket": {"mass_kg": 8.0, "planar": {
                       "inertia_kgm2": 0.2, "position_m": [0.0, 0.5], "velocity_mps": [1.0, 0.0],
                       "pitch_rate_dps": 30.0}}},
                   joints={"track": {"type": "translational", "from": "base",
                                     "from_point_m": [0.0, 0.0], "to": "bucket",
                                     "to_point_m": [0.0, -0.1], "axis_deg": 90.0,
                                     "stiffness_npm": 1e7, "damping_nspm": 2e4,
                                     "rotation": {"stiffness_nmprad": 2e5,
                                                  "damping_nmsprad": 200.0}}},
                   record={"duration_s": 0.2})
    raw = run(scenario)
    ix, iz, ip = dofs(raw, "bucket")
    t = raw.t0 + np.arange(raw.displacement.shape[0]) / raw.fs
    np.testing.assert_allclose(raw.displacement[:, iz], -0.5 * G0 * t ** 2, atol=1e-9)
    assert np.abs(raw.displacement[:, ix]).max() < 1.0 / math.sqrt(1e7 / 8.0)  # v / ω
    assert np.abs(raw.displacement[-50:, ix]).max() < 1e-6  # damped out
    assert np.abs(raw.displacement[-50:, ip]).max() < 1e-5


def test_the_settling_finds_the_static_pose_on_masses_raised_for_its_step():
    # a 0.1 kg pad on a stiff track (1e8 N/m across it: ω h 3.2 at the settling's step on its
    # own mass, unstable) pulled by a pretensioned cable into a linear contact above it: the
    # settling moves it on a mass raised to ω h = SETTLE_OMEGA_STEP and stops where it is
    # static, at the penetration T0 / k of the pretension on the contact
    tension, k = 100.0, 1e5
    scenario = rig({"pad": {"mass_kg": 0.1, "planar": {"inertia_kgm2": 1e-4,
                                                       "position_m": [0.0, 0.0]}}},
                   joints={"track": {"type": "translational", "from": "base",
                                     "from_point_m": [0.0, 0.0], "to": "pad",
                                     "to_point_m": [0.0, 0.0], "axis_deg": 90.0,
                                     "stiffness_npm": 1e8, "damping_nspm": 100.0,
                                     "rotation": {"stiffness_nmprad": 1e3,
                                                  "damping_nmsprad": 0.2}}},
                   cables={"pull": {"from": "base", "from_point_m": [0.0, 1.0], "to": "pad",
                                    "to_point_m": [0.0, 0.0], "stiffness_npm": 1e4,
                                    "pretension_n": tension}},
                   contacts={"stop": {
                       "surface": {"body": "base", "point_m": [0.0, 0.01], "normal_deg": -90.0,
                                   "length_m": 1.0},
                       "shape": {"body": "pad", "type": "capsule", "from_m": [-0.05, 0.0],
                                 "to_m": [0.05, 0.0], "radius_m": 0.01},
                       # near-critical on the settling's mass
                       "law": "contact", "stiffness_npm": k, "damping_nspm": 1000.0,
                       "gap_m": 0.0, "travel_m": 1.0, "bottoming_stiffness_npm": 0.0}},
                   record={"duration_s": 0.001, "settle_s": 1.0})
    # to 1e-5 m/s: static to 1e-7 m (at the shipped 1e-3 m/s, 5 µm short)
    model = assemble(scenario, settle_speed=1e-5)
    ix, iz, ip = (model.topology.body_x[0], model.topology.body_dof[0],
                  model.topology.body_pitch[0])
    step = model.step_s * SETTLE_SUBSTEPS_PLANAR
    settle_mass = model.variants[0].settle_mass
    # the track's and the cable's stiffness on the pad: 4 kg
    assert settle_mass[iz] == pytest.approx((1e8 + 1e4) * (step / SETTLE_OMEGA_STEP) ** 2)
    assert settle_mass[ix] == settle_mass[iz] and settle_mass[ip] == 1e-4  # the pitch's own
    raw = run_model(model)[0]
    assert raw.settling[1] == 1.0 and 0 < raw.settling[0] < model.variants[0].settle_steps
    assert raw.displacement[0, iz] == pytest.approx(tension / k, abs=1e-7)  # 1 mm
    assert abs(raw.displacement[0, ix]) < 1e-9


def test_a_penalty_damped_near_critical_settles_on_masses_raised_for_its_dampers():
    # every hinge of the seated Hybrid II damped x7 (~35 % of critical on the lightest pair),
    # stable at the record's step of 8 substeps: on masses raised for the stiffnesses alone
    # the settling's step (four times longer) diverged on those dampers
    scenario = load_scenario("drop-3m05-articulated")
    damped = scenario.with_overrides(
        [*hinge_penalty_overrides(scenario, 1.0, damping_factor=7.0), "record.substeps=8",
         "record.duration_s=0.001"])
    raw = integrate(damped)
    assert raw.divergence == "" and raw.settling[1] == 1.0, raw.divergence


@pytest.mark.parametrize("name", PLANAR_RIGS)
def test_every_shipped_planar_rig_settles_static_within_its_settle_s(name):
    raw = integrate(load_scenario(name).with_overrides(["record.duration_s=0.001"]))
    assert raw.settling[1] == 1.0, raw.settling


# the step must not move the lumbar load cell's peak by more than 2 %, nor any raw
# acceleration's by more than 5 % (the bounds)
LUMBAR_BOUND, ACCELERATION_BOUND = 0.02, 0.05


def _step_misses(scenario, substeps: int, subcycles: int | None = None,
                 fine=None) -> dict[str, float]:
    """Each bounded channel's peak at ``substeps`` (and ``subcycles``; default the record's)
    against 8 substeps' at the record's subcycles (``fine``, that run if already made),
    relative, over its bound (above 1: out of it)."""
    shipped = integrate(scenario, substeps=substeps, subcycles=subcycles)
    fine = fine if fine is not None else integrate(scenario, substeps=8)
    misses = {}
    for k, name in enumerate(shipped.model.topology.channels):
        unit = CATALOGUE[name].unit
        if name == "lumbar_fz" or unit == "m/s^2":
            bound = LUMBAR_BOUND if name == "lumbar_fz" else ACCELERATION_BOUND
            a, b = np.abs(shipped.sensors[:, k]).max(), np.abs(fine.sensors[:, k]).max()
            misses[name] = abs(a / b - 1.0) / bound
    return misses


@pytest.mark.parametrize("name", PLANAR_RIGS)
def test_every_shipped_planar_rigs_own_step_is_converged(name):
    # each rig's record.substeps against 8: its figures do not depend on the step it ships with
    scenario = load_scenario(name)
    misses = _step_misses(scenario, scenario.get("record.substeps"))
    assert "lumbar_fz" in misses and len(misses) > 3
    assert max(misses.values()) < 1.0, misses


@pytest.mark.parametrize(("name", "channel", "miss"), [
    ("drop-3m05-articulated", "carriage_az", 1.5),  # 8.4 % off (its occupant within 2.5 %)
    ("cert-27-562-1", "lumbar_fz", 5.0),  # 17 % off
])
def test_one_step_per_sample_is_not_converged(name, channel, miss):
    # why the articulated rigs keep two substeps (half the record's steps at one): at one a
    # channel leaves its bound
    scenario = load_scenario(name)
    assert scenario.get("record.substeps") == 2
    assert _step_misses(scenario, 1, subcycles=1)[channel] > miss
    # at one substep the settling still steps at SETTLE_STEP_MAX_S (160 µs), not four record
    # steps (320 µs, where the drop is not static within its 1 s), and ends static
    short = integrate(scenario.with_overrides(["record.duration_s=0.001"]), substeps=1,
                      subcycles=1)
    assert short.model.variants[0].start[4] * short.model.step_s == pytest.approx(
        SETTLE_STEP_MAX_S)
    assert short.settling[1] == 1.0


def test_the_drops_occupant_steps_once_per_sample_on_its_structures_two_steps():
    # the drop subcycles its 1-D structure (ground, subfloor columns) twice per step of the
    # occupant and seat (planar elements and the 1-D elements on a planar body)
    scenario = load_scenario("drop-3m05-articulated")
    assert (scenario.get("record.substeps"), scenario.get("record.subcycles")) == (2, 2)
    topology = integrate(scenario.with_overrides(["record.duration_s=0.001"])).model.topology
    subcycled = dict(zip(topology.element_names, topology.line_subcycled.tolist(), strict=True))
    assert subcycled == {"ground": 1, "column_fl": 1, "column_fr": 1, "column_rl": 1,
                         "column_rr": 1, "seat_ea": 0, "seat_pan": 0, "buttock": 0}
    # the occupant at one step per sample is within the issue's bounds of 8 substeps' (as every
    # element at one step per sample is, but for the structure: the test above), the carriage
    # at two steps per sample
    fine = integrate(scenario, substeps=8)
    misses = _step_misses(scenario, 2, fine=fine)
    assert max(misses.values()) < 0.5, misses
    every_step = _step_misses(scenario, 2, 1, fine=fine)
    assert misses["carriage_az"] == pytest.approx(every_step["carriage_az"], abs=0.02)


@pytest.mark.parametrize("name", ["drop-3m05", "vdt-10g", "honeycomb-block-drop"])
def test_subcycles_leave_a_rig_without_planar_bodies_bit_identical(name):
    # every element of a 1-D rig steps at every step whatever record.subcycles says
    scenario = load_scenario(name)
    one, two = integrate(scenario), integrate(scenario, subcycles=2)
    assert np.array_equal(one.sensors, two.sensors)
    assert np.array_equal(one.energy, two.energy)


def test_subcycles_that_do_not_divide_the_substeps_are_refused():
    with pytest.raises(ScenarioError, match=r"record.subcycles \(3\) must divide "
                                            r"record.substeps \(2\)"):
        load_scenario("drop-3m05-articulated", ["record.subcycles=3"])
    with pytest.raises(ValueError, match="must divide"):
        integrate(load_scenario("drop-3m05-articulated"), substeps=1)


def test_a_release_inside_the_record_holds_whole_planar_steps_and_keeps_the_balance():
    # a drop of 2 mm (a 20 ms fall) released inside the 50 ms pretrigger: held still until a
    # step, chosen half a step past a subcycled step's boundary, so the hold differs by one
    # step with subcycles 1 and 2
    base = load_scenario("drop-3m05-articulated")
    step = 1.0 / (base.get("record.fs_hz") * base.get("record.substeps"))
    fall = base.get("record.pretrigger_s") - 744.5 * step
    height = 0.5 * G0 * fall * fall
    holds = {}
    for cycles in (1, 2):
        model = assemble(load_scenario("drop-3m05-articulated", [
            f"base.height_m={height!r}", "record.duration_s=0.002", f"record.subcycles={cycles}"]))
        holds[cycles] = model.variants[0].start[3]
        assert holds[cycles] % cycles == 0
        raw = run_model(model)[0]
        # the held dummy sits where its settling left it: the balance has no jump at the
        # release (the held samples had dropped the settling's offsets: 16 % of the energy)
        assert raw.divergence == ""
        assert np.abs(raw.energy_history.energy_error).max() < 1e-3
        # time zero, first contact, still falls on a step, at the fall's speed
        topology = model.topology
        carriage = topology.body_dof[topology.body_names.index("carriage")]
        at_zero = round(-raw.t0 * raw.fs)
        assert raw.velocity[at_zero, carriage] == pytest.approx(-math.sqrt(2 * G0 * height),
                                                                rel=1e-12)
    assert holds == {1: 745, 2: 746}
