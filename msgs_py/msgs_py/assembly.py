"""Reassembly of streamed sample blocks into contiguous arrays, by sample index.

Gaps and overlaps are detected from the blocks' first-sample indices, never from timestamps.
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from msgs_py.blocks import Block
from msgs_py.channelset import ChannelSet


@dataclass
class Gap:
    channel_id: str
    expected_index: int  # index the stream should have continued at
    received_index: int  # first index of the block that arrived

    @property
    def missing(self) -> int:
        """Samples missing (negative for an overlap)."""
        return self.received_index - self.expected_index


@dataclass
class ChannelAssembler:
    """Collects one channel's blocks; a gap is held at the last value and recorded."""

    channel_id: str
    sample_rate: float = 0.0
    unit: str = ""
    first_index: int | None = None
    next_index: int | None = None
    gaps: list[Gap] = field(default_factory=list)
    _chunks: list[np.ndarray] = field(default_factory=list)
    _joined: np.ndarray | None = None

    def add(self, first_index: int, data: np.ndarray) -> Gap | None:
        """Append a block; returns the Gap when it does not continue the stream."""
        data = np.asarray(data, dtype=np.float64)
        gap = None
        if self.next_index is None:
            self.first_index = self.next_index = first_index
        elif first_index != self.next_index:
            gap = Gap(self.channel_id, self.next_index, first_index)
            self.gaps.append(gap)
            if first_index > self.next_index:  # hold the last value over the missing samples
                last = self._chunks[-1][-1] if self._chunks else 0.0
                self._chunks.append(np.full(first_index - self.next_index, last))
                self._joined = None
                self.next_index = first_index
            else:  # overlap: keep what arrived first
                data = data[self.next_index - first_index:]
        if data.size:
            self._chunks.append(data)
            self._joined = None
            self.next_index += data.size
        return gap

    @property
    def n_samples(self) -> int:
        return 0 if self.first_index is None else self.next_index - self.first_index

    @property
    def lost_samples(self) -> int:
        return sum(g.missing for g in self.gaps if g.missing > 0)

    def array(self) -> np.ndarray:
        if self._joined is None:
            self._joined = np.concatenate(self._chunks) if self._chunks else np.empty(0)
            self._chunks = [self._joined] if self._joined.size else []
        return self._joined


def add_block(assemblers: dict[str, ChannelAssembler], block: Block) -> Gap | None:
    """File ``block`` with its channel's assembler (made on its first block); the Gap if any."""
    asm = assemblers.get(block.channel_id)
    if asm is None:
        asm = assemblers[block.channel_id] = ChannelAssembler(block.channel_id,
                                                              block.sample_rate, block.unit)
    return asm.add(block.first_index, block.data)


def overlapping(assemblers: Mapping[str, ChannelAssembler], min_samples: int = 2
                ) -> ChannelSet | None:
    """The channels cut to the index range every one of them covers, as one ChannelSet.

    None when there are no channels or the common range is shorter than ``min_samples``;
    ValueError when the channels are not at one sample rate.
    """
    if not assemblers:
        return None
    rates = {a.sample_rate for a in assemblers.values()}
    if len(rates) != 1:
        raise ValueError(f"channels at different sample rates {sorted(rates)}")
    fs = rates.pop()
    start = max(a.first_index for a in assemblers.values())
    stop = min(a.next_index for a in assemblers.values())
    if stop - start < min_samples:
        return None
    return ChannelSet(fs, start / fs,
                      {cid: a.array()[start - a.first_index:stop - a.first_index]
                       for cid, a in sorted(assemblers.items())},
                      {cid: a.unit for cid, a in assemblers.items()})
