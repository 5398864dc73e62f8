"""An element law along a prescribed deflection history: a component test's force.

The kernel's laws (:mod:`sim_nodes.solver.laws`) run here as they run in a rig, their state
carried from sample to sample, so a law fitted to component tests through this function is the
law the rig integrates."""
from __future__ import annotations

import numpy as np
from numba import njit

from sim_nodes.solver import laws


@njit(cache=True, error_model="numpy")
def _history(law, row, delta, rate):
    state = np.zeros(laws.N_STATE)
    aux = np.zeros(laws.N_AUX)
    out = np.empty(delta.size)
    for n in range(delta.size):
        out[n] = laws.law_force(law, row, 0, delta[n], rate[n], state, 0, aux, 0)
    return out


def force_history(law: str, row: np.ndarray, delta: np.ndarray, rate: np.ndarray) -> np.ndarray:
    """Force of law ``law`` (a name of :data:`~sim_nodes.solver.laws.LAWS`; its packed ``row``)
    at each sample of the deflection ``delta`` (m, compression +) moving at ``rate`` (m/s),
    starting unloaded, N.  For the laws without step-dependent coefficients (not ``qlv``: its
    memory needs the step, :func:`sim_nodes.solver.elements.qlv_force_history`)."""
    entry = laws.LAWS[law]
    if law == "qlv":
        raise ValueError("qlv takes its step: elements.qlv_force_history")
    d = np.ascontiguousarray(delta, dtype=np.float64)
    r = np.ascontiguousarray(rate, dtype=np.float64)
    if d.shape != r.shape:
        raise ValueError("delta and rate must have one shape")
    return _history(entry.id, np.ascontiguousarray(row, dtype=np.float64), d.ravel(),
                    r.ravel()).reshape(d.shape)
