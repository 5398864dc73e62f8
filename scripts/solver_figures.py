"""Print the figures of the rig solver that issue 9 names, measured on the shipped scenarios.

    source ./env.sh && python scripts/solver_figures.py

Belt share at the lumbar peak, carriage peak at 2 and 8 substeps, energy balance, the block
drop's N/cell, the static seat test's pan/cushion ratio, the VDT's DRI and the cushion overshoot.
The calibration (parameters, bounds, sensitivity, seeds, hold-out) is
``python -m rig_nodes.core.calibration``; its record is
``sim_nodes/sim_nodes/scenarios/drop-3m05.calibration.json``.
"""
from __future__ import annotations

import json

import numpy as np

from msgs_py.catalogue import G0
from rig_nodes.core.calibration import STATIC_SEAT_LOAD_N, static_cushion_deflection
from rig_nodes.core.cfc import filter_channelset
from rig_nodes.core.criteria import dri
from rig_nodes.core.drop_figures import drop_figures, specimen_figures
from sim_nodes.solver import load_scenario, simulate

TWO_MASS_NO_BELTS = ["occupant.form=two-mass", "cushion.form=linear",
                     "elements.shoulder_belt.pretension_n=0", "elements.shoulder_belt.slack_m=1",
                     "elements.lap_belt.pretension_n=0",
                     "elements.lap_belt.slack_m=1", "cushion.damping_nspm=200"]


def main() -> None:
    out: dict = {}
    drop = load_scenario("drop-3m05")
    result = simulate(drop)
    raw = result.raw
    lumbar = raw.force[:, raw.element("lumbar")]
    belt = raw.force[:, raw.element("shoulder_belt")]
    k = int(np.argmax(lumbar))
    out["belt_share_at_lumbar_peak"] = float(belt[k] / (belt[k] + lumbar[k]))
    out["cushion_strain_max"] = float(raw.delta[:, raw.element("cushion")].max()
                                      / drop.get("elements.cushion.thickness_m"))
    out["energy_error_max"] = float(np.abs(result.energy.balance_error).max())
    out["energy_error_plain_ke_max"] = float(np.abs(result.energy.balance_error_plain).max())
    peaks = {}
    for n in (2, 8):
        r = simulate(load_scenario("drop-3m05", [f"record.substeps={n}"]))
        peaks[n] = float(r.channels.channels["carriage_az"].max() / G0)
        out[f"energy_error_max_substeps_{n}"] = float(np.abs(r.energy.balance_error).max())
    out["carriage_az_peak_g"] = peaks
    out["carriage_az_peak_change_2_vs_8"] = abs(peaks[2] - peaks[8]) / peaks[8]
    out["drop_figures_cfc180"] = drop_figures(filter_channelset(result.channels)).to_dict()
    block = load_scenario("honeycomb-block-drop")
    out["block_drop"] = specimen_figures(filter_channelset(simulate(block).channels),
                                         block.get("specimen.cells"))
    pan = STATIC_SEAT_LOAD_N / drop.get("elements.seat_pan.stiffness_npm")
    out["static_seat_pan_over_cushion"] = pan / static_cushion_deflection(drop)
    vdt = simulate(load_scenario("vdt-10g"))
    out["vdt10_dri_carriage"] = dri(vdt.channels.channels["carriage_az"], vdt.channels.fs)[0]
    out["vdt10_dri_seat_pan"] = dri(vdt.channels.channels["seat_pan_az"], vdt.channels.fs)[0]
    out["vdt_lumbar_peak_n"] = {n: float(simulate(load_scenario(n)).channels.channels[
        "lumbar_fz"].max()) for n in ("vdt-8g", "vdt-10g", "vdt-12g")}
    overshoot = {}
    for stiffness in (3.0e7, 1.0e6, 3.0e5, 1.5e5, 1.0e5, 6.0e4, 4.0e4):
        s = load_scenario("vdt-10g", TWO_MASS_NO_BELTS + [f"cushion.stiffness_npm={stiffness}"])
        overshoot[f"{stiffness:g}"] = float(simulate(s).channels.channels["lumbar_fz"].max())
    out["vdt10_two_mass_lumbar_peak_by_cushion_stiffness"] = overshoot
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
