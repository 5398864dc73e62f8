"""Print the drop figures the README's drop-3m05-articulated table quotes, and how they move with
the step.

    source ./env.sh && python scripts/articulated_figures.py [SCENARIO [PATH=VALUE ...]]

Drop figures on the CFC 180 channels (as the demo reads them), the lumbar load cell's share of
the EA load and the dynamic factor, the energy split by group with the energy error against the
parts' own work, the cushion's largest penetration; what loads the lumbar cell at its peak (raw
channels: the cushion's force and penetration against its travel to the solid stop, the
pelvis's and the bucket's pitch); then the raw lumbar peak, raw pelvis acceleration, energy
error and settling time at 2, 4 and 8 substeps with the record's subcycles and at 1 and 2 with
every element at every step, and the raw acceleration channel whose peak is furthest from 8
substeps' (at 1, the carriage's: why the structure keeps 2).
"""
from __future__ import annotations

import json
import sys

import numpy as np

from msgs_py.catalogue import CATALOGUE
from rig_nodes.core.cfc import filter_channelset
from rig_nodes.core.drop_figures import drop_figures, energy_split, lumbar_share
from sim_nodes.solver import load_scenario, simulate
from sim_nodes.solver.energy import energy_by_group, energy_history
from sim_nodes.solver.model import integrate
from sim_nodes.solver.scenario import validate_scenario


def mechanism(scenario) -> None:
    """The cushion's force and penetration, and the pitches, at the raw lumbar peak."""
    data = scenario.to_dict()
    data["sensors"] = {**data["sensors"], "seat_pan_fz": {"contact": "cushion",
                                                          "quantity": "force"}}
    raw = integrate(validate_scenario(data))
    names = raw.model.topology.channels
    read = {n: raw.sensors[:, k] for k, n in enumerate(names)}
    t = raw.t0 + np.arange(raw.sensors.shape[0]) / raw.fs
    peak = int(np.argmax(read["lumbar_fz"]))
    cushion = next(c for c in scenario.rig.contacts if c.name == "cushion")
    travel = cushion.params["thickness_m"] * cushion.params.get("strain_cap", 1.0)
    bottomed = read["cushion_stroke"] > travel
    print(f"lumbar raw peak {read['lumbar_fz'][peak]:.0f} N at {t[peak] * 1e3:.1f} ms; cushion "
          f"force there {read['seat_pan_fz'][peak]:.0f} N (max {read['seat_pan_fz'].max():.0f} N "
          f"at {t[np.argmax(read['seat_pan_fz'])] * 1e3:.1f} ms), penetration "
          f"{read['cushion_stroke'][peak] * 1e3:.1f} mm of {travel * 1e3:.1f} mm to the solid "
          f"stop; past it for {bottomed.sum() / raw.fs * 1e3:.1f} ms")
    topo = raw.model.topology
    if "buttock" in topo.element_names:
        flesh = scenario.rig.element("buttock")
        k = raw.element("buttock")
        spring = flesh.params["stiffness_npm"] * raw.delta[peak, k]
        print(f"flesh at the peak {raw.force[peak, k]:.0f} N: spring {spring:.0f} N, damper "
              f"{raw.force[peak, k] - spring:.0f} N; compressed {raw.delta[peak, k] * 1e3:.1f} mm; "
              f"dissipated {raw.work[-1, k] - raw.stored[-1, k]:.0f} J")
    for body in ("pelvis", "bucket", "pan"):
        i = topo.body_names.index(body)
        if topo.body_pitch[i] >= 0:
            pitch = np.degrees(raw.displacement[:, topo.body_pitch[i]])
            print(f"{body} pitch at the peak {pitch[peak]:+.2f} deg, range "
                  f"[{pitch.min():+.2f}, {pitch.max():+.2f}] deg")


def main(argv: list[str]) -> int:
    name = argv[0] if argv else "drop-3m05-articulated"
    scenario = load_scenario(name, argv[1:])
    result = simulate(scenario)
    figures = drop_figures(filter_channelset(result.channels, 180), lumbar_share(scenario),
                           energy_split(result.energy)).to_dict()
    print(json.dumps(figures, indent=1))
    print("energy by group:", json.dumps(energy_by_group(result.energy)))
    channels = result.channels.channels
    if "cushion_stroke" in channels:
        print(f"cushion penetration max: {channels['cushion_stroke'].max() * 1e3:.1f} mm")
        mechanism(scenario)
    # the shipped subcycling at 2, 4 and 8 substeps, and every element at every step at 1 and 2
    shipped = scenario.get("record.subcycles")
    runs = {(n, c): integrate(scenario, substeps=n, subcycles=c)
            for n, c in ((1, 1), (2, 1), (2, shipped), (4, shipped), (8, shipped))}
    fine_run = runs[8, shipped]
    names = fine_run.model.topology.channels
    accelerations = [k for k, n in enumerate(names) if CATALOGUE[n].unit == "m/s^2"]
    fine = np.abs(fine_run.sensors[:, accelerations]).max(axis=0)
    for (substeps, subcycles), raw in runs.items():
        lumbar = raw.sensors[:, names.index("lumbar_fz")].max()
        pelvis = np.abs(raw.sensors[:, names.index("pelvis_az")]).max()
        error = np.abs(energy_history(raw).energy_error).max()
        # the raw acceleration whose peak is furthest from 8 substeps' (the issue allows 5 %)
        change = np.abs(np.abs(raw.sensors[:, accelerations]).max(axis=0) / fine - 1.0)
        worst = int(np.argmax(change))
        print(f"substeps {substeps}, subcycles {subcycles}: lumbar raw {lumbar:.0f} N, "
              f"pelvis raw {pelvis:.0f} m/s2, energy error {error:.2e}; "
              f"furthest raw acceleration from 8 substeps: "
              f"{names[accelerations[worst]]} {100 * change[worst]:.1f} %; settling "
              f"{raw.settling_s:.3f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
