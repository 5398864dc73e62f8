"""LS-DYNA low-density foam (MAT_057) fitted to cushion component tests.

The law is the solver's ``low_density_foam`` (:mod:`sim_nodes.solver.laws`), evaluated along each
test's deflection history by the same compiled code the rig runs
(:func:`sim_nodes.solver.prescribed.force_history`). Fitted to every test at once (each weighted
by its peak force and length, as the QLV fit): the tabulated loading curve (``knots`` nominal
stresses at equal strain steps up to the largest strain the tests reach, non-decreasing), the
hysteretic unloading HU and its SHAPE, and the rate damping DAMP. Given, not fitted: the pad's
thickness and contact area, the foam's density (it scales DAMP's viscosity), the solid thickness
and the compacted foam's bottoming stiffness, which the tests do not reach.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from rig_nodes.core.design.cushion import CushionDataError, CushionTest, fit_weights

LAW_TEXT = (
    "LS-DYNA MAT_LOW_DENSITY_FOAM (MAT_057) at a contact area: e = d / thickness_m; loading: the "
    "nominal stress s_l(e) through (0, 0) and curve_stress_pa at equal strain steps up to "
    "curve_strain_max (then along its last piece); below the largest strain reached, "
    "(1 - (1 - hysteretic_unloading)(1 - (W(e)/W(e_max))^unloading_shape)) s_l(e), W the loading "
    "curve's energy density; rate damping damping * sqrt(density_kgpm3 * ds_l/de) * dd/dt; past "
    "thickness_m - solid_thickness_m the compacted foam adds bottoming_stiffness_npm; "
    "F = area_m2 (s + s_v) + bottoming, compression only. SI units: m, s, N, Pa.")
DEFAULT_KNOTS = 8
SOLID_FRACTION = 0.1  # assumed default solid thickness: 10 % of the pad (compacted foam)
BOTTOMING_NPM = 5.0e7  # assumed default: the compacted foam stops the indenter
HU_BOUNDS = (0.0, 1.0)
SHAPE_BOUNDS = (0.2, 10.0)
DAMP_BOUNDS = (0.0, 0.5)  # LS-DYNA's recommended range of DAMP is 0.05-0.5


@dataclass(frozen=True)
class FoamFit:
    """The fitted law's section (the ``low_density_foam`` keys at the indenter's area) and
    the weighted least-squares cost."""

    section: dict
    cost: float

    def force(self, test: CushionTest) -> np.ndarray:
        """The law's force along ``test``'s deflection history, N."""
        return foam_force(self.section, test)

    def scaled(self, area_m2: float) -> dict:
        """The section at another contact area (forces scale with it; strains do not)."""
        return {**self.section, "area_m2": float(area_m2)}


def foam_force(section: dict, test: CushionTest) -> np.ndarray:
    """Force of the ``low_density_foam`` law ``section`` along ``test``, N."""
    from sim_nodes.solver import laws
    from sim_nodes.solver.prescribed import force_history

    row = laws.LAWS["low_density_foam"].row(section)
    return force_history("low_density_foam", row, test.delta, test.rate)


def _section(x: np.ndarray, base: dict, knots: int) -> dict:
    stresses = np.cumsum(x[:knots])
    return {**base, "curve_stress_pa": [float(s) for s in stresses],
            "hysteretic_unloading": float(x[knots]), "unloading_shape": float(x[knots + 1]),
            "damping": float(x[knots + 2])}


def fit_low_density_foam(tests: Sequence[CushionTest], thickness_m: float, area_m2: float,
                         density_kgpm3: float, knots: int = DEFAULT_KNOTS,
                         solid_thickness_m: float | None = None,
                         bottoming_stiffness_npm: float = BOTTOMING_NPM) -> FoamFit:
    """Fit MAT_057's loading curve, HU, SHAPE and DAMP to every test at once (forces at the
    indenter's ``area_m2``; ``solid_thickness_m`` default :data:`SOLID_FRACTION` of the pad)."""
    if not 2 <= knots <= _max_knots():
        raise CushionDataError(f"knots must be 2..{_max_knots()}, got {knots}")
    solid = SOLID_FRACTION * thickness_m if solid_thickness_m is None else solid_thickness_m
    if not 0.0 < solid < thickness_m:
        raise CushionDataError("the solid thickness must lie between 0 and the pad's thickness")
    strain_max = max(float(np.max(t.delta)) for t in tests) / thickness_m
    if not 0.0 < strain_max < 1.0:
        raise CushionDataError(f"the tests reach a strain of {strain_max:.3g}: a loading curve "
                               f"needs one in (0, 1) of --thickness-m")
    base = {"thickness_m": float(thickness_m), "area_m2": float(area_m2),
            "curve_strain_max": float(strain_max), "density_kgpm3": float(density_kgpm3),
            "solid_thickness_m": float(solid), "bottoming_stiffness_npm":
                float(bottoming_stiffness_npm), "gap_m": 0.0}
    weights = fit_weights(tests)

    def residuals(x: np.ndarray) -> np.ndarray:
        section = _section(x, base, knots)
        return np.concatenate([(foam_force(section, t) - t.force) * w
                               for t, w in zip(tests, weights, strict=True)])

    # start: the slowest test's loading branch, as nominal stress at the knots' strains
    slowest = min(tests, key=lambda t: np.max(np.abs(t.rate)))
    loading = slowest.rate > 0.0
    eps, stress = slowest.delta[loading] / thickness_m, slowest.force[loading] / area_m2
    order = np.argsort(eps)
    at = strain_max * np.arange(1, knots + 1) / knots
    guess = np.maximum.accumulate(np.maximum(np.interp(at, eps[order], stress[order]), 0.0))
    increments = np.diff(guess, prepend=0.0)
    scale = max(float(guess[-1]), 1.0)
    x0 = np.concatenate([np.maximum(increments, 1e-6 * scale), [0.5, 1.0, 0.1]])
    lo = np.concatenate([np.zeros(knots), [HU_BOUNDS[0], SHAPE_BOUNDS[0], DAMP_BOUNDS[0]]])
    hi = np.concatenate([np.full(knots, np.inf), [HU_BOUNDS[1], SHAPE_BOUNDS[1],
                                                  DAMP_BOUNDS[1]]])
    fit = least_squares(residuals, x0, bounds=(lo, hi), x_scale="jac", method="trf",
                        max_nfev=200 * x0.size, ftol=1e-12, xtol=1e-12, gtol=1e-12)
    return FoamFit(_section(fit.x, base, knots), float(fit.cost))


def _max_knots() -> int:
    from sim_nodes.solver import laws

    return laws.LDF_MAX_KNOTS
