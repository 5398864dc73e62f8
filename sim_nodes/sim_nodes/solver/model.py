"""Lumped-parameter model of the drop rig: assembly from a scenario and the time-stepping kernel.

Bodies move vertically only (rig z up); the floor also pitches (small angles: a floor point at
``x`` metres ahead of the floor's centre of mass moves by ``u_floor + x·θ``).  Displacements
``u`` are measured from the configuration at first ground contact with every element unloaded,
so gravitational potential energy is ``Σ m g u`` and equals ``M g h`` at release.

Load paths from the floor: seat EA → bucket → pan → cushion → buttock flesh → pelvis → lumbar
spine → upper torso → neck → head; the legs stand on the floor and hang from the pelvis at the
hip; the shoulder straps of the 4-point belt run from the bucket (anchors behind the backrest)
to the upper torso, so part of its deceleration bypasses the lumbar load cell.

Integrator: kick-drift-kick leapfrog at ``1 / (fs · substeps)``.  It is exact for the free fall
(first contact falls exactly on t = 0), second order for the elastic forces, and with element
work accumulated by the trapezoid rule the discrete energy balance telescopes to a bounded
O(h²) residual.  Velocity-dependent forces (dampers, crush rate) use the mid-step velocity.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from msgs_py.catalogue import G0
from sim_nodes.solver import elements as el
from sim_nodes.solver.scenario import Scenario

# degrees of freedom
CARRIAGE, FLOOR, PITCH, BUCKET, PAN, FLESH, PELVIS, TORSO, HEAD, LEGS = range(10)
N_DOF = 10
TRANSLATIONAL = np.array([d for d in range(N_DOF) if d != PITCH])

# elements
(GROUND, COLUMN_FL, COLUMN_FR, COLUMN_RL, COLUMN_RR, SEAT_EA, SEAT_PAN, CUSHION, BUTTOCK,
 LUMBAR, NECK, HIP, FEET, SHOULDER_BELT) = range(14)
N_ELEMENT = 14
COLUMNS = (COLUMN_FL, COLUMN_FR, COLUMN_RL, COLUMN_RR)
CRUSH_ELEMENTS = (COLUMN_FL, COLUMN_FR, COLUMN_RL, COLUMN_RR, SEAT_EA)  # rows of ModelArrays.crush

ELEMENT_FAMILY = {
    GROUND: "ground", COLUMN_FL: "subfloor", COLUMN_FR: "subfloor", COLUMN_RL: "subfloor",
    COLUMN_RR: "subfloor", SEAT_EA: "seat_ea", SEAT_PAN: "seat_pan", CUSHION: "cushion",
    BUTTOCK: "atd", LUMBAR: "atd", NECK: "atd", HIP: "atd", FEET: "atd",
    SHOULDER_BELT: "restraint",
}


@dataclass(frozen=True)
class ModelArrays:
    """Everything the kernel needs, as contiguous arrays (built by :func:`assemble`)."""

    mass: np.ndarray  # (N_DOF,) kg, or kg m² for the pitch
    lever: np.ndarray  # floor-point positions ahead of the floor's CG, m: front, rear, seat, feet
    linear: np.ndarray  # (N_ELEMENT, 2): stiffness, damping of contact/spring elements
    crush: np.ndarray  # (len(CRUSH_ELEMENTS), CRUSH_NPARAM), rows in CRUSH_ELEMENTS order
    qlv: np.ndarray  # (QLV_NPARAM,)
    prony_weights: np.ndarray
    prony_taus: np.ndarray
    gravity: float
    step_s: float
    substeps: int
    n_samples: int
    hold_steps: int  # steps held before release (only when the fall is shorter than the pretrigger)
    start_u: float  # common displacement of every body once integration starts, m
    start_v: float  # common velocity then, m/s
    height_m: float  # drop height (the held position)
    belt_slack_m: float  # torso travel down the backrest before the shoulder belts pull


def _crush_from(section: dict, onset_m: float, scale: float = 1.0) -> np.ndarray:
    return el.crush_params(section["stiffness_npm"], section["peak_n"], section["plateau_n"],
                           section["peak_decay_m"], section["rate_factor"],
                           section["rate_speed_mps"], onset_m,
                           section["densification_stiffness_npm"], scale,
                           section["plateau_rise_n"] / onset_m)


def impact_speed(height_m: float, gravity: float = G0) -> float:
    """Free-fall speed after ``height_m``, m/s (v = √(2 g h))."""
    return math.sqrt(2.0 * gravity * height_m)


def assemble(scenario: Scenario, substeps: int | None = None) -> ModelArrays:
    """Kernel arrays of a scenario; ``substeps`` overrides ``record.substeps`` (convergence)."""
    p = scenario.to_dict()
    gravity = G0
    atd, seat, floor, sub = p["atd"], p["seat"], p["floor"], p["subfloor"]
    pelvis_kg = atd["mass_kg"] - atd["upper_torso_kg"] - atd["head_kg"] - atd["legs_kg"] \
        - atd["buttock_flesh_kg"]
    mass = np.empty(N_DOF)
    mass[CARRIAGE] = p["carriage"]["mass_kg"]
    mass[FLOOR] = floor["mass_kg"]
    mass[PITCH] = floor["pitch_inertia_kgm2"]
    mass[BUCKET] = seat["bucket_mass_kg"]
    mass[PAN] = seat["pan_mass_kg"]
    mass[FLESH] = atd["buttock_flesh_kg"]
    mass[PELVIS] = pelvis_kg
    mass[TORSO] = atd["upper_torso_kg"]
    mass[HEAD] = atd["head_kg"]
    mass[LEGS] = atd["legs_kg"]

    sx = floor["seat_x_m"]
    lever = np.array([sub["front_x_m"], sub["rear_x_m"], sx, floor["feet_x_m"]])
    linear = np.zeros((N_ELEMENT, 2))
    for e, section in ((GROUND, p["ground"]), (SEAT_PAN, seat["pan"]), (BUTTOCK, atd["buttock"]),
                       (LUMBAR, atd["lumbar"]), (NECK, atd["neck"]), (HIP, atd["hip"]),
                       (FEET, atd["feet"]), (SHOULDER_BELT, seat["shoulder_belt"])):
        linear[e] = section["stiffness_npm"], section["damping_nspm"]

    columns = sub["columns"]
    column_onset = columns["densification_fraction"] * columns["height_m"]
    scales = sub["force_scale"]
    crush = np.stack([
        _crush_from(columns, column_onset, scales["fl"]),
        _crush_from(columns, column_onset, scales["fr"]),
        _crush_from(columns, column_onset, scales["rl"]),
        _crush_from(columns, column_onset, scales["rr"]),
        _crush_from(seat["ea"], seat["ea"]["stroke_m"]),
    ])

    cushion = p["cushion"]
    elastic = cushion["elastic"]
    qlv = el.qlv_params(elastic["exponential_a_n"], elastic["exponential_b_per_m"],
                        cushion["thickness_m"], elastic["densification_n"],
                        elastic["strain_cap"], cushion["prony"]["g_inf"],
                        tuple(elastic["polynomial_coefficients"]))

    record = p["record"]
    n_sub = int(substeps if substeps is not None else record["substeps"])
    fs = record["fs_hz"]
    step = 1.0 / (fs * n_sub)
    n_samples = int(round((record["pretrigger_s"] + record["duration_s"]) * fs)) + 1
    height = p["drop"]["height_m"]
    pretrigger = round(record["pretrigger_s"] * fs) / fs
    fall_time = math.sqrt(2.0 * height / gravity)
    if fall_time >= pretrigger:
        hold_steps = 0
        start_u = impact_speed(height, gravity) * pretrigger - 0.5 * gravity * pretrigger ** 2
        start_v = -(impact_speed(height, gravity) - gravity * pretrigger)
    else:
        # released inside the record: held still until the first step after release, started
        # there on the analytic fall so that first contact still falls exactly on t = 0
        hold_steps = int(math.ceil((pretrigger - fall_time) / step))
        since_release = hold_steps * step - (pretrigger - fall_time)
        start_u = height - 0.5 * gravity * since_release ** 2
        start_v = -gravity * since_release
    return ModelArrays(mass, lever, linear, crush, qlv,
                       np.array(cushion["prony"]["weights"], dtype=np.float64),
                       np.array(cushion["prony"]["tau_s"], dtype=np.float64),
                       gravity, step, n_sub, n_samples, hold_steps, start_u, start_v, height,
                       seat["shoulder_belt"]["slack_m"])


@njit(cache=True)
def run_kernel(mass: np.ndarray, lever: np.ndarray, linear: np.ndarray, crush: np.ndarray,
               qlv: np.ndarray, weights: np.ndarray, taus: np.ndarray, gravity: float, h: float,
               substeps: int, n_samples: int, hold_steps: int, start_u: float, start_v: float,
               held_u: float, belt_slack: float):
    """Integrate the model; returns per-sample arrays (see :class:`RawResult`).

    The kinematics are written out element by element (rather than through a generic
    connectivity table) so the whole state stays in registers: this is the hot loop.
    """
    xf, xr, xs, xk = lever[0], lever[1], lever[2], lever[3]
    inv = 1.0 / mass
    k_g, c_g = linear[GROUND, 0], linear[GROUND, 1]
    k_pan, c_pan = linear[SEAT_PAN, 0], linear[SEAT_PAN, 1]
    k_bt, c_bt = linear[BUTTOCK, 0], linear[BUTTOCK, 1]
    k_lu, c_lu = linear[LUMBAR, 0], linear[LUMBAR, 1]
    k_nk, c_nk = linear[NECK, 0], linear[NECK, 1]
    k_hp, c_hp = linear[HIP, 0], linear[HIP, 1]
    k_ft, c_ft = linear[FEET, 0], linear[FEET, 1]
    k_sb, c_sb = linear[SHOULDER_BELT, 0], linear[SHOULDER_BELT, 1]
    p_fl, p_fr, p_rl, p_rr, p_ea = crush[0], crush[1], crush[2], crush[3], crush[4]
    decay, ramp = el.prony_coefficients(weights, taus, h)
    history = np.zeros(taus.size)

    u = np.full(N_DOF, start_u)
    v = np.full(N_DOF, start_v)
    u[PITCH] = 0.0
    v[PITCH] = 0.0
    a = np.zeros(N_DOF)
    for i in range(N_DOF):
        a[i] = -gravity
    a[PITCH] = 0.0
    d = np.zeros(N_ELEMENT)
    f = np.zeros(N_ELEMENT)
    work = np.zeros(N_ELEMENT)
    s_fl = s_fr = s_rl = s_rr = s_ea = 0.0
    fe = 0.0
    hv = np.empty(N_DOF)
    d_old = np.empty(N_ELEMENT)
    f_old = np.empty(N_ELEMENT)
    stored = np.empty(N_ELEMENT)

    out_u = np.empty((n_samples, N_DOF))
    out_v = np.empty((n_samples, N_DOF))
    out_a = np.empty((n_samples, N_DOF))
    out_delta = np.empty((n_samples, N_ELEMENT))
    out_force = np.empty((n_samples, N_ELEMENT))
    out_work = np.empty((n_samples, N_ELEMENT))
    out_stored = np.empty((n_samples, N_ELEMENT))
    out_plastic = np.empty((n_samples, len(CRUSH_ELEMENTS)))
    step = 0
    for s in range(n_samples):
        if s > 0:
            for _ in range(substeps):
                step += 1
                if step <= hold_steps:
                    continue
                for i in range(N_DOF):
                    hv[i] = v[i] + 0.5 * h * a[i]
                    u[i] += h * hv[i]
                for e in range(N_ELEMENT):
                    d_old[e] = d[e]
                    f_old[e] = f[e]
                floor_f = u[FLOOR] + xf * u[PITCH]
                floor_r = u[FLOOR] + xr * u[PITCH]
                floor_s = u[FLOOR] + xs * u[PITCH]
                floor_k = u[FLOOR] + xk * u[PITCH]
                rate_f = hv[CARRIAGE] - hv[FLOOR] - xf * hv[PITCH]
                rate_r = hv[CARRIAGE] - hv[FLOOR] - xr * hv[PITCH]

                d[GROUND] = -u[CARRIAGE]
                f[GROUND] = el.contact_force(d[GROUND], -hv[CARRIAGE], k_g, c_g)
                d[COLUMN_FL] = u[CARRIAGE] - floor_f
                f[COLUMN_FL], s_fl = el.crush_force(d[COLUMN_FL], rate_f, s_fl, p_fl)
                d[COLUMN_FR] = d[COLUMN_FL]
                f[COLUMN_FR], s_fr = el.crush_force(d[COLUMN_FR], rate_f, s_fr, p_fr)
                d[COLUMN_RL] = u[CARRIAGE] - floor_r
                f[COLUMN_RL], s_rl = el.crush_force(d[COLUMN_RL], rate_r, s_rl, p_rl)
                d[COLUMN_RR] = d[COLUMN_RL]
                f[COLUMN_RR], s_rr = el.crush_force(d[COLUMN_RR], rate_r, s_rr, p_rr)
                d[SEAT_EA] = floor_s - u[BUCKET]
                f[SEAT_EA], s_ea = el.crush_force(
                    d[SEAT_EA], hv[FLOOR] + xs * hv[PITCH] - hv[BUCKET], s_ea, p_ea)
                d[SEAT_PAN] = u[BUCKET] - u[PAN]
                f[SEAT_PAN] = el.spring_damper_force(d[SEAT_PAN], hv[BUCKET] - hv[PAN],
                                                     k_pan, c_pan)
                d[CUSHION] = u[PAN] - u[FLESH]
                f[CUSHION], fe = el.qlv_step(d[CUSHION], fe, history, qlv, weights, decay, ramp)
                d[BUTTOCK] = u[FLESH] - u[PELVIS]
                f[BUTTOCK] = el.spring_damper_force(d[BUTTOCK], hv[FLESH] - hv[PELVIS],
                                                    k_bt, c_bt)
                d[LUMBAR] = u[PELVIS] - u[TORSO]
                f[LUMBAR] = el.spring_damper_force(d[LUMBAR], hv[PELVIS] - hv[TORSO], k_lu, c_lu)
                d[NECK] = u[TORSO] - u[HEAD]
                f[NECK] = el.spring_damper_force(d[NECK], hv[TORSO] - hv[HEAD], k_nk, c_nk)
                d[HIP] = u[LEGS] - u[PELVIS]
                f[HIP] = el.spring_damper_force(d[HIP], hv[LEGS] - hv[PELVIS], k_hp, c_hp)
                d[FEET] = floor_k - u[LEGS]
                f[FEET] = el.contact_force(d[FEET], hv[FLOOR] + xk * hv[PITCH] - hv[LEGS],
                                           k_ft, c_ft)
                # belt stretch (+ as the torso slides down the backrest): the shoulder straps
                # run back over the shoulders to anchors behind the backrest, so they only pull
                # the torso up, once the slack is taken up
                d[SHOULDER_BELT] = u[BUCKET] - u[TORSO]
                f[SHOULDER_BELT] = el.contact_force(d[SHOULDER_BELT] - belt_slack,
                                                    hv[BUCKET] - hv[TORSO], k_sb, c_sb)

                front = f[COLUMN_FL] + f[COLUMN_FR]
                rear = f[COLUMN_RL] + f[COLUMN_RR]
                a[CARRIAGE] = (f[GROUND] - front - rear) * inv[CARRIAGE] - gravity
                a[FLOOR] = (front + rear - f[SEAT_EA] - f[FEET]) * inv[FLOOR] - gravity
                a[PITCH] = (xf * front + xr * rear - xs * f[SEAT_EA] - xk * f[FEET]) * inv[PITCH]
                a[BUCKET] = (f[SEAT_EA] - f[SEAT_PAN] - f[SHOULDER_BELT]) * inv[BUCKET] - gravity
                a[PAN] = (f[SEAT_PAN] - f[CUSHION]) * inv[PAN] - gravity
                a[FLESH] = (f[CUSHION] - f[BUTTOCK]) * inv[FLESH] - gravity
                a[PELVIS] = (f[BUTTOCK] + f[HIP] - f[LUMBAR]) * inv[PELVIS] - gravity
                a[TORSO] = (f[LUMBAR] + f[SHOULDER_BELT] - f[NECK]) * inv[TORSO] - gravity
                a[HEAD] = f[NECK] * inv[HEAD] - gravity
                a[LEGS] = (f[FEET] - f[HIP]) * inv[LEGS] - gravity
                for i in range(N_DOF):
                    v[i] = hv[i] + 0.5 * h * a[i]
                for e in range(N_ELEMENT):
                    work[e] += 0.5 * (f[e] + f_old[e]) * (d[e] - d_old[e])
        held = step < hold_steps
        plastic = (s_fl, s_fr, s_rl, s_rr, s_ea)
        for e in range(N_ELEMENT):
            stored[e] = 0.5 * linear[e, 0] * d[e] * d[e]
        stored[GROUND] = stored[GROUND] if d[GROUND] > 0.0 else 0.0
        stored[FEET] = stored[FEET] if d[FEET] > 0.0 else 0.0
        belt_stretch = d[SHOULDER_BELT] - belt_slack
        stored[SHOULDER_BELT] = 0.5 * k_sb * belt_stretch * belt_stretch if belt_stretch > 0.0 \
            else 0.0
        for row in range(len(CRUSH_ELEMENTS)):
            e = CRUSH_ELEMENTS[row]
            stored[e] = el.crush_stored_energy(f[e], crush[row])
            out_plastic[s, row] = plastic[row]
        # the cushion's recoverable energy: its long-time elastic law G∞·Fe
        stored[CUSHION] = qlv[el.QLV_G_INF] * el.qlv_elastic_energy(d[CUSHION], qlv)
        for i in range(N_DOF):
            # a body still held before release does not move (its accelerometer reads 1 g)
            out_u[s, i] = (0.0 if i == PITCH else held_u) if held else u[i]
            out_v[s, i] = 0.0 if held else v[i]
            out_a[s, i] = 0.0 if held else a[i]
        for e in range(N_ELEMENT):
            out_delta[s, e] = d[e]
            out_force[s, e] = f[e]
            out_work[s, e] = work[e]
            out_stored[s, e] = stored[e]
    return out_u, out_v, out_a, out_delta, out_force, out_work, out_stored, out_plastic


@dataclass(frozen=True)
class RawResult:
    """Per-sample model state: rows are samples at ``t0 + k/fs``.

    ``acceleration`` is the kinematic acceleration (m/s², rad/s² for the pitch);
    ``work`` the work done on each element since the start, ``stored`` its recoverable energy.
    """

    t0: float
    fs: float
    displacement: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    delta: np.ndarray
    force: np.ndarray
    work: np.ndarray
    stored: np.ndarray
    plastic: np.ndarray
    model: ModelArrays


def integrate(scenario: Scenario, substeps: int | None = None) -> RawResult:
    """Run the model of ``scenario`` over its record window (no DAQ, no summary)."""
    m = assemble(scenario, substeps)
    outputs = run_kernel(m.mass, m.lever, m.linear, m.crush, m.qlv, m.prony_weights,
                         m.prony_taus, m.gravity, m.step_s, m.substeps, m.n_samples,
                         m.hold_steps, m.start_u, m.start_v, m.height_m, m.belt_slack_m)
    fs = scenario.get("record.fs_hz")
    t0 = -round(scenario.get("record.pretrigger_s") * fs) / fs
    return RawResult(t0, fs, *outputs, m)
