"""PNG plots of the main drop-test channels (matplotlib, no display needed)."""
from __future__ import annotations

import io
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from msgs_py.catalogue import G0
from msgs_py.channelset import ChannelSet
from rig_nodes.core.io.atomic import atomic_write_bytes

PANELS = {
    "accelerations": (["carriage_az", "floor_az", "seat_pan_az", "pelvis_az", "chest_az",
                       "head_az"], "acceleration [g]", 1.0 / G0),
    "loads": (["lumbar_fz", "seat_ea_fz", "subfloor_fz_fl", "subfloor_fz_fr", "subfloor_fz_rl",
               "subfloor_fz_rr"], "force [kN]", 1e-3),
    "strokes": (["seat_stroke", "subfloor_stroke_front", "subfloor_stroke_rear"],
                "stroke [mm]", 1e3),
}


def plot_channels(chset: ChannelSet, out_dir: Path, title: str) -> list[Path]:
    """One PNG per panel of PANELS that has channels (overlays with a reference are the
    comparison report's)."""
    written = []
    t_ms = chset.time * 1e3
    for panel, (names, ylabel, scale) in PANELS.items():
        present = [n for n in names if n in chset.channels]
        if not present:
            continue
        fig, ax = plt.subplots(figsize=(9, 4.8), dpi=100)
        for name in present:
            ax.plot(t_ms, chset.channels[name] * scale, lw=1.0, label=name)
        ax.set_xlabel("time since impact [ms]")
        ax.set_ylabel(ylabel)
        ax.set_title(f"{title}: {panel}")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
        fig.tight_layout()
        path = out_dir / f"{panel}.png"
        buf = io.BytesIO()
        fig.savefig(buf, format="png")
        plt.close(fig)
        atomic_write_bytes(path, buf.getvalue())
        written.append(path)
    return written
