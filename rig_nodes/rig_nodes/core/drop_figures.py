"""The drop-test figures the calibration targets (Aerospace 2020), measured from channels the
way a lab reads them off its recording: no solver internals, so they apply to tests too."""
from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from msgs_py.channelset import ChannelSet
from rig_nodes.core.criteria import find_major_peaks

# The seat "starts stroking" once its potentiometer passes 2 mm: the absorber's elastic
# deflection at its plateau load is about 1.2 mm, so this is about 1 mm of plastic stroke.
STROKE_START_M = 0.002
# The subfloor "has crushed" once the summed crush of both column pairs is at 99 % of its
# maximum (at 95 % the last millimetres of a crush that is still going on would count as done).
CRUSH_DONE_FRACTION = 0.99
STROKING_RATE_FRACTION = 0.2  # "stroking" = faster than 20 % of the peak stroke rate
# An absorber crushes only where its stroke is at the deepest it has reached (within 10x the
# DAQ's 0.1 mm stroke noise): a bucket that rebounds and falls back onto its crushed absorber
# strokes fast with no load until it is back at its set
CRUSH_DEPTH_TOLERANCE_M = 0.001
# The residual strokes are the stroke channels' last samples; a lab measures them with the rig at
# rest. The floor's speed on its columns at the record's end is the least-squares slope of each
# subfloor stroke channel over its last RESIDUAL_WINDOW_S (DAQ noise of 0.1 mm leaves ~1 mm/s);
# faster than RESIDUAL_REST_SPEED_MPS (0.2 mm over the window), the residuals are a snapshot of
# a floor still moving
RESIDUAL_WINDOW_S = 0.02
RESIDUAL_REST_SPEED_MPS = 0.01
# Families of elements that carry the seat (and what is on it) down to the ground: not part of
# the mass the seat's absorber decelerates (:func:`lumbar_share`)
SUPPORT_FAMILIES = ("ground", "subfloor", "seat_ea")


@dataclass(frozen=True)
class DropTarget:
    """A published figure of the drop test and the band the twin is held to."""

    key: str  # a DropFigures field
    label: str
    display_scale: float  # SI value x this = the value as the label shows it
    published: str
    low: float
    high: float

    @property
    def value(self) -> float:
        return 0.5 * (self.low + self.high)

    @property
    def tolerance(self) -> float:
        return 0.5 * (self.high - self.low)

    def met_by(self, value: float) -> bool:
        return self.low <= value <= self.high


# The published results of the 3.05 m drop test (Aerospace 2020): the one home of these
# numbers, for the demo, the calibration and the tests.
PUBLISHED_DROP_TEST: tuple[DropTarget, ...] = (
    DropTarget("lumbar_peak_n", "lumbar load peak [N]", 1.0, "slightly above 6670 N",
               6670.0, 6900.0),
    DropTarget("lumbar_peak_count", "lumbar load major peaks", 1.0, "double peak", 2, 2),
    DropTarget("seat_ea_plateau_n", "seat EA plateau [N]", 1.0, "11 kN + 12 % = 12.3 kN",
               11900.0, 12700.0),
    DropTarget("subfloor_residual_front_m", "subfloor residual front [mm]", 1e3, "112 mm",
               0.104, 0.120),
    DropTarget("subfloor_residual_rear_m", "subfloor residual rear [mm]", 1e3, "88 mm",
               0.080, 0.096),
)

# The published static seat test of the same seat: loaded to ~8000 N, the pan tip deflects
# ~10 % of the cushion's deflection there (the seat-pan stiffness follows from the cushion law)
STATIC_SEAT_LOAD_N = 8000.0
PAN_TO_CUSHION = 0.10


@dataclass(frozen=True)
class DropFigures:
    lumbar_peak_n: float
    lumbar_peak_count: int
    lumbar_peak_times_s: list[float]
    seat_ea_plateau_n: float
    seat_stroke_max_m: float
    subfloor_residual_front_m: float
    subfloor_residual_rear_m: float
    subfloor_crush_done_s: float
    seat_ea_stroke_start_s: float
    seat_rebound_mps: float  # upward speed of the bucket over the floor after its largest stroke
    pelvis_rebound_mps: float | None  # the pelvis's over the floor (None: no pelvis/floor channels)
    lumbar_share: float | None = None  # quasi-static share of the EA load in the lumbar cell
    energy_split_j: dict[str, float] | None = None  # energy absorbed per element family
    # the subfloor's summed crush when the seat passes STROKE_START_M, over its largest crush:
    # how far from done the subfloor is where the order is decided (None: the seat never
    # strokes, or the subfloor never crushes)
    subfloor_crush_at_stroke_start: float | None = None
    # the faster of the two subfloor stroke channels over the record's last RESIDUAL_WINDOW_S
    # (m/s, either way): where the residuals are read
    subfloor_end_speed_mps: float | None = None

    @property
    def residuals_at_rest(self) -> bool | None:
        """Whether the floor has stopped on its columns where the residuals are read."""
        if self.subfloor_end_speed_mps is None:
            return None
        return self.subfloor_end_speed_mps <= RESIDUAL_REST_SPEED_MPS

    @property
    def ea_strokes_after_subfloor(self) -> bool:
        return self.seat_ea_stroke_start_s > self.subfloor_crush_done_s

    @property
    def dynamic_factor(self) -> float | None:
        """Lumbar peak over its quasi-static share of the EA plateau: 1 when the occupant rides
        the stroking seat as one rigid body, above 1 by how much the occupant's own dynamics
        (cushion, spine, belts) overshoot it (the drop test: about 1.1)."""
        if self.lumbar_share is None or self.seat_ea_plateau_n <= 0.0:
            return None
        return self.lumbar_peak_n / (self.lumbar_share * self.seat_ea_plateau_n)

    def to_dict(self) -> dict:
        d = asdict(self)
        d["ea_strokes_after_subfloor"] = self.ea_strokes_after_subfloor
        d["dynamic_factor"] = self.dynamic_factor
        d["residuals_at_rest"] = self.residuals_at_rest
        return d


def crushing(stroke: np.ndarray, fs: float, start_m: float = 0.0) -> np.ndarray:
    """Samples at which a crush element (an energy absorber, a specimen) crushes: its stroke
    ``stroke`` (m, compression +, sampled at ``fs``) past ``start_m``, within
    CRUSH_DEPTH_TOLERANCE_M of the deepest it has reached so far, and rising faster than
    STROKING_RATE_FRACTION of the fastest such rise.  Boolean mask, one per sample.  A stroke
    that comes back down and falls onto its set again (a rebound, a record that outlasts it)
    moves fast without crushing, and is left out."""
    rate = np.gradient(stroke, 1.0 / fs)
    deepest = (stroke > start_m) & (stroke >= np.maximum.accumulate(stroke)
                                    - CRUSH_DEPTH_TOLERANCE_M)
    # (a stroke that never rises has no sample above a non-positive fastest rise)
    fastest = max(float(rate[deepest].max()), 0.0) if deepest.any() else 0.0
    return deepest & (rate > STROKING_RATE_FRACTION * fastest)


def _rebound(speed_up: np.ndarray, after: int) -> float:
    """The largest upward speed from sample ``after`` on, m/s (0 if it never moves up)."""
    return max(float(speed_up[after:].max()), 0.0) if speed_up.size > after else 0.0


def drop_figures(chset: ChannelSet, lumbar_share: float | None = None,
                 energy_split_j: dict[str, float] | None = None,
                 crush_done_fraction: float = CRUSH_DONE_FRACTION) -> DropFigures:
    """Figures of a drop test from its channels (lumbar_fz, seat_ea_fz, seat_stroke, subfloor
    strokes; pelvis_az and floor_az for the pelvis rebound).

    Residual strokes are the last samples of the stroke channels (the record must run past the
    rebound: ``subfloor_end_speed_mps`` says how fast the floor still moves on its columns over
    the last RESIDUAL_WINDOW_S, None for a record shorter than that). The EA plateau is the
    median absorber load while the seat strokes (:func:`crushing`: at its deepest stroke so far,
    faster than STROKING_RATE_FRACTION of its peak stroke rate): the elastic onset, the stop,
    the rebound oscillations and a fall back onto the crushed stroke are left out.  The
    order: the subfloor has crushed at ``crush_done_fraction`` (CRUSH_DONE_FRACTION) of its
    largest crush, the seat strokes once past STROKE_START_M; ``subfloor_crush_at_stroke_start``
    says what share of its largest crush the subfloor has crushed by then.

    Rebound speeds, after the seat's largest stroke: the bucket's from the stroke's rate; the
    pelvis's over the floor from the integral of the difference of their accelerometers (both
    fall together before contact, so the integral starts at zero relative speed).

    The dynamic factor needs ``lumbar_share`` (:func:`lumbar_share`: the mass above the lumbar
    load cell over the mass the absorber decelerates), which no channel carries; the energy
    split (J per element family) comes from the simulation.
    """
    ch, t, fs = chset.channels, chset.time, chset.fs
    lumbar = ch["lumbar_fz"]
    peak_times, _ = find_major_peaks(lumbar, fs, t0=chset.t0)
    stroke = ch["seat_stroke"]
    rate = np.gradient(stroke, 1.0 / fs)
    stroking = crushing(stroke, fs)
    plateau = float(np.median(ch["seat_ea_fz"][stroking])) if stroking.any() else 0.0
    crush = ch["subfloor_stroke_front"] + ch["subfloor_stroke_rear"]
    crush_done = t[np.argmax(crush >= crush_done_fraction * crush.max())]
    moving = np.flatnonzero(stroke > STROKE_START_M)
    ea_start = float(t[moving[0]]) if moving.size else float("inf")
    crush_at_start = float(crush[moving[0]] / crush.max()) \
        if moving.size and crush.max() > 0.0 else None
    tail = t >= t[-1] - RESIDUAL_WINDOW_S
    end_speed = max(abs(float(np.polyfit(t[tail], ch[name][tail], 1)[0]))
                    for name in ("subfloor_stroke_front", "subfloor_stroke_rear")) \
        if t[-1] - t[0] >= RESIDUAL_WINDOW_S else None
    deepest = int(np.argmax(stroke))
    pelvis_rebound = None
    if "pelvis_az" in ch and "floor_az" in ch:
        relative = np.cumsum(ch["pelvis_az"] - ch["floor_az"]) / fs
        pelvis_rebound = _rebound(relative - relative[0], deepest)
    return DropFigures(
        lumbar_peak_n=float(lumbar.max()),
        lumbar_peak_count=len(peak_times),
        lumbar_peak_times_s=[float(x) for x in peak_times],
        seat_ea_plateau_n=plateau,
        seat_stroke_max_m=float(stroke.max()),
        subfloor_residual_front_m=float(ch["subfloor_stroke_front"][-1]),
        subfloor_residual_rear_m=float(ch["subfloor_stroke_rear"][-1]),
        subfloor_crush_done_s=float(crush_done),
        seat_ea_stroke_start_s=ea_start,
        seat_rebound_mps=_rebound(-rate, deepest),
        pelvis_rebound_mps=pelvis_rebound,
        lumbar_share=lumbar_share,
        energy_split_j=dict(energy_split_j) if energy_split_j is not None else None,
        subfloor_crush_at_stroke_start=crush_at_start,
        subfloor_end_speed_mps=end_speed,
    )


@dataclass(frozen=True)
class _Link:
    """A contact as the body graph of :func:`lumbar_share` sees it."""

    name: str
    lower: str
    upper: str
    family: str


def lumbar_share(scenario) -> float:
    """Quasi-static share of the seat absorber's load that the lumbar load cell carries: the
    mass above the cell over the mass the absorber decelerates.

    Riding a seat that strokes at a constant load F as one rigid body of mass m, the occupant's
    mass above the cell, m_up, decelerates with it, and the cell carries m_up·F/m.  m_up: the
    bodies joined to the cell's upper body without crossing the cell (an articulated dummy's:
    along its hinges); m: the bodies joined to
    the absorber's upper body without crossing a support element (ground, subfloor, the
    absorber itself), less those that rest on the absorber's lower body themselves (the legs
    on their feet: the floor carries them).
    """
    rig = scenario.rig
    elements = list(rig.elements)
    sensor = next(x for x in rig.sensors if x.channel == "lumbar_fz")
    absorber = next(e for e in elements if e.family == "seat_ea")
    if sensor.kind == "joint_force":
        # an articulated occupant: its joints, contacts and cables join bodies as elements do
        # (a contact from its surface's body to its shape's body)
        elements += [*rig.joints, *rig.cables]
        elements += [_Link(c.name, c.surface_body, c.shape_body, c.family) for c in rig.contacts]
        lumbar = next(e for e in elements if e.name == sensor.target)
    else:
        lumbar = rig.element(sensor.target)

    def reach(start: str, skip) -> set[str]:
        seen, stack = {start}, [start]
        while stack:
            body = stack.pop()
            for e in elements:
                if skip(e) or body not in (e.lower, e.upper):
                    continue
                other = e.upper if body == e.lower else e.lower
                if other != "base" and other not in seen:
                    seen.add(other)
                    stack.append(other)
        return seen

    masses = {b.name: b.mass_kg for b in rig.bodies}

    def mass(bodies) -> float:
        # in the rig's order, not the set's: a set's order follows the process's string hashes,
        # and the sum's last digit with it
        return sum(m for name, m in masses.items() if name in bodies)

    hinges = set(map(id, rig.joints))
    # an articulated occupant's mass above the cell: along its hinges only (the forearms rest
    # on the thighs, the back on the backrest: contacts that lead round the cell)
    above = reach(lumbar.upper, lambda e: e is lumbar or e.family in SUPPORT_FAMILIES
                  or e.family == "restraint" or e.lower == absorber.lower
                  or (sensor.kind == "joint_force" and id(e) not in hinges))
    # a translational joint (a bucket on its tracks) carries nothing along its axis: the
    # absorber carries what it guides
    on_floor = {e.upper for e in elements if e.lower == absorber.lower and e is not absorber
                and getattr(e, "type", None) != "translational"}
    carried = reach(absorber.upper, lambda e: e.family in SUPPORT_FAMILIES
                    or e.lower == absorber.lower) - on_floor - {absorber.lower}
    return mass(above) / mass(carried)


def energy_split(energy) -> dict[str, float]:
    """Where the drop's energy went by the end of a run, J: the energy each element family
    dissipated (its work less what it still stores), then what is still stored and kinetic.
    ``energy`` is a simulation's :class:`~sim_nodes.solver.energy.EnergyHistory` (kept with
    the full state, so that it splits by family)."""
    out = {family: float(w[-1]) for family, w in energy.dissipated.items() if family != "total"}
    out["stored"] = float(energy.stored[-1])
    out["kinetic"] = float(energy.kinetic[-1])
    return out


SPECIMEN_START_M = 0.005  # past the initiation peak of a honeycomb specimen (~1.5 cells)


def specimen_figures(chset: ChannelSet, cells: float | None = None) -> dict:
    """Figures of a component drop test from ``specimen_fz`` and ``specimen_stroke``: the mean
    crush load while the specimen crushes past SPECIMEN_START_M faster than
    STROKING_RATE_FRACTION of its peak rate (the study's mean plateau), the maximum stroke, and
    the plateau per cell when the specimen's cell count is known (:func:`crushing`: a rebound's
    fall back onto the crushed stroke is not crush)."""
    stroke, force = chset.channels["specimen_stroke"], chset.channels["specimen_fz"]
    crushed = crushing(stroke, chset.fs, SPECIMEN_START_M)
    plateau = float(np.mean(force[crushed])) if crushed.any() else 0.0
    out = {"specimen_plateau_n": plateau, "specimen_stroke_max_m": float(stroke.max()),
           "specimen_force_max_n": float(force.max())}
    if cells:
        out["specimen_plateau_n_per_cell"] = plateau / cells
    return out
