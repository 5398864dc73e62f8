"""The behind-real-time sweep's judgement of a node from its numbers (synthetic inputs; the
sweep itself is measured in bench/bench_behind.py, nothing timed here)."""
from __future__ import annotations

import pytest

from bench.bench_behind import _share, first_behind, is_behind, log_lines


def test_a_node_within_the_lag_limit_and_below_a_core_keeps_up():
    assert not is_behind(0.3, 0.5, lag_limit_s=1.0)
    assert not is_behind(1.0, 0.94, lag_limit_s=1.0)  # the limits themselves are not behind


def test_a_node_late_by_more_than_the_limit_is_behind_whatever_its_cpu():
    assert is_behind(1.01, 0.1, lag_limit_s=1.0)


def test_a_node_on_a_whole_core_is_behind_even_when_not_late_yet():
    assert is_behind(0.0, 0.95, lag_limit_s=1.0)
    assert is_behind(0.0, 1.3, lag_limit_s=1.0)  # its DDS threads can add to its one core


def test_a_node_that_never_finished_is_behind_and_an_unknown_cpu_judges_by_lag():
    assert is_behind(None, 0.2, lag_limit_s=1.0)
    assert not is_behind(0.2, None, lag_limit_s=1.0)


def test_the_first_channel_count_behind_is_the_smallest_whatever_the_order():
    behind = {128: ["evaluator", "recorder"], 32: [], 96: ["evaluator"], 64: []}
    assert first_behind(behind, "evaluator") == 96
    assert first_behind(behind, "recorder") == 128
    assert first_behind(behind, "cfc_filter") is None


def test_cpu_share_between_two_instants_interpolates_the_samples():
    # one core from t=10 to t=20, idle before and after
    samples = [(0.0, 0.0), (10.0, 0.0), (20.0, 10.0), (30.0, 10.0)]
    assert _share(samples, 10.0, 20.0) == pytest.approx(1.0)
    assert _share(samples, 5.0, 25.0) == pytest.approx(0.5)
    assert _share(samples, 15.0, 17.0) == pytest.approx(1.0)
    # a window the samples do not cover is not guessed
    assert _share(samples, -1.0, 20.0) is None
    assert _share(samples, 10.0, 31.0) is None
    assert _share(samples[:1], 0.0, 0.0) is None


def test_log_lines_read_the_ros_log_prefix_and_skip_other_lines(tmp_path):
    log = tmp_path / "evaluator.log"
    log.write_text(
        "[INFO] [1797906722.947420205] [evaluator]: behind: 4000 samples of 32 channel(s) still "
        "to come (up to 0.320 s of data short of END)\n"
        "Traceback-like noise without a prefix\n"
        "[WARN] [1797906723.5] [evaluator]: final criteria of t1: fail (0 samples lost)\n")
    lines = log_lines(log)
    assert [round(t, 3) for t, _ in lines] == [1797906722.947, 1797906723.5]
    assert lines[1][1] == "final criteria of t1: fail (0 samples lost)"
    assert log_lines(tmp_path / "absent.log") == []


def test_the_sweep_reads_how_far_behind_the_evaluator_says_it_is():
    import numpy as np

    from bench.bench_behind import _BEHIND_S
    from msgs_py.assembly import StreamAssembly
    from msgs_py.blocks import Block

    s = StreamAssembly(["a"])
    s.start(0)
    s.add(Block("a", "N", 100.0, 0, np.zeros(50)))
    s.end(125)
    m = _BEHIND_S.match(s.behind())
    assert m is not None and float(m.group(1)) == pytest.approx(0.75)


def test_the_stream_starts_at_its_first_sample_not_at_armed(tmp_path):
    """ARMED is stamped at its own test time, the armed lead before the release: the sweep
    once took it for the stream's start, so a 10 s test counted as a 15.8 s record and no CPU
    share was measured (the first CPU sample came after that instant)."""
    from bench.bench_behind import _bag_times
    from msgs_py import interfaces, messages, topics
    from msgs_py.bags import BagWriter

    fs, first, stamp0 = 12500.0, -625, 1_797_900_000_000_000_000  # the stream starts at -50 ms
    armed_at = -5.74  # test time of ARMED: release less the armed lead
    armed_stamp = stamp0 + round((armed_at - first / fs) * 1e9)
    end_stamp = stamp0 + 2_000_000_000
    with BagWriter(tmp_path / "bag") as bag:
        bag.write(topics.events_topic(), interfaces.TEST_EVENT, armed_stamp, messages.test_event(
            bag.make, "armed", armed_stamp, "t", "drop-3m05", armed_at, fs, first))
        bag.write(topics.events_topic(), interfaces.TEST_EVENT, end_stamp, messages.test_event(
            bag.make, "end", end_stamp, "t", "drop-3m05", 1.95, fs))
    times = _bag_times(tmp_path / "bag")
    assert times["start"] == pytest.approx(stamp0 / 1e9, abs=1e-6)
    assert times["end"] - times["start"] == pytest.approx(2.0, abs=1e-6)
