"""Cushion characterisation from component tests (AFRL step 1a; the Aerospace 2020 tests).

A component test is a CSV ``time_s,deflection_m,force_n`` (SI units, compression +) of an
indenter on a foam specimen: a static ramp, a constant-speed compression, or a drop of a known
mass. Two models are fitted to all tests at once:

* the study's regression polynomial ``F(δ, δ̇) = Σ a_ij δ^i δ̇^j`` (linear least squares);
* a QLV law (:mod:`.qlv`): an elastic law Fe(δ) — exponential ``A (e^(Bδ) − 1)`` plus the
  densification term ``D ε³/(1 − ε)``, or the cubic ``c1 δ + c2 δ² + c3 δ³`` plus densification —
  and an N-term Prony series with G(0) = 1 (nonlinear least squares, each test weighted alike).

Goodness per test: R², RMS error normalised by the test's force range, ISO/TS 18571 R. Forces
scale with contact area (specimen → seat: × seat area / indenter area; deflections and G(t)
unchanged); a cover on a foam is two layers in series (:func:`series_law`).
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.optimize import brentq, least_squares

from msgs_py.errors import InputError
from rig_nodes.core.design.qlv import ElasticLaw, Prony, QlvLaw

CSV_COLUMNS = ("time_s", "deflection_m", "force_n")
QUASI_STATIC_SPEED = 0.01  # m/s: a test whose peak rate stays below this is a static ramp
ISO_MAX_DURATION_S = 1.0  # longer (quasi-static) tests are ISO-rated on a time-normalised grid
ISO_NORMALISED_SAMPLES = 2000


class CushionDataError(InputError):
    """A component-test file cannot be used (one line naming the file and line)."""


@dataclass(frozen=True)
class CushionTest:
    name: str
    t: np.ndarray
    delta: np.ndarray
    force: np.ndarray

    @property
    def rate(self) -> np.ndarray:
        return np.gradient(self.delta, self.t)

    @property
    def kind(self) -> str:
        return "static" if np.max(np.abs(self.rate)) < QUASI_STATIC_SPEED else "dynamic"


def read_test_csv(path: str | Path) -> CushionTest:
    """Read a ``time_s,deflection_m,force_n`` CSV (time strictly increasing, finite values)."""
    path = Path(path)
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except FileNotFoundError:
        raise CushionDataError(f"no such file: {path}") from None
    except (OSError, UnicodeDecodeError) as err:
        raise CushionDataError(f"{path}: cannot read ({err})") from None
    if not lines:
        raise CushionDataError(f"{path}: empty file")
    header = tuple(c.strip() for c in lines[0].split(","))
    if header != CSV_COLUMNS:
        raise CushionDataError(f"{path}: line 1: expected header {','.join(CSV_COLUMNS)}, "
                               f"got {lines[0].strip()!r}")
    rows = []
    for k, line in enumerate(lines[1:], start=2):
        parts = line.split(",")
        try:
            row = [float(p) for p in parts]
        except ValueError:
            raise CushionDataError(f"{path}: line {k}: not three numbers") from None
        if len(row) != 3 or not all(math.isfinite(v) for v in row):
            raise CushionDataError(f"{path}: line {k}: expected three finite numbers")
        rows.append(row)
    if len(rows) < 10:
        raise CushionDataError(f"{path}: needs at least 10 samples, got {len(rows)}")
    table = np.array(rows)
    bad = np.flatnonzero(np.diff(table[:, 0]) <= 0)
    if bad.size:
        raise CushionDataError(f"{path}: line {bad[0] + 3}: time does not increase")
    if np.max(table[:, 1]) <= 0:
        raise CushionDataError(f"{path}: the deflection never becomes positive (compression +)")
    return CushionTest(path.stem, table[:, 0].copy(), table[:, 1].copy(), table[:, 2].copy())


def write_test_csv(path: str | Path, test: CushionTest) -> None:
    from rig_nodes.core.io.atomic import atomic_write_text

    rows = zip(test.t.tolist(), test.delta.tolist(), test.force.tolist(), strict=True)
    body = "\n".join(f"{t!r},{d!r},{f!r}" for t, d, f in rows)
    atomic_write_text(path, ",".join(CSV_COLUMNS) + "\n" + body + "\n")


# --- goodness of fit ----------------------------------------------------------------------------
@dataclass(frozen=True)
class Goodness:
    r2: float
    nrmse: float
    iso_r: float | None
    iso_basis: str

    def to_dict(self) -> dict:
        return {"r2": self.r2, "nrmse": self.nrmse, "iso18571_r": self.iso_r,
                "iso18571_basis": self.iso_basis}


def goodness(test: CushionTest, predicted: np.ndarray) -> Goodness:
    from rig_nodes.core.compare import ComparisonError, iso18571, iso18571_resampled

    measured = test.force
    residual = predicted - measured
    ss_tot = float(np.sum((measured - measured.mean()) ** 2))
    r2 = 1.0 - float(np.sum(residual ** 2)) / ss_tot if ss_tot > 0 else float("nan")
    span = float(measured.max() - measured.min())
    nrmse = float(np.sqrt(np.mean(residual ** 2)) / span) if span > 0 else float("nan")
    duration = float(test.t[-1] - test.t[0])
    try:
        if duration <= ISO_MAX_DURATION_S:
            grid = np.linspace(test.t[0], test.t[-1], max(int(duration * 10000) + 1, 20))
            ref, tst = np.interp(grid, test.t, measured), np.interp(grid, test.t, predicted)
            iso = iso18571_resampled(ref, tst, 10000.0).R
            basis = "10 kHz"
        else:
            grid = np.linspace(test.t[0], test.t[-1], ISO_NORMALISED_SAMPLES)
            ref, tst = np.interp(grid, test.t, measured), np.interp(grid, test.t, predicted)
            iso = iso18571(ref, tst, 10000.0).R
            basis = f"time-normalised to {ISO_NORMALISED_SAMPLES} samples (quasi-static test)"
    except ComparisonError:
        iso, basis = None, "undefined"
    return Goodness(r2, nrmse, None if iso is None else float(iso), basis)


# --- the study's regression polynomial F(δ, δ̇) -------------------------------------------------
@dataclass(frozen=True)
class RegressionPolynomial:
    """``F = Σ coefficients[(i, j)] δ^i δ̇^j`` (δ in m, δ̇ in m/s, F in N)."""

    terms: tuple[tuple[int, int], ...]
    coefficients: tuple[float, ...]

    def force(self, delta: np.ndarray, rate: np.ndarray) -> np.ndarray:
        return _design(delta, rate, self.terms) @ np.asarray(self.coefficients)

    def scaled(self, factor: float) -> RegressionPolynomial:
        return RegressionPolynomial(self.terms, tuple(c * factor for c in self.coefficients))

    def to_dict(self) -> dict:
        return {"law": "F = sum a_ij * deflection_m**i * rate_mps**j (N)",
                "terms": [{"i": i, "j": j, "a": c} for (i, j), c in
                          zip(self.terms, self.coefficients, strict=True)]}


def _design(delta: np.ndarray, rate: np.ndarray, terms) -> np.ndarray:
    return np.stack([delta ** i * rate ** j for i, j in terms], axis=-1)


def fit_regression(tests: Sequence[CushionTest], deflection_degree: int = 3,
                   rate_degree: int = 2) -> RegressionPolynomial:
    """Least squares over every sample, each test weighted alike; no constant term."""
    terms = tuple((i, j) for j in range(rate_degree + 1) for i in range(deflection_degree + 1)
                  if (i, j) != (0, 0) and i + j <= max(deflection_degree, rate_degree) + 1)
    rows, rhs = [], []
    for test in tests:
        weight = 1.0 / (np.max(np.abs(test.force)) * math.sqrt(test.t.size))
        rows.append(_design(test.delta, test.rate, terms) * weight)
        rhs.append(test.force * weight)
    a = np.vstack(rows)
    scale = np.max(np.abs(a), axis=0)
    scale[scale == 0] = 1.0
    coef, *_ = np.linalg.lstsq(a / scale, np.concatenate(rhs), rcond=None)
    return RegressionPolynomial(terms, tuple(float(c) for c in coef / scale))


# --- QLV fit ------------------------------------------------------------------------------------
@dataclass(frozen=True)
class QlvFit:
    law: QlvLaw
    cost: float
    family: str


def _stick_breaking(s: np.ndarray) -> tuple[float, tuple[float, ...]]:
    weights, rest = [], 1.0
    for si in s:
        weights.append(rest * si)
        rest *= 1.0 - si
    return rest, tuple(weights)


def _law_of(x: np.ndarray, family: str, thickness: float, n_terms: int,
            strain_cap: float) -> QlvLaw:
    if family == "exponential":
        a, b, dens = math.exp(x[0]), math.exp(x[1]), x[2]
        elastic = ElasticLaw(thickness, a, b, (0.0, 0.0, 0.0), dens, strain_cap)
        k = 3
    else:
        elastic = ElasticLaw(thickness, 0.0, 0.0, (x[0], x[1], x[2]), x[3], strain_cap)
        k = 4
    g_inf, weights = _stick_breaking(x[k:k + n_terms])
    taus = tuple(math.exp(v) for v in x[k + n_terms:k + 2 * n_terms])
    return QlvLaw(elastic, Prony(g_inf, weights, taus))


WEIGHTING = "each test alike (residual / peak force / sqrt(samples))"


def fit_weights(tests: Sequence[CushionTest]) -> list[float]:
    """The residual weight of each test in a fit (:data:`WEIGHTING`): every test counts alike,
    whatever its force and length."""
    return [1.0 / (np.max(np.abs(t.force)) * math.sqrt(t.t.size)) for t in tests]


def fit_qlv(tests: Sequence[CushionTest], thickness_m: float, family: str = "exponential",
            n_terms: int = 2, strain_cap: float = 0.95, starts: int = 3) -> QlvFit:
    """Fit Fe and the Prony series to every test at once (each weighted by its peak force and
    length), from ``starts`` spreads of initial time constants; the best fit is kept."""
    if family not in ("exponential", "polynomial"):
        raise CushionDataError(f"unknown elastic law {family!r} (exponential or polynomial)")
    if n_terms < 1:
        raise CushionDataError("the Prony series needs at least one term")
    weights = fit_weights(tests)
    slowest = min(tests, key=lambda t: np.max(np.abs(t.rate)))
    dmax = max(float(np.max(t.delta)) for t in tests)
    fmax = float(np.max(slowest.force))
    durations = [float(t.t[-1] - t.t[0]) for t in tests]
    dt_min = min(float(np.min(np.diff(t.t))) for t in tests)
    tau_lo = max(5.0 * dt_min, 1e-4)
    tau_hi = max(min(max(durations), 10.0), 10 * tau_lo)

    def residuals(x: np.ndarray) -> np.ndarray:
        law = _law_of(x, family, thickness_m, n_terms, strain_cap)
        return np.concatenate([(law.force(t.t, t.delta) - t.force) * w
                               for t, w in zip(tests, weights, strict=True)])

    if family == "exponential":
        b0 = 3.0 / dmax
        elastic0 = [math.log(2.0 * fmax / math.expm1(b0 * dmax)), math.log(b0), 0.0]
        lo_e = [math.log(1e-6), math.log(1e-2), 0.0]
        hi_e = [math.log(1e9), math.log(1e4), 1e9]
    else:
        elastic0 = [2.0 * fmax / dmax, 0.0, 0.0, 0.0]
        lo_e, hi_e = [0.0] * 4, [np.inf] * 4
    best = None
    for start in range(starts):
        spread = 10.0 ** ((start - (starts - 1) / 2.0) * 0.5)
        taus0 = np.geomspace(tau_lo * 3, tau_hi / 10, n_terms) * spread
        taus0 = np.clip(taus0, tau_lo * 1.01, tau_hi * 0.99)
        s0 = [0.3] * n_terms
        x0 = np.array(elastic0 + s0 + list(np.log(taus0)))
        lo = lo_e + [0.0] * n_terms + [math.log(tau_lo)] * n_terms
        hi = hi_e + [1.0] * n_terms + [math.log(tau_hi)] * n_terms
        fit = least_squares(residuals, x0, bounds=(lo, hi), x_scale="jac", method="trf",
                            max_nfev=400 * len(x0), ftol=1e-12, xtol=1e-12, gtol=1e-12)
        if best is None or fit.cost < best.cost:
            best = fit
    law = _law_of(best.x, family, thickness_m, n_terms, strain_cap)
    # order the terms by time constant
    order = np.argsort(law.prony.tau_s)
    prony = Prony(law.prony.g_inf, tuple(law.prony.weights[i] for i in order),
                  tuple(law.prony.tau_s[i] for i in order))
    return QlvFit(QlvLaw(law.elastic, prony), float(best.cost), family)


# --- layers in series ----------------------------------------------------------------------------
def _inverse(law: ElasticLaw, force: float) -> float:
    """Deflection at which ``law`` carries ``force``."""
    if force <= 0:
        return 0.0
    hi = law.thickness_m * law.strain_cap
    while float(law.force(np.array([hi]))[0]) < force:
        hi *= 1.5
    return brentq(lambda d: float(law.force(np.array([d]))[0]) - force, 0.0, hi, xtol=1e-12)


def series_split(cover: ElasticLaw, foam: ElasticLaw, total: np.ndarray,
                 n_grid: int = 400) -> np.ndarray:
    """The cover's share of a total deflection of the stack when both layers carry the same
    elastic force (deflections add)."""
    f_top = min(float(law.force(np.array([0.999 * law.strain_cap * law.thickness_m]))[0])
                for law in (cover, foam))
    forces = np.linspace(0.0, f_top, n_grid)
    d_cover = np.array([_inverse(cover, f) for f in forces])
    d_total = d_cover + np.array([_inverse(foam, f) for f in forces])
    return np.interp(total, d_total, d_cover)


def series_law(cover: QlvLaw, foam: QlvLaw, speeds: Sequence[float] = (0.001, 0.1, 1.0, 4.0),
               n_terms: int = 2) -> QlvLaw:
    """One QLV law equivalent to ``cover`` on ``foam``: two layers in series.

    The stack's constant-speed compressions (``speeds``, to 60 % of the stack height) are
    computed with the deflection split between the layers at equal elastic force and each
    layer's own QLV history; a single exponential law with densification is fitted to them.
    Exact when both layers share one G(t) (then the stack is QLV with the series elastic law);
    otherwise the split neglects the layers' different relaxation, and the fit reports how well
    one law represents the stack.
    """
    from rig_nodes.core.design.qlv import qlv_force

    thickness = cover.elastic.thickness_m + foam.elastic.thickness_m
    tests = []
    for v in speeds:
        t = np.linspace(0.0, 0.6 * thickness / v, 1200)
        total = v * t
        d_cover = series_split(cover.elastic, foam.elastic, total)
        f_cover = qlv_force(t, cover.elastic.force(d_cover), cover.prony)
        f_foam = qlv_force(t, foam.elastic.force(total - d_cover), foam.prony)
        tests.append(CushionTest(f"series-{v:g}", t, total, 0.5 * (f_cover + f_foam)))
    return fit_qlv(tests, thickness, "exponential", n_terms).law


# --- the cushion parameter file -----------------------------------------------------------------
FILE_FORMAT = "rigtwin-cushion/1"
INDENTER_AREA_M2 = 0.0322580  # the study's 50 in² circular indenter foot
LAW_TEXT = (
    "QLV (AFRL cushion design method, Eq. 1): F(t) = integral_0^t G(t - s) dFe/dd(d(s)) dd/ds ds, "
    "G(t) = g_inf + sum_i weights[i] exp(-t / tau_s[i]), G(0) = g_inf + sum(weights) = 1; "
    "Fe(d) = exponential_a_n (exp(exponential_b_per_m d) - 1) + c1 d + c2 d^2 + c3 d^3 "
    "+ densification_n e^3 / (1 - e), e = d / thickness_m, continued along its tangent past "
    "strain_cap; Fe(d <= 0) = 0; compression only. SI units: m, s, N.")


def law_mapping(law: QlvLaw) -> dict:
    """The scenario's ``cushion`` section for ``law`` (plain floats)."""
    e, p = law.elastic, law.prony
    return {"thickness_m": float(e.thickness_m),
            "elastic": {"exponential_a_n": float(e.exponential_a_n),
                        "exponential_b_per_m": float(e.exponential_b_per_m),
                        "polynomial_coefficients": [float(c) for c in e.polynomial_coefficients],
                        "densification_n": float(e.densification_n),
                        "strain_cap": float(e.strain_cap)},
            "prony": {"g_inf": float(p.g_inf), "weights": [float(w) for w in p.weights],
                      "tau_s": [float(t) for t in p.tau_s]}}


def law_from_mapping(section: dict) -> QlvLaw:
    e, p = section["elastic"], section["prony"]
    weights = tuple(float(w) for w in p["weights"])
    # the file stores floats rounded by YAML: renormalise G(0) = 1 within its tolerance
    return QlvLaw(ElasticLaw(float(section["thickness_m"]), float(e["exponential_a_n"]),
                             float(e["exponential_b_per_m"]),
                             tuple(float(c) for c in e["polynomial_coefficients"]),
                             float(e["densification_n"]), float(e["strain_cap"])),
                  Prony(float(p["g_inf"]), weights, tuple(float(t) for t in p["tau_s"])))


def read_cushion_file(path: str | Path) -> QlvLaw:
    """The seat-level law of a cushion parameter file (its ``cushion`` section)."""
    import yaml

    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise CushionDataError(f"no such cushion file: {path}") from None
    except yaml.YAMLError:
        raise CushionDataError(f"{path}: not valid YAML") from None
    if not isinstance(data, dict) or data.get("format") != FILE_FORMAT:
        raise CushionDataError(f"{path}: not a {FILE_FORMAT} cushion file")
    try:
        return law_from_mapping(data["cushion"])
    except (KeyError, TypeError, ValueError) as err:
        raise CushionDataError(f"{path}: bad cushion section ({err})") from None
