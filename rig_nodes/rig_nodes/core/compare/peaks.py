"""Peak values and times of a test history against a reference history."""

from __future__ import annotations

import numpy as np

from rig_nodes.core.compare.resample import ComparisonError, as_signal, check_fs

__all__ = ["peak_compare"]


def _extreme(x: np.ndarray, index: int, fs: float, t0: float) -> tuple[float, float]:
    return float(x[index]), float(t0 + index / fs)


def _entry(ref: tuple[float, float], tst: tuple[float, float]) -> dict[str, float | None]:
    ref_value, ref_time = ref
    tst_value, tst_time = tst
    if ref_value != 0.0:
        rel_error: float | None = (tst_value - ref_value) / abs(ref_value)
    else:
        rel_error = 0.0 if tst_value == 0.0 else None
    return {
        "reference": ref_value,
        "t_reference": ref_time,
        "test": tst_value,
        "t_test": tst_time,
        "rel_error": rel_error,
        "dt": tst_time - ref_time,
    }


def peak_compare(
    reference: np.ndarray, test: np.ndarray, fs: float, t0_ref: float = 0.0, t0_test: float = 0.0
) -> dict[str, dict[str, float | None]]:
    """Compare the extremes of ``test`` with those of ``reference``.

    Each signal is sampled at ``fs`` Hz and starts at its own time (``t0_ref``, ``t0_test`` s);
    the lengths may differ.  Returns ``{"max": …, "min": …, "abs": …}`` where ``max`` and ``min``
    are the largest and smallest values and ``abs`` the value of largest magnitude (with its
    sign); each entry holds ``reference`` and ``test`` values, their times ``t_reference`` and
    ``t_test`` (first occurrence, s), ``rel_error = (test − reference)/|reference|`` and
    ``dt = t_test − t_reference`` (s).  ``rel_error`` is ``None`` when the reference value is 0
    and the test value is not (0 when both are 0).
    """
    fs = check_fs(fs)
    ref = as_signal(reference, "reference")
    tst = as_signal(test, "test")
    if ref.size == 0 or tst.size == 0:
        raise ComparisonError("reference and test need at least one sample each")
    result = {}
    for key, pick in (("max", np.argmax), ("min", np.argmin), ("abs", lambda x: np.argmax(np.abs(x)))):
        result[key] = _entry(
            _extreme(ref, int(pick(ref)), fs, t0_ref), _extreme(tst, int(pick(tst)), fs, t0_test)
        )
    return result
