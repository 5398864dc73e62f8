"""Wavelet decomposition correlation of a test against a reference history (Cheng & Pellettiere).

Both signals are split into an approximation ``A_J`` and details ``D_J … D_1`` *as signals in
time* that add back up to the signal, and compared level by level: correlation coefficient at
zero lag, peak of the correlation coefficient function ρ(τ) over a bounded lag range, and the
energy share of each level.  Wavelet-packet energy distributions by frequency band complete the
picture.

Choices (and why):

* **Undecimated multiresolution analysis** (``pywt.mra(..., transform="swt")``).  The decimated
  DWT is shift-variant — delaying a signal by one sample moves energy between levels — which
  would mix timing differences into the level-by-level comparison.  The stationary-transform MRA
  is invariant to (circular) shifts and its analysis + synthesis is zero-phase, so each level
  component is time-aligned with the signal.  The SWT needs a length that is a multiple of
  ``2^J`` and is circular; the signal is therefore extended by mirror images (``symmetric``) on
  both sides by at least the support of the level-J filter, up to such a multiple, decomposed, and
  the components cropped back to the original span.  The cropped components still sum to the
  signal to round-off, and wrap-around artefacts stay in the discarded extension.
* **Default wavelet ``db4``**: short support (8 taps, so little smearing of an impact pulse in
  time) with four vanishing moments (smooth pulses put little energy in the fine details).
* **Default level**: the smallest ``J`` whose approximation band ``0 … fs/2^(J+1)`` lies below
  100 Hz — the occupant and seat responses of a drop test (pulses of 50–100 ms, body modes
  around 10 Hz) then sit in ``A_J`` while the details split the CFC-180 band and the noise above
  it.  At 12.5 kHz this is level 6 (A6 < 98 Hz, D6 98–195 Hz, …, D1 3.1–6.25 kHz), at 10 kHz also
  6, at 2 kHz level 4.  It is capped by ``pywt.dwt_max_level`` for short signals.
* **Energy shares**: MRA components are not mutually orthogonal, so their energies do not add to
  the signal energy exactly; a level's share is its energy over the sum of all level energies
  (shares sum to 1 per signal).  Levels below ``empty_share`` in *both* signals are flagged
  ``empty`` and left out of the weighted scores (after CFC 180 the finest details are nearly
  empty and their correlation is noise against noise).
* **Correlation of a constant level** is undefined: such a level reports ``correlation_defined =
  False`` and a correlation of 1.0 when both components are equal (e.g. identical signals), 0.0
  otherwise — never NaN.
* **ρ(τ)** is the normalised cross-covariance ``Σ a'(t) b'(t+τ) / √(Σa'² Σb'²)`` with full-length
  means removed (bounded by 1, equal to the Pearson coefficient at τ = 0); a positive lag means
  the test is late.
* **Packet similarity** ``1 − ½ Σ|p_ref − p_test|`` of the packet energy distributions (one minus
  their total-variation distance): 1 for equal distributions, 0 for disjoint ones.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pywt
from scipy.signal import correlate

from rig_nodes.core.compare.resample import ComparisonError, check_fs, check_pair, inner

__all__ = [
    "DEFAULT_WAVELET",
    "WaveletLevel",
    "PacketEnergy",
    "WaveletComparison",
    "default_level",
    "mra_components",
    "level_names",
    "level_bands_hz",
    "wavelet_compare",
]

DEFAULT_WAVELET = "db4"
#: Upper edge of the approximation band targeted by :func:`default_level`, Hz.
APPROXIMATION_BAND_HZ = 100.0
# A level whose standard deviation is below this fraction of the whole signal's RMS is constant.
_CONSTANT_LEVEL = 1e-9


@dataclass(frozen=True)
class WaveletLevel:
    """Comparison of one MRA level (``A_J`` or ``D_j``) of the two signals."""

    name: str
    band_hz: tuple[float, float]
    correlation: float
    correlation_defined: bool
    peak_correlation: float
    peak_lag_s: float
    energy_share_reference: float
    energy_share_test: float
    empty: bool

    def to_dict(self) -> dict:
        return {
            "name": self.name,
            "band_hz": [float(self.band_hz[0]), float(self.band_hz[1])],
            "correlation": float(self.correlation),
            "correlation_defined": bool(self.correlation_defined),
            "peak_correlation": float(self.peak_correlation),
            "peak_lag_s": float(self.peak_lag_s),
            "energy_share_reference": float(self.energy_share_reference),
            "energy_share_test": float(self.energy_share_test),
            "empty": bool(self.empty),
        }


@dataclass(frozen=True)
class PacketEnergy:
    """Wavelet-packet energy distribution of both signals over ``2^level`` frequency bands."""

    level: int
    bands_hz: tuple[tuple[float, float], ...]
    share_reference: tuple[float, ...]
    share_test: tuple[float, ...]
    similarity: float

    def to_dict(self) -> dict:
        return {
            "level": int(self.level),
            "bands_hz": [[float(lo), float(hi)] for lo, hi in self.bands_hz],
            "share_reference": [float(v) for v in self.share_reference],
            "share_test": [float(v) for v in self.share_test],
            "similarity": float(self.similarity),
        }


@dataclass(frozen=True)
class WaveletComparison:
    """Level-by-level wavelet comparison; ``levels`` ordered A_J, D_J, …, D_1.

    ``weighted_correlation`` is Σ w_j ρ_j over the non-empty levels with w_j the mean energy share
    of level j in the two signals (renormalised); ``weighted_peak_correlation`` the same with the
    peaks of ρ(τ); ``signal_correlation`` the plain correlation coefficient of the two signals.
    """

    wavelet: str
    level: int
    fs: float
    levels: tuple[WaveletLevel, ...]
    weighted_correlation: float
    weighted_peak_correlation: float
    signal_correlation: float
    packets: PacketEnergy

    def to_dict(self) -> dict:
        return {
            "wavelet": self.wavelet,
            "level": int(self.level),
            "fs": float(self.fs),
            "levels": [lvl.to_dict() for lvl in self.levels],
            "weighted_correlation": float(self.weighted_correlation),
            "weighted_peak_correlation": float(self.weighted_peak_correlation),
            "signal_correlation": float(self.signal_correlation),
            "packets": self.packets.to_dict(),
        }


def _wavelet(wavelet: str) -> pywt.Wavelet:
    try:
        return pywt.Wavelet(wavelet)
    except ValueError:
        raise ComparisonError(f"unknown discrete wavelet {wavelet!r}") from None


def default_level(fs: float, n_samples: int, wavelet: str = DEFAULT_WAVELET) -> int:
    """Decomposition level used when none is given (see the module notes): the smallest ``J``
    with ``fs / 2^(J+1) ≤ 100 Hz``, capped by ``pywt.dwt_max_level``."""
    fs = check_fs(fs)
    wanted = max(1, int(np.ceil(np.log2(fs / APPROXIMATION_BAND_HZ))) - 1)
    possible = pywt.dwt_max_level(int(n_samples), _wavelet(wavelet).dec_len)
    if possible < 1:
        raise ComparisonError(f"{n_samples} samples are too few for a wavelet decomposition with {wavelet}")
    return min(wanted, possible)


def level_names(level: int) -> list[str]:
    """``["A<J>", "D<J>", …, "D1"]``."""
    return [f"A{level}"] + [f"D{j}" for j in range(level, 0, -1)]


def level_bands_hz(fs: float, level: int) -> list[tuple[float, float]]:
    """Nominal frequency bands of ``A_J, D_J … D_1``: ``D_j`` covers fs/2^(j+1) … fs/2^j."""
    return [(0.0, fs / 2 ** (level + 1))] + [(fs / 2 ** (j + 1), fs / 2**j) for j in range(level, 0, -1)]


def mra_components(signal: np.ndarray, wavelet: str = DEFAULT_WAVELET, level: int = 6) -> np.ndarray:
    """Undecimated MRA of ``signal``: array ``(level + 1, n)`` with rows A_J, D_J, …, D_1.

    The rows sum to ``signal`` to round-off.  See the module notes for the extension used.
    """
    x = np.asarray(signal, dtype=np.float64)
    wav = _wavelet(wavelet)
    if level < 1:
        raise ComparisonError(f"decomposition level must be >= 1, got {level}")
    block = 2**level
    margin = (wav.dec_len - 1) * block
    total = x.size + 2 * margin
    extra = (-total) % block
    padded = np.pad(x, (margin, margin + extra), mode="symmetric")
    parts = pywt.mra(padded, wav, level=level, transform="swt")
    return np.stack([part[margin : margin + x.size] for part in parts])


def _level_correlation(a: np.ndarray, b: np.ndarray, scale_a: float, scale_b: float) -> tuple[float, bool]:
    ac = a - a.mean()
    bc = b - b.mean()
    sa = np.sqrt(inner(ac, ac) / a.size)
    sb = np.sqrt(inner(bc, bc) / b.size)
    if sa <= _CONSTANT_LEVEL * scale_a or sb <= _CONSTANT_LEVEL * scale_b:
        same = np.allclose(a, b, rtol=1e-9, atol=_CONSTANT_LEVEL * max(scale_a, scale_b))
        return (1.0 if same else 0.0), False
    return float(np.clip(inner(ac, bc) / (a.size * sa * sb), -1.0, 1.0)), True


def _correlation_function_peak(a: np.ndarray, b: np.ndarray, max_lag: int) -> tuple[float, int]:
    ac = a - a.mean()
    bc = b - b.mean()
    n = a.size
    lags = np.arange(-max_lag, max_lag + 1)
    rho = correlate(bc, ac, mode="full", method="fft")[n - 1 + lags] / np.sqrt(inner(ac, ac) * inner(bc, bc))
    # Among equal peaks the smallest |lag| wins: scan lags in order of growing size.
    order = np.argsort(np.abs(lags), kind="stable")
    best = order[np.argmax(rho[order])]
    return float(np.clip(rho[best], -1.0, 1.0)), int(lags[best])


def _packet_shares(x: np.ndarray, wav: pywt.Wavelet, level: int) -> np.ndarray:
    packet = pywt.WaveletPacket(x, wav, mode="symmetric", maxlevel=level)
    energy = np.array([inner(node.data, node.data) for node in packet.get_level(level, order="freq")])
    return energy / energy.sum()


def _weighted(values: np.ndarray, weights: np.ndarray) -> float:
    return float(inner(values, weights) / weights.sum())


def wavelet_compare(
    reference: np.ndarray,
    test: np.ndarray,
    fs: float,
    wavelet: str = DEFAULT_WAVELET,
    level: int | None = None,
    *,
    max_lag_s: float = 0.01,
    empty_share: float = 1e-3,
    packet_level: int | None = None,
) -> WaveletComparison:
    """Wavelet decomposition correlation of ``test`` against ``reference``.

    Parameters
    ----------
    reference, test : 1-D arrays on one grid (same length, sample rate ``fs`` Hz).
    wavelet : PyWavelets discrete wavelet name (default ``"db4"``).
    level : decomposition depth J; default :func:`default_level` (6 at 12.5 kHz).
    max_lag_s : ρ(τ) is searched over ``|τ| ≤ max_lag_s`` (default 10 ms).
    empty_share : energy share below which a level counts as empty when it is below it in both
        signals; must be below ``1/(J+1)`` so at least one level remains.
    packet_level : depth of the wavelet-packet energy distribution (default J: ``2^J`` bands of
        width ``fs/2^(J+1)``).

    Raises :class:`ComparisonError` if either signal is identically zero (no energy to share),
    for too-short signals and for invalid options.
    """
    fs = check_fs(fs)
    ref, tst = check_pair(reference, test, min_len=2)
    if not np.any(ref) or not np.any(tst):
        which = "reference" if not np.any(ref) else "test"
        raise ComparisonError(f"{which} is identically zero; wavelet energy shares are undefined")
    wav = _wavelet(wavelet)
    if level is None:
        level = default_level(fs, ref.size, wavelet)
    level = int(level)
    if level < 1:
        raise ComparisonError(f"decomposition level must be >= 1, got {level}")
    if not 0.0 <= empty_share < 1.0 / (level + 1):
        raise ComparisonError(f"empty_share must be in [0, {1.0 / (level + 1):.3g}) for level {level}, "
                              f"got {empty_share}")
    if not np.isfinite(max_lag_s) or max_lag_s < 0.0:
        raise ComparisonError(f"max_lag_s must be finite and >= 0, got {max_lag_s}")
    packet_level = level if packet_level is None else int(packet_level)
    if packet_level < 1:
        raise ComparisonError(f"packet_level must be >= 1, got {packet_level}")
    max_lag = min(int(round(max_lag_s * fs)), ref.size - 1)

    comps_ref = mra_components(ref, wav.name, level)
    comps_tst = mra_components(tst, wav.name, level)
    energy_ref = np.einsum("ij,ij->i", comps_ref, comps_ref)
    energy_tst = np.einsum("ij,ij->i", comps_tst, comps_tst)
    share_ref = energy_ref / energy_ref.sum()
    share_tst = energy_tst / energy_tst.sum()
    scale_ref = float(np.sqrt(np.mean(ref * ref)))
    scale_tst = float(np.sqrt(np.mean(tst * tst)))

    levels = []
    for name, band, a, b, s_ref, s_tst in zip(
        level_names(level), level_bands_hz(fs, level), comps_ref, comps_tst, share_ref, share_tst, strict=False
    ):
        rho0, defined = _level_correlation(a, b, scale_ref, scale_tst)
        peak, lag = _correlation_function_peak(a, b, max_lag) if defined else (rho0, 0)
        levels.append(
            WaveletLevel(
                name=name,
                band_hz=band,
                correlation=rho0,
                correlation_defined=defined,
                peak_correlation=peak,
                peak_lag_s=lag / fs,
                energy_share_reference=float(s_ref),
                energy_share_test=float(s_tst),
                empty=bool(s_ref < empty_share and s_tst < empty_share),
            )
        )

    kept = np.array([not lvl.empty for lvl in levels])
    weights = 0.5 * (share_ref + share_tst)[kept]
    rho_zero = np.array([lvl.correlation for lvl in levels])[kept]
    rho_peak = np.array([lvl.peak_correlation for lvl in levels])[kept]
    signal_rho, _ = _level_correlation(ref, tst, scale_ref, scale_tst)

    packet_ref = _packet_shares(ref, wav, packet_level)
    packet_tst = _packet_shares(tst, wav, packet_level)
    width = fs / 2 ** (packet_level + 1)
    packets = PacketEnergy(
        level=packet_level,
        bands_hz=tuple((k * width, (k + 1) * width) for k in range(2**packet_level)),
        share_reference=tuple(float(v) for v in packet_ref),
        share_test=tuple(float(v) for v in packet_tst),
        similarity=float(1.0 - 0.5 * np.abs(packet_ref - packet_tst).sum()),
    )
    return WaveletComparison(
        wavelet=wav.name,
        level=level,
        fs=fs,
        levels=tuple(levels),
        weighted_correlation=_weighted(rho_zero, weights),
        weighted_peak_correlation=_weighted(rho_peak, weights),
        signal_correlation=signal_rho,
        packets=packets,
    )
