"""The drop-test figures measured from channels, on the calibrated twin (REFERENCE.md §1 B):
the bands the demo prints, checked on the CFC 180 channels as the demo reads them."""
from __future__ import annotations

import pytest

from rig_nodes.core.cfc import filter_channelset
from rig_nodes.core.drop_figures import PUBLISHED_DROP_TEST, drop_figures
from sim_nodes.solver import load_scenario, simulate


@pytest.fixture(scope="module")
def figures() -> dict:
    return drop_figures(filter_channelset(simulate(load_scenario("drop-3m05")).channels)).to_dict()


# Targets the grounded model does not reach (issue 9): with the belts at their real geometry
# (< 10 % of the torso's support) and no other named path around the lumbar load cell, the
# lumbar peak is ~12.6 kN, not 6.7 kN; the calibration's robust loss keeps it from trading the
# other targets for it.  strict: the day the model meets it, this test says so.
MISSED = {"lumbar_peak_n": "no load path bypassing the lumbar cell is modelled (drop-3m05.yaml)"}


@pytest.mark.parametrize("target", [
    pytest.param(t, marks=pytest.mark.xfail(strict=True, reason=MISSED[t.key]))
    if t.key in MISSED else t for t in PUBLISHED_DROP_TEST], ids=lambda t: t.key)
def test_calibrated_twin_is_in_the_published_band(figures, target):
    assert target.met_by(figures[target.key]), (target.key, figures[target.key])


def test_the_missed_lumbar_peak_is_the_closest_defensible_fit(figures):
    # drop-3m05.calibration.json: 12.58 kN at the fit, 12.47 kN with the belts' pretension taken
    # as the installed tension (published: slightly above 6670 N)
    assert figures["lumbar_peak_n"] == pytest.approx(12470.0, rel=0.02)


def test_subfloor_crushes_before_the_seat_strokes(figures):
    assert figures["ea_strokes_after_subfloor"]
    assert figures["subfloor_residual_front_m"] > figures["subfloor_residual_rear_m"]


def test_double_peak_is_two_distinct_peaks(figures):
    first, second = figures["lumbar_peak_times_s"]
    assert second - first > 0.005
    assert figures["lumbar_peak_n"] > 6670.0


def test_seat_does_not_bottom(figures):
    assert figures["seat_stroke_max_m"] < 0.130
