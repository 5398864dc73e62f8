"""Figures of a cushion characterisation: each component test, measured against both fits."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from rig_nodes.report.design_plots import save_figure


def plot_cushion_test(path: Path, name: str, t: np.ndarray, delta: np.ndarray,
                      measured: np.ndarray, qlv: np.ndarray, regression: np.ndarray,
                      title_note: str = "", law_label: str = "QLV") -> Path:
    """Force against time and against deflection: measured, the law's fit (``qlv``: a QLV or
    another law, ``law_label``), regression polynomial."""
    fig, (ax_t, ax_d) = plt.subplots(1, 2, figsize=(11, 4.2), dpi=100)
    for ax, x, xlabel in ((ax_t, (t - t[0]) * 1e3, "time [ms]"),
                          (ax_d, delta * 1e3, "deflection [mm]")):
        ax.plot(x, measured * 1e-3, lw=1.4, color="0.2", label="measured")
        ax.plot(x, qlv * 1e-3, lw=1.1, color="tab:red", label=f"{law_label} fit")
        ax.plot(x, regression * 1e-3, lw=1.0, ls="--", color="tab:blue",
                label="regression F(δ, δ̇)")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("force [kN]")
        ax.grid(alpha=0.3)
    ax_t.legend(fontsize=8)
    fig.suptitle(f"{name} {title_note}".strip(), fontsize=10)
    return save_figure(fig, path)
