"""How the articulated drop's figures move with the values that are not calibrated.

    python scripts/articulated_sensitivity.py [scenario]

For a drop (default ``drop-3m05-articulated``) two tables, each row one run of ``simulate`` and
``drop_figures`` on its CFC 180 channels (the lumbar peak, its number of major peaks, the
dynamic factor, the seat stroke, the front residual, the pelvis's rebound, and the share of its
crush the subfloor has reached when the seat passes 2 mm: the order wants 99 %); for any other
articulated scenario (the VDT's, the certification sled's) the second table alone, with the
lumbar peak at CFC 600 (the criteria's class) and the chest's at CFC 180:

1. one value at a time at half and twice its shipped value: the cushion law's shape, the buttock
   flesh, the seat pan, the penalty of single hinges. A sensitivity, not a search: nothing here
   is fitted, and no shipped value changes.
2. the hinges' penalty (the stiffness on each hinge's separation, MUSIAC's non-ideal
   constraint) scaled together, its damping by the square root (the same fraction of critical),
   from 0.5 to 128 times the shipped value, each at the fewest record substeps (2, 4 or 8) that
   stay stable: whether the figures have converged with the penalty, as they must with the step;
   then the penalty's damping alone, from 1 to 20 times the shipped value.
3. (a drop) the subfloor stronger than its published sizing, every column's ``force_scale``
   together from 1.06 to 1.3: whether the floor's side decides the order of crush and stroke;
4. (a drop) the first table's largest levers softened together (the seat pan, the flesh's
   damping, the cushion's scale): what reaching the lumbar band takes. Not a fit either: a
   handful of fixed combinations.

Beside the rear residual (the rear stroke channel's last sample, as ``drop_figures`` reads it)
each row gives the rear column's plastic set ("set mm"): where they differ, the floor's rear is
still off its columns at the record's end.
"""
from __future__ import annotations

import sys

from msgs_py.catalogue import G0
from rig_nodes.core.cfc import filter_channelset
from rig_nodes.core.drop_figures import drop_figures, energy_split, lumbar_share
from sim_nodes.solver import load_scenario, simulate
from sim_nodes.solver.scenario import hinge_penalty_overrides, hinges, scaled_overrides
from sim_nodes.solver.simulate import SolverDivergedError

ONE_AT_A_TIME = (
    "contacts.cushion.exponential_a_n",
    "contacts.cushion.exponential_b_per_m",
    "contacts.cushion.friction",
    "elements.buttock.stiffness_npm",
    "elements.buttock.damping_nspm",
    "bodies.flesh.mass_kg",
    "elements.seat_pan.stiffness_npm",
    "joints.lumbar.stiffness_npm",
    "joints.lumbar_top.stiffness_npm",
    "joints.hips.stiffness_npm",
)
PENALTY_FACTORS = (0.5, 1, 2, 4, 8, 16, 32, 64, 128)
DAMPING_FACTORS = (1, 4, 7, 10, 14, 20)
SUBSTEPS = (2, 4, 8)
SUBFLOOR_FACTORS = (1.06, 1.12, 1.2, 1.3)
PAN = "elements.seat_pan.stiffness_npm"
FLESH_DAMPING = "elements.buttock.damping_nspm"
CUSHION_SCALE = "contacts.cushion.exponential_a_n"
SHORT = {PAN: "pan k", FLESH_DAMPING: "flesh c", CUSHION_SCALE: "cushion a"}
SOFTER_TOGETHER = ({PAN: 0.5, FLESH_DAMPING: 0.5}, {PAN: 0.5, CUSHION_SCALE: 2.0},
                   {PAN: 0.5, FLESH_DAMPING: 0.5, CUSHION_SCALE: 2.0}, {PAN: 0.25},
                   {PAN: 0.25, FLESH_DAMPING: 0.5})
HEADER = (f"{'':44s} {'lumbar N':>9s} {'peaks':>5s} {'DF':>6s} {'stroke mm':>9s} {'front mm':>8s} "
          f"{'rear mm':>7s} {'set mm':>6s} {'pelvis m/s':>10s} {'crush %':>7s}")


def figures(name: str, overrides: list[str]) -> dict:
    """The drop figures, and the rear column's plastic set at the record's end: the crush a lab
    measures once the rig is at rest, where the rear stroke channel's last sample (the figures'
    residual) reads less while the floor's rear is still lifted off its columns."""
    scenario = load_scenario(name, overrides)
    result = simulate(scenario)
    f = drop_figures(filter_channelset(result.channels, 180), lumbar_share(scenario),
                     energy_split(result.energy)).to_dict()
    return {**f, "rear_set_m": result.raw.end_set("subfloor_stroke_rear")}


def row(label: str, f: dict) -> str:
    return (f"{label:44s} {f['lumbar_peak_n']:9.0f} {f['lumbar_peak_count']:5d} "
            f"{f['dynamic_factor']:6.3f} {f['seat_stroke_max_m'] * 1e3:9.1f} "
            f"{f['subfloor_residual_front_m'] * 1e3:8.1f} "
            f"{f['subfloor_residual_rear_m'] * 1e3:7.1f} {f['rear_set_m'] * 1e3:6.1f} "
            f"{f['pelvis_rebound_mps']:10.2f} "
            f"{f['subfloor_crush_at_stroke_start'] * 100:7.1f}")


def peaks(name: str, overrides: list[str]) -> dict:
    """The lumbar peak (CFC 600) and the chest's (CFC 180), as the criteria filter them."""
    channels = simulate(load_scenario(name, overrides)).channels
    return {"lumbar_n": filter_channelset(channels, 600).channels["lumbar_fz"].max(),
            "chest_g": abs(filter_channelset(channels, 180).channels["chest_az"]).max() / G0}


def penalty_table(name: str, base, measure, header: str, show) -> None:
    for what, factors, overrides_for in (
            ("penalty", PENALTY_FACTORS, lambda f: hinge_penalty_overrides(base, f)),
            ("penalty damping", DAMPING_FACTORS,
             lambda f: hinge_penalty_overrides(base, 1.0, damping_factor=f))):
        print(f"\n{name}: every hinge's {what} ({', '.join(hinges(base))}) scaled together")
        print(header)
        # the record's subcycles at each substeps, then every element at the finest step
        steps = [(n, base.get("record.subcycles")) for n in SUBSTEPS] + [(SUBSTEPS[-1], 1)]
        for factor in factors:
            for substeps, subcycles in steps:
                try:
                    f = measure(name, [*overrides_for(factor), f"record.substeps={substeps}",
                                       f"record.subcycles={subcycles}"])
                except SolverDivergedError:
                    continue
                print(show(f"{what} x{factor:g} (substeps {substeps}, subcycles {subcycles})",
                           f), flush=True)
                break
            else:
                print(f"{what} x{factor:g}: diverges at every (substeps, subcycles) of {steps}")


def main(argv: list[str]) -> int:
    name = argv[0] if argv else "drop-3m05-articulated"
    base = load_scenario(name)
    if base.get("family") != "drop":
        penalty_table(name, base, peaks, f"{'':44s} {'lumbar N':>9s} {'chest g':>8s}",
                      lambda label, f: f"{label:44s} {f['lumbar_n']:9.0f} {f['chest_g']:8.2f}")
        return 0
    print(f"{name}: one value at a time (x0.5, x2)")
    print(HEADER)
    print(row("as shipped", figures(name, [])))
    for path in ONE_AT_A_TIME:
        for factor in (0.5, 2.0):
            print(row(f"{path} x{factor:g}", figures(name, scaled_overrides(base, {path: factor}))),
                  flush=True)
    penalty_table(name, base, figures, HEADER, row)
    columns = [e.name for e in base.rig.elements if e.family == "subfloor"]
    print(f"\n{name}: every subfloor column's force_scale ({', '.join(columns)}) together")
    print(HEADER)
    for factor in SUBFLOOR_FACTORS:
        overrides = scaled_overrides(base, {f"elements.{c}.force_scale": factor for c in columns})
        print(row(f"subfloor x{factor:g}", figures(name, overrides)), flush=True)
    print(f"\n{name}: the largest levers softened together")
    print(HEADER)
    for combination in SOFTER_TOGETHER:
        label = ", ".join(f"{SHORT[path]} x{f:g}" for path, f in combination.items())
        print(row(label, figures(name, scaled_overrides(base, combination))), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
