"""Element laws of the lumped impact model, as numba kernels plus thin wrappers.

Conventions shared by every law: the deformation ``delta`` is the shortening of the element in
metres (+ compression), ``delta_dot`` its rate (m/s, + while shortening) and the returned force is
in newtons, + compression.  Each law is a pure function of its inputs and its explicit state, so
the same code runs inside the full-model kernel and in the single-DOF runner used by the tests.

Parameter vectors (float64 arrays) are laid out by the ``CRUSH_*`` and ``QLV_*`` indices below;
build them with :func:`crush_params` and :func:`qlv_params` rather than by hand.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

# --- crushable element (honeycomb column, stroking seat energy absorber) -----------------------
CRUSH_STIFFNESS = 0  # elastic loading/unloading stiffness, N/m
CRUSH_PEAK = 1  # static initiation peak, N
CRUSH_PLATEAU = 2  # static crush plateau, N
CRUSH_PEAK_DECAY = 3  # plastic set over which the initiation peak falls to the plateau, m
CRUSH_RATE_FACTOR = 4  # dynamic/static force ratio at high crush speed (honeycomb practice: ~1.1)
CRUSH_RATE_SPEED = 5  # crush speed at which half of the rate effect is reached, m/s
CRUSH_DENSIFICATION_ONSET = 6  # plastic set at which densification / bottoming starts, m
CRUSH_DENSIFICATION_STIFFNESS = 7  # tangent stiffness of the yield force past the onset, N/m
CRUSH_FORCE_SCALE = 8  # per-specimen scatter factor on peak and plateau
CRUSH_PLATEAU_SLOPE = 9  # slight rise of the static plateau with plastic set, N/m
CRUSH_TENSION = 10  # static yield force pulling (0: pushes only, as a honeycomb column), N
CRUSH_NPARAM = 11

# --- QLV foam cushion ---------------------------------------------------------------------------
QLV_EXP_A = 0  # elastic law A (e^(B δ) − 1), N
QLV_EXP_B = 1  # 1/m
QLV_THICKNESS = 2  # uncompressed foam thickness, m
QLV_DENSIFICATION = 3  # coefficient D of the densification term D ε³/(1 − ε), N
QLV_STRAIN_CAP = 4  # strain beyond which the elastic law continues linearly (keeps it finite)
QLV_G_INF = 5  # long-time relaxation modulus fraction G∞
QLV_POLY_1 = 6  # polynomial elastic law c1 δ + c2 δ² + c3 δ³: c1 in N/m
QLV_POLY_2 = 7  # c2, N/m²
QLV_POLY_3 = 8  # c3, N/m³
QLV_BOTTOMING = 9  # stiffness of the compacted foam past the strain cap (solid thickness), N/m
QLV_NPARAM = 10


def crush_params(stiffness_npm: float, peak_n: float, plateau_n: float, peak_decay_m: float,
                 rate_factor: float, rate_speed_mps: float, densification_onset_m: float,
                 densification_stiffness_npm: float, force_scale: float = 1.0,
                 plateau_slope_npm: float = 0.0, tension_n: float = 0.0) -> np.ndarray:
    """Parameter vector of a crushable element (see the ``CRUSH_*`` indices)."""
    p = np.empty(CRUSH_NPARAM)
    p[CRUSH_TENSION] = tension_n
    p[CRUSH_PLATEAU_SLOPE] = plateau_slope_npm
    p[CRUSH_STIFFNESS] = stiffness_npm
    p[CRUSH_PEAK] = peak_n
    p[CRUSH_PLATEAU] = plateau_n
    p[CRUSH_PEAK_DECAY] = peak_decay_m
    p[CRUSH_RATE_FACTOR] = rate_factor
    p[CRUSH_RATE_SPEED] = rate_speed_mps
    p[CRUSH_DENSIFICATION_ONSET] = densification_onset_m
    p[CRUSH_DENSIFICATION_STIFFNESS] = densification_stiffness_npm
    p[CRUSH_FORCE_SCALE] = force_scale
    return p


def qlv_params(a_n: float, b_per_m: float, thickness_m: float, densification_n: float,
               strain_cap: float, g_inf: float,
               polynomial: tuple[float, float, float] = (0.0, 0.0, 0.0),
               bottoming_npm: float = 0.0) -> np.ndarray:
    """Parameter vector of the QLV cushion's elastic law and G∞ (see the ``QLV_*`` indices).

    The elastic law is the sum of the exponential and the polynomial terms, so either family
    is obtained by zeroing the other.
    """
    p = np.empty(QLV_NPARAM)
    p[QLV_POLY_1], p[QLV_POLY_2], p[QLV_POLY_3] = polynomial
    p[QLV_EXP_A] = a_n
    p[QLV_EXP_B] = b_per_m
    p[QLV_THICKNESS] = thickness_m
    p[QLV_DENSIFICATION] = densification_n
    p[QLV_STRAIN_CAP] = strain_cap
    p[QLV_G_INF] = g_inf
    p[QLV_BOTTOMING] = bottoming_npm
    return p


@njit(cache=True, error_model="numpy", inline="always")
def crush_rate_factor(crush_speed: float, p: np.ndarray, o: int = 0) -> float:
    """Dynamic/static force ratio: 1 at rest, rising to ``rate_factor`` as the speed grows.

    1 + (r − 1)·v/(v + v_ref): half of the effect at v_ref, strong from static to low speed
    and weak above, the trend of the component tests.
    """
    speed = crush_speed if crush_speed > 0.0 else 0.0
    return 1.0 + (p[o + CRUSH_RATE_FACTOR] - 1.0) * speed / (speed + p[o + CRUSH_RATE_SPEED])


@njit(cache=True, error_model="numpy", inline="always")
def crush_yield_force(plastic_set: float, crush_speed: float, p: np.ndarray, o: int = 0) -> float:
    """Force at which the element crushes further, N.

    Initiation peak falling linearly to a slightly rising plateau over ``peak_decay`` of plastic
    set, times the rate factor, plus a linear densification/bottoming term once the set passes
    the onset.
    """
    onset = p[o + CRUSH_DENSIFICATION_ONSET]
    static = p[o + CRUSH_PLATEAU] + p[o + CRUSH_PLATEAU_SLOPE] * (plastic_set if plastic_set < onset
                                                          else onset)
    if plastic_set < p[o + CRUSH_PEAK_DECAY]:
        static += (p[o + CRUSH_PEAK] - p[o + CRUSH_PLATEAU]) * (1.0 - plastic_set / p[o + CRUSH_PEAK_DECAY])
    force = p[o + CRUSH_FORCE_SCALE] * static * crush_rate_factor(crush_speed, p, o)
    if plastic_set > onset:
        force += p[o + CRUSH_DENSIFICATION_STIFFNESS] * (plastic_set - onset)
    return force


@njit(cache=True, error_model="numpy", inline="always")
def crush_yield_slope(plastic_set: float, crush_speed: float, p: np.ndarray, o: int = 0) -> float:
    """d(yield force)/d(plastic set) at fixed speed, N/m (used by the return mapping)."""
    static_slope = p[o + CRUSH_PLATEAU_SLOPE] if plastic_set < p[o + CRUSH_DENSIFICATION_ONSET] else 0.0
    if plastic_set < p[o + CRUSH_PEAK_DECAY]:
        static_slope -= (p[o + CRUSH_PEAK] - p[o + CRUSH_PLATEAU]) / p[o + CRUSH_PEAK_DECAY]
    slope = p[o + CRUSH_FORCE_SCALE] * crush_rate_factor(crush_speed, p, o) * static_slope
    if plastic_set >= p[o + CRUSH_DENSIFICATION_ONSET]:
        slope += p[o + CRUSH_DENSIFICATION_STIFFNESS]
    return slope


@njit(cache=True, error_model="numpy", inline="always")
def crush_force(delta: float, delta_dot: float, plastic_set: float,
                p: np.ndarray, o: int = 0) -> tuple[float, float]:
    """Elastic-plastic crush law with a one-sided contact: returns (force, new plastic set).

    Elastic with stiffness k on ``delta − plastic_set``; when the elastic trial force exceeds the
    yield force the plastic set grows until ``k (delta − set) = yield(set)``, solved exactly on the
    piecewise-linear yield curve (peak drop, plateau, densification) at the current crush speed.
    Unloading is elastic and keeps the set. Stretched (delta below its set), an element with no
    tension yield (``CRUSH_TENSION`` 0: a honeycomb column) carries no load; one with a tension
    yield (an absorber built as an elastic-perfectly-plastic beam) pulls elastically on the same
    stiffness up to that yield (times the force scale) and then yields, its set drawn back.
    """
    k = p[o + CRUSH_STIFFNESS]
    trial = k * (delta - plastic_set)
    if trial <= 0.0:
        pull = p[o + CRUSH_TENSION] * p[o + CRUSH_FORCE_SCALE]
        if pull <= 0.0:
            return 0.0, plastic_set
        if trial >= -pull:
            return trial, plastic_set
        return -pull, delta + pull / k
    if trial <= p[o + CRUSH_FORCE_SCALE] * p[o + CRUSH_PLATEAU]:
        return trial, plastic_set  # below the lowest possible yield force
    new_set = plastic_set
    for _ in range(3):  # at most one pass per segment of the yield curve
        excess = k * (delta - new_set) - crush_yield_force(new_set, delta_dot, p, o)
        if excess <= 0.0:
            break
        step = excess / (k + crush_yield_slope(new_set, delta_dot, p, o))
        if new_set < p[o + CRUSH_PEAK_DECAY]:
            segment_end = p[o + CRUSH_PEAK_DECAY]
        elif new_set < p[o + CRUSH_DENSIFICATION_ONSET]:
            segment_end = p[o + CRUSH_DENSIFICATION_ONSET]
        else:
            segment_end = math.inf
        if new_set + step <= segment_end:
            new_set += step
            break
        new_set = segment_end
    return k * (delta - new_set), new_set


@njit(cache=True, error_model="numpy")
def crush_stored_energy(force: float, p: np.ndarray, o: int = 0) -> float:
    """Recoverable elastic energy of a crush element carrying ``force``, J."""
    return 0.5 * force * force / p[o + CRUSH_STIFFNESS]


@njit(cache=True, error_model="numpy", inline="always")
def contact_force(delta: float, delta_dot: float, stiffness: float, damping: float) -> float:
    """Compression-only spring-damper (ground, feet): never pulls, N."""
    if delta <= 0.0:
        return 0.0
    force = stiffness * delta + damping * delta_dot
    return force if force > 0.0 else 0.0


@njit(cache=True, error_model="numpy")
def spring_damper_force(delta: float, delta_dot: float, stiffness: float, damping: float) -> float:
    """Linear two-sided spring-damper (lumbar, neck, hip, pan, buttock tissue), N."""
    return stiffness * delta + damping * delta_dot


@njit(cache=True, error_model="numpy", inline="always")
def qlv_elastic_force(delta: float, p: np.ndarray, o: int = 0) -> float:
    """Instantaneous elastic response Fe(δ) of the foam, N; Fe(δ ≤ 0) = 0.

    A (e^(Bδ) − 1) + c1 δ + c2 δ² + c3 δ³, plus D ε³/(1 − ε) with ε = δ/thickness for
    densification; past the strain cap the law continues along its tangent so an overshooting
    explicit step stays finite; the compacted foam adds ``bottoming`` stiffness there, so the
    cushion stops at its solid thickness.
    """
    if delta <= 0.0:
        return 0.0
    thickness = p[o + QLV_THICKNESS]
    cap = p[o + QLV_STRAIN_CAP] * thickness
    d = delta if delta < cap else cap
    eps = d / thickness
    force = p[o + QLV_EXP_A] * (math.exp(p[o + QLV_EXP_B] * d) - 1.0) \
        + d * (p[o + QLV_POLY_1] + d * (p[o + QLV_POLY_2] + d * p[o + QLV_POLY_3])) \
        + p[o + QLV_DENSIFICATION] * eps * eps * eps / (1.0 - eps)
    if delta > cap:
        slope = p[o + QLV_EXP_A] * p[o + QLV_EXP_B] * math.exp(p[o + QLV_EXP_B] * d) \
            + p[o + QLV_POLY_1] + d * (2.0 * p[o + QLV_POLY_2] + 3.0 * d * p[o + QLV_POLY_3]) \
            + p[o + QLV_DENSIFICATION] / thickness * eps * eps * (3.0 - 2.0 * eps) \
            / ((1.0 - eps) * (1.0 - eps))
        force += (slope + p[o + QLV_BOTTOMING]) * (delta - cap)
    return force


@njit(cache=True, error_model="numpy")
def _qlv_energy_below_cap(d: float, p: np.ndarray, o: int = 0) -> float:
    a = p[o + QLV_EXP_A]
    b = p[o + QLV_EXP_B]
    thickness = p[o + QLV_THICKNESS]
    exponential = a * (math.expm1(b * d) / b - d) if b > 0.0 else 0.0
    polynomial = d * d * (p[o + QLV_POLY_1] / 2.0 + d * (p[o + QLV_POLY_2] / 3.0 + d * p[o + QLV_POLY_3] / 4.0))
    eps = d / thickness
    densification = p[o + QLV_DENSIFICATION] * thickness \
        * (-math.log1p(-eps) - eps - eps * eps / 2.0 - eps * eps * eps / 3.0)
    return exponential + polynomial + densification


@njit(cache=True, error_model="numpy")
def qlv_elastic_energy(delta: float, p: np.ndarray, o: int = 0) -> float:
    """Ψ(δ) = ∫0^δ Fe ds in closed form, J (energy bookkeeping)."""
    if delta <= 0.0:
        return 0.0
    cap = p[o + QLV_STRAIN_CAP] * p[o + QLV_THICKNESS]
    if delta <= cap:
        return _qlv_energy_below_cap(delta, p, o)
    f_cap = qlv_elastic_force(cap, p, o)
    f_delta = qlv_elastic_force(delta, p, o)  # linear past the cap: the trapezoid is exact
    return _qlv_energy_below_cap(cap, p, o) + 0.5 * (f_cap + f_delta) * (delta - cap)


# --- the Prony recursion: the one QLV memory of the solver, the kernel and the design tools ---
# A QLV row continues the elastic law's parameters (``qlv_params``) with the contact's gap and
# its Prony series; the recursion's state is [previous Fe, H_1..H_MAX_PRONY] and its step-size
# dependent coefficients [decay_1..decay_MAX_PRONY, ramp_1..ramp_MAX_PRONY].
MAX_PRONY = 3
QLV_GAP = QLV_NPARAM  # free gap before the foam is touched, m
QLV_N_TERMS = QLV_GAP + 1
QLV_WEIGHTS = QLV_N_TERMS + 1  # Prony weights Gi
QLV_TAUS = QLV_WEIGHTS + MAX_PRONY  # time constants τi, s
QLV_ROW = QLV_TAUS + MAX_PRONY
QLV_N_STATE = 1 + MAX_PRONY
QLV_N_COEFFICIENTS = 2 * MAX_PRONY


def qlv_row(elastic: np.ndarray, weights, taus, gap_m: float = 0.0) -> np.ndarray:
    """A QLV row: the elastic law and G∞ of :func:`qlv_params`, the gap and the Prony series."""
    if len(weights) != len(taus) or len(weights) > MAX_PRONY:
        raise ValueError(f"a QLV row takes as many weights as time constants, at most "
                         f"{MAX_PRONY}")
    p = np.zeros(QLV_ROW)
    p[:QLV_NPARAM] = elastic[:QLV_NPARAM]
    p[QLV_GAP] = gap_m
    p[QLV_N_TERMS] = len(weights)
    p[QLV_WEIGHTS:QLV_WEIGHTS + len(weights)] = weights
    p[QLV_TAUS:QLV_TAUS + len(taus)] = taus
    return p


@njit(cache=True, error_model="numpy", inline="always")
def prony_coefficients(h: float, p: np.ndarray, o: int, coefficients: np.ndarray,
                       co: int) -> None:
    """Per-step decay gi = e^(−h/τi) and ramp Si = (1 − gi)/(h/τi) of a QLV row, in place.

    A zero step (the first sample of a record) neither decays nor ramps: gi = Si = 1.
    """
    for i in range(int(p[o + QLV_N_TERMS])):
        x = h / p[o + QLV_TAUS + i]
        if x > 0.0:
            coefficients[co + i] = math.exp(-x)
            coefficients[co + MAX_PRONY + i] = -math.expm1(-x) / x
        else:
            coefficients[co + i] = 1.0
            coefficients[co + MAX_PRONY + i] = 1.0


@njit(cache=True, error_model="numpy", inline="always")
def qlv_relaxed_force(fe: float, p: np.ndarray, o: int, state: np.ndarray, so: int,
                      coefficients: np.ndarray, co: int) -> float:
    """One recursive QLV update (Prony series) from the elastic force ``fe``; changes ``state``.

    ``Hi ← gi Hi + Si ΔFe``, ``F = G∞ Fe + Σ Gi Hi`` (not clipped); exact when Fe is linear in
    time over the step, O(1) per step and term: no convolution integral is evaluated.
    """
    d_fe = fe - state[so]
    state[so] = fe
    force = p[o + QLV_G_INF] * fe
    for i in range(int(p[o + QLV_N_TERMS])):
        state[so + 1 + i] = coefficients[co + i] * state[so + 1 + i] \
            + coefficients[co + MAX_PRONY + i] * d_fe
        force += p[o + QLV_WEIGHTS + i] * state[so + 1 + i]
    return force


@njit(cache=True, error_model="numpy", inline="always")
def qlv_force(delta: float, p: np.ndarray, o: int, state: np.ndarray, so: int,
              coefficients: np.ndarray, co: int) -> float:
    """QLV cushion force at shortening ``delta`` past the row's gap, clipped at zero, N.

    The relaxed force of a fast unloading would turn tensile, which a loose cushion cannot
    transmit.
    """
    force = qlv_relaxed_force(qlv_elastic_force(delta - p[o + QLV_GAP], p, o), p, o, state, so,
                              coefficients, co)
    return force if force > 0.0 else 0.0


@njit(cache=True, error_model="numpy")
def _qlv_memory_kernel(h: np.ndarray, fe: np.ndarray, p: np.ndarray) -> np.ndarray:
    state = np.zeros(QLV_N_STATE)
    coefficients = np.zeros(QLV_N_COEFFICIENTS)
    out = np.empty(fe.size)
    for n in range(fe.size):
        if n == 0 or h[n] != h[n - 1]:
            prony_coefficients(h[n], p, 0, coefficients, 0)
        force = qlv_relaxed_force(fe[n], p, 0, state, 0, coefficients, 0)
        out[n] = force if force > 0.0 else 0.0
    return out


@njit(cache=True, error_model="numpy")
def _elastic_kernel(delta: np.ndarray, p: np.ndarray) -> np.ndarray:
    out = np.empty(delta.size)
    for n in range(delta.size):
        out[n] = qlv_elastic_force(delta[n], p, 0)
    return out


def qlv_elastic_force_array(delta: np.ndarray, params: np.ndarray) -> np.ndarray:
    """:func:`qlv_elastic_force` of every sample of ``delta`` (any shape), N."""
    d = np.ascontiguousarray(delta, dtype=np.float64)
    return _elastic_kernel(d.ravel(), np.ascontiguousarray(params, dtype=np.float64)) \
        .reshape(d.shape)


def qlv_memory_history(steps_s: np.ndarray, fe: np.ndarray, row: np.ndarray) -> np.ndarray:
    """QLV force (clipped at zero) of an elastic-force history ``fe``, N.

    ``steps_s[n]`` is the time step before sample ``n`` (0 for the first sample of a record
    starting relaxed, Fe = 0 before it); ``row`` a :func:`qlv_row`.
    """
    return _qlv_memory_kernel(np.ascontiguousarray(steps_s, dtype=np.float64),
                              np.ascontiguousarray(fe, dtype=np.float64),
                              np.ascontiguousarray(row, dtype=np.float64))


def qlv_force_history(delta: np.ndarray, dt: float, params: np.ndarray, weights: np.ndarray,
                      taus: np.ndarray) -> np.ndarray:
    """Cushion force for a prescribed deflection history sampled every ``dt`` s, N.

    ``delta[0]`` is the deflection after the first step from an unloaded, relaxed start (δ = 0
    before the record).  ``weights`` are the Prony Gi, ``taus`` the τi in s.
    """
    fe = qlv_elastic_force_array(delta, params)
    return qlv_memory_history(np.full(fe.size, float(dt)), fe, qlv_row(params, weights, taus))


# --- single-DOF runner: one mass dropped on one element over a rigid base ----------------------
LAW_CRUSH = 0
LAW_CONTACT = 1
LAW_QLV = 2


@njit(cache=True, error_model="numpy")
def _single_dof_kernel(law: int, params: np.ndarray, mass: float, speed: float, gravity: float,
                       h: float, n_steps: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    state = np.zeros(QLV_N_STATE)
    coefficients = np.zeros(QLV_N_COEFFICIENTS)
    if law == LAW_QLV:
        prony_coefficients(h, params, 0, coefficients, 0)
    plastic_set = 0.0
    delta = 0.0
    rate = speed
    force = 0.0
    deltas = np.empty(n_steps + 1)
    forces = np.empty(n_steps + 1)
    rates = np.empty(n_steps + 1)
    deltas[0] = 0.0
    forces[0] = 0.0
    rates[0] = speed
    for n in range(n_steps):
        # kick-drift-kick leapfrog on the shortening (the mass moves down as δ grows)
        half = rate + 0.5 * h * (gravity - force / mass)
        delta += h * half
        if law == LAW_CRUSH:
            force, plastic_set = crush_force(delta, half, plastic_set, params)
        elif law == LAW_CONTACT:
            force = contact_force(delta, half, params[0], params[1])
        else:
            force = qlv_force(delta, params, 0, state, 0, coefficients, 0)
        rate = half + 0.5 * h * (gravity - force / mass)
        deltas[n + 1] = delta
        forces[n + 1] = force
        rates[n + 1] = rate
    return deltas, forces, rates


def run_single_dof(law: int, params: np.ndarray, mass_kg: float, speed_mps: float,
                   duration_s: float, dt_s: float, gravity_mps2: float = 9.80665,
                   weights: np.ndarray | None = None,
                   taus: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Drop a point mass at ``speed_mps`` (downward) onto one element standing on a rigid base.

    ``law`` is ``LAW_CRUSH`` (``params`` from :func:`crush_params`), ``LAW_CONTACT``
    (``params = [stiffness, damping]``) or ``LAW_QLV`` (``params`` from :func:`qlv_params` with
    ``weights``/``taus`` the Prony series, or a whole :func:`qlv_row`).  Integrated with the
    same leapfrog as the full model.
    Returns (t, shortening δ, element force, shortening rate), t = 0 at first contact.
    """
    n_steps = int(round(duration_s / dt_s))
    params = np.ascontiguousarray(params, dtype=np.float64)
    if law == LAW_QLV and params.size < QLV_ROW:
        weights = np.zeros(0) if weights is None else weights
        params = qlv_row(params, weights, np.ones(len(weights)) if taus is None else taus)
    deltas, forces, rates = _single_dof_kernel(int(law), params, float(mass_kg),
                                               float(speed_mps), float(gravity_mps2),
                                               float(dt_s), n_steps)
    return np.arange(n_steps + 1) * dt_s, deltas, forces, rates
