"""Injury criteria against analytic answers, brute force and invariants."""
import math

import numpy as np
import pytest
from scipy import integrate, optimize

from msgs_py.catalogue import CATALOGUE, G0
from rig_nodes.core.cfc import cfc_filter
from rig_nodes.core.criteria import (
    CRITERION_INPUTS,
    DRI_OMEGA,
    DRI_ZETA,
    CriteriaInputError,
    Criterion,
    DropLimits,
    channels_read,
    clip_3ms,
    clip_samples,
    dri,
    dri_response,
    evaluate,
    evaluate_raw,
    find_major_peaks,
    hic,
    peak,
)

FS = 12500.0
OMEGA_D = DRI_OMEGA * math.sqrt(1 - DRI_ZETA ** 2)


def time_axis(duration_s: float, fs: float = FS) -> np.ndarray:
    return np.arange(round(duration_s * fs)) / fs


def half_sine(t: np.ndarray, amplitude: float, duration_s: float, start_s: float = 0.0):
    phase = (t - start_s) / duration_s
    return np.where((phase >= 0) & (phase <= 1), amplitude * np.sin(np.pi * phase), 0.0)


# ------------------------------------------------------------------------------------ DRI

@pytest.mark.parametrize("n_g", [1.0, 10.0, 20.0])
def test_dri_sustained_step(n_g):
    t = time_axis(0.4)
    value, index = dri(np.where(t >= 0.01, n_g * G0, 0.0), FS)
    assert value == pytest.approx(1.4857 * n_g, rel=0.01)
    assert index / FS - 0.01 == pytest.approx(math.pi / OMEGA_D, rel=0.01)
    assert math.pi / OMEGA_D == pytest.approx(0.0609, abs=1e-4)


def test_dri_short_pulse_is_proportional_to_delta_v():
    az = np.zeros(round(0.3 * FS))
    az[125:137] = 2500.0  # ~1 ms, much shorter than 1/omega = 19 ms
    delta_v = np.trapezoid(az, dx=1 / FS)  # the input is linear between samples
    assert delta_v == pytest.approx(12 * 2500.0 / FS)  # 2.4 m/s
    assert dri(az, FS)[0] == pytest.approx(3.960 * delta_v, rel=0.01)


def test_dri_10g_100ms_half_sine():
    t = time_axis(0.4)
    assert dri(half_sine(t, 10 * G0, 0.1, 0.01), FS)[0] == pytest.approx(13.4, rel=0.01)


def test_dri_quasi_static_equals_g_level():
    t = time_axis(1.5)
    ramp = 0.5 * (1 - np.cos(np.pi * np.clip(t / 0.8, 0, 1)))  # slow compared with 1/omega
    assert dri(6.0 * G0 * ramp, FS)[0] == pytest.approx(6.0, rel=0.01)


def test_dri_gravity_preload_adds_exactly_one():
    # Record at rest (+1 g from t=0, model starts pre-loaded at g/omega^2) plus a pulse gives
    # the DRI of the same pulse with gravity removed (model starts at rest) plus 1.
    t = time_axis(0.4)
    pulse = half_sine(t, 12 * G0, 0.06, 0.02)
    with_gravity = dri_response(G0 + pulse, FS)
    assert with_gravity[0] == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(with_gravity, 1.0 + dri_response(pulse, FS), rtol=0, atol=1e-6)
    assert dri(G0 + pulse, FS)[0] == pytest.approx(dri(pulse, FS)[0] + 1.0, abs=1e-6)


def test_dri_is_compression_not_absolute_value():
    t = time_axis(0.4)
    pulse = half_sine(t, 10 * G0, 0.05, 0.01)
    response = dri_response(-pulse, FS)
    assert dri(-pulse, FS)[0] == pytest.approx(response.max())
    assert dri(-pulse, FS)[0] < 0.5 * abs(response.min())


def test_dri_exact_for_piecewise_linear_input_at_coarse_rate():
    fs = 500.0  # coarse: an approximate integrator would be visibly off
    rng = np.random.default_rng(4)
    knots = rng.normal(0.0, 50.0, 200)
    knots[0] = 30.0
    t = np.arange(knots.size) / fs

    def rhs(time, state):
        az = np.interp(time, t, knots)
        return [state[1], az - 2 * DRI_ZETA * DRI_OMEGA * state[1] - DRI_OMEGA ** 2 * state[0]]

    sol = integrate.solve_ivp(rhs, (0, t[-1]), [knots[0] / DRI_OMEGA ** 2, 0.0], t_eval=t,
                              rtol=1e-11, atol=1e-13, max_step=0.5 / fs)
    expected = sol.y[0] * DRI_OMEGA ** 2 / G0
    np.testing.assert_allclose(dri_response(knots, fs), expected, rtol=0,
                               atol=1e-8 * np.max(np.abs(expected)))


def test_dri_bad_input():
    with pytest.raises(CriteriaInputError, match="NaN"):
        dri(np.array([0.0, np.nan]), FS)
    with pytest.raises(CriteriaInputError, match="sample rate"):
        dri(np.zeros(10), 0.0)
    with pytest.raises(CriteriaInputError, match="1-D"):
        dri(np.zeros((2, 10)), FS)


# ------------------------------------------------------------------------------------ HIC

def analytic_half_sine_hic(amplitude: float, duration_s: float, max_window_s: float) -> float:
    """HIC of A*sin(pi t/T) on [0, T] by direct optimisation of the closed-form integral."""
    def window_hic(params) -> float:
        u, v = np.clip(params, 0, 1)
        width = max(v * min(max_window_s, duration_s), 1e-9)
        t1 = u * (duration_s - width)
        area = amplitude * duration_s / math.pi * (
            math.cos(math.pi * t1 / duration_s) - math.cos(math.pi * (t1 + width) / duration_s))
        return -width * (area / width) ** 2.5

    best = min((optimize.minimize(window_hic, start, method="Nelder-Mead",
                                  options={"xatol": 1e-10, "fatol": 1e-10})
                for start in ([0.5, 0.5], [0.3, 0.9], [0.7, 0.2], [0.5, 1.0])),
               key=lambda r: r.fun)
    return -window_hic(best.x)


@pytest.mark.parametrize("amplitude, duration_s, window_s", [
    (100.0, 0.030, 0.015), (100.0, 0.030, 0.036), (80.0, 0.010, 0.015), (60.0, 0.080, 0.036)])
def test_hic_half_sine_matches_analytic_optimum(amplitude, duration_s, window_s):
    t = time_axis(duration_s + 0.04)
    a = half_sine(t, amplitude, duration_s, 0.01)
    value, t1, t2 = hic(a, FS, window_s)
    assert value == pytest.approx(analytic_half_sine_hic(amplitude, duration_s, window_s),
                                  rel=0.005)
    assert round((t2 - t1) * FS) <= math.floor(round(window_s * FS, 9))
    assert (t1 + t2) / 2 == pytest.approx(0.01 + duration_s / 2, abs=1.5 / FS)


def test_hic_finds_window_shorter_than_the_maximum():
    # For a half-sine the unconstrained optimum is ~0.665 T wide: 20 ms for a 30 ms pulse.
    t = time_axis(0.1)
    a = half_sine(t, 100.0, 0.030, 0.01)
    value, t1, t2 = hic(a, FS, 0.036)
    assert t2 - t1 == pytest.approx(0.665 * 0.030, abs=0.0005)
    m = 450  # what a search over the longest window only would report
    q = np.concatenate(([0.0], np.cumsum(0.5 * (a[1:] + a[:-1])) / FS))
    longest_only = (m / FS) * ((q[m:] - q[:-m]).max() / (m / FS)) ** 2.5
    assert value > 1.5 * longest_only


def test_hic_of_constant_is_window_times_level_to_2p5():
    a = np.full(round(0.1 * FS), 45.0)
    for window_s, intervals in ((0.015, 187), (0.036, 450)):  # 187.5 rounds down to 187
        value, t1, t2 = hic(a, FS, window_s)
        assert value == pytest.approx(intervals / FS * 45.0 ** 2.5, rel=1e-12)
        assert round((t2 - t1) * FS) == intervals


def brute_force_hic(a: np.ndarray, fs: float, max_intervals: int) -> float:
    q = np.concatenate(([0.0], np.cumsum(0.5 * (a[1:] + a[:-1])) / fs))
    best = 0.0
    for i in range(a.size):
        for j in range(i + 1, min(a.size, i + max_intervals + 1)):
            mean = (q[j] - q[i]) / ((j - i) / fs)
            best = max(best, (j - i) / fs * max(mean, 0.0) ** 2.5)
    return best


@pytest.mark.parametrize("seed", range(4))
def test_hic_equals_brute_force_over_all_windows(seed):
    rng = np.random.default_rng(seed)
    t = time_axis(0.024)
    a = half_sine(t, 70.0, 0.006, rng.uniform(0.002, 0.015)) + rng.normal(0, 8.0, t.size)
    a[rng.integers(0, t.size)] += 150.0  # a spike elsewhere tempts a short window
    value, t1, t2 = hic(a, FS, 0.005)  # 62 intervals
    assert value == pytest.approx(brute_force_hic(a, FS, 62), rel=1e-12)


@pytest.mark.parametrize("seed", range(5))
def test_hic15_never_exceeds_hic36(seed):
    rng = np.random.default_rng(seed)
    t = time_axis(0.2)
    a = np.abs(half_sine(t, rng.uniform(20, 150), rng.uniform(0.003, 0.08), 0.02)
               + rng.normal(0, 3.0, t.size))
    assert hic(a, FS, 0.015)[0] <= hic(a, FS, 0.036)[0]


def test_hic_negative_mean_counts_as_zero():
    assert hic(np.full(500, -20.0), FS, 0.015) == (0.0, 0.0, 0.0)
    a = np.full(500, -20.0)
    a[200:210] = 30.0
    assert hic(a, FS, 0.015)[0] > 0


def test_hic_bad_input():
    with pytest.raises(CriteriaInputError, match="shorter than one sample"):
        hic(np.ones(100), FS, 1e-5)
    with pytest.raises(CriteriaInputError, match="at least 2"):
        hic(np.ones(1), FS, 0.015)
    with pytest.raises(CriteriaInputError, match="positive"):
        hic(np.ones(100), FS, -0.015)


# ------------------------------------------------------------------------------ 3 ms clip

def test_clip_rounding_is_stated():
    assert clip_samples(FS) == 38  # 3 ms = 37.5 samples -> 38 samples = 3.04 ms
    assert clip_samples(10000.0) == 30
    a = np.zeros(200)
    a[50:88] = 50.0  # exactly 38 samples
    assert clip_3ms(a, FS) == 50.0
    a[87] = 0.0  # 37 samples = 2.96 ms
    assert clip_3ms(a, FS) == 0.0


@pytest.mark.parametrize("mode", ["cumulative", "continuous"])
@pytest.mark.parametrize("duration_s", [0.010, 0.020, 0.1])
def test_clip_half_sine_matches_analytic_level(mode, duration_s):
    t = time_axis(duration_s + 0.02)
    a = half_sine(t, 55.0, duration_s, 0.01)
    expected = 55.0 * math.cos(math.pi * 0.0015 / duration_s)  # above it for exactly 3 ms
    assert clip_3ms(a, FS, mode=mode) == pytest.approx(expected, rel=0.005)


def test_clip_cumulative_and_continuous_differ_on_split_exceedance():
    a = np.full(1000, 20.0)
    a[100:125] = 80.0  # 2 ms
    a[500:525] = 80.0  # 2 ms more, 4 ms in total
    assert clip_3ms(a, FS, mode="cumulative") == 80.0
    assert clip_3ms(a, FS, mode="continuous") == 20.0


def test_clip_bad_input():
    with pytest.raises(CriteriaInputError, match="clip mode"):
        clip_3ms(np.ones(100), FS, mode="peak")
    with pytest.raises(CriteriaInputError, match="at least 38"):
        clip_3ms(np.ones(37), FS)


# ---------------------------------------------------------------------------------- peaks

def test_peak_value_and_time():
    x = np.array([0.0, 3.0, -5.0, 2.0])
    assert peak(x, 100.0) == (3.0, 0.01)
    assert peak(x, 100.0, t0=-1.0, sign=-1) == (-5.0, -0.98)
    with pytest.raises(CriteriaInputError, match="sign"):
        peak(x, 100.0, sign=2)


def double_hump(t: np.ndarray) -> np.ndarray:
    return (6700.0 * np.exp(-((t - 0.040) / 0.006) ** 2)
            + 5600.0 * np.exp(-((t - 0.070) / 0.008) ** 2) + 400.0)


def test_major_peaks_find_the_double_peak_and_ignore_ripple():
    t = time_axis(0.15)
    x = double_hump(t) + 60.0 * np.sin(2 * np.pi * 400 * t)
    times, values = find_major_peaks(x, FS)
    assert times.size == 2
    np.testing.assert_allclose(times, [0.040, 0.070], atol=0.0015)
    np.testing.assert_allclose(values, [6700 + 400, 5600 + 400], rtol=0.02)
    single = 6700.0 * np.exp(-((t - 0.05) / 0.01) ** 2)
    assert find_major_peaks(single, FS)[0].size == 1
    assert find_major_peaks(-single, FS)[0].size == 0


# ------------------------------------------------------------------------------- evaluate

def drop_channels(n: int = 12500) -> dict[str, np.ndarray]:
    t = np.arange(n) / FS
    rng = np.random.default_rng(7)
    return {
        "lumbar_fz": double_hump(t) + 100.0,  # 7200 N: fails 6672 N
        "seat_pan_az": G0 + half_sine(t, 10 * G0, 0.05, 0.02),
        "chest_az": G0 + half_sine(t, 35 * G0, 0.03, 0.03) + rng.normal(0, 0.1, n),
        "head_az": G0 + half_sine(t, 30 * G0, 0.02, 0.035),
        "seat_stroke": 0.1295 * np.clip((t - 0.02) / 0.05, 0, 1),  # within 1 mm: bottomed
        "subfloor_stroke_front": 0.112 * np.clip(t / 0.03, 0, 1),
        "subfloor_stroke_rear": 0.088 * np.clip(t / 0.03, 0, 1),
    }


def test_evaluate_names_units_limits_and_verdicts():
    ch = drop_channels()
    t0 = -0.01
    res = {c.name: c for c in evaluate(ch, FS, t0=t0)}
    assert all(isinstance(c, Criterion) for c in res.values())
    table = {name: (c.unit, c.limit, c.passed) for name, c in res.items()}
    assert table == {
        "lumbar_compression_peak": ("N", 6672.0, False),
        "dri": ("-", 18.0, True),
        "chest_az_peak": ("g", 60.0, True),
        "chest_az_3ms": ("g", 60.0, True),
        "hic15": ("-", 700.0, True),
        "hic36": ("-", 1000.0, True),
        "seat_stroke_max": ("m", 0.130, False),
        "seat_bottomed_out": ("bool", 0.0, False),
        "subfloor_stroke_max": ("m", 0.130, True),
    }
    lumbar, index = ch["lumbar_fz"].max(), int(np.argmax(ch["lumbar_fz"]))
    assert res["lumbar_compression_peak"].value == lumbar
    assert res["lumbar_compression_peak"].time_s == pytest.approx(t0 + index / FS)
    dri_value, dri_index = dri(ch["seat_pan_az"], FS)
    assert res["dri"].value == dri_value
    assert res["dri"].time_s == pytest.approx(t0 + dri_index / FS)
    assert res["chest_az_peak"].value == pytest.approx(36.0, abs=0.1)
    assert res["chest_az_3ms"].value < res["chest_az_peak"].value
    head_g = ch["head_az"] / G0
    assert res["hic15"].value == pytest.approx(hic(head_g, FS, 0.015)[0])
    assert res["hic36"].value == pytest.approx(hic(head_g, FS, 0.036)[0])
    assert res["hic15"].value <= res["hic36"].value
    assert res["seat_bottomed_out"].value == 1.0
    assert res["seat_bottomed_out"].time_s == pytest.approx(t0 + 0.02 + 0.129 / 0.1295 * 0.05,
                                                           abs=2 / FS)
    assert res["subfloor_stroke_max"].value == pytest.approx(0.112)
    assert "front" in res["subfloor_stroke_max"].note


# ------------------------------------------------------------------------- filter classes

def test_each_criterion_reads_its_channels_at_its_standards_class_and_the_catalogues():
    """Lumbar load at CFC 600 (aircraft-seat practice), HIC from CFC 1000 head acceleration,
    the chest at CFC 180; every criterion's class is its channels' catalogue class, so
    filtering a record at the catalogue classes serves the criteria too."""
    assert {n: s.cfc for n, s in CRITERION_INPUTS.items()} == {
        "lumbar_compression_peak": 600, "dri": 180, "chest_az_peak": 180, "chest_az_3ms": 180,
        "hic15": 1000, "hic36": 1000, "seat_stroke_max": 180, "seat_bottomed_out": 180,
        "subfloor_stroke_max": 180}
    for spec in CRITERION_INPUTS.values():
        assert spec.source and all(CATALOGUE[c].default_cfc == spec.cfc for c in spec.channels)
    ch = drop_channels()
    assert channels_read([*ch, "pelvis_az", "lap_belt_fz"]) == {
        "lumbar_fz": 600, "seat_pan_az": 180, "chest_az": 180, "head_az": 1000,
        "seat_stroke": 180, "subfloor_stroke_front": 180, "subfloor_stroke_rear": 180}
    assert channels_read(ch) == channels_read(list(ch))  # a mapping or its keys


def test_evaluate_raw_is_evaluate_of_the_channels_filtered_at_their_classes():
    ch = drop_channels()
    classes = channels_read(ch)
    filtered = {c: cfc_filter(x, FS, classes[c]) for c, x in ch.items()}
    raw = evaluate_raw(ch, FS, t0=-0.01)
    assert raw == evaluate(filtered, FS, t0=-0.01, classes=classes)
    assert {c.name: c.cfc for c in raw}["lumbar_compression_peak"] == 600
    assert {c.name: c.cfc for c in raw}["hic15"] == 1000
    assert not any("standard names" in c.note for c in raw)
    # the lumbar peak differs between classes: the class is not a label only
    at_180 = {c.name: c for c in evaluate_raw(ch, FS, cfc=180)}
    assert at_180["lumbar_compression_peak"].value == cfc_filter(ch["lumbar_fz"], FS, 180).max()
    assert at_180["lumbar_compression_peak"].cfc == 180
    assert "not at the CFC 600 its standard names" in at_180["lumbar_compression_peak"].note
    # channels of unknown class say so, and state no class
    unknown = {c.name: c for c in evaluate(ch, FS)}
    assert unknown["hic15"].cfc is None and "unknown class" in unknown["hic15"].note


def test_evaluate_raw_below_the_rate_a_class_needs_uses_the_highest_it_allows():
    fs = 2000.0  # CFC 1000 needs 10 kHz, CFC 180 needs 1.8 kHz
    t = np.arange(400) / fs
    ch = {"head_az": G0 + half_sine(t, 30 * G0, 0.02, 0.05), "chest_az": np.full(400, G0)}
    res = {c.name: c for c in evaluate_raw(ch, fs)}
    assert res["hic15"].cfc == 180 and "not at the CFC 1000" in res["hic15"].note
    assert res["hic15"].value == pytest.approx(
        hic(cfc_filter(ch["head_az"], fs, 180) / G0, fs, 0.015)[0], rel=1e-12)
    assert res["chest_az_peak"].cfc == 180 and "standard names" not in res["chest_az_peak"].note


def test_evaluate_head_resultant_and_custom_limits():
    n = 2000
    t = np.arange(n) / FS
    pulse = half_sine(t, 60 * G0, 0.015, 0.03)
    ch = {"head_ax": 0.6 * pulse, "head_ay": np.zeros(n), "head_az": 0.8 * pulse,
          "seat_stroke": np.full(n, 0.05)}
    limits = DropLimits(hic15=100.0, seat_stroke_m=0.06, bottoming_tolerance_m=0.005)
    res = {c.name: c for c in evaluate(ch, FS, limits=limits)}
    expected = hic(pulse / G0, FS, 0.015)[0]
    assert res["hic15"].value == pytest.approx(expected, rel=1e-9)
    assert res["hic15"].passed is False
    assert res["seat_bottomed_out"].value == 0.0 and res["seat_bottomed_out"].passed
    assert res["seat_stroke_max"].passed  # 0.050 < 0.060 - 0.005
    assert evaluate({}, FS) == []
    short = {c.name: c for c in evaluate({"chest_az": np.full(37, G0)}, FS)}
    # the 3 ms clip needs 38 samples: below it no criterion is judged, none passes
    assert set(short) == {"chest_az_peak", "chest_az_3ms"}
    assert {c.verdict for c in short.values()} == {"not evaluable"}
    assert all(c.passed is None for c in short.values())


def test_a_two_sample_record_passes_no_criterion():
    """160 µs of data (a 2-row CSV) once passed every criterion."""
    ch = {name: np.zeros(2) for name in ("lumbar_fz", "seat_pan_az", "chest_az", "head_az",
                                         "seat_stroke", "subfloor_stroke_front")}
    res = evaluate(ch, FS)
    assert res and {c.verdict for c in res} == {"not evaluable"}
    assert "needs 15 ms of data" in next(c.note for c in res if c.name == "hic15")
    # 449 samples span 35.9 ms: the HIC15 window fits, the HIC36 one does not
    verdicts = {c.name: c.verdict for c in evaluate({"head_az": np.zeros(449)}, FS)}
    assert verdicts == {"hic15": "pass", "hic36": "not evaluable"}


def test_drop_limits_validation():
    with pytest.raises(CriteriaInputError, match="lumbar"):
        DropLimits(lumbar_compression_n=-1.0)
    with pytest.raises(CriteriaInputError, match="bottoming"):
        DropLimits(bottoming_tolerance_m=0.2)
    with pytest.raises(CriteriaInputError, match="clip_mode"):
        DropLimits(clip_mode="peak")


def test_the_evaluators_warm_up_takes_any_channels_it_may_be_given():
    """An evaluator warms its criteria's kernels on its own channel list before it announces
    itself: every catalogue channel, none, or a lab's extension channel the criteria do not
    read; nothing is returned or kept (a criteria run afterwards is that of a fresh process)."""
    from msgs_py.catalogue import CATALOGUE
    from rig_nodes.core.criteria import evaluate_raw, warm_up

    for channels in ([], list(CATALOGUE), ["aux_az_01", "lumbar_fz"]):
        assert warm_up(channels) is None
    fs = 12500.0
    t = np.arange(3000) / fs
    pulse = {"lumbar_fz": 5000.0 * np.sin(np.pi * t / t[-1])}
    values = {c.name: c.value for c in evaluate_raw(pulse, fs)}
    warm_up(["lumbar_fz"])
    assert {c.name: c.value for c in evaluate_raw(pulse, fs)} == values
