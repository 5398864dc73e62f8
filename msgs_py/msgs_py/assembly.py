"""Following streamed sample blocks through a test, and reassembling them into arrays.

:class:`StreamProgress` is the one place that knows where each channel's stream stands: the
next sample index it should continue at, the gaps and overlaps seen (from the blocks'
first-sample indices, never from timestamps) and whether every channel reached the test's END.
Every consumer (filter, evaluator, comparator, recorder, bag reader) keeps one.
:class:`StreamAssembly` is a StreamProgress that also keeps the samples.
"""
from __future__ import annotations

from collections.abc import Iterable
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


class StreamProgress:
    """Where a test's channel streams stand.

    ``channels``: the channels the test must deliver; empty means "whichever arrive". A stream
    continues at the index one past the last sample received (an overlap never moves it back,
    a gap moves it forward); the test is complete once END was announced and every expected
    channel (or, with none expected, every channel that arrived) reached its sample index.
    """

    def __init__(self, channels: Iterable[str] = ()) -> None:
        self.channels: tuple[str, ...] = tuple(channels)
        self.reset()

    def reset(self) -> None:
        """Forget the test: a new one starts."""
        self.first_index: dict[str, int] = {}
        self.next_index: dict[str, int] = {}
        self.gaps: list[Gap] = []
        self.end_index: int | None = None
        self.test_id = ""

    def begin(self, test_id: str) -> bool:
        """Follow test ``test_id``: a test id other than the current one starts a new test
        (``reset``); True when it did. Events and blocks of one test travel on different topics
        and may arrive in either order, so a test is told from the next by its id."""
        if test_id == self.test_id:
            return False
        self.reset()
        self.test_id = test_id
        return True

    def advance(self, channel_id: str, first_index: int, n_samples: int) -> Gap | None:
        """Note ``n_samples`` from ``first_index`` on ``channel_id``; the Gap if they do not
        continue its stream (``missing`` > 0: samples lost; < 0: an overlap)."""
        expected = self.next_index.get(channel_id)
        gap = None
        if expected is None:
            self.first_index[channel_id] = first_index
            expected = first_index
        elif first_index != expected:
            gap = Gap(channel_id, expected, first_index)
            self.gaps.append(gap)
        self.next_index[channel_id] = max(expected, first_index + n_samples)
        return gap

    def end(self, end_index: int) -> None:
        """The test's END event: every stream should reach ``end_index``."""
        self.end_index = int(end_index)

    def reached_end(self, channel_id: str) -> bool:
        return (self.end_index is not None
                and self.next_index.get(channel_id, self.end_index - 1) >= self.end_index)

    def expected_channels(self) -> tuple[str, ...]:
        return self.channels or tuple(self.next_index)

    def short_of_end(self) -> list[str]:
        """Expected channels that have not reached END (all of them before END is known)."""
        return [c for c in self.expected_channels() if not self.reached_end(c)]

    @property
    def complete(self) -> bool:
        return self.end_index is not None and bool(self.expected_channels()) and not self.short_of_end()

    @property
    def lost_samples(self) -> int:
        return sum(g.missing for g in self.gaps if g.missing > 0)


@dataclass
class _Samples:
    """One channel's samples, in the order the stream progress placed them."""

    sample_rate: float
    unit: str
    _chunks: list[np.ndarray] = field(default_factory=list)
    _joined: np.ndarray | None = None

    def append(self, data: np.ndarray) -> None:
        if data.size:
            self._chunks.append(data)
            self._joined = None

    def hold(self, n: int) -> None:
        """Fill ``n`` missing samples with the last value (0 before any)."""
        last = self._chunks[-1][-1] if self._chunks else 0.0
        self.append(np.full(n, last))

    def array(self) -> np.ndarray:
        if self._joined is None:
            self._joined = np.concatenate(self._chunks) if self._chunks else np.empty(0)
            self._chunks = [self._joined] if self._joined.size else []
        return self._joined


class StreamAssembly(StreamProgress):
    """A StreamProgress that keeps the samples: a gap is held at the last value, an overlap
    keeps what arrived first."""

    def reset(self) -> None:
        super().reset()
        self._samples: dict[str, _Samples] = {}

    def add(self, block: Block) -> Gap | None:
        """File ``block``; the Gap if it does not continue its channel's stream."""
        samples = self._samples.get(block.channel_id)
        if samples is None:
            samples = self._samples[block.channel_id] = _Samples(block.sample_rate, block.unit)
        before = self.next_index.get(block.channel_id, block.first_index)
        gap = self.advance(block.channel_id, block.first_index, block.data.size)
        data = np.asarray(block.data, dtype=np.float64)
        if block.first_index > before:
            samples.hold(block.first_index - before)
        elif block.first_index < before:
            data = data[before - block.first_index:]
        samples.append(data)
        return gap

    def add_blocks(self, blocks: Iterable[Block]) -> list[Gap]:
        return [gap for gap in map(self.add, blocks) if gap is not None]

    def overlapping(self, channels: Iterable[str] | None = None, min_samples: int = 2
                    ) -> ChannelSet | None:
        """The channels (all received, or those of ``channels`` received) cut to the index
        range every one of them covers, as one ChannelSet.

        None when there is no such channel or the common range is shorter than ``min_samples``;
        ValueError when the channels are not at one sample rate.
        """
        names = sorted(self._samples if channels is None else
                       (c for c in channels if c in self._samples))
        if not names:
            return None
        rates = {self._samples[c].sample_rate for c in names}
        if len(rates) != 1:
            raise ValueError(f"channels at different sample rates {sorted(rates)}")
        fs = rates.pop()
        start = max(self.first_index[c] for c in names)
        stop = min(self.next_index[c] for c in names)
        if stop - start < min_samples:
            return None
        return ChannelSet(fs, start / fs,
                          {c: self._samples[c].array()[start - self.first_index[c]:stop - self.first_index[c]]
                           for c in names},
                          {c: self._samples[c].unit for c in names})
