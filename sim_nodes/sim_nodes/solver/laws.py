"""Element laws of the rig kernel: one registry, one compiled dispatcher.

An element joins two points (body ``from`` below, body ``to`` above, or the base) and carries
one axial force ``f`` (compression +).  Its shortening is ``δ = u_from − u_to`` and its rate
``δ̇ = v_from − v_to``; ``f`` pushes ``from`` down and ``to`` up.  Every law is a compiled
function of the same shape ``(p, δ, δ̇, state, aux) -> f`` with ``p`` its parameter vector (a row
of ``N_PARAM`` floats), ``state`` its history (a row of ``N_STATE`` floats, changed in place) and
``aux`` step-size dependent coefficients; its recoverable energy is ``stored(p, δ, f, state)``.

Adding a law: write its force and stored-energy functions, give it the next id with its YAML
parameters (:class:`Law` in :data:`LAWS`), and add one branch to :func:`law_force` and
:func:`law_stored` (a test checks every registered law is dispatched).  Compile the functions
without numba's runtime (``_nrt=False``) like the others: the kernel evaluates them every step
and sample, and a call compiled with it pays numba's atomic reference counts on the arrays it is
handed (several times the law); without it, LLVM inlines a small law into the kernel and calls a
large one.  Only the dispatch (:func:`law_force`, :func:`law_stored`) and the crush law, which
most rigs evaluate several times a step, are ``inline="always"``: numba's own inlining copies a
function into every call site before type inference, and the kernel's compile time grew much
faster than the number of copies (minutes).  A law allocates nothing (no ``np.empty``, no array
results): the kernel's integration loop runs without numba's runtime (:func:`model._integrate`),
scratch lives in the ``state`` row.
"""
from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np
from numba import njit

from sim_nodes.solver import elements as el
from sim_nodes.solver.kernel_cache import drop_stale_cache

N_PARAM = 20
N_STATE = 5  # [0] plastic set / previous Fe, [1..3] QLV histories
N_AUX = 6  # QLV decay[3], ramp[3]
MAX_PRONY = el.MAX_PRONY
assert el.QLV_N_STATE <= N_STATE and el.QLV_N_COEFFICIENTS <= N_AUX

SPRING_DAMPER, CONTACT, HUNT_CROSSLEY, CRUSH, QLV, BELT, NONLINEAR_SPRING = range(7)
FORCE_DEFLECTION = 7
LOW_DENSITY_FOAM = 8

# QLV parameter rows are elements.qlv_row: the elastic law, the gap, the Prony series
QLV_GAP = el.QLV_GAP
assert el.QLV_ROW <= N_PARAM

# force_deflection parameter rows: stroke, knot count, bottoming stiffness, gap, knot forces
FD_STROKE, FD_KNOTS, FD_BOTTOMING, FD_GAP, FD_FORCES = range(5)
FD_MAX_KNOTS = N_PARAM - FD_FORCES

# low_density_foam parameter rows (LS-DYNA MAT_LOW_DENSITY_FOAM scaled to a contact area): then
# the nominal stresses of the loading curve at equal steps of nominal strain
(LDF_THICKNESS, LDF_AREA, LDF_HU, LDF_SHAPE, LDF_DAMP, LDF_DENSITY, LDF_SOLID, LDF_BOTTOMING,
 LDF_GAP, LDF_STRAIN_STEP, LDF_KNOTS, LDF_STRESS) = range(12)
LDF_MAX_KNOTS = N_PARAM - LDF_STRESS
LDF_QUADRATURE = 8  # Simpson intervals per curve piece of the stored energy along an unloading curve


# --- the laws -----------------------------------------------------------------------------------
# Each takes the flat parameter array of all elements ``p`` and its row offset ``o`` (likewise
# the state ``st``/``so`` and ``aux``/``ao``): no array views in the hot loop.
@njit(cache=True, error_model="numpy", _nrt=False)
def spring_damper(p, o, d, rate):
    return p[o] * d + p[o + 1] * rate


@njit(cache=True, error_model="numpy", _nrt=False)
def contact(p, o, d, rate):
    """Compression-only spring-damper past a gap ``p[2]`` (damping acts from first touch); past
    its travel ``p[3]`` (a pad's thickness less its solid thickness; infinite: no stop) the
    compacted pad adds the bottoming stiffness ``p[4]``."""
    x = d - p[o + 2]
    force = el.contact_force(x, rate, p[o], p[o + 1])
    if x > p[o + 3]:
        force += p[o + 4] * (x - p[o + 3])
    return force


@njit(cache=True, error_model="numpy", _nrt=False)
def hunt_crossley(p, o, d, rate):
    """Hunt–Crossley contact ``k x^n (1 + α ẋ)``, x = δ − gap: zero force at first touch."""
    x = d - p[o + 3]
    if x <= 0.0:
        return 0.0
    n = p[o + 1]
    # pow(x, 1) is x exactly, and the linear law is the common one: skip the libm call (~15 % of a run)
    force = p[o] * (x if n == 1.0 else x ** n) * (1.0 + p[o + 2] * rate)
    return force if force > 0.0 else 0.0


@njit(cache=True, error_model="numpy", _nrt=False)
def hunt_crossley_stored(p, o, d):
    x = d - p[o + 3]
    if x <= 0.0:
        return 0.0
    n = p[o + 1]
    # the linear law's x² without pow, as the force's x (a libm call every sample)
    return p[o] * (x * x if n == 1.0 else x ** (n + 1.0)) / (n + 1.0)


@njit(cache=True, error_model="numpy", _nrt=False)
def belt(p, o, d, rate, st, so, aux, ao):
    """Belt (webbing) seen along the rig's z axis, pulling only.

    ``p``: strap stiffness k (N/m along the strap, both straps together), damping c, slack s0
    (along the strap), pretension T0, sin of the strap's angle to the horizontal.  A vertical
    shortening δ of the element stretches the strap by (δ − δ0)·sinθ; the strap tension is
    T = T0 + k ((δ − δ0) sinθ − s0) + c δ̇ sinθ while positive, and the element force (the
    vertical component on the bodies) is T·sinθ.  δ0 (``st[so]``) is where the occupant settled
    under the pretension: while settling (``aux[ao]`` = 1) the belt is tightened as the occupant
    sinks in and pulls with T0, so that T0 is the tension of the installed belt.

    Backrest friction (``p[5]`` = μ·cosθ, ``p[6]`` a slip speed): shoulder straps that run back
    to anchors behind the backrest press the torso onto it with T·cosθ, whose Coulomb friction
    μ·T·cosθ opposes the torso sliding along an upright backrest (regularised: linear below the
    slip speed).  It acts between the same two bodies as the strap, so it is part of this
    element's force (:func:`belt_backrest_friction` splits it off).
    """
    s = p[o + 4]
    if aux[ao] > 0.0:
        return p[o + 3] * s
    stretch = (d - st[so]) * s - p[o + 2]
    if p[o + 3] + p[o] * stretch <= 0.0:
        return 0.0
    tension = p[o + 3] + p[o] * stretch + p[o + 1] * rate * s
    if tension <= 0.0:
        return 0.0
    return tension * (s + p[o + 5] * _slip(rate, p[o + 6]))


@njit(cache=True, error_model="numpy", _nrt=False)
def _slip(rate, speed):
    """Regularised sign of a sliding speed: ±1 past ``speed``, linear below."""
    x = rate / speed
    return x if -1.0 < x < 1.0 else (1.0 if x > 0.0 else -1.0)


def belt_backrest_friction(force: np.ndarray, rate: np.ndarray, p: np.ndarray) -> np.ndarray:
    """The backrest-friction part of a belt element's force history (``p`` its parameter row)."""
    slip = np.clip(rate / p[6], -1.0, 1.0) * p[5]
    return force * slip / (p[4] + slip)


@njit(cache=True, error_model="numpy", _nrt=False)
def belt_stored(p, o, d, st, so):
    stretch = (d - st[so]) * p[o + 4] - p[o + 2]
    k, t0 = p[o], p[o + 3]
    if t0 + k * stretch <= 0.0:
        return 0.0
    return t0 * stretch + 0.5 * k * stretch * stretch + 0.5 * t0 * t0 / k


@njit(cache=True, error_model="numpy", _nrt=False)
def nonlinear_spring(p, o, d, rate):
    """Two-sided spring-damper ``k1 δ + k3 δ³ + c δ̇``."""
    return p[o] * d + p[o + 1] * d * d * d + p[o + 2] * rate


@njit(cache=True, error_model="numpy", _nrt=False)
def qlv(p, o, d, st, so, aux, ao):
    """QLV foam cushion (Prony series) past a gap; ``st[so]`` is the previous Fe."""
    return el.qlv_force(d, p, o, st, so, aux, ao)


@njit(cache=True, error_model="numpy", _nrt=False)
def force_deflection(p, o, d):
    """Generic control force: an elastic, piecewise-linear F(δ) past a gap, through F(0) = 0 and
    the knot forces at n equal steps of the available stroke; past the stroke the element is
    solid (its last force plus the bottoming stiffness).  Compression only."""
    x = d - p[o + FD_GAP]
    if x <= 0.0:
        return 0.0
    stroke = p[o + FD_STROKE]
    n = int(p[o + FD_KNOTS])
    if x >= stroke:
        return p[o + FD_FORCES + n - 1] + p[o + FD_BOTTOMING] * (x - stroke)
    s = x * n / stroke
    k = min(int(s), n - 1)
    lo = p[o + FD_FORCES + k - 1] if k > 0 else 0.0
    return lo + (p[o + FD_FORCES + k] - lo) * (s - k)


@njit(cache=True, error_model="numpy", _nrt=False)
def force_deflection_stored(p, o, d):
    """∫ F dδ of :func:`force_deflection` (trapezoids are exact on its linear pieces)."""
    x = d - p[o + FD_GAP]
    if x <= 0.0:
        return 0.0
    stroke = p[o + FD_STROKE]
    n = int(p[o + FD_KNOTS])
    step = stroke / n
    energy = 0.0
    lo = 0.0
    for k in range(n):
        start = k * step
        if x <= start:
            break
        hi = p[o + FD_FORCES + k]
        width = min(x, start + step) - start
        energy += width * (lo + 0.5 * (hi - lo) * width / step)
        lo = hi
    if x > stroke:
        energy += (x - stroke) * (lo + 0.5 * p[o + FD_BOTTOMING] * (x - stroke))
    return energy


# --- LS-DYNA low-density foam (MAT_057) as a contact law -------------------------------------
@njit(cache=True, error_model="numpy", _nrt=False)
def _ldf_curve(p, o, eps):
    """Loading curve: nominal stress σ_l(ε) and its tangent E_t = dσ_l/dε, Pa.  Piecewise
    linear through (0, 0) and the knots at equal strain steps; past the last knot it goes on
    along the last piece (LS-DYNA extrapolates a load curve linearly)."""
    step = p[o + LDF_STRAIN_STEP]
    n = int(p[o + LDF_KNOTS])
    s = eps / step
    k = min(int(s), n - 1)
    lo = p[o + LDF_STRESS + k - 1] if k > 0 else 0.0
    slope = (p[o + LDF_STRESS + k] - lo) / step
    return lo + slope * (eps - k * step), slope


@njit(cache=True, error_model="numpy", _nrt=False)
def _ldf_energy_density(p, o, eps):
    """W(ε) = ∫0^ε σ_l dε, J/m³ (exact on the linear pieces)."""
    step = p[o + LDF_STRAIN_STEP]
    n = int(p[o + LDF_KNOTS])
    w = 0.0
    lo = 0.0
    for k in range(n):
        start = k * step
        if eps <= start:
            return w
        hi = p[o + LDF_STRESS + k]
        slope = (hi - lo) / step
        width = eps - start if (eps < start + step or k == n - 1) else step
        w += width * (lo + 0.5 * slope * width)
        lo = hi
    return w


@njit(cache=True, error_model="numpy", _nrt=False)
def _ldf_unloading_factor(p, o, eps, eps_max):
    """1 − d of the hysteretic unloading: d = (1 − HU)(1 − (W(ε)/W(ε_max))^SHAPE) below the
    largest strain reached, 0 on the loading curve; reloading follows the same curve (MAT_057
    with its decay constant BETA = 0)."""
    if eps >= eps_max:
        return 1.0
    w_max = _ldf_energy_density(p, o, eps_max)
    if w_max <= 0.0:
        return 1.0
    ratio = _ldf_energy_density(p, o, eps) / w_max
    return 1.0 - (1.0 - p[o + LDF_HU]) * (1.0 - ratio ** p[o + LDF_SHAPE])


@njit(cache=True, error_model="numpy", _nrt=False)
def low_density_foam(p, o, d, rate, st, so):
    """LS-DYNA MAT_LOW_DENSITY_FOAM (MAT_057) in one dimension, scaled to a contact area.

    ε = (δ − gap)/L nominal strain of a pad of thickness L and area A, compression +.  Loading:
    the tabulated nominal stress σ_l(ε).  Unloading below the largest strain ε_max reached
    (``st[so]``): (1 − d)·σ_l(ε), d = (1 − HU)(1 − (W/W_max)^SHAPE) with W the loading curve's
    energy density (HU = 1: no hysteresis; at ε → 0 the unloading stress falls to HU·σ_l).
    Rate damping: σ_v = DAMP·√(ρ E_t)·δ̇, the foam's linear viscosity β ρ L c ε̇ with the
    sound speed c = √(E_t/ρ) of the current tangent and the pad's thickness as the length.
    Past the solid thickness (δ − gap > L − solid) the compacted foam adds the bottoming
    stiffness.  F = A (σ + σ_v) + bottoming, compression only.
    """
    x = d - p[o + LDF_GAP]
    if x <= 0.0:
        return 0.0
    thickness = p[o + LDF_THICKNESS]
    eps = x / thickness
    if eps > st[so]:
        st[so] = eps
    stress, tangent = _ldf_curve(p, o, eps)
    stress *= _ldf_unloading_factor(p, o, eps, st[so])
    if tangent < 0.0:
        tangent = 0.0
    stress += p[o + LDF_DAMP] * math.sqrt(p[o + LDF_DENSITY] * tangent) * rate
    force = p[o + LDF_AREA] * stress
    solid = x - (thickness - p[o + LDF_SOLID])
    if solid > 0.0:
        force += p[o + LDF_BOTTOMING] * solid
    return force if force > 0.0 else 0.0


@njit(cache=True, error_model="numpy", _nrt=False)
def low_density_foam_stored(p, o, d, st, so):
    """Energy the pad gives back unloading from δ along its unloading curve, J (on the loading
    curve, the unloading curve that starts there: the loop's energy is lost as the foam loads)."""
    x = d - p[o + LDF_GAP]
    if x <= 0.0:
        return 0.0
    thickness = p[o + LDF_THICKNESS]
    eps = x / thickness
    # on the loading curve too, the way back is the unloading curve from here
    eps_max = st[so] if st[so] > eps else eps
    # Simpson along that curve, piece by piece of the loading curve (smooth within a piece)
    step = p[o + LDF_STRAIN_STEP]
    n = int(p[o + LDF_KNOTS])
    w = 0.0
    for k in range(n):
        start = k * step
        if eps <= start:
            break
        end = eps if (eps < start + step or k == n - 1) else start + step
        h = (end - start) / LDF_QUADRATURE
        piece = 0.0
        for i in range(LDF_QUADRATURE + 1):
            e = start + i * h
            weight = 1.0 if (i == 0 or i == LDF_QUADRATURE) else (4.0 if i % 2 else 2.0)
            piece += weight * _ldf_curve(p, o, e)[0] * _ldf_unloading_factor(p, o, e, eps_max)
        w += piece * h / 3.0
    energy = p[o + LDF_AREA] * thickness * w
    solid = x - (thickness - p[o + LDF_SOLID])
    if solid > 0.0:
        energy += 0.5 * p[o + LDF_BOTTOMING] * solid * solid
    return energy


# --- dispatch -----------------------------------------------------------------------------------
@njit(cache=True, error_model="numpy", inline="always")
def law_force(law, p, o, d, rate, st, so, aux, ao):
    """Force of an element of law ``law`` (one branch per registered law)."""
    if law == SPRING_DAMPER:
        return spring_damper(p, o, d, rate)
    if law == CONTACT:
        return contact(p, o, d, rate)
    if law == HUNT_CROSSLEY:
        return hunt_crossley(p, o, d, rate)
    if law == CRUSH:
        force, st[so] = el.crush_force(d, rate, st[so], p, o)
        return force
    if law == QLV:
        return qlv(p, o, d, st, so, aux, ao)
    if law == BELT:
        return belt(p, o, d, rate, st, so, aux, ao)
    if law == NONLINEAR_SPRING:
        return nonlinear_spring(p, o, d, rate)
    if law == FORCE_DEFLECTION:
        return force_deflection(p, o, d)
    if law == LOW_DENSITY_FOAM:
        return low_density_foam(p, o, d, rate, st, so)
    return math.nan


@njit(cache=True, error_model="numpy", inline="always")
def law_stored(law, p, o, d, f, st, so):
    """Recoverable elastic energy of an element, J."""
    if law == SPRING_DAMPER:
        return 0.5 * p[o] * d * d
    if law == CONTACT:
        x = d - p[o + 2]
        solid = x - p[o + 3] if x > p[o + 3] else 0.0
        return 0.5 * (p[o] * x * x + p[o + 4] * solid * solid) if x > 0.0 else 0.0
    if law == HUNT_CROSSLEY:
        return hunt_crossley_stored(p, o, d)
    if law == CRUSH:
        return el.crush_stored_energy(f, p, o)
    if law == QLV:
        # the foam's recoverable energy: its long-time elastic law G∞·Fe
        return p[o + el.QLV_G_INF] * el.qlv_elastic_energy(d - p[o + QLV_GAP], p, o)
    if law == BELT:
        return belt_stored(p, o, d, st, so)
    if law == NONLINEAR_SPRING:
        return 0.5 * p[o] * d * d + 0.25 * p[o + 1] * d * d * d * d
    if law == FORCE_DEFLECTION:
        return force_deflection_stored(p, o, d)
    if law == LOW_DENSITY_FOAM:
        return low_density_foam_stored(p, o, d, st, so)
    return math.nan


@njit(cache=True, error_model="numpy")
def law_aux(law, p, o, h, aux, ao):
    """Step-size dependent coefficients of an element (QLV: Prony decay and ramp factors)."""
    for i in range(N_AUX):
        aux[ao + i] = 0.0
    if law == QLV:
        el.prony_coefficients(h, p, o, aux, ao)


# the laws inline the element functions of elements.py into their own cached code
drop_stale_cache(law_force, "laws", (el,))


# --- the registry: YAML parameters of each law and their packing into a parameter row ---------
@dataclass(frozen=True)
class Law:
    """A registered element law: its id, the YAML keys it takes, how they pack into ``p``, a
    consistency check (returns an error text naming the key, or None) and whether it stores
    history (needs the QLV recursion)."""

    id: int
    keys: Mapping[str, str]  # key -> rule name of scenario.RULES
    pack: Callable[[Mapping], np.ndarray]
    check: Callable[[Mapping], str | None] = lambda s: None
    optional: Mapping[str, float] = None  # keys with defaults

    def row(self, section: Mapping) -> np.ndarray:
        full = dict(self.optional or {})
        full.update(section)
        p = np.zeros(N_PARAM)
        packed = self.pack(full)
        p[:packed.size] = packed
        return p


def _pack_crush(s: Mapping) -> np.ndarray:
    onset = s["densification_onset_m"]
    return el.crush_params(s["stiffness_npm"], s["peak_n"], s["plateau_n"], s["peak_decay_m"],
                           s["rate_factor"], s["rate_speed_mps"], onset,
                           s["densification_stiffness_npm"],
                           s["force_scale"] * s["installation_factor"],
                           s["plateau_rise_n"] / onset, s["tension_yield_n"])


def _check_crush(s: Mapping) -> str | None:
    if s["peak_n"] < s["plateau_n"]:
        return "peak_n: initiation peak below the plateau"
    if s["peak_n"] - s["plateau_n"] >= s["stiffness_npm"] * s["peak_decay_m"]:
        return "peak_decay_m: the drop from peak to plateau is steeper than the elastic " \
               "stiffness (unstable softening)"
    if s["rate_factor"] < 1.0:
        return "rate_factor: must be >= 1 (dynamic over static)"
    return None


def _pack_qlv(s: Mapping) -> np.ndarray:
    elastic = el.qlv_params(s["exponential_a_n"], s["exponential_b_per_m"], s["thickness_m"],
                            s["densification_n"], s["strain_cap"], s["g_inf"],
                            tuple(s["polynomial_coefficients"]), s["bottoming_stiffness_npm"])
    return el.qlv_row(elastic, s["prony_weights"], s["prony_tau_s"], s["gap_m"])


def _check_qlv(s: Mapping) -> str | None:
    w, t = s["prony_weights"], s["prony_tau_s"]
    if len(w) != len(t):
        return "prony_weights: prony_weights and prony_tau_s differ in length"
    if len(w) > MAX_PRONY:
        return f"prony_weights: at most {MAX_PRONY} Prony terms"
    if any(x < 0 for x in w):
        return "prony_weights: must be >= 0"
    if any(x <= 0 for x in t):
        return "prony_tau_s: every time constant must be > 0"
    total = s["g_inf"] + sum(w)
    if abs(total - 1.0) > 1e-6:
        return f"g_inf: g_inf + sum(prony_weights) must be 1, got {total:.6g}"
    c = s["polynomial_coefficients"]
    if len(c) != 3:
        return "polynomial_coefficients: expected 3 values (c1, c2, c3)"
    if any(x < 0 for x in c):
        return "polynomial_coefficients: must be >= 0"
    if s["exponential_a_n"] * s["exponential_b_per_m"] == 0 and c[0] == 0:
        return "exponential_a_n: the law has no initial stiffness (set exponential_a_n and " \
               "_b_per_m, or polynomial c1)"
    return None


def _check_belt(s: Mapping) -> str | None:
    if s["slack_m"] > 0 and s["pretension_n"] > 0:
        return "pretension_n: a slack belt cannot be pretensioned (set slack_m or pretension_n)"
    if not 0 < s["angle_deg"] <= 90:
        return f"angle_deg: must lie in (0, 90], got {s['angle_deg']:g}"
    return None


def _pack_force_deflection(s: Mapping) -> np.ndarray:
    forces = s["forces_n"]
    return np.array([s["stroke_m"], len(forces), s["bottoming_stiffness_npm"], s["gap_m"],
                     *forces])


def _check_force_deflection(s: Mapping) -> str | None:
    forces = s["forces_n"]
    if len(forces) > FD_MAX_KNOTS:
        return f"forces_n: at most {FD_MAX_KNOTS} knots"
    if any(f < 0 for f in forces):
        return "forces_n: a cushion only pushes (every knot force >= 0)"
    return None


def _pack_low_density_foam(s: Mapping) -> np.ndarray:
    stresses = s["curve_stress_pa"]
    return np.array([s["thickness_m"], s["area_m2"], s["hysteretic_unloading"], s["unloading_shape"],
                     s["damping"], s["density_kgpm3"], s["solid_thickness_m"],
                     s["bottoming_stiffness_npm"], s["gap_m"],
                     s["curve_strain_max"] / len(stresses), len(stresses), *stresses])


def _check_low_density_foam(s: Mapping) -> str | None:
    stresses = s["curve_stress_pa"]
    if len(stresses) > LDF_MAX_KNOTS:
        return f"curve_stress_pa: at most {LDF_MAX_KNOTS} knots"
    if any(b < a for a, b in zip((0.0, *stresses), stresses, strict=False)):
        return "curve_stress_pa: the loading curve must not fall (non-decreasing stresses from 0)"
    if s["hysteretic_unloading"] > 1.0:
        return "hysteretic_unloading: must lie in [0, 1] (1: no hysteresis)"
    if s["solid_thickness_m"] >= s["thickness_m"]:
        return "solid_thickness_m: must be below the pad's thickness_m"
    return None


_CRUSH_KEYS = {"stiffness_npm": "positive", "peak_n": "positive", "plateau_n": "positive",
               "plateau_rise_n": "nonnegative", "peak_decay_m": "positive",
               "rate_factor": "positive", "rate_speed_mps": "positive",
               "densification_onset_m": "positive", "densification_stiffness_npm": "positive",
               "force_scale": "positive", "installation_factor": "positive",
               "tension_yield_n": "nonnegative"}
# MAT_057's own names: HU = hysteretic_unloading, SHAPE = unloading_shape (not
# "shape": a contact names its body-fixed shape so), DAMP = damping, the load curve
# LCID = curve_stress_pa at equal steps up to curve_strain_max
LOW_DENSITY_FOAM_KEYS = {"thickness_m": "positive", "area_m2": "positive",
                         "curve_strain_max": "fraction", "curve_stress_pa": "floats",
                         "hysteretic_unloading": "nonnegative", "unloading_shape": "positive",
                         "damping": "nonnegative", "density_kgpm3": "positive",
                         "solid_thickness_m": "positive", "bottoming_stiffness_npm": "nonnegative",
                         "gap_m": "nonnegative"}

def contact_travel(section: Mapping) -> float:
    """Travel of a contact law to its stop, m (infinite when ``travel_m`` is not given)."""
    travel = section.get("travel_m")
    return math.inf if travel is None else travel


LAWS: dict[str, Law] = {
    "spring_damper": Law(SPRING_DAMPER, {"stiffness_npm": "nonnegative",
                                         "damping_nspm": "nonnegative"},
                         lambda s: np.array([s["stiffness_npm"], s["damping_nspm"]])),
    "contact": Law(CONTACT, {"stiffness_npm": "positive", "damping_nspm": "nonnegative",
                             "gap_m": "nonnegative", "travel_m": "positive_or_inf",
                             "bottoming_stiffness_npm": "nonnegative"},
                   lambda s: np.array([s["stiffness_npm"], s["damping_nspm"], s["gap_m"],
                                       contact_travel(s), s["bottoming_stiffness_npm"]]),
                   # travel_m absent: no stop (no default, so that a round trip through YAML
                   # does not write an infinite travel)
                   optional={"gap_m": 0.0, "travel_m": None, "bottoming_stiffness_npm": 0.0}),
    "hunt_crossley": Law(HUNT_CROSSLEY, {"stiffness_npm": "positive", "exponent": "positive",
                                         "damping_spm": "nonnegative", "gap_m": "nonnegative"},
                         lambda s: np.array([s["stiffness_npm"], s["exponent"],
                                             s["damping_spm"], s["gap_m"]]),
                         optional={"gap_m": 0.0, "exponent": 1.0}),
    "crush": Law(CRUSH, _CRUSH_KEYS, _pack_crush, _check_crush,
                 optional={"force_scale": 1.0, "installation_factor": 1.0,
                           "plateau_rise_n": 0.0, "tension_yield_n": 0.0}),
    "qlv": Law(QLV, {"thickness_m": "positive", "exponential_a_n": "nonnegative",
                     "exponential_b_per_m": "nonnegative", "polynomial_coefficients": "floats",
                     "densification_n": "nonnegative", "strain_cap": "fraction",
                     "bottoming_stiffness_npm": "nonnegative", "g_inf": "nonnegative",
                     "prony_weights": "floats", "prony_tau_s": "floats", "gap_m": "nonnegative"},
               _pack_qlv, _check_qlv,
               optional={"gap_m": 0.0, "bottoming_stiffness_npm": 0.0,
                         "polynomial_coefficients": [0.0, 0.0, 0.0]}),
    "belt": Law(BELT, {"stiffness_npm": "positive", "damping_nspm": "nonnegative",
                       "slack_m": "nonnegative", "pretension_n": "nonnegative",
                       "angle_deg": "positive", "backrest_friction": "nonnegative",
                       "slip_speed_mps": "positive"},
                lambda s: np.array([s["stiffness_npm"], s["damping_nspm"], s["slack_m"],
                                    s["pretension_n"], math.sin(math.radians(s["angle_deg"])),
                                    s["backrest_friction"] * math.cos(math.radians(s["angle_deg"])),
                                    s["slip_speed_mps"]]),
                _check_belt, optional={"slack_m": 0.0, "pretension_n": 0.0, "damping_nspm": 0.0,
                                       "angle_deg": 90.0, "backrest_friction": 0.0,
                                       "slip_speed_mps": 0.01}),
    "nonlinear_spring": Law(NONLINEAR_SPRING, {"stiffness_npm": "nonnegative",
                                               "cubic_npm3": "nonnegative",
                                               "damping_nspm": "nonnegative"},
                            lambda s: np.array([s["stiffness_npm"], s["cubic_npm3"],
                                                s["damping_nspm"]]),
                            optional={"cubic_npm3": 0.0, "damping_nspm": 0.0}),
    "force_deflection": Law(FORCE_DEFLECTION, {"stroke_m": "positive", "forces_n": "floats",
                                               "bottoming_stiffness_npm": "nonnegative",
                                               "gap_m": "nonnegative"},
                            _pack_force_deflection, _check_force_deflection,
                            optional={"gap_m": 0.0}),
    "low_density_foam": Law(LOW_DENSITY_FOAM, LOW_DENSITY_FOAM_KEYS, _pack_low_density_foam,
                            _check_low_density_foam,
                            optional={"gap_m": 0.0, "unloading_shape": 1.0, "damping": 0.0,
                                      "hysteretic_unloading": 1.0}),
}
