"""drop-3m05 with the articulated Hybrid II (drop-3m05-articulated): the shipped file is what its
builder makes, the dummy sits closed and unloaded at time zero, the result does not depend on
the step, and the energy balance closes against the parts' own work."""
from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from rig_nodes.core.cfc import filter_channelset
from rig_nodes.core.drop_figures import PUBLISHED_DROP_TEST, drop_figures, lumbar_share
from sim_nodes.solver import load_scenario, simulate
from sim_nodes.solver.articulated import NAME, SEAT_X_BOUNDS_M, SEAT_X_M, build
from sim_nodes.solver.dummies import load_dummy
from sim_nodes.solver.energy import energy_history
from sim_nodes.solver.model import assemble, integrate, run_model
from sim_nodes.solver.scenario import (
    SCENARIO_DIR,
    hinge_penalty_overrides,
    scaled_overrides,
    validate_scenario,
)


@pytest.fixture(scope="module")
def scenario():
    return load_scenario(NAME)


SHIPPED = 2  # the record's substeps


@pytest.fixture(scope="module")
def runs(scenario):
    assert scenario.get("record.substeps") == SHIPPED
    return {n: integrate(scenario, substeps=n) for n in (2, 4, 8)}


def test_the_shipped_file_is_what_the_builder_makes(scenario):
    assert scenario.to_dict() == validate_scenario(build()).to_dict()


def test_the_cell_carries_the_dummys_mass_above_the_lumbar_hinge(scenario):
    dummy = load_dummy("hybrid2_50th")
    above = dummy.mass_above("lumbar")
    carried = 8.0 + 2.0 + dummy.mass_kg - dummy.segments["lower_legs"].mass_kg  # bucket, pan
    assert lumbar_share(scenario) == pytest.approx(above / carried, rel=1e-6)  # masses to µg


def test_nothing_works_in_the_free_fall_after_the_settling(runs):
    # settled under the belts' pretension, the rig falls as one until the ground contact: no
    # hinge, contact or belt does work over the pretrigger
    raw = runs[SHIPPED]
    before = raw.t0 + np.arange(raw.planar_work.shape[0]) / raw.fs < -1e-3
    drift = np.abs(raw.planar_work[before] - raw.planar_work[0]).max(axis=0)
    # a few mJ (of a 3.9 kJ drop): what the settling's damping left moving
    assert drift.max() < 1e-2, dict(zip(raw.model.topology.planar_names, drift, strict=True))


@pytest.mark.parametrize("substeps", [4, 8])
def test_the_lumbar_peak_and_raw_accelerations_do_not_depend_on_the_step(runs, substeps):
    reference, other = runs[SHIPPED], runs[substeps]
    channels = reference.model.topology.channels
    lumbar = channels.index("lumbar_fz")
    peak = reference.sensors[:, lumbar].max()
    assert other.sensors[:, lumbar].max() == pytest.approx(peak, rel=0.02)
    for name in ("pelvis_az", "chest_az", "head_az", "seat_pan_az", "floor_az"):
        k = channels.index(name)
        a, b = reference.sensors[:, k], other.sensors[:, k]
        assert np.abs(b).max() == pytest.approx(np.abs(a).max(), rel=0.05), name


def test_the_energy_balance_closes_against_every_parts_own_work(runs):
    errors = [float(np.abs(energy_history(runs[n]).energy_error).max()) for n in (2, 4, 8)]
    assert errors[0] < 2e-3  # 5.8e-4 at the shipped step
    # the integrator's error, shrinking with the step as a second-order scheme's (x4 a halving)
    assert all(longer > 3.0 * shorter
               for longer, shorter in zip(errors[:-1], errors[1:], strict=True)), errors


def test_each_familys_energy_is_its_members_work_summed(runs):
    # the history's per-family series (the report's energy split, the bag's energy channels)
    # against the elements' and planar parts' own columns, and the families against the total
    raw = runs[SHIPPED]
    topo = raw.model.topology
    history = energy_history(raw)
    columns = [(raw.work[:, k], raw.stored[:, k], f) for k, f in enumerate(topo.element_families)]
    columns += [(raw.planar_work[:, k], raw.planar_stored[:, k], f)
                for k, f in enumerate(topo.planar_families)]
    assert set(history.absorbed) == {f for _, _, f in columns} and len(history.absorbed) > 5
    for family, absorbed in history.absorbed.items():
        work = sum(w for w, _, f in columns if f == family)
        stored = sum(s for _, s, f in columns if f == family)
        np.testing.assert_allclose(absorbed, work, rtol=1e-12, atol=1e-9)
        np.testing.assert_allclose(history.dissipated[family], work - stored, rtol=1e-12,
                                   atol=1e-9)
    total = sum(history.dissipated[f] for f in history.absorbed)
    np.testing.assert_allclose(total, history.dissipated["total"], rtol=1e-9, atol=1e-6)


def test_the_figures_of_a_run(scenario):
    result = simulate(scenario)
    lumbar = result.channels.channels["lumbar_fz"]
    assert np.isfinite(lumbar).all()
    assert 1000.0 < lumbar.max() < 30000.0  # a load, not a blow-up (the figure: README)


def test_the_seats_position_is_solved_for_the_front_residual_and_predicts_the_rear(scenario):
    """The one calibrated value: the record (scripts/calibrate_articulated_seat.py) is the
    builder's, clear of its bounds, on a bracket where the front residual is monotone; the
    shipped run meets the front residual it was solved for and predicts the held-out rear one
    inside its band."""
    record = json.loads((SCENARIO_DIR / f"{NAME}.calibration.json").read_text(encoding="utf-8"))
    assert record["value"] == SEAT_X_M == scenario.get("elements.seat_ea.from_x_m")
    assert (record["low"], record["high"]) == SEAT_X_BOUNDS_M
    assert record["bound_margin"] >= 0.10 and record["bracket_monotone"]
    assert record["bracket"][0] < SEAT_X_M < record["bracket"][1]
    figures = drop_figures(filter_channelset(simulate(scenario).channels, 180),
                           lumbar_share(scenario))
    bands = {t.key: t for t in PUBLISHED_DROP_TEST}
    front = figures.subfloor_residual_front_m
    assert front == pytest.approx(bands["subfloor_residual_front_m"].value, abs=1e-3)
    assert front == pytest.approx(record["figures"]["subfloor_residual_front_m"], abs=1e-4)
    assert bands[record["holdout"]].met_by(figures.subfloor_residual_rear_m)


def test_the_shipped_residual_channels_read_the_columns_sets(scenario):
    """The residuals the figures read are the stroke channels' last samples; a lab measures the
    columns' plastic set with the rig at rest. The shipped record ends with the floor at rest
    on its columns (the next test), each channel within 0.5 mm of its column's set (at 300 ms
    the rear was lifted 54 mm off it by the rebound)."""
    result = simulate(scenario)
    channels = result.channels.channels
    for side in ("front", "rear"):
        channel = f"subfloor_stroke_{side}"
        assert channels[channel][-1] == pytest.approx(result.raw.end_set(channel), abs=5e-4)
    with pytest.raises(ValueError, match="not an element's stroke"):
        result.raw.end_set("lumbar_fz")


def test_the_record_outlasts_the_rebound(scenario):
    """The floor has come to rest on its columns by the record's end (600 ms: the 300 ms record
    ended with its rear still moving 55 mm/s, and with the absorber holding the bucket the
    floor is lifted off its columns until ~0.55 s)."""
    figures = drop_figures(filter_channelset(simulate(scenario).channels, 180))
    assert figures.residuals_at_rest
    short = scenario.with_overrides(["record.duration_s=0.3"])
    lifted = drop_figures(filter_channelset(simulate(short).channels, 180))
    assert not lifted.residuals_at_rest
    assert lifted.subfloor_residual_rear_m < figures.subfloor_residual_rear_m - 0.03


def test_the_figures_do_not_depend_on_how_long_the_record_runs_past_the_rebound(scenario):
    """With drop-3m05's push-only absorber (no tension yield), run on from 300 to 500 ms, the
    record sees the bucket climb ~20 mm above its start, fall back down its tracks and land on
    its crushed absorber. The plateau, the dynamic factor, the peaks and the rebounds are the
    300 ms record's (drop_figures.crushing: a fall back onto the crushed stroke is not crush)."""
    push_only = ["elements.seat_ea.tension_yield_n=0.0"]
    short, run_on = (scenario.with_overrides([*push_only, f"record.duration_s={d}"])
                     for d in (0.3, 0.5))
    figures = [drop_figures(filter_channelset(simulate(s).channels, 180), lumbar_share(s))
               for s in (short, run_on)]
    for key in ("seat_ea_plateau_n", "dynamic_factor", "lumbar_peak_n", "seat_rebound_mps",
                "pelvis_rebound_mps", "seat_stroke_max_m"):
        assert getattr(figures[1], key) == pytest.approx(getattr(figures[0], key), rel=1e-3), key
    result = simulate(run_on)
    stroke, t = result.channels.channels["seat_stroke"], result.channels.time
    assert stroke[(t > 0.2) & (t < 0.3)].min() < -0.01 and stroke[-1] > 0.06  # it fell back


def test_the_absorber_holds_the_bucket_on_its_crushed_stroke(scenario):
    """The study's absorber beam is perfectly elastic-plastic (REFERENCE.md 9): pulled by the
    rebounding occupant it holds the bucket within its elastic stretch of its set (1.2 mm at its
    12.3 kN yield, never reached), where a push-only absorber let the bucket climb its tracks ~20 mm above its
    start; the seat's rebound is then the floor's, the pelvis's off the cushion unchanged."""
    shipped = simulate(scenario)
    push_only = simulate(scenario.with_overrides(["elements.seat_ea.tension_yield_n=0.0"]))
    figures = [drop_figures(filter_channelset(r.channels, 180)) for r in (shipped, push_only)]
    for result, held in ((shipped, True), (push_only, False)):
        stroke = result.channels.channels["seat_stroke"]
        after = stroke[int(np.argmax(stroke)):]
        assert bool(after.min() > stroke.max() - 0.002) is held, after.min()
    assert push_only.channels.channels["seat_stroke"].min() < -0.01
    assert figures[0].seat_rebound_mps < 0.5 < 1.5 < figures[1].seat_rebound_mps
    assert figures[0].pelvis_rebound_mps == pytest.approx(figures[1].pelvis_rebound_mps, rel=0.05)
    ea = shipped.raw.element("seat_ea")
    pull = (scenario.get("elements.seat_ea.tension_yield_n")
            * scenario.get("elements.seat_ea.installation_factor"))
    assert -pull < shipped.raw.force[:, ea].min() < 0.0  # it pulls, short of its yield


def _softened(scenario, factors):
    softened = load_scenario(NAME, scaled_overrides(scenario, factors))
    result = simulate(softened)
    return result, drop_figures(filter_channelset(result.channels, 180), lumbar_share(softened))


def test_softened_load_paths_reach_the_lumbar_band_with_the_columns_sets_in_theirs(scenario):
    """README, "What reaching the band takes" (scripts/articulated_sensitivity.py's last two
    tables): the seat pan x0.5 or x0.25 with the flesh's damping x0.5 brings the lumbar peak
    into the articulated dummy's band (5.7-7.7 kN) with both columns' plastic sets inside the
    residual bands, and the order still wrong. Their occupants rebound faster (2.4 and 2.8 m/s
    against 1.8), so the floor still moves at 600 ms and the sets are read, not the channels.
    The cushion law's exponent x2, the one value that reaches the band alone, crushes the rear
    columns past their band: the held-out residual rules it out."""
    bands = {t.key: t for t in PUBLISHED_DROP_TEST}

    def sets(result):
        return {side: result.raw.end_set(f"subfloor_stroke_{side}") for side in ("front", "rear")}

    for pan in (0.5, 0.25):
        result, figures = _softened(scenario, {"elements.seat_pan.stiffness_npm": pan,
                                               "elements.buttock.damping_nspm": 0.5})
        assert 5.7e3 < figures.lumbar_peak_n < 7.7e3, pan
        assert not figures.ea_strokes_after_subfloor
        assert all(bands[f"subfloor_residual_{side}_m"].met_by(crush)
                   for side, crush in sets(result).items()), (pan, sets(result))
    result, figures = _softened(scenario, {"contacts.cushion.exponential_b_per_m": 2.0})
    assert 5.7e3 < figures.lumbar_peak_n < 7.7e3
    assert sets(result)["rear"] > bands["subfloor_residual_rear_m"].high


def _world(raw, body, point):
    """A body-fixed point's rig-frame path over a run, and the body's pitch."""
    topo, pose0, u = raw.model.topology, raw.model.variants[0].pose0, raw.displacement
    x = pose0[body, 0] + (u[:, topo.body_x[body]] if topo.body_x[body] >= 0 else 0.0)
    z = pose0[body, 1] + u[:, topo.body_dof[body]]
    theta = pose0[body, 2] + u[:, topo.body_pitch[body]]
    c, s = np.cos(theta), np.sin(theta)
    return x + c * point[0] - s * point[1], z + s * point[0] + c * point[1], theta


def test_the_flesh_stays_under_the_pelvis_and_carries_the_cushion_to_it(scenario, runs):
    # the buttock flesh slides only along the pelvis's vertical, compressed by its spring and
    # damper: the cushion's force reaches the pelvis through it, so it compresses by centimetres
    # when the buttocks bottom the cushion (less than its depth) and dissipates
    raw = runs[SHIPPED]
    topo = raw.model.topology
    guide = next(j for j in scenario.rig.joints if j.name == "flesh_guide")
    assert (guide.lower, guide.upper) == ("pelvis", "flesh")
    cushion = next(c for c in scenario.rig.contacts if c.name == "cushion")
    assert cushion.shape_body == "flesh"
    pelvis, flesh = topo.body_names.index("pelvis"), topo.body_names.index("flesh")
    px, pz, pitch = _world(raw, pelvis, guide.lower_point_m)
    qx, qz, _ = _world(raw, flesh, guide.upper_point_m)
    across = np.cos(pitch) * (qx - px) + np.sin(pitch) * (qz - pz)
    assert np.abs(across).max() < 1e-3
    compression = raw.delta[:, raw.element("buttock")]
    depth = cushion.shape["semi_axes_m"][1]  # the flesh under the pelvis: the ellipse's half height
    assert 0.01 < compression.max() < depth
    assert raw.work[-1, raw.element("buttock")] > raw.stored[-1, raw.element("buttock")]


def test_the_bucket_strokes_along_its_tracks_which_resist_its_pitch(scenario, runs):
    # the bucket rides its tracks on the floor: it strokes along them, stays on them, and
    # pitches with the floor (which pitches as its front and rear columns crush unequally)
    # rather than on its own; the tracks carry nothing along their axis: the absorber does
    raw = runs[SHIPPED]
    topo = raw.model.topology
    track = next(j for j in scenario.rig.joints if j.name == "seat_track")
    assert (track.lower, track.upper, track.axis_deg) == ("floor", "bucket", 90.0)
    bucket, floor = topo.body_names.index("bucket"), topo.body_names.index("floor")
    fx, fz, floor_pitch = _world(raw, floor, track.lower_point_m)
    bx, bz, bucket_pitch = _world(raw, bucket, track.upper_point_m)
    # the track's axis turns with the floor: the bucket's offset across it, and along it
    across = np.cos(floor_pitch) * (bx - fx) + np.sin(floor_pitch) * (bz - fz)
    along = -np.sin(floor_pitch) * (bx - fx) + np.cos(floor_pitch) * (bz - fz)
    stroke = raw.delta[:, raw.element("seat_ea")]
    assert stroke.max() > 0.05
    assert np.abs(along + stroke).max() < 0.01 * stroke.max() + 1e-3  # strokes down its tracks
    assert np.abs(across).max() < 1e-3  # stays on them (roller contact: < 1 mm at 10 kN)
    assert np.abs(floor_pitch).max() > np.radians(3.0)
    assert np.abs(bucket_pitch - floor_pitch).max() < np.radians(0.5)
    k = topo.planar_names.index("seat_track")
    absorber = raw.work[-1, raw.element("seat_ea")]
    assert 0.0 <= raw.planar_work[-1, k] < 0.01 * absorber


def _with_start_speed_changed(scenario, by, substeps=None):
    model = assemble(scenario, substeps)
    variant = model.variants[0]
    start = variant.start.copy()
    start[1] += by  # the fall's speed at the record's start, m/s
    return run_model(dataclasses.replace(model, variants=(dataclasses.replace(variant,
                                                                              start=start),)),
                     full=False)[0]


def test_a_nanometre_per_second_at_the_start_moves_no_channel_through_the_impact(scenario, runs):
    # no knife edge: a friction that chatters at the step (its regularised damping past the
    # explicit step's bound) turns rounding into percent-size changes of the feet's and the
    # subfloor's forces within milliseconds; a trajectory that is not chaotic moves by about the
    # perturbation's own size.  Through the impact and the crush (to 200 ms, where every peak,
    # the crush order and the seat's stroke are read) no channel moves by 1e-4 of its peak
    # (4e-9 measured).  Later the floor rocks back onto its columns and the carriage bounces on
    # the ground, and there the same change grows (e-folding in ~18 ms) to 1e-3-1e-2 of a peak
    # by 450 ms at 2, 4 and 8 substeps alike: the rig's dynamics, not the step.  Where it starts
    # (0.2-0.45 s) moves with any value of the rig, so no window past the crush is tested; what
    # a lab reads at rest, the strokes, moves by less than the 0.1 mm it is read to (29 µm)
    raw = runs[SHIPPED]
    moved = _with_start_speed_changed(scenario, 1e-9)
    t = raw.t0 + np.arange(raw.sensors.shape[0]) / raw.fs
    impact = t < 0.2
    change = {}
    channels = raw.model.topology.channels
    for k, name in enumerate(channels):
        a, b = raw.sensors[:, k], moved.sensors[:, k]
        change[name] = np.abs(a - b)[impact].max() / np.abs(a).max()
    assert max(change.values()) < 1e-4, change
    for name in ("subfloor_stroke_front", "subfloor_stroke_rear", "seat_stroke"):
        k = channels.index(name)
        assert abs(raw.sensors[-1, k] - moved.sensors[-1, k]) < 1e-4, name


def test_the_settling_is_converged_at_its_tolerance(scenario):
    # the settling's static speed, SETTLE_STATIC_SPEED (1e-3 m/s, rad/s), against ten times
    # tighter: a third more settling steps for a start that moves nothing the record reads
    tight = integrate(scenario, settle_speed=1e-4)
    shipped = integrate(scenario)
    assert shipped.settling[1] == tight.settling[1] == 1.0
    assert shipped.settling[0] < 0.8 * tight.settling[0], (shipped.settling, tight.settling)
    assert np.abs(shipped.displacement[0] - tight.displacement[0]).max() < 1e-3  # m or rad
    channels = shipped.model.topology.channels
    for name, rel in (("lumbar_fz", 1e-4), ("pelvis_az", 5e-4), ("chest_az", 5e-4),
                      ("head_az", 5e-4)):
        k = channels.index(name)
        assert np.abs(shipped.sensors[:, k]).max() == pytest.approx(
            np.abs(tight.sensors[:, k]).max(), rel=rel), name


def test_the_settling_ends_static_before_its_longest(scenario):
    # the belts' pretension seats the dummy and its friction joints and contacts stick: the
    # settling stops where every body is static (SETTLE_STATIC_SPEED), before the shipped
    # settle_s, so a longer one starts the drop from the same pose bit for bit; a shorter one
    # stops it still moving (regularised friction alone crept on: 4.5 mrad in the 0.7 s after
    # 0.3 s)
    def start_pose(settle_s):
        data = scenario.to_dict()
        data["record"] = {**data["record"], "settle_s": settle_s, "duration_s": 0.001}
        return integrate(validate_scenario(data)).displacement[0]

    shipped = start_pose(scenario.get("record")["settle_s"])
    np.testing.assert_array_equal(start_pose(3.0), shipped)
    early = np.abs(start_pose(0.3) - shipped).max()
    assert 1e-5 < early < 1e-3  # m or rad: it was still moving, by less than a millimetre


def _lumbar_cfc180(scenario, factor: float, substeps: int, subcycles: int = 2) -> float:
    run = simulate(scenario.with_overrides([*hinge_penalty_overrides(scenario, factor),
                                            f"record.substeps={substeps}",
                                            f"record.subcycles={subcycles}"]))
    return float(filter_channelset(run.channels, 180).channels["lumbar_fz"].max())


@pytest.mark.xfail(strict=True, reason="the seat's absorber reaches its plateau with the floor still "
                   "sinking at 1.6 m/s: the seat passes 2 mm with the subfloor at 96.5 % of its "
                   "crush (95.4-98.0 % with any assumed value of scripts/articulated_sensitivity.py "
                   "halved or doubled; README, the articulated drop)")
def test_the_subfloor_has_crushed_before_the_seat_strokes(scenario):
    figures = drop_figures(filter_channelset(simulate(scenario).channels, 180))
    assert figures.subfloor_crush_at_stroke_start >= 0.99
    assert figures.ea_strokes_after_subfloor


def test_the_lumbar_figure_converges_for_a_rigid_spine(scenario):
    """Every hinge's penalty x64 and x128 (8 substeps, every element at every step: stable):
    the figure of a rigid spine, 7.8 kN, where the penalty no longer moves it
    (scripts/articulated_sensitivity.py)."""
    stiff, stiffer = _lumbar_cfc180(scenario, 64.0, 8, 1), _lumbar_cfc180(scenario, 128.0, 8, 1)
    assert stiffer == pytest.approx(stiff, rel=0.01)
    assert 7.0e3 < stiffer < 8.5e3


@pytest.mark.xfail(strict=True, reason="the hinges' assumed penalty (2e7 N/m) is the spine's only axial "
                   "compliance and its mode (117 Hz) is in the CFC 180 band: x4 moves the lumbar "
                   "peak 15 % (hybrid3_50th.yaml's penalty tag; README, the articulated drop)")
def test_the_lumbar_figure_does_not_hang_on_the_hinges_penalty(scenario):
    shipped = _lumbar_cfc180(scenario, 1.0, 2)
    assert _lumbar_cfc180(scenario, 4.0, 2) == pytest.approx(shipped, rel=0.02)
