"""Energy bookkeeping of a model run: kinetic, potential, stored elastic and dissipated energy."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim_nodes.solver.model import ELEMENT_FAMILY, TRANSLATIONAL, RawResult


@dataclass(frozen=True)
class EnergyHistory:
    """Energies in J on the channel time base.

    ``potential`` is gravitational, zero in the configuration of first ground contact, so it is
    ``M g h`` at release; ``stored`` is the recoverable elastic energy of all elements;
    ``dissipated`` maps each element family (ground, subfloor, seat_ea, seat_pan, cushion, atd,
    restraint) to the work done on it that is not recoverable, and ``"total"`` to their sum.
    Conservation: ``kinetic + potential + stored + dissipated["total"]`` equals ``M g h``.
    """

    kinetic: np.ndarray
    potential: np.ndarray
    stored: np.ndarray
    dissipated: dict[str, np.ndarray]
    released: float  # M g h, J

    @property
    def balance_error(self) -> np.ndarray:
        """(kinetic + potential + stored + dissipated − M g h) / (M g h) per sample."""
        total = self.kinetic + self.potential + self.stored + self.dissipated["total"]
        return (total - self.released) / self.released


def energy_history(raw: RawResult, height_m: float) -> EnergyHistory:
    """Energy history of a raw model run from a drop of ``height_m``."""
    m = raw.model
    kinetic = 0.5 * (raw.velocity ** 2) @ m.mass
    potential = m.gravity * (raw.displacement[:, TRANSLATIONAL] @ m.mass[TRANSLATIONAL])
    stored = raw.stored.sum(axis=1)
    lost = raw.work - raw.stored
    dissipated: dict[str, np.ndarray] = {}
    for element, family in ELEMENT_FAMILY.items():
        dissipated[family] = dissipated.get(family, 0.0) + lost[:, element]
    dissipated["total"] = lost.sum(axis=1)
    released = m.gravity * height_m * float(m.mass[TRANSLATIONAL].sum())
    return EnergyHistory(kinetic, potential, stored, dissipated, released)
