"""Data-acquisition model: sensor offset, noise and quantisation of raw channels."""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from msgs_py.catalogue import channel


@dataclass(frozen=True)
class SensorModel:
    """Errors added to every channel of one quantity (acceleration, force or displacement).

    ``noise_std`` and ``offset`` in the channel's SI unit; the ADC has ``bits`` bits over
    ``±full_scale`` (values outside the range clip, as an overloaded amplifier does).
    """

    noise_std: float
    offset: float
    bits: int
    full_scale: float

    @property
    def resolution(self) -> float:
        """One ADC count in the channel unit."""
        return 2.0 * self.full_scale / 2 ** self.bits


def sensor_models(daq_section: Mapping) -> dict[str, SensorModel]:
    """Sensor models per quantity from a scenario's ``daq`` section."""
    return {q: SensorModel(float(daq_section[q]["noise_std"]), float(daq_section[q]["offset"]),
                           int(daq_section[q]["bits"]), float(daq_section[q]["full_scale"]))
            for q in ("acceleration", "force", "displacement")}


def acquire(channels: Mapping[str, np.ndarray], models: Mapping[str, SensorModel],
            seed: int) -> dict[str, np.ndarray]:
    """Readings of ideal channel signals through the DAQ (raw: no filtering).

    reading = quantise(clip(signal + offset + N(0, noise_std²)))  with mid-tread rounding to the
    ADC count; channels draw their noise in the order given from
    ``numpy.random.default_rng(seed)``, so a seed fixes every sample.
    """
    rng = np.random.default_rng(seed)
    out: dict[str, np.ndarray] = {}
    for name, signal in channels.items():
        model = models[channel(name).quantity]
        reading = np.asarray(signal, dtype=np.float64) + model.offset
        if model.noise_std > 0:
            reading = reading + rng.normal(0.0, model.noise_std, reading.size)
        step = model.resolution
        counts = np.clip(np.round(reading / step), -2 ** (model.bits - 1), 2 ** (model.bits - 1) - 1)
        out[name] = counts * step
    return out
