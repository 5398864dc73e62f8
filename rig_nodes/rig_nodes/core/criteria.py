"""Injury criteria of vertical impact tests: DRI, lumbar load, chest acceleration, HIC, strokes.

Conventions (as the channel catalogue): accelerations in m/s^2 are what an accelerometer reads
(specific force: +1 g at rest, 0 in free fall), positive headward (+z); forces in N, positive in
compression; strokes in m, positive as the absorber shortens.  Functions documented as taking g
take plain numbers in units of ``G0``.  ``fs`` is the sample rate in Hz; times are seconds
from the first sample unless a ``t0`` is given.

Each criterion reads its channels CFC-filtered at the class its standard names
(:data:`CRITERION_INPUTS`); :func:`evaluate_raw` filters raw channels so, :func:`evaluate` takes
channels already filtered and is told their classes.
"""
from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import numpy as np
from numba import njit
from numpy.lib.stride_tricks import sliding_window_view
from scipy import linalg, signal

from msgs_py.catalogue import CFC_CLASSES, G0
from msgs_py.errors import InputError
from rig_nodes.core.cfc import cfc_filter, pad_samples

DRI_OMEGA = 52.9  # rad/s, Stech & Payne
DRI_ZETA = 0.224
_CLIP_MODES = ("cumulative", "continuous")


class CriteriaInputError(InputError):
    """Invalid signal, sample rate or criterion parameter."""


@dataclass(frozen=True)
class Criterion:
    """One evaluated criterion; ``limit``/``passed`` are None when it has no limit, ``passed``
    also when the record is too short for it (``evaluable`` False: "not evaluable")."""

    name: str
    value: float
    unit: str
    limit: float | None
    passed: bool | None
    time_s: float | None
    note: str = ""
    evaluable: bool = True
    cfc: int | None = None  # CFC class of the channels it was computed from; None: unfiltered

    @property
    def verdict(self) -> str:
        """pass, fail, not evaluable, or "" without a limit."""
        if not self.evaluable:
            return NOT_EVALUABLE
        if self.limit is None:
            return ""
        return "pass" if self.passed else "fail"


NOT_EVALUABLE = "not evaluable"


@dataclass(frozen=True)
class CriterionInput:
    """The catalogue channels a criterion reads (whichever are present) and the CFC class its
    standard names for them, with who names it."""

    channels: tuple[str, ...]
    cfc: int
    source: str


_CHEST = CriterionInput(("chest_az",), 180, "FMVSS 208 and SAE J211-1: chest (spine) "
                        "acceleration at CFC 180")
_HEAD = CriterionInput(("head_ax", "head_ay", "head_az"), 1000, "FMVSS 208 and SAE J211-1: HIC "
                       "from head acceleration at CFC 1000")
_STROKE = "no standard names a class for a stroke; CFC 180, the catalogue's (a stroke has " \
          "almost nothing above 100 Hz)"
CRITERION_INPUTS: dict[str, CriterionInput] = {
    "lumbar_compression_peak": CriterionInput(
        ("lumbar_fz",), 600, "aircraft-seat practice for 14 CFR 2x.562 (SAE AS8049, FAA AC "
        "25.562-1B): lumbar load at CFC 600"),
    "dri": CriterionInput(
        ("seat_pan_az",), 180, "none of the DRI sources consulted names a class: CFC 180, "
        "SAE J211-1's class for structural acceleration to be integrated (the spinal model's "
        "8.4 Hz response barely depends on the class)"),
    "chest_az_peak": _CHEST,
    "chest_az_3ms": _CHEST,
    "hic15": _HEAD,
    "hic36": _HEAD,
    "seat_stroke_max": CriterionInput(("seat_stroke",), 180, _STROKE),
    "seat_bottomed_out": CriterionInput(("seat_stroke",), 180, _STROKE),
    "subfloor_stroke_max": CriterionInput(("subfloor_stroke_front", "subfloor_stroke_rear"), 180,
                                          _STROKE),
}


def channels_read(channels, names: Iterable[str] | None = None) -> dict[str, int]:
    """Which of ``channels`` (channel ids, or a mapping keyed by them) the criteria read (those
    ``names`` when given), each with the CFC class the criterion's standard names for it: the
    only channels a caller of :func:`evaluate` needs to filter."""
    present = set(channels)
    wanted = None if names is None else set(names)
    return {cid: spec.cfc for name, spec in CRITERION_INPUTS.items()
            if wanted is None or name in wanted for cid in spec.channels if cid in present}


# Every channel :func:`evaluate` reads (it ignores any other): a caller that filters only what the
# criteria need filters these (a test checks the criteria of these channels alone are those of a
# whole run).
CRITERIA_CHANNELS = tuple(dict.fromkeys(cid for spec in CRITERION_INPUTS.values()
                                        for cid in spec.channels))


@dataclass(frozen=True)
class DropLimits:
    """Limits and model constants used by :func:`evaluate`.

    Stroke criteria pass when the maximum stroke stays below ``stroke - bottoming_tolerance_m``:
    a stroke that reaches the available stroke within that tolerance counts as bottomed out
    (the measured stroke at bottoming reads slightly short of the nominal one).
    """

    lumbar_compression_n: float = 6672.0  # 1500 lbf, 14 CFR 2x.562
    dri: float = 18.0
    chest_peak_g: float = 60.0
    chest_3ms_g: float = 60.0
    hic15: float = 700.0
    hic36: float = 1000.0
    seat_stroke_m: float = 0.130
    subfloor_stroke_m: float = 0.130
    bottoming_tolerance_m: float = 0.001
    dri_omega: float = DRI_OMEGA
    dri_zeta: float = DRI_ZETA
    hic15_window_s: float = 0.015
    hic36_window_s: float = 0.036
    clip_duration_s: float = 0.003
    clip_mode: str = "cumulative"

    def __post_init__(self) -> None:
        for name in ("lumbar_compression_n", "dri", "chest_peak_g", "chest_3ms_g", "hic15",
                     "hic36", "seat_stroke_m", "subfloor_stroke_m", "dri_omega", "dri_zeta",
                     "hic15_window_s", "hic36_window_s", "clip_duration_s"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise CriteriaInputError(f"limit {name} must be positive, got {value}")
        if not 0 <= self.bottoming_tolerance_m < min(self.seat_stroke_m, self.subfloor_stroke_m):
            raise CriteriaInputError(
                f"bottoming_tolerance_m must lie in [0, stroke), got {self.bottoming_tolerance_m}")
        if self.clip_mode not in _CLIP_MODES:
            raise CriteriaInputError(
                f"clip_mode must be one of {_CLIP_MODES}, got {self.clip_mode!r}")


def _signal(x: np.ndarray, name: str, min_samples: int = 1) -> np.ndarray:
    arr = np.asarray(x, dtype=np.float64)
    if arr.ndim != 1:
        raise CriteriaInputError(f"{name} must be 1-D, got shape {arr.shape}")
    if arr.size < min_samples:
        raise CriteriaInputError(f"{name} has {arr.size} samples, needs at least {min_samples}")
    if not np.all(np.isfinite(arr)):
        raise CriteriaInputError(f"{name} contains NaN or infinite values")
    return arr


def _rate(fs: float) -> float:
    if not (isinstance(fs, (int, float, np.integer, np.floating))
            and math.isfinite(fs) and fs > 0):
        raise CriteriaInputError(f"sample rate must be positive, got {fs!r}")
    return float(fs)


def _samples_in(duration_s: float, fs: float) -> float:
    # round() first: 0.036*12500 evaluates to 449.99999999999994, which floor() would make 449
    return round(duration_s * fs, 9)


# --------------------------------------------------------------------------------------------
# Dynamic Response Index


@functools.lru_cache(maxsize=16)  # the live evaluator asks for the same model every call
def _dri_model(fs: float, omega: float, zeta: float) -> tuple[np.ndarray, np.ndarray]:
    """Discrete x/z'' of x'' + 2 zeta omega x' + omega^2 x = z'', exact for piecewise-linear z''.

    First-order hold: over one step h with z'' linear from u0 to u1 the state (x, x') maps as
    ``s1 = Phi s0 + Gc u0 + Gr (u1 - u0)``, with Phi, Gc, Gr from one matrix exponential.  The
    transfer function is assembled from the analytic poles and the first three impulse-response
    samples; scipy's ss2tf route loses ~1e-8 in the tiny numerator at kHz rates.
    """
    h = 1.0 / fs
    augmented = np.zeros((4, 4))
    augmented[0, 1] = 1.0
    augmented[1, :3] = (-omega * omega, -2.0 * zeta * omega, 1.0)
    augmented[2, 3] = 1.0 / h  # z'' rises by (u1 - u0) over the step
    expm = linalg.expm(augmented * h)
    phi, hold_const, hold_ramp = expm[:2, :2], expm[:2, 2], expm[:2, 3]
    # x[k] responds to u[k] already (the segment k-1..k), then freely after the segment k..k+1
    after_step = phi @ hold_ramp + (hold_const - hold_ramp)
    impulse = np.array([hold_ramp[0], after_step[0], (phi @ after_step)[0]])
    r = math.exp(-zeta * omega * h)
    omega_d = omega * math.sqrt(1.0 - zeta * zeta)
    den = np.array([1.0, -2.0 * r * math.cos(omega_d * h), r * r])
    num = np.array([impulse[0], impulse[1] + den[1] * impulse[0],
                    impulse[2] + den[1] * impulse[1] + den[2] * impulse[0]])
    num.setflags(write=False)
    den.setflags(write=False)
    return num, den


def dri_response(az: np.ndarray, fs: float, omega: float = DRI_OMEGA,
                 zeta: float = DRI_ZETA) -> np.ndarray:
    """DRI time history ``omega**2 * x(t) / g`` of the Stech & Payne spinal model.

    ``x'' + 2 zeta omega x' + omega**2 x = az(t)`` with ``az`` the seat (pelvis) acceleration as
    an accelerometer reads it (m/s^2, specific force, +headward) and ``x`` > 0 compression.
    The model starts in equilibrium with the first sample (``x0 = az[0]/omega**2``,
    ``x'0 = 0``): for data at rest (``az[0]`` = +1 g) that is the spine pre-loaded at
    ``g/omega**2``, for data starting at 0 (gravity removed, or free fall) it is the start
    from rest.  ``az`` is taken as linear between samples and integrated exactly for that
    (first-order-hold discretisation).  By linearity a record sitting at +1 g with a pulse
    ``p`` added has the response ``1 + dri_response(p)`` for a pulse with gravity removed.
    """
    fs = _rate(fs)
    if not (omega > 0 and 0 <= zeta < 1):
        raise CriteriaInputError(
            f"DRI model needs omega > 0 and 0 <= zeta < 1, got {omega}, {zeta}")
    a = _signal(az, "seat acceleration")
    b, den = _dri_model(fs, omega, zeta)
    # the equilibrium is added exactly rather than through the discrete model's DC gain
    deviation = signal.lfilter(b, den, a - a[0])
    return a[0] / G0 + deviation * (omega * omega / G0)


def dri(az: np.ndarray, fs: float, omega: float = DRI_OMEGA,
        zeta: float = DRI_ZETA) -> tuple[float, int]:
    """Dynamic Response Index ``omega**2 * max(x) / g`` (compression) and the sample index of
    the maximum; conventions as :func:`dri_response`."""
    response = dri_response(az, fs, omega, zeta)
    index = int(np.argmax(response))
    return float(response[index]), index


# --------------------------------------------------------------------------------------------
# Head Injury Criterion and 3 ms clip


def hic(a_res_g: np.ndarray, fs: float, max_window_s: float) -> tuple[float, float, float]:
    """Head Injury Criterion: ``(HIC, t1, t2)`` with t1, t2 in s from the first sample.

    ``HIC = max (t2 - t1) * [1/(t2 - t1) * integral_t1^t2 a dt]**2.5`` over all windows whose
    ends lie on samples and whose length is at most ``max_window_s``, i.e. up to
    ``floor(max_window_s * fs)`` sample intervals (15 ms at 12.5 kHz = 187.5 -> 187 intervals,
    36 ms -> 450).  ``a_res_g`` is the resultant head acceleration in g; the integral is the
    trapezoidal rule on the samples; a window with a negative mean contributes 0.  Every window
    length is searched, not only the longest.
    """
    fs = _rate(fs)
    a = _signal(a_res_g, "head acceleration", min_samples=2)
    if not (math.isfinite(max_window_s) and max_window_s > 0):
        raise CriteriaInputError(f"HIC window must be positive, got {max_window_s}")
    longest = min(math.floor(_samples_in(max_window_s, fs)), a.size - 1)
    if longest < 1:
        raise CriteriaInputError(
            f"HIC window {max_window_s} s is shorter than one sample interval at {fs} Hz")
    dt = 1.0 / fs
    integral = np.concatenate(([0.0], np.cumsum(0.5 * (a[1:] + a[:-1])) * dt))
    best, start, end = _hic_search(integral, a, longest, dt)
    if best == 0.0:
        return 0.0, 0.0, 0.0
    return float(best), start * dt, end * dt


@njit(cache=True, error_model="numpy", inline="always")
def _hic_of_length(q: np.ndarray, lo: int, hi: int, m: int, dt: float) -> tuple[float, int]:
    """Best HIC of the windows of ``m`` intervals within ``q[lo:hi]`` and its start (the first
    of equal ones); a negative mean contributes 0."""
    top = q[lo + m] - q[lo]
    at = lo
    for k in range(lo + 1, hi - m):
        rise = q[k + m] - q[k]
        if rise > top:
            top, at = rise, k
    return (m * dt) ** -1.5 * max(top, 0.0) ** 2.5, at


@njit(cache=True, error_model="numpy")
def _hic_search(integral: np.ndarray, a: np.ndarray, longest: int,
                dt: float) -> tuple[float, int, int]:
    """(HIC, first, last sample of its window) over every window of 1..``longest`` intervals of
    the trapezoid integral ``integral`` of ``a``."""
    best, start = _hic_of_length(integral, 0, integral.size, longest, dt)
    window = (start, start + longest)
    # A window beating the best longest window has a mean >= a_floor, so it contains a sample
    # >= a_floor (the trapezoidal mean never exceeds the largest sample): search only there.
    a_floor = (best / (longest * dt)) ** 0.4 * (1.0 - 1e-9)
    first, last = -1, -1
    for k in range(a.size):
        if a[k] >= a_floor:
            last = k
            if first < 0:
                first = k
    if first < 0:
        return 0.0, 0, 0
    lo = max(0, first - longest)
    hi = min(a.size, last + longest + 1)
    # a window of m intervals rises at most m·dt·max(a) (plus the integral's rounding): the
    # lengths whose best cannot beat the best so far are skipped
    top, scale = 0.0, 0.0
    for k in range(lo, hi):
        top = max(top, a[k])
        scale = max(scale, abs(integral[k]))
    slack = 1e-9 * scale
    for m in range(1, min(longest, hi - lo - 1) + 1):
        if (m * dt) ** -1.5 * (m * dt * top + slack) ** 2.5 * (1.0 + 1e-9) < best:
            continue
        value, at = _hic_of_length(integral, lo, hi, m, dt)
        if value > best:
            best, window = value, (at, at + m)
    return best, window[0], window[1]


def clip_samples(fs: float, duration_s: float = 0.003) -> int:
    """Samples needed to span ``duration_s`` when each sample counts for 1/fs:
    ``ceil(duration_s * fs)`` (3 ms at 12.5 kHz = 37.5 -> 38 samples = 3.04 ms)."""
    return math.ceil(_samples_in(duration_s, _rate(fs)))


def clip_3ms(a_g: np.ndarray, fs: float, duration_s: float = 0.003,
             mode: str = "cumulative") -> float:
    """Highest level the signal stays at or above for ``duration_s`` (the "3 ms clip").

    Each sample counts for ``1/fs`` of time, so the level must be reached by
    :func:`clip_samples` samples: in total (``"cumulative"``, the FMVSS 208 reading) or
    consecutively (``"continuous"``).  Same unit as ``a_g`` (g by custom).
    """
    if mode not in _CLIP_MODES:
        raise CriteriaInputError(f"clip mode must be one of {_CLIP_MODES}, got {mode!r}")
    if not (math.isfinite(duration_s) and duration_s > 0):
        raise CriteriaInputError(f"clip duration must be positive, got {duration_s}")
    n = clip_samples(fs, duration_s)
    a = _signal(a_g, "acceleration", min_samples=n)
    if mode == "cumulative":
        return float(np.partition(a, a.size - n)[a.size - n])
    return float(sliding_window_view(a, n).min(axis=1).max())


# --------------------------------------------------------------------------------------------
# Peaks


def peak(x: np.ndarray, fs: float, t0: float = 0.0, sign: int = +1) -> tuple[float, float]:
    """Largest value of ``sign * x`` as ``(x at the peak, t0 + index/fs)``; sign +1 gives the
    maximum, -1 the minimum (returned with its own sign)."""
    if sign not in (1, -1):
        raise CriteriaInputError(f"sign must be +1 or -1, got {sign!r}")
    fs = _rate(fs)
    arr = _signal(x, "signal")
    index = int(np.argmax(sign * arr))
    return float(arr[index]), t0 + index / fs


def find_major_peaks(x: np.ndarray, fs: float, min_prominence_frac: float = 0.1,
                     min_height_frac: float = 0.5, min_separation_s: float = 0.0,
                     t0: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Times (``t0 + index/fs``) and values of the distinct major maxima of ``x``.

    A major peak is an interior local maximum at least ``min_height_frac * max(x)`` high that
    stands out by at least ``min_prominence_frac * max(x)`` from the deeper of the valleys
    separating it from higher ground (scipy.signal.find_peaks prominence), at least
    ``min_separation_s`` from a higher peak.  A signal whose maximum is <= 0 has none.
    """
    fs = _rate(fs)
    arr = _signal(x, "signal")
    for name, frac in (("min_prominence_frac", min_prominence_frac),
                       ("min_height_frac", min_height_frac)):
        if not 0 <= frac <= 1:
            raise CriteriaInputError(f"{name} must lie in [0, 1], got {frac}")
    if not (math.isfinite(min_separation_s) and min_separation_s >= 0):
        raise CriteriaInputError(f"min_separation_s must be >= 0, got {min_separation_s}")
    top = float(arr.max())
    if top <= 0:
        return np.empty(0), np.empty(0)
    distance = max(1, math.ceil(_samples_in(min_separation_s, fs)))
    indices, _ = signal.find_peaks(arr, height=min_height_frac * top,
                                   prominence=max(min_prominence_frac * top, np.finfo(float).tiny),
                                   distance=distance)
    return t0 + indices / fs, arr[indices]


# --------------------------------------------------------------------------------------------
# All criteria of a drop test


def _upper(name: str, value: float, unit: str, limit: float, time_s: float | None,
           note: str = "") -> Criterion:
    return Criterion(name, value, unit, limit, bool(value <= limit), time_s, note)


def _stroke(name: str, stroke: np.ndarray, fs: float, t0: float, available: float,
            tolerance: float, note: str) -> Criterion:
    value, time_s = peak(stroke, fs, t0)
    return Criterion(name, value, "m", available, bool(value < available - tolerance), time_s,
                     note)


def evaluate(channels: dict[str, np.ndarray], fs: float, t0: float = 0.0,
             limits: DropLimits | None = None,
             classes: Mapping[str, int | None] | None = None) -> list[Criterion]:
    """Criteria of whichever catalogue channels are present (SI units, catalogue signs).

    ``classes``: the CFC class each channel was filtered at (None or absent: unfiltered or
    unknown); each criterion states the class of its channels (``Criterion.cfc``), and its note
    says so when that is not the class its standard names (:data:`CRITERION_INPUTS`).

    * ``lumbar_compression_peak`` (N) from ``lumbar_fz``: maximum compression, pass if <= limit.
    * ``dri`` (-) from ``seat_pan_az``, starting in equilibrium with the first sample.
    * ``chest_az_peak`` (g) from ``chest_az``: maximum of +az (headward, the injurious direction
      in vertical loading), as read by the accelerometer; ``chest_az_3ms`` (g): its 3 ms clip
      (``limits.clip_mode``) against the same 60 g bound.
    * ``hic15``/``hic36`` (-) from the resultant of ``head_ax``, ``head_ay``, ``head_az`` when all
      three exist, else from ``|head_az|``; specific force as measured (crash-test practice).
      ``time_s`` is the window start, the note gives the window.
    * ``seat_stroke_max`` (m) from ``seat_stroke`` and ``seat_bottomed_out`` (bool 1/0;
      bottomed when the stroke reaches ``seat_stroke_m - bottoming_tolerance_m``);
      ``subfloor_stroke_max`` (m), the larger of ``subfloor_stroke_front``/``_rear``.  Stroke
      criteria pass when not bottomed.

    Pass/fail is ``value <= limit`` otherwise.  ``time_s = t0 + index/fs``.  For a live caller
    on a growing record, ``chest_az_3ms`` is left out while the record is shorter than the clip
    duration and the HIC needs two samples.
    """
    fs = _rate(fs)
    lim = limits or DropLimits()
    out: list[Criterion] = []

    if "lumbar_fz" in channels:
        value, time_s = peak(channels["lumbar_fz"], fs, t0)
        out.append(_upper("lumbar_compression_peak", value, "N", lim.lumbar_compression_n, time_s))

    if "seat_pan_az" in channels:
        value, index = dri(channels["seat_pan_az"], fs, lim.dri_omega, lim.dri_zeta)
        out.append(_upper("dri", value, "-", lim.dri, t0 + index / fs,
                          "starts in equilibrium with the first sample"))

    if "chest_az" in channels:
        chest_g = _signal(channels["chest_az"], "chest_az") / G0
        value, time_s = peak(chest_g, fs, t0)
        out.append(_upper("chest_az_peak", value, "g", lim.chest_peak_g, time_s, "+az headward"))
        if chest_g.size >= clip_samples(fs, lim.clip_duration_s):
            clip = clip_3ms(chest_g, fs, lim.clip_duration_s, lim.clip_mode)
            out.append(_upper("chest_az_3ms", clip, "g", lim.chest_3ms_g, None,
                              f"{lim.clip_mode} {lim.clip_duration_s * 1e3:g} ms clip"))
        else:
            out.append(Criterion("chest_az_3ms", math.nan, "g", lim.chest_3ms_g, None, None,
                                 f"{lim.clip_mode} {lim.clip_duration_s * 1e3:g} ms clip"))

    head_axes = ("head_ax", "head_ay", "head_az")
    if all(k in channels for k in head_axes):
        parts = [_signal(channels[k], k) for k in head_axes]
        head_g = np.sqrt(sum(p * p for p in parts)) / G0
        source = "resultant head acceleration"
    elif "head_az" in channels:
        head_g = np.abs(_signal(channels["head_az"], "head_az")) / G0
        source = "|head_az|"
    else:
        head_g = None
    if head_g is not None:
        for name, window, limit in (("hic15", lim.hic15_window_s, lim.hic15),
                                    ("hic36", lim.hic36_window_s, lim.hic36)):
            value, t1, t2 = hic(head_g, fs, window)
            out.append(_upper(name, value, "-", limit, t0 + t1,
                              f"{source}, window {t0 + t1:.5f}..{t0 + t2:.5f} s"))

    if "seat_stroke" in channels:
        stroke = _signal(channels["seat_stroke"], "seat_stroke")
        threshold = lim.seat_stroke_m - lim.bottoming_tolerance_m
        out.append(_stroke("seat_stroke_max", stroke, fs, t0, lim.seat_stroke_m,
                           lim.bottoming_tolerance_m, "pass if not bottomed out"))
        reached = np.flatnonzero(stroke >= threshold)
        bottomed = reached.size > 0
        out.append(Criterion("seat_bottomed_out", 1.0 if bottomed else 0.0, "bool", 0.0,
                             not bottomed, t0 + reached[0] / fs if bottomed else None,
                             f"bottomed when stroke >= {threshold:.4f} m"))

    subfloor = [k for k in ("subfloor_stroke_front", "subfloor_stroke_rear") if k in channels]
    if subfloor:
        strokes = {k: _signal(channels[k], k) for k in subfloor}
        worst = max(subfloor, key=lambda k: strokes[k].max())
        out.append(_stroke("subfloor_stroke_max", strokes[worst], fs, t0, lim.subfloor_stroke_m,
                           lim.bottoming_tolerance_m, f"from {worst}; pass if not bottomed out"))
    n = max((np.asarray(v).size for v in channels.values()), default=0)
    return [_judged(_classed(c, channels, classes or {}), n / fs, minimum_duration(c.name, lim))
            for c in out]


def _classed(c: Criterion, channels: Mapping, classes: Mapping[str, int | None]) -> Criterion:
    spec = CRITERION_INPUTS[c.name]
    used = {classes.get(cid) for cid in spec.channels if cid in channels}
    cfc = used.pop() if len(used) == 1 else None
    if cfc == spec.cfc:
        return dataclasses.replace(c, cfc=cfc)
    got = "unfiltered or of unknown class" if cfc is None else f"at CFC {cfc}"
    note = f"computed {got}, not at the CFC {spec.cfc} its standard names"
    return dataclasses.replace(c, cfc=cfc, note=f"{c.note}; {note}" if c.note else note)


def warm_up(channels: Iterable[str]) -> None:
    """Load the compiled kernels :func:`evaluate_raw` runs on ``channels`` now (the first call
    costs ~0.2 s, ~50 times a later one), not in a live test's first report: one call on a
    short synthetic record at the lowest rate every CFC class takes, its result dropped."""
    fs = 10.0 * max(CFC_CLASSES)
    wave = np.sin(np.linspace(0.0, 3.0, pad_samples(fs) + 64))
    evaluate_raw({cid: wave for cid in channels}, fs)


def evaluate_raw(channels: Mapping[str, np.ndarray], fs: float, t0: float = 0.0,
                 limits: DropLimits | None = None, variant: str = "sae",
                 cfc: int | None = None, names: Iterable[str] | None = None) -> list[Criterion]:
    """Criteria of raw (unfiltered) channels, each read CFC-filtered (SAE J211-1 filter,
    ``variant`` "sae" or ISO 6487 "iso") at the class its standard names, or at ``cfc`` for
    every channel when given.  A class needs a sample rate of at least 10 x CFC: below it the
    highest class the rate allows is used (and each criterion says so), below CFC 60's the
    channels are evaluated unfiltered.  A record shorter than the filter's start-up rule needs
    (``pad_samples(fs) + 1``) gives its criteria as not evaluable.

    ``names``: only the channels these criteria read are filtered and evaluated (a design loop
    that judges two criteria filters two channels); the result holds every criterion of those
    channels (e.g. ``chest_az_3ms`` with ``chest_az_peak``), each the value of a full call."""
    fs = _rate(fs)
    allowed = [c for c in CFC_CLASSES if 10 * c <= fs]
    if names is not None:
        channels = {cid: channels[cid] for cid in channels_read(channels, names)}
    read = {cid: min(cfc or c, max(allowed)) for cid, c in channels_read(channels).items()
            } if allowed else {}
    if not allowed:
        return evaluate(dict(channels), fs, t0, limits)
    n = max((np.asarray(channels[cid]).size for cid in read), default=0)
    if n <= pad_samples(fs):
        short = evaluate({cid: channels[cid] for cid in read}, fs, t0, limits)
        note = f"{n} samples are too few to CFC-filter (needs {pad_samples(fs) + 1})"
        return [dataclasses.replace(c, passed=None, evaluable=False,
                                    note=f"{c.note}; {note}" if c.note else note) for c in short]
    filtered = {cid: cfc_filter(channels[cid], fs, c, variant) for cid, c in read.items()}
    return evaluate(filtered, fs, t0, limits, classes=read)


def minimum_duration(name: str, limits: DropLimits | None = None) -> float:
    """Seconds of data a criterion needs before it can be judged: the HIC window, one DRI
    period (2π/ω, the model's response to a pulse is not over before it) and, for every other
    criterion, the 3 ms clip (a peak of a shorter record says nothing of a test)."""
    lim = limits or DropLimits()
    return {"hic15": lim.hic15_window_s, "hic36": lim.hic36_window_s,
            "dri": 2 * math.pi / lim.dri_omega}.get(name, lim.clip_duration_s)


def _judged(c: Criterion, duration_s: float, needed_s: float) -> Criterion:
    # samples are instants: a record of n samples at fs spans n/fs (the 3 ms clip needs 37.5)
    if duration_s + 1e-12 >= needed_s and math.isfinite(c.value):
        return c
    note = f"needs {needed_s * 1e3:.3g} ms of data, has {duration_s * 1e3:.3g} ms"
    return dataclasses.replace(c, passed=None, evaluable=False,
                               note=f"{c.note}; {note}" if c.note else note)
