"""Cutting channel sets into sample blocks, and the block description shared by live and offline code."""
from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from msgs_py.channelset import ChannelSet

FILTER_NONE, FILTER_CFC_SAE, FILTER_CFC_ISO = 0, 1, 2
FILTER_TYPES = {"none": FILTER_NONE, "sae": FILTER_CFC_SAE, "iso": FILTER_CFC_ISO}
# the CFC filter variants (SAE J211-1 Appendix C, ISO 6487), as the messages' filter_type names them
FILTER_VARIANTS: tuple[str, ...] = ("sae", "iso")
EVENT_NAMES = ("armed", "release", "impact", "end")  # index = TestEvent constant


@dataclass(frozen=True)
class Block:
    """One channel's consecutive samples; ``first_index`` counts from the test's time zero."""

    channel_id: str
    unit: str
    sample_rate: float
    first_index: int
    data: np.ndarray
    filter_type: int = FILTER_NONE
    cfc_class: int = 0

    @property
    def t0(self) -> float:
        return self.first_index / self.sample_rate


def block_size_for(sample_rate: float, period_s: float = 0.010) -> int:
    """Samples per block of ``period_s`` (10 ms = 125 samples at 12.5 kHz), integer arithmetic."""
    return max(1, int(round(sample_rate * period_s)))


def iter_blocks(chset: ChannelSet, block_size: int, filter_type: int = FILTER_NONE,
                cfc_class: int = 0) -> Iterator[tuple[int, list[Block]]]:
    """Yield (first_index, blocks of every channel) per block period, in time order."""
    first = chset.first_index
    names = list(chset.channels)
    for start in range(0, chset.n_samples, block_size):
        yield first + start, [
            Block(name, chset.units.get(name, ""), chset.fs, first + start,
                  chset.channels[name][start:start + block_size], filter_type, cfc_class)
            for name in names]
