"""Run a drop scenario: DAQ channels, test events and energy history.

The drop-test figures (lumbar peak, EA plateau, residual strokes...) are measured from the
channels, as a lab measures them from its recording: :mod:`rig_nodes.core.drop_figures`."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from msgs_py.catalogue import CATALOGUE, DROP_RIG_CHANNELS
from msgs_py.channelset import ChannelSet
from sim_nodes.solver.daq import acquire, sensor_models
from sim_nodes.solver.energy import EnergyHistory, energy_history
from sim_nodes.solver.model import (
    CARRIAGE,
    COLUMN_FL,
    COLUMN_FR,
    COLUMN_RL,
    COLUMN_RR,
    FLOOR,
    HEAD,
    LUMBAR,
    PAN,
    PELVIS,
    PITCH,
    SEAT_EA,
    TORSO,
    RawResult,
    integrate,
)
from sim_nodes.solver.scenario import Scenario


@dataclass(frozen=True)
class SimResult:
    """Outcome of :func:`simulate`.

    ``channels`` holds the catalogue's drop-rig channels (SI, catalogue sign conventions) with
    t0 = −pretrigger and time zero at first ground contact; ``events`` the test times in s of
    ``armed``, ``release``, ``impact`` and ``end``; ``energy`` the energy history on the same time
    base; ``impact_speed_mps`` the carriage speed at first ground contact.
    """

    channels: ChannelSet
    events: dict[str, float]
    energy: EnergyHistory
    impact_speed_mps: float
    raw: RawResult


def ideal_channels(raw: RawResult) -> dict[str, np.ndarray]:
    """Catalogue channels as perfect sensors would read them."""
    g = raw.model.gravity
    a, f, d = raw.acceleration, raw.force, raw.delta
    floor_at_seat = a[:, FLOOR] + raw.model.lever[2] * a[:, PITCH]
    signals = {
        "carriage_az": a[:, CARRIAGE] + g,
        "floor_az": floor_at_seat + g,
        "seat_pan_az": a[:, PAN] + g,
        "pelvis_az": a[:, PELVIS] + g,
        "chest_az": a[:, TORSO] + g,
        "head_az": a[:, HEAD] + g,
        "lumbar_fz": f[:, LUMBAR],
        "seat_ea_fz": f[:, SEAT_EA],
        "seat_stroke": d[:, SEAT_EA],
        "subfloor_fz_fl": f[:, COLUMN_FL],
        "subfloor_fz_fr": f[:, COLUMN_FR],
        "subfloor_fz_rl": f[:, COLUMN_RL],
        "subfloor_fz_rr": f[:, COLUMN_RR],
        "subfloor_stroke_front": d[:, COLUMN_FL],
        "subfloor_stroke_rear": d[:, COLUMN_RL],
    }
    return {name: np.ascontiguousarray(signals[name]) for name in DROP_RIG_CHANNELS}


def impact_speed(raw: RawResult) -> float:
    """Carriage speed at first ground contact (t = 0): the last sample before it plus the free
    fall over one sample interval (the t = 0 sample already feels the contact)."""
    impact_index = max(int(round(-raw.t0 * raw.fs)), 1)
    return float(-raw.velocity[impact_index - 1, CARRIAGE] + raw.model.gravity / raw.fs)


def simulate(scenario: Scenario, seed: int | None = None) -> SimResult:
    """Simulate a drop scenario.  ``seed`` (default: ``daq.seed``) drives the DAQ noise only.

    Same scenario and seed give bit-identical channels.
    """
    raw = integrate(scenario)
    ideal = ideal_channels(raw)
    daq = scenario.to_dict()["daq"]
    if daq["enabled"]:
        signals = acquire(ideal, sensor_models(daq), daq["seed"] if seed is None else int(seed))
    else:
        signals = ideal
    units = {name: CATALOGUE[name].unit for name in signals}
    channels = ChannelSet(raw.fs, raw.t0, signals, units)
    height = scenario.get("drop.height_m")
    release = -math.sqrt(2.0 * height / raw.model.gravity)
    events = {
        "armed": release - scenario.get("drop.armed_lead_s"),
        "release": release,
        "impact": 0.0,
        "end": raw.t0 + (channels.n_samples - 1) / raw.fs,
    }
    return SimResult(channels, events, energy_history(raw, height), impact_speed(raw), raw)
