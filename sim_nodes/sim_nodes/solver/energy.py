"""Energy bookkeeping of a model run: kinetic, potential, stored elastic and dissipated energy."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim_nodes.solver.model import RawResult


@dataclass(frozen=True)
class EnergyHistory:
    """Energies in J on the channel time base.

    ``potential`` is gravitational, zero in the configuration of time zero, so it is ``M g h``
    at release; ``stored`` is the recoverable elastic energy of all elements; ``dissipated``
    maps each element family to the work done on it that is not recoverable, and ``"total"`` to
    their sum; ``base_work`` the work a prescribed base did on the rig; ``leapfrog`` the
    integrator's kinetic-energy term ``Σ m h² a²/8``.  ``released`` is the energy at the start.
    """

    kinetic: np.ndarray
    potential: np.ndarray
    stored: np.ndarray
    dissipated: dict[str, np.ndarray]
    base_work: np.ndarray
    leapfrog: np.ndarray
    released: float

    @property
    def balance_error(self) -> np.ndarray:
        """Relative error of the discrete energy balance per sample: (kinetic − leapfrog term +
        potential + stored + dissipated − base work − start) / start.  The leapfrog conserves
        this exactly (the trapezoid work of the elements telescopes), so it shows round-off and
        bookkeeping errors only."""
        total = self.kinetic - self.leapfrog + self.potential + self.stored \
            + self.dissipated["total"] - self.base_work
        start = total[0] if self.released == 0 else self.kinetic[0] - self.leapfrog[0] \
            + self.potential[0] + self.stored[0] + self.dissipated["total"][0]
        return (total - start) / self.scale

    @property
    def balance_error_plain(self) -> np.ndarray:
        """The same with the plain kinetic energy ½ m v²: the leapfrog's O(h²) deviation."""
        return self.balance_error + (self.leapfrog - self.leapfrog[0]) / self.scale

    @property
    def scale(self) -> float:
        return max(self.released, float(np.abs(self.base_work).max()), 1e-12)


def energy_history(raw: RawResult) -> EnergyHistory:
    """Energy history of a raw model run (per family when the run kept its full state)."""
    e = raw.energy
    kinetic, leapfrog, potential, stored, work, base_work = (e[:, i] for i in range(6))
    dissipated: dict[str, np.ndarray] = {}
    if raw.work.shape[0]:
        lost = raw.work - raw.stored
        for k, family in enumerate(raw.model.topology.element_families):
            dissipated[family] = dissipated.get(family, 0.0) + lost[:, k]
    dissipated["total"] = work - stored
    released = float(kinetic[0] + potential[0] + work[0])
    return EnergyHistory(kinetic, potential, stored, dissipated, base_work, leapfrog, released)
