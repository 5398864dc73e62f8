"""The drop-test figures measured from channels, on the calibrated twin (REFERENCE.md §1 B):
the bands the demo prints, checked on the CFC 180 channels as the demo reads them; why the
lumbar peak misses its band; and what the calibration record says about identifiability."""
from __future__ import annotations

import json
import re

import numpy as np
import pytest

from msgs_py.catalogue import G0
from msgs_py.channelset import ChannelSet
from rig_nodes.core.cfc import filter_channelset
from rig_nodes.core.design.drop_calibration import CALIBRATED, HOLDOUT
from rig_nodes.core.drop_figures import (
    CRUSH_DEPTH_TOLERANCE_M,
    CRUSH_DONE_FRACTION,
    PUBLISHED_DROP_TEST,
    STROKING_RATE_FRACTION,
    crushing,
    drop_figures,
    energy_split,
    lumbar_share,
)
from sim_nodes.solver import load_scenario, simulate
from sim_nodes.solver.scenario import SCENARIO_DIR

LUMBAR = next(t for t in PUBLISHED_DROP_TEST if t.key == "lumbar_peak_n")
CALIBRATION = json.loads((SCENARIO_DIR / "drop-3m05.calibration.json").read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def run():
    return simulate(load_scenario("drop-3m05"))


@pytest.fixture(scope="module")
def figures(run) -> dict:
    # CFC 180 for every channel, as the demo reads the live filter node's stage (not the
    # criteria's classes: the published figures of the drop study are CFC 180 ones)
    return drop_figures(filter_channelset(run.channels, 180),
                        lumbar_share(load_scenario("drop-3m05")), energy_split(run.energy)).to_dict()


# Targets the grounded model does not reach (issue 9): the occupant on the soft seat cushion
# hardly slows during the subfloor crush, reaches the cushion's solid stop and overshoots; the
# belts carry < 10 % of the torso's support and the one named bypass, the straps' friction on
# the backrest, ~5 %; the calibration's robust loss keeps it from trading the other targets for it.
# strict: the day the model meets it, this test says so.
MISSED = {"lumbar_peak_n": "occupant bottoms the soft cushion; the named bypass (backrest friction) "
                           "carries ~5 % (drop-3m05.yaml, scripts/solver_figures.py lumbar_diagnosis)"}


@pytest.mark.parametrize("target", [
    pytest.param(t, marks=pytest.mark.xfail(strict=True, reason=MISSED[t.key]))
    if t.key in MISSED else t for t in PUBLISHED_DROP_TEST], ids=lambda t: t.key)
def test_calibrated_twin_is_in_the_published_band(figures, target):
    assert target.met_by(figures[target.key]), (target.key, figures[target.key])


def test_the_missed_lumbar_peak_is_the_closest_defensible_fit(figures):
    # drop-3m05.calibration.json: 12.38 kN unfiltered at the fit (13.14 kN without the straps'
    # backrest friction); CFC 180 as the demo reads it (published: slightly above 6670 N)
    assert figures["lumbar_peak_n"] == pytest.approx(12400.0, rel=0.02)


def test_why_the_lumbar_peak_misses(run):
    """The occupant rides the soft cushion through the subfloor crush: when the floor has
    nearly stopped crushing (95 %) the pelvis still falls ~5 m/s faster than the bucket, the cushion reaches
    its solid stop and its force jumps tenfold; the torso then sees twice the deceleration the
    seat's 12.3 kN absorber sets (~17 g on the 74 kg above it)."""
    s = load_scenario("drop-3m05")
    raw, t = run.raw, run.channels.time
    cushion = raw.element("cushion")
    strain = raw.delta[:, cushion] / s.get("elements.cushion.thickness_m")
    crush = run.channels.channels["subfloor_stroke_front"] + run.channels.channels["subfloor_stroke_rear"]
    done = t[np.argmax(crush >= 0.95 * crush.max())]  # the subfloor's crush nearly done
    solid = int(np.argmax(strain >= s.get("elements.cushion.strain_cap")))
    assert strain.max() >= s.get("elements.cushion.strain_cap")  # the solid stop is reached ...
    assert t[solid] < done  # ... while the subfloor still crushes
    assert raw.force[:, cushion].max() > 8.0 * raw.force[solid - 25, cushion]  # 2 ms before
    k = int(np.argmin(np.abs(t - done)))
    slip = raw.velocity[k, raw.body("bucket")] - raw.velocity[k, raw.body("pelvis")]
    assert slip > 4.0  # m/s
    seated = sum(s.get(f"bodies.{b}.mass_kg") for b in ("bucket", "pan", "flesh", "pelvis",
                                                        "torso", "head"))
    seat_g = s.get("elements.seat_ea.plateau_n") * s.get("elements.seat_ea.installation_factor") \
        / (seated * G0)
    assert seat_g == pytest.approx(17.0, abs=0.3)
    assert run.channels.channels["chest_az"].max() / G0 > 2.0 * seat_g


def test_no_cushion_and_no_lumbar_damping_reaches_the_band():
    """With the cushion made near-rigid, or the lumbar damped to critical (15 kN s/m), the vertical
    chain still overshoots the band: the miss is not one badly chosen cushion or damping."""
    base = load_scenario("drop-3m05")
    rigid = base.with_overrides(["elements.cushion.exponential_a_n=1e6",
                                 "elements.cushion.exponential_b_per_m=10"])
    damped = base.with_overrides(["elements.lumbar.damping_nspm=15000"])
    for scenario, floor in ((rigid, 7000.0), (damped, 9000.0)):
        peak = simulate(scenario).channels.channels["lumbar_fz"].max()
        assert peak > floor > LUMBAR.high


@pytest.mark.xfail(strict=True, reason="the 1-D chain's seat starts stroking ~6 ms before the "
                   "subfloor reaches 99 % of its crush (it held at 95 %)")
def test_subfloor_crushes_before_the_seat_strokes(figures):
    assert CRUSH_DONE_FRACTION == 0.99
    assert figures["ea_strokes_after_subfloor"]


def test_the_order_is_read_where_the_seat_passes_its_2_mm():
    """A subfloor that crushes c(t) = C (1 - e^(-t/τ)) and a seat that passes 2 mm at t_s: the
    subfloor is done (99 %) at τ ln 100, and at t_s it has crushed 1 - e^(-t_s/τ) of its crush
    (its largest: the record's last sample)."""
    fs, tau, t_s = 100000.0, 0.006, 0.02
    t = np.arange(0, 0.1, 1 / fs)
    crush = 0.2 * (1.0 - np.exp(-t / tau))
    stroke = np.where(t >= t_s, 0.003 + (t - t_s), 0.0)
    zeros = np.zeros(t.size)
    ch = ChannelSet(fs, 0.0, {"lumbar_fz": zeros, "seat_ea_fz": zeros, "seat_stroke": stroke,
                              "subfloor_stroke_front": 0.6 * crush,
                              "subfloor_stroke_rear": 0.4 * crush})
    f = drop_figures(ch)
    assert f.seat_ea_stroke_start_s == pytest.approx(t_s, abs=1.5 / fs)
    assert f.subfloor_crush_done_s == pytest.approx(tau * np.log(100.0), abs=1.5 / fs)
    assert f.subfloor_crush_at_stroke_start == pytest.approx(
        (1.0 - np.exp(-t_s / tau)) / (1.0 - np.exp(-t[-1] / tau)), rel=1e-3)
    assert not f.ea_strokes_after_subfloor  # 20 ms is before the 27.6 ms of 99 %
    # a seat that never strokes, or a subfloor that never crushes: no share to give
    still = ChannelSet(fs, 0.0, {**ch.channels, "seat_stroke": zeros})
    assert drop_figures(still).subfloor_crush_at_stroke_start is None
    rigid = ChannelSet(fs, 0.0, {**ch.channels, "subfloor_stroke_front": zeros,
                                 "subfloor_stroke_rear": zeros})
    assert drop_figures(rigid).subfloor_crush_at_stroke_start is None


def test_the_residuals_say_whether_the_floor_has_stopped_on_its_columns():
    """Subfloor strokes that end at rest, and the same with the rear still rising at 0.1 m/s
    over the last 50 ms: the end speed is that slope, and only the first is at rest."""
    fs = 10000.0
    t = np.arange(0, 0.3, 1 / fs)
    front = np.minimum(t, 0.1)  # crushes at 1 m/s to 0.1 m, then rests
    zeros = np.zeros(t.size)
    channels = {"lumbar_fz": zeros, "seat_ea_fz": zeros, "seat_stroke": zeros,
                "subfloor_stroke_front": front, "subfloor_stroke_rear": 0.8 * front}
    still = drop_figures(ChannelSet(fs, 0.0, channels))
    assert still.subfloor_end_speed_mps == pytest.approx(0.0, abs=1e-9)
    assert still.residuals_at_rest
    rising = 0.8 * front - 0.1 * np.maximum(t - 0.25, 0.0)
    lifted = drop_figures(ChannelSet(fs, 0.0, {**channels, "subfloor_stroke_rear": rising}))
    assert lifted.subfloor_end_speed_mps == pytest.approx(0.1, rel=1e-6)
    assert lifted.residuals_at_rest is False
    assert lifted.to_dict()["residuals_at_rest"] is False
    short = ChannelSet(fs, 0.0, {k: v[:100] for k, v in channels.items()})  # 10 ms
    assert drop_figures(short).residuals_at_rest is None


def test_front_crushes_more_than_rear(figures):
    assert figures["subfloor_residual_front_m"] > figures["subfloor_residual_rear_m"]


def test_lumbar_share_is_the_mass_above_the_cell_over_the_mass_on_the_absorber():
    """36 kg above the lumbar cell (torso and head) over the 74 kg the absorber decelerates
    (bucket, pan, flesh, pelvis, torso, head: the legs stand on the floor)."""
    assert lumbar_share(load_scenario("drop-3m05")) == pytest.approx(36.0 / 74.0, rel=1e-12)


def test_dynamic_factor_of_the_1d_chain(figures):
    """The vertical chain overshoots the quasi-static share twofold (the test: ~1.1)."""
    share = 36.0 / 74.0
    assert figures["dynamic_factor"] == pytest.approx(
        figures["lumbar_peak_n"] / (share * figures["seat_ea_plateau_n"]), rel=1e-12)
    assert figures["dynamic_factor"] == pytest.approx(2.06, abs=0.03)


def test_rebound_speeds_of_the_1d_chain(figures):
    """The pelvis rebounds off the cushion at ~2.7 m/s over the floor and the lap belt throws
    the 8 kg bucket up at ~3.3 m/s: the energy that should have stayed in the seat's stroke."""
    assert figures["pelvis_rebound_mps"] == pytest.approx(2.68, abs=0.1)
    assert figures["seat_rebound_mps"] == pytest.approx(3.32, abs=0.1)


def test_rebound_speeds_from_channels_are_the_known_motion():
    """A seat that strokes s(t) = S sin(πt/T) and a pelvis whose acceleration over the floor is
    a: the bucket's rebound is the stroke's largest falling rate πS/T, the pelvis's ∫a."""
    fs, stroke_max, period = 10000.0, 0.1, 0.1
    t = np.arange(0, 0.2, 1 / fs)
    stroke = np.where(t < period, stroke_max * np.sin(np.pi * t / period), 0.0)
    relative_acc = np.where((t > 0.05) & (t < 0.07), 100.0, 0.0)  # 2 m/s up over the floor
    ch = ChannelSet(fs, 0.0, {"lumbar_fz": np.sin(np.pi * t / period) * 5000.0,
                              "seat_ea_fz": np.full(t.size, 12000.0), "seat_stroke": stroke,
                              "subfloor_stroke_front": np.zeros(t.size),
                              "subfloor_stroke_rear": np.zeros(t.size),
                              "pelvis_az": 9.8 + relative_acc, "floor_az": np.full(t.size, 9.8)})
    f = drop_figures(ch, lumbar_share=0.5)
    assert f.seat_rebound_mps == pytest.approx(np.pi * stroke_max / period, rel=2e-3)
    assert f.pelvis_rebound_mps == pytest.approx(2.0, rel=1e-2)
    assert f.dynamic_factor == pytest.approx(5000.0 / (0.5 * 12000.0), rel=1e-3)


def test_energy_split_accounts_for_the_drop(run, figures):
    """The split by family plus what is still stored and moving is the energy the drop brought
    (released) less the potential energy left: a conservation check, not an identity of the
    split (the families' works are integrated element by element)."""
    split = figures["energy_split_j"]
    e = run.energy
    total = sum(split.values()) + float(e.potential[-1]) - float(e.base_work[-1]) \
        - float(e.leapfrog[-1])
    assert total == pytest.approx(e.released, rel=1e-6)
    # today's split: the occupant's dampers and belts take ~0.86 kJ, the seat absorber ~0.67 kJ
    assert split["seat_ea"] == pytest.approx(figures["seat_ea_plateau_n"]
                                             * figures["seat_stroke_max_m"], rel=0.1)
    assert split["atd"] + split["restraint"] > 0.8e3


def test_double_peak_is_two_distinct_peaks(figures):
    first, second = figures["lumbar_peak_times_s"]
    assert second - first > 0.005
    assert figures["lumbar_peak_n"] > 6670.0


def test_seat_does_not_bottom(figures):
    assert figures["seat_stroke_max_m"] < 0.130


def test_calibration_record_is_identified_and_shipped():
    """At most five parameters, none within 5 % of a bound, five seeds within 10 %, the rear
    residual held out; the scenario carries a fit the seeds agree on (each value within the
    seeds' range and within their spread of the best) and tags exactly these as calibrated."""
    parameters = CALIBRATION["parameters"]
    assert len(parameters) <= 5
    assert [p["path"] for p in parameters] == [p.path for p in CALIBRATED]
    assert [p["log"] for p in parameters] == [p.log for p in CALIBRATED]
    assert len(CALIBRATION["seeds"]) == 5
    assert CALIBRATION["holdout"] == HOLDOUT
    s = load_scenario("drop-3m05")
    for i, p in enumerate(parameters):
        assert p["bound_margin"] >= 0.05, p["path"]
        assert p["seed_spread"] <= 0.10, p["path"]
        seeds = [values[i] for values in CALIBRATION["seeds"].values()]
        assert min(seeds) <= s.get(p["path"]) <= max(seeds), p["path"]
        assert s.get(p["path"]) == pytest.approx(p["value"], rel=p["seed_spread"]), p["path"]
        assert CALIBRATION["sensitivity"][p["path"]]["objective_rise"] > 0.0, p["path"]
    text = (SCENARIO_DIR / "drop-3m05.yaml").read_text(encoding="utf-8")
    tagged = len(re.findall(r"#\s*calibrated:", text))
    assert tagged == len(parameters)
    # the held-out rear residual, predicted: inside its band (published 88 mm, 80-96)
    rear = next(t for t in PUBLISHED_DROP_TEST if t.key == HOLDOUT)
    assert rear.met_by(CALIBRATION["figures"][HOLDOUT])


def test_the_design_engine_gives_the_recorded_objective_at_the_fit():
    """The drop rig's calibration is the design engine against the published targets: its
    error at the recorded fit is the record's objective (targets under the robust loss, the
    graded double peak, stroke order and bottoming), and the scenario's values cost the same."""
    from rig_nodes.core.design.drop_calibration import calibration

    engine, start = calibration(CALIBRATION["holdout"])
    fit = {p["path"]: p["value"] for p in CALIBRATION["parameters"]}
    assert engine.error_at(fit) == pytest.approx(CALIBRATION["objective"], rel=1e-8)
    # the scenario's (rounded, earlier) fit costs what the record says, hardly more than the best
    assert engine.error_at(start) == pytest.approx(CALIBRATION["scenario_objective"], rel=1e-8)
    assert engine.error_at(start) == pytest.approx(CALIBRATION["objective"], rel=1e-3)
    assert f"elements.seat_pan.stiffness_npm={float(CALIBRATION['overrides'][-1].split('=')[1])!r}" \
        in engine.evaluator.base_overrides


def test_a_fall_back_onto_the_crushed_stroke_is_not_crush():
    """An absorber that crushes 72 mm at 12 kN and 5 m/s, climbs 92 mm back up its tracks and
    falls onto its set again at 1.5 m/s with no load (the articulated drop's record run on: its
    bucket falls back onto its compression-only absorber at ~0.4 s) crushes on its first stroke
    only: the plateau is its load. The stroke rate alone would take the fall, four times as
    long as the crush, and give a plateau of zero."""
    fs = 12500.0
    t = np.arange(0.0, 0.6, 1.0 / fs)
    crushed_at = 0.072 / 5.0
    stroke = np.interp(t, [0.0, crushed_at, 0.1, 0.25, 0.25 + 0.092 / 1.5, 0.6],
                       [0.0, 0.072, 0.072, -0.020, 0.072, 0.072])
    force = np.where(t <= crushed_at, 12e3, 0.0)
    mask = crushing(stroke, fs)
    assert np.median(force[mask]) == 12e3
    assert mask[(t > 0.0) & (t < crushed_at)].all()
    # the fall's last millimetre is within the noise tolerance of the set: a few samples
    falling = (t > crushed_at + 2.0 / fs) & (stroke < 0.072 - CRUSH_DEPTH_TOLERANCE_M)
    assert not mask[falling].any() and mask[t > crushed_at + 2.0 / fs].sum() < 10
    rate = np.gradient(stroke, 1.0 / fs)
    by_rate = rate > STROKING_RATE_FRACTION * rate.max()
    assert by_rate[t > 0.25].sum() > 3 * by_rate[t <= 0.1].sum()
    assert np.median(force[by_rate]) == 0.0
