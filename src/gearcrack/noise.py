"""Measurement noise and detection statistics ("beyond the thesis" noise studies).

The thesis's signals are noise-free (chapter 5), so every indicator change, however small, is a
"detection".  A sensor adds noise; a crack is *detected* at a level when an indicator leaves the
range it takes on the healthy gear often enough.  This module

* adds seeded, reproducible measurement noise to clean simulated signals (:func:`add_noise`,
  :func:`noise_rng`);
* computes every indicator of chapter 5 (and the TSA-based ones of :mod:`gearcrack.tsa`) on
  many noisy realizations of a whole monitoring campaign (:func:`noisy_indicators`);
* turns healthy realizations into thresholds at a chosen false-alarm rate
  (:func:`threshold_quantile`, :func:`threshold_mean_ksigma`) and cracked realizations into
  detection probabilities, earliest detection levels and ROC areas
  (:func:`detection_probability`, :func:`earliest_detection`, :func:`roc_auc`,
  :func:`earliest_detection_levels`).

Signal-to-noise ratio.  ``SNR = 20 log10(reference_rms / noise_std)`` dB with ``reference_rms``
the AC RMS (standard deviation about the mean, :func:`gearcrack.indicators.rms`) of the *healthy*
clean signal, so the noise has the same power at every crack level: a sensor's noise floor is a
property of the sensor and its electronics, not of the gear, and does not grow with the crack.
The mean is excluded because the displacement ``y1`` rides on a static deflection of several
micrometres that carries no vibration.

Monitoring campaign.  Realization ``r`` is one independent campaign: a practitioner records the
healthy gearbox first -- a Method 2 reference record, a record for the time-domain baseline
spread ``sigma0`` and the frequency-domain baseline records, each with its own noise -- and
then measures one record at every crack level.  All are noisy: a recorded healthy baseline is
itself a measurement.  The healthy-level measurements of the campaigns give the indicator
distribution from which thresholds are set.  See :func:`noisy_indicators` for the details.

References
----------
Bamber, D. (1975). The area above the ordinal dominance graph and the area below the receiver
operating characteristic graph. J. Math. Psychol. 12, 387-415.
Hanley, J. A., McNeil, B. J. (1982). The meaning and use of the area under a receiver operating
characteristic (ROC) curve. Radiology 143, 29-36.
Hyndman, R. J., Fan, Y. (1996). Sample quantiles in statistical packages. Am. Stat. 50,
361-365.
Kay, S. M. (1998). Fundamentals of Statistical Signal Processing, Vol. II: Detection Theory.
Prentice Hall.
Zakrajsek, J. J., Townsend, D. P., Decker, H. J. (1993). An analysis of gear fault detection
methods as applied to pitting fatigue failure data. NASA TM-105950.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import stats

from gearcrack import indicators as ind
from gearcrack import residuals as res
from gearcrack import tsa as tsa_mod

__all__ = [
    "NOISY_INDICATORS",
    "NOISY_SIGNALS",
    "NoisyIndicators",
    "Threshold",
    "add_noise",
    "detection_probability",
    "earliest_detection",
    "earliest_detection_levels",
    "noise_rng",
    "noise_std",
    "noisy_indicators",
    "roc_auc",
    "threshold_mean_ksigma",
    "threshold_quantile",
]

FloatArray = NDArray[np.float64]
Direction = Literal["up", "down", "both"]
NoiseModel = Literal["white", "bandlimited"]

NOISY_SIGNALS = (
    "original",
    "residual_method1",
    "residual_method2",
    "tsa_residual",
    "tsa_difference",
)
"""Labels of the ``signal`` dimension of :func:`noisy_indicators`."""

NOISY_INDICATORS = (
    "rms",
    "kurtosis",
    "s_r",
    "s_alpha",
    "crest_factor",
    "peak",
    "fgp",
    "fgp1",
    "fm4",
    "na4",
    "m6a",
    "m8a",
    "frequency_fgp",
)
"""Labels of the ``indicator`` dimension of :func:`noisy_indicators`."""

_DIRECTIONS = ("up", "down", "both")
_MODELS = ("white", "bandlimited")
_M2_REFERENCES = ("record", "synchronous")
_THRESHOLDS = ("quantile", "gaussian")
# First key of noise_rng in noisy_indicators: one independent stream per role.
_MEASUREMENT, _REFERENCE, _SIGMA0_BASELINE, _SPECTRUM_BASELINE = range(4)
# Indicators defined on a derived signal only (cf. gearcrack.analysis): FM4, M6A, M8A on a
# difference signal, NA4 on a residual.
_DIFFERENCE_ROWS = ("original", "tsa_difference")
_NA4_ROWS = ("residual_method1", "residual_method2", "tsa_residual")


# --- helpers ---------------------------------------------------------------------------------
def _positive(value: float, name: str) -> float:
    out = float(value)
    if not (math.isfinite(out) and out > 0):
        raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    return out


def _count(value: int, name: str, minimum: int = 0) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def _snr(snr_db: float) -> float:
    snr = float(snr_db)
    if math.isnan(snr) or snr == -math.inf:
        raise ValueError(f"snr_db must be a number or +inf (no noise), got {snr_db!r}")
    return snr


def _direction(direction: str) -> str:
    if direction not in _DIRECTIONS:
        raise ValueError(f"direction must be one of {_DIRECTIONS}, got {direction!r}")
    return direction


def _key(value: Any) -> int:
    """A spawn key of :class:`numpy.random.SeedSequence` from an int or a float."""
    if isinstance(value, bool):
        raise ValueError(f"noise_rng keys must be integers or floats, got {value!r}")
    if isinstance(value, int | np.integer):
        if value < 0:
            raise ValueError(f"integer noise_rng keys must be >= 0, got {value!r}")
        return int(value)
    if isinstance(value, float | np.floating):
        # The IEEE-754 bit pattern: distinct for distinct values, and stable across runs.
        return int(np.float64(value).view(np.uint64))
    raise ValueError(f"noise_rng keys must be integers or floats, got {value!r}")


# --- noise -----------------------------------------------------------------------------------
def noise_rng(seed: int, *keys: float) -> np.random.Generator:
    """An independent, reproducible generator for one (seed, keys) combination.

    ``numpy.random.default_rng(SeedSequence(seed, spawn_key=keys))``: generators with distinct
    keys have statistically independent streams (SeedSequence hashes the keys), and the
    stream of one combination does not depend on which other combinations are drawn -- adding
    a crack level, an SNR or a realization leaves the noise of the others unchanged.

    Parameters
    ----------
    seed
        Study seed, a non-negative integer.
    *keys
        Integers (>= 0) or floats, e.g. ``(role, snr_db, crack_level)``.  A float enters by
        its IEEE-754 bit pattern, so ``40.0`` and ``40`` are different keys.

    Returns
    -------
    numpy.random.Generator
        PCG64 generator.
    """
    s = _count(seed, "seed")
    return np.random.default_rng(np.random.SeedSequence(s, spawn_key=tuple(_key(k) for k in keys)))


def noise_std(reference_rms: float, snr_db: float) -> float:
    """Noise standard deviation ``reference_rms 10**(-snr_db / 20)`` for an SNR in dB.

    Parameters
    ----------
    reference_rms
        AC RMS of the healthy clean signal, > 0.
    snr_db
        Signal-to-noise ratio [dB]; ``inf`` gives 0.

    Returns
    -------
    float
        Noise standard deviation, in the units of ``reference_rms``.
    """
    ref = _positive(reference_rms, "reference_rms")
    return ref * 10.0 ** (-_snr(snr_db) / 20.0)


def add_noise(
    signal: ArrayLike,
    snr_db: float,
    realizations: int,
    rng: np.random.Generator,
    *,
    reference_rms: float,
    model: NoiseModel = "white",
    band: tuple[float, float] | None = None,
    fs: float | None = None,
) -> FloatArray:
    """Realizations of ``signal`` plus additive Gaussian measurement noise.

    The noise has standard deviation ``sigma = reference_rms 10**(-snr_db / 20)`` whatever the
    signal (see the module docstring for why the reference is the healthy signal's AC RMS).

    * ``model="white"``: independent ``N(0, sigma**2)`` samples.
    * ``model="bandlimited"``: white Gaussian noise passed through an ideal (FFT-domain
      brick-wall) band-pass that keeps the bins with ``f_lo <= k fs / n <= f_hi``, then scaled
      by ``sqrt(n / kept)`` (``kept`` = number of two-sided bins kept) so that its *expected*
      variance is ``sigma**2``.  It is Gaussian, stationary and circular over the record, and
      has no power outside the band.  The power of each realization is left random, as a
      sensor's is, rather than normalized record by record.

    Parameters
    ----------
    signal
        Clean signal(s), time on the last axis.
    snr_db
        SNR [dB]; ``numpy.inf`` returns ``signal`` itself, exactly, in every realization (and
        draws nothing from ``rng``).
    realizations
        Number of noisy copies, >= 1.
    rng
        Generator (e.g. from :func:`noise_rng`); the result is a deterministic function of its
        state.  Noise is drawn in C order over ``(realizations, *signal.shape)``, so asking for
        more realizations from a fresh generator extends, and does not change, the first ones.
    reference_rms
        AC RMS of the healthy clean signal [signal units], > 0.
    model
        ``"white"`` or ``"bandlimited"``.
    band
        ``(f_lo, f_hi)`` [Hz], ``0 <= f_lo < f_hi <= fs / 2``; band-limited model only.
    fs
        Sample rate [Hz]; band-limited model only.

    Returns
    -------
    numpy.ndarray of float64
        Shape ``(realizations, *signal.shape)``.

    Raises
    ------
    ValueError
        For a bad argument, e.g. a band outside ``[0, fs/2]`` or one holding no FFT bin.
    """
    x = np.asarray(signal)
    if np.iscomplexobj(x):
        raise ValueError(f"signal must be real-valued, got dtype {x.dtype}")
    x = x.astype(np.float64, copy=False)
    if x.ndim == 0 or x.shape[-1] < 1:
        raise ValueError(f"signal must have a time axis, got shape {x.shape}")
    r = _count(realizations, "realizations", 1)
    if not isinstance(rng, np.random.Generator):
        raise TypeError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
    sigma = noise_std(reference_rms, snr_db)
    if model not in _MODELS:
        raise ValueError(f"model must be one of {_MODELS}, got {model!r}")
    if model == "white":
        if band is not None or fs is not None:
            raise ValueError("band and fs are only used with model='bandlimited'")
    else:
        if band is None or fs is None:
            raise ValueError("model='bandlimited' needs band=(f_lo, f_hi) [Hz] and fs [Hz]")
        rate = _positive(fs, "fs")
        lo, hi = (float(b) for b in band)
        if not (0 <= lo < hi <= rate / 2):
            raise ValueError(
                f"band must satisfy 0 <= f_lo < f_hi <= fs/2 = {rate / 2:g}, got {band}"
            )
    shape = (r, *x.shape)
    if sigma == 0:
        return np.broadcast_to(x, shape).copy()
    white = rng.standard_normal(shape)
    if model == "white":
        return x + sigma * white
    n = x.shape[-1]
    freq = np.fft.rfftfreq(n, 1.0 / rate)
    keep = (freq >= lo) & (freq <= hi)
    # Bins other than DC and (even n) Nyquist stand for two of the n two-sided bins.
    weight = np.full(freq.size, 2.0)
    weight[0] = 1.0
    if n % 2 == 0:
        weight[-1] = 1.0
    kept = float(weight[keep].sum())
    if kept == 0:
        raise ValueError(f"band {band} holds no FFT bin of an {n}-sample record at fs={rate:g}")
    spectrum = np.fft.rfft(white, axis=-1)
    spectrum[..., ~keep] = 0.0
    noise = np.fft.irfft(spectrum, n=n, axis=-1) * math.sqrt(n / kept)
    return x + sigma * noise


# --- thresholds and detection ----------------------------------------------------------------
class Threshold(NamedTuple):
    """Detection threshold: a value is a detection if it is above ``upper`` or below ``lower``."""

    lower: FloatArray
    """Lower bound (``-inf`` for ``direction="up"``)."""
    upper: FloatArray
    """Upper bound (``+inf`` for ``direction="down"``)."""
    direction: str
    """``"up"``, ``"down"`` or ``"both"``."""


def _healthy(values: ArrayLike, axis: int) -> tuple[FloatArray, int]:
    arr = np.asarray(values, dtype=np.float64)
    if arr.ndim == 0:
        raise ValueError("healthy_values must have a realization axis")
    if not -arr.ndim <= axis < arr.ndim:
        raise ValueError(f"axis {axis} is out of bounds for healthy_values of shape {arr.shape}")
    return arr, axis % arr.ndim


def _bounds(center_lo: FloatArray, center_hi: FloatArray, direction: str) -> Threshold:
    lo = np.asarray(center_lo, dtype=np.float64)
    hi = np.asarray(center_hi, dtype=np.float64)
    if direction == "up":
        lo = np.where(np.isnan(hi), np.nan, -np.inf)
    elif direction == "down":
        hi = np.where(np.isnan(lo), np.nan, np.inf)
    return Threshold(lo, hi, direction)


def threshold_mean_ksigma(
    healthy_values: ArrayLike,
    k: float,
    *,
    direction: Direction = "up",
    axis: int = 0,
    ddof: int = 1,
) -> Threshold:
    """Threshold ``mean + k std`` (``"up"``), ``mean - k std`` (``"down"``) or both.

    The classical control-chart threshold.  For Gaussian indicator values its false-alarm rate
    is ``1 - Phi(k)`` one-sided (``k = 2.326`` for 1 %) and ``2 (1 - Phi(k))`` for ``"both"``;
    indicators such as the kurtosis are skewed, so prefer :func:`threshold_quantile` when
    enough healthy realizations are available.  Use ``"down"`` for an indicator that falls
    with the crack (the thesis's S_alpha of the Method 2 residual, section 5.2.2) and
    ``"both"`` when the direction is not known in advance.

    Parameters
    ----------
    healthy_values
        Indicator values of healthy realizations, realizations along ``axis``.
    k
        Number of standard deviations, > 0.
    direction
        ``"up"``, ``"down"`` or ``"both"``.
    axis
        Realization axis (reduced).
    ddof
        Delta degrees of freedom of the standard deviation.

    Returns
    -------
    Threshold
        Bounds with the shape of ``healthy_values`` without ``axis``; NaN where a healthy
        value is NaN.
    """
    h, axis = _healthy(healthy_values, axis)
    kk = _positive(k, "k")
    _direction(direction)
    n_min = _count(ddof, "ddof") + 2
    if h.shape[axis] < n_min:
        raise ValueError(
            f"healthy_values needs >= {n_min} realizations along axis {axis}, got {h.shape}"
        )
    mean = h.mean(axis=axis)
    std = h.std(axis=axis, ddof=ddof)
    return _bounds(mean - kk * std, mean + kk * std, direction)


def threshold_quantile(
    healthy_values: ArrayLike,
    false_alarm: float,
    *,
    direction: Direction = "up",
    axis: int = 0,
) -> Threshold:
    """Empirical-quantile threshold at a false-alarm rate ``alpha`` (distribution-free).

    ``"up"``: the ``1 - alpha`` quantile of the healthy values; ``"down"``: the ``alpha``
    quantile; ``"both"``: the ``alpha / 2`` and ``1 - alpha / 2`` quantiles.  Quantiles use the
    Weibull plotting position ``p (n + 1)`` (Hyndman & Fan 1996, definition 6; numpy
    ``method="weibull"``), for which the order statistic ``X_(j)`` has ``E[F(X_(j))] = j /
    (n + 1)``: the expected false-alarm rate on fresh healthy data is ``alpha`` for any
    continuous distribution (with ties, such as the discrete FGP, it is at most ``alpha``,
    detections being strict).  The default (linear) quantile of numpy would give about
    ``(alpha (n - 1) + 1) / (n + 1)`` -- 2.9 % instead of 1 % from 50 realizations.

    Parameters
    ----------
    healthy_values
        Indicator values of healthy realizations, realizations along ``axis``.
    false_alarm
        Nominal false-alarm probability ``alpha``, ``0 < alpha < 1``.
    direction
        ``"up"``, ``"down"`` or ``"both"``.
    axis
        Realization axis (reduced).

    Returns
    -------
    Threshold
        Bounds with the shape of ``healthy_values`` without ``axis``; NaN where a healthy
        value is NaN.

    Raises
    ------
    ValueError
        If there are fewer than ``1 / alpha - 1`` realizations (``2 / alpha - 1`` for
        ``"both"``): the tail quantile would then lie beyond the largest value and the
        false-alarm rate could not be ``alpha``.
    """
    h, axis = _healthy(healthy_values, axis)
    alpha = float(false_alarm)
    if not 0 < alpha < 1:
        raise ValueError(f"false_alarm must lie in (0, 1), got {false_alarm!r}")
    _direction(direction)
    tail = alpha / 2 if direction == "both" else alpha
    n = h.shape[axis]
    n_min = math.ceil((1 - tail) / tail - 1e-9)
    if n < n_min:
        raise ValueError(
            f"false_alarm={alpha:g} ({direction}) needs >= {n_min} healthy realizations along "
            f"axis {axis}, got {n}; add realizations or use threshold_mean_ksigma"
        )
    # NaNs propagate into the quantile (NaN threshold), as into mean and std.
    lo = np.quantile(h, tail, axis=axis, method="weibull")
    hi = np.quantile(h, 1 - tail, axis=axis, method="weibull")
    return _bounds(lo, hi, direction)


def detection_probability(
    values: ArrayLike,
    threshold: Threshold | ArrayLike,
    direction: Direction | None = None,
    *,
    axis: int = 0,
) -> FloatArray:
    """Fraction of realizations beyond a threshold (strictly).

    Parameters
    ----------
    values
        Indicator values, realizations along ``axis``.
    threshold
        A :class:`Threshold`, or a plain array of bounds with ``direction`` ``"up"`` (detect
        ``value > threshold``) or ``"down"`` (``value < threshold``).  Its shape must broadcast
        to ``values`` without ``axis`` (it is expanded at ``axis``).
    direction
        Only with a plain-array threshold (and then required); must match a
        :class:`Threshold`'s own direction if given with one.
    axis
        Realization axis (reduced).

    Returns
    -------
    numpy.ndarray of float64
        Detection probability; NaN where the threshold is NaN (undefined healthy indicator).
        A NaN value counts as no detection.
    """
    v = np.asarray(values, dtype=np.float64)
    if v.ndim == 0:
        raise ValueError("values must have a realization axis")
    if not -v.ndim <= axis < v.ndim:
        raise ValueError(f"axis {axis} is out of bounds for values of shape {v.shape}")
    axis %= v.ndim
    if isinstance(threshold, Threshold):
        if direction is not None and direction != threshold.direction:
            raise ValueError(
                f"direction={direction!r} contradicts the threshold's {threshold.direction!r}"
            )
        thr = threshold
    else:
        if direction not in ("up", "down"):
            raise ValueError(
                "a plain-array threshold needs direction='up' or 'down' (use a Threshold from "
                "threshold_quantile / threshold_mean_ksigma for 'both')"
            )
        t = np.asarray(threshold, dtype=np.float64)
        thr = _bounds(t, t, direction)
    lo = np.asarray(thr.lower, dtype=np.float64)
    hi = np.asarray(thr.upper, dtype=np.float64)
    if lo.shape != hi.shape or lo.ndim not in (0, v.ndim - 1):
        raise ValueError(
            f"threshold must be a scalar or have {v.ndim - 1} axes (values {v.shape} without "
            f"axis {axis}), got shape {hi.shape}"
        )
    lo = np.expand_dims(lo, axis) if lo.ndim else lo.reshape((1,) * v.ndim)
    hi = np.expand_dims(hi, axis) if hi.ndim else hi.reshape((1,) * v.ndim)
    try:
        beyond = (v > hi) | (v < lo)
    except ValueError:
        raise ValueError(
            f"threshold shape {np.shape(thr.upper)} does not broadcast to values {v.shape} "
            f"without axis {axis}"
        ) from None
    p = beyond.mean(axis=axis)
    undefined = np.squeeze(np.isnan(lo) | np.isnan(hi), axis=axis)
    return np.asarray(np.where(np.broadcast_to(undefined, p.shape), np.nan, p), dtype=np.float64)


def earliest_detection(levels: ArrayLike, probabilities: ArrayLike, required: float) -> FloatArray:
    """First level from which the detection probability stays >= ``required``.

    The detection level is the lowest level L such that the probability is at least
    ``required`` at L and at every higher level: a level that reaches the requirement followed
    by one that dips back below it does not count, only the levels after the last dip do (the
    rule of :func:`gearcrack.analysis.detection_table`).  A NaN probability fails.

    Parameters
    ----------
    levels
        Crack levels, strictly increasing, shape ``(n_levels,)``.
    probabilities
        Detection probabilities, levels on the last axis, shape ``(..., n_levels)``.
    required
        Required detection probability, in (0, 1].

    Returns
    -------
    numpy.ndarray of float64
        Detection level over the leading axes; NaN where the requirement does not hold at the
        highest level (never detected).
    """
    lv = np.asarray(levels, dtype=np.float64)
    p = np.asarray(probabilities, dtype=np.float64)
    if lv.ndim != 1 or lv.size == 0 or np.any(np.diff(lv) <= 0):
        raise ValueError("levels must be a non-empty, strictly increasing 1-D array")
    if p.ndim == 0 or p.shape[-1] != lv.size:
        raise ValueError(
            f"probabilities must have the {lv.size} levels on the last axis, got {p.shape}"
        )
    req = float(required)
    if not 0 < req <= 1:
        raise ValueError(f"required must lie in (0, 1], got {required!r}")
    ok = p >= req
    # Levels from index i on all pass iff no failure at or after i: count trailing passes.
    trailing = np.cumprod(ok[..., ::-1], axis=-1).sum(axis=-1)
    first = lv.size - trailing
    return np.where(trailing > 0, lv[np.minimum(first, lv.size - 1)], np.nan)


def roc_auc(
    healthy_values: ArrayLike,
    cracked_values: ArrayLike,
    *,
    axis: int = 0,
    direction_agnostic: bool = False,
) -> FloatArray:
    """Area under the ROC curve, ``P(cracked > healthy) + P(cracked = healthy) / 2``.

    The Mann-Whitney statistic of the cracked sample over ``n1 n2`` (Bamber 1975; Hanley &
    McNeil 1982), from mid-ranks, so ties count one half: 0.5 for identical samples, 1 for
    cracked values all above the healthy ones, 0 for all below.  For normal values with a
    mean shift ``d`` standard deviations it tends to ``Phi(d / sqrt 2)``.

    Parameters
    ----------
    healthy_values, cracked_values
        Samples along ``axis`` (sizes may differ); other axes must broadcast.
    axis
        Sample axis (reduced).
    direction_agnostic
        Return ``max(auc, 1 - auc)``: separability whichever way the indicator moves.

    Returns
    -------
    numpy.ndarray of float64
        AUC over the other axes; NaN where a sample contains NaN.
    """
    h = np.asarray(healthy_values, dtype=np.float64)
    c = np.asarray(cracked_values, dtype=np.float64)
    if h.ndim == 0 or c.ndim == 0 or h.ndim != c.ndim:
        raise ValueError(
            f"healthy_values and cracked_values need the same number of axes (>= 1), got "
            f"{h.shape} and {c.shape}"
        )
    if not -h.ndim <= axis < h.ndim:
        raise ValueError(f"axis {axis} is out of bounds for shape {h.shape}")
    axis %= h.ndim
    h = np.moveaxis(h, axis, -1)
    c = np.moveaxis(c, axis, -1)
    try:
        lead = np.broadcast_shapes(h.shape[:-1], c.shape[:-1])
    except ValueError:
        raise ValueError(
            f"healthy_values {h.shape} and cracked_values {c.shape} must broadcast apart from "
            "the sample axis"
        ) from None
    n1, n2 = h.shape[-1], c.shape[-1]
    if n1 == 0 or n2 == 0:
        raise ValueError("healthy_values and cracked_values must not be empty along axis")
    pooled = np.concatenate(
        [np.broadcast_to(h, (*lead, n1)), np.broadcast_to(c, (*lead, n2))], axis=-1
    )
    ranks = stats.rankdata(pooled, axis=-1)  # mid-ranks; NaN rows stay NaN
    u = ranks[..., n1:].sum(axis=-1) - n2 * (n2 + 1) / 2
    auc = u / (n1 * n2)
    if direction_agnostic:
        auc = np.maximum(auc, 1 - auc)
    return np.asarray(auc, dtype=np.float64)


# --- indicators on noisy campaigns -----------------------------------------------------------
@dataclass(frozen=True, eq=False)
class NoisyIndicators:
    """Indicator values of :func:`noisy_indicators` with their labels."""

    values: FloatArray
    """Indicator values, dims ``(snr, realization, signal, indicator, level)``; NaN where an
    indicator does not apply to a signal or is undefined."""
    sigma0: FloatArray
    """Baseline spread of FGP / FGP1, dims ``(snr, realization, signal)``."""
    snr_db: FloatArray
    """SNR [dB] of each ``snr`` entry."""
    level_keys: tuple[float, ...]
    """Noise key of each level (see :func:`noisy_indicators`)."""
    reference_rms: float
    """AC RMS of the healthy clean signal, the SNR reference."""
    signal: tuple[str, ...] = NOISY_SIGNALS
    """Labels of the ``signal`` dimension."""
    indicator: tuple[str, ...] = NOISY_INDICATORS
    """Labels of the ``indicator`` dimension."""
    settings: dict[str, Any] = field(default_factory=dict)
    """The settings the values were computed with."""

    dims = ("snr", "realization", "signal", "indicator", "level")

    def get(self, signal: str, indicator: str) -> FloatArray:
        """Values of one signal and indicator, dims ``(snr, realization, level)``."""
        if signal not in self.signal:
            raise ValueError(f"signal must be one of {self.signal}, got {signal!r}")
        if indicator not in self.indicator:
            raise ValueError(f"indicator must be one of {self.indicator}, got {indicator!r}")
        return self.values[:, :, self.signal.index(signal), self.indicator.index(indicator)]

    def to_xarray(self) -> Any:
        """The values as an :class:`xarray.DataArray` with labelled coordinates."""
        import xarray as xr  # noqa: PLC0415 -- only this convenience needs xarray

        return xr.DataArray(
            self.values,
            dims=self.dims,
            coords={
                "snr": ("snr", self.snr_db, {"units": "dB", "long_name": "signal-to-noise ratio"}),
                "realization": np.arange(self.values.shape[1]),
                "signal": list(self.signal),
                "indicator": list(self.indicator),
                "level_key": ("level", list(self.level_keys)),
            },
            name="indicator_value",
            attrs={
                "long_name": "condition indicator of noisy realizations",
                "reference_rms": self.reference_rms,
                **{k: str(v) for k, v in self.settings.items()},
            },
        )


def _fgp_pair(x: FloatArray, s0: FloatArray, k: float) -> tuple[FloatArray, FloatArray]:
    """FGP and FGP1 with a per-realization sigma0 ``(rc,)``; NaN where sigma0 is 0."""
    ok = s0 > 0
    s = np.where(ok, s0, 1.0)[:, None]
    bad = ~ok[:, None]
    f = np.where(bad, np.nan, ind.fgp(x, s, k=k))
    f1 = np.where(bad, np.nan, ind.fgp1(x, s, k=k))
    return f, f1


def noisy_indicators(
    signals: ArrayLike,
    *,
    snr_db: Sequence[float] | float,
    realizations: int,
    seed: int,
    fs: float,
    mesh_frequency: float,
    shaft_frequency: float,
    healthy_index: int = 0,
    n_mesh_harmonics: int = 8,
    n_shaft_harmonics: int = 10,
    baseline_indices: Sequence[int] | None = None,
    sigma0_index: int | Mapping[str, int] | None = None,
    level_keys: Sequence[float] | None = None,
    noise_model: NoiseModel = "white",
    band: tuple[float, float] | None = None,
    method2_reference: Literal["record", "synchronous"] = "record",
    reference_records: int = 1,
    threshold_sigma: float = 3.0,
    std_ddof: int = 1,
    samples_per_revolution: int | None = None,
    tsa_method: tsa_mod.Method = "fourier",
    method1_variant: res.Variant = "two_sided",
    remove_mean: bool = False,
    chunk_size: int = 32,
) -> NoisyIndicators:
    """Indicators of every signal kind on noisy realizations of a monitoring campaign.

    For every SNR and realization (an independent campaign, see the module docstring) the
    clean record of every level gets its own noise (:func:`add_noise`) and is processed into
    the signals of :data:`NOISY_SIGNALS`:

    * ``original`` -- the noisy record;
    * ``residual_method1`` -- :func:`gearcrack.residuals.residual_method1` (section 5.2.1);
    * ``residual_method2`` -- the record minus the campaign's noisy healthy *reference*
      (section 5.2.2).  ``method2_reference="record"`` (default): the reference is the mean of
      ``reference_records`` independent healthy records (one by default: what a practitioner
      who recorded the healthy gearbox once has; the residual then holds the noise of both
      records, ``sqrt 2`` times the measurement noise).  ``"synchronous"``: the reference is
      also reduced to its synchronous part (:func:`gearcrack.tsa.synchronous_component`, a
      tachometer-synchronized average), which removes most of its noise and, for the thesis's
      undersampled records, the aliases of the mesh harmonics above fs/2.  The same reference
      serves every level of a campaign, as a recorded baseline would.  Under noise the
      healthy residual is no longer identically zero (NOTES item 17).
    * ``tsa_residual``, ``tsa_difference`` -- :func:`gearcrack.tsa.time_synchronous_average`
      of the record at the nominal shaft angle ``2 pi f1 t`` (a perfect tachometer), then
      :func:`gearcrack.tsa.tsa_residual` / :func:`gearcrack.tsa.tsa_difference` with
      ``teeth = fm / f1`` (mesh orders ``1 .. n_mesh_harmonics``, shaft orders
      ``1 .. n_shaft_harmonics``).

    Indicators (:data:`NOISY_INDICATORS`), all from :mod:`gearcrack.indicators`:

    * rms, kurtosis, s_r, s_alpha, crest_factor, peak -- on every signal;
    * fgp, fgp1 (``k = threshold_sigma``) -- ``sigma0`` is the standard deviation (``std_ddof``)
      of an independent noisy *baseline* record of level ``sigma0_index`` (default: healthy),
      processed into the same signal kind (for Method 2: minus the campaign's reference); where
      it is exactly 0 (the clean healthy Method 2 residual) FGP and FGP1 are NaN;
    * fm4, m6a, m8a -- on a difference signal: for ``original`` the time-domain
      :func:`gearcrack.residuals.difference_signal` of the record (as
      :func:`gearcrack.analysis.time_domain_indicators`), for ``tsa_difference`` the signal
      itself; NaN in the other rows;
    * na4 -- on ``residual_method1``, ``residual_method2`` and ``tsa_residual``, with the
      levels of a campaign, in the given order, as its run sequence (so order ``signals`` by
      increasing crack); NaN elsewhere;
    * frequency_fgp -- ``original`` row only: :func:`gearcrack.indicators.frequency_domain_fgp`
      of the record's FFT magnitude against the per-bin mean and standard deviation of the
      campaign's *spectral baseline*: one independent noisy record of each level in
      ``baseline_indices`` (the thesis: healthy + 0.1 %...0.9 %, section 5.3), FFT magnitudes
      as :func:`gearcrack.indicators.fft_magnitude`; NaN without ``baseline_indices``.

    With ``snr_db = inf`` no noise is drawn and every value equals the clean pipeline's
    (:mod:`gearcrack.analysis` with the same settings; pass ``sigma0_index`` its Method 2
    reference level to match its Method 2 FGP).

    Noise streams: :func:`noise_rng` ``(seed, role, snr_db, level_key)``, one per role
    (measurement, Method 2 reference, sigma0 baseline, spectral baseline), SNR and level, with
    the realizations drawn in sequence; so the noise of a level does not change when levels or
    SNRs are added, and asking for more realizations keeps the first ones.

    Parameters
    ----------
    signals
        Clean signals, shape ``(n_levels, n_time)``, uniformly sampled at ``fs``.
    snr_db
        SNR(s) [dB] (:func:`add_noise`), ``inf`` allowed.
    realizations
        Number of campaigns per SNR.
    seed
        Study seed.
    fs, mesh_frequency, shaft_frequency
        Sample rate, mesh frequency fm and shaft frequency f1 [Hz]; ``fm / f1`` must be an
        integer (teeth of the averaged shaft's gear).
    healthy_index
        Level of the healthy gear: SNR reference, Method 2 reference.
    n_mesh_harmonics, n_shaft_harmonics
        Removed mesh and shaft harmonics (orders) of every residual and difference signal.
    baseline_indices
        Levels forming the spectral baseline (>= ``std_ddof + 1``).
    sigma0_index
        Level of the sigma0 baseline record: one for all signals, or a mapping from signal to
        level (missing signals: ``healthy_index``).
    level_keys
        Noise key of each level (ints or floats, e.g. the crack level in percent); default the
        level index.  Give stable keys to keep a level's noise when levels are inserted.
    noise_model, band
        :func:`add_noise` model and band [Hz].
    method2_reference, reference_records
        Method 2 reference (see above).
    threshold_sigma, std_ddof
        ``k`` of the FGP thresholds (time and frequency domain) and ddof of their spreads.
    samples_per_revolution
        TSA grid size; default ``ceil(fs / f1)`` (no loss of angular resolution).
    tsa_method
        Interpolation of the TSA (:func:`gearcrack.tsa.time_synchronous_average`).
    method1_variant, remove_mean
        Options of :func:`gearcrack.residuals.residual_method1` (``remove_mean`` also of the
        difference signal).
    chunk_size
        Realizations processed at once (memory only; results do not depend on it).

    Returns
    -------
    NoisyIndicators
        Values with dims ``(snr, realization, signal, indicator, level)`` and the sigma0 used.
    """
    x = np.asarray(signals)
    if np.iscomplexobj(x) or x.ndim != 2 or x.shape[1] < 2:
        raise ValueError(f"signals must be real with shape (n_levels, n_time), got {x.shape}")
    x = x.astype(np.float64, copy=False)
    n_levels, n = x.shape
    snrs = np.atleast_1d(np.asarray(snr_db, dtype=np.float64))
    if snrs.ndim != 1 or snrs.size == 0:
        raise ValueError("snr_db must be a number or a non-empty 1-D sequence")
    for s in snrs:
        _snr(s)
    n_real = _count(realizations, "realizations", 1)
    _count(seed, "seed")
    rate = _positive(fs, "fs")
    fm = _positive(mesh_frequency, "mesh_frequency")
    f1 = _positive(shaft_frequency, "shaft_frequency")
    teeth_f = fm / f1
    teeth = round(teeth_f)
    if abs(teeth_f - teeth) > 1e-9 * teeth_f or teeth < 2:
        raise ValueError(
            f"mesh_frequency / shaft_frequency = {teeth_f:g} must be an integer >= 2 (the "
            "teeth of the averaged shaft's gear)"
        )
    h_idx = _count(healthy_index, "healthy_index")
    if h_idx >= n_levels:
        raise ValueError(f"healthy_index {h_idx} is out of range for {n_levels} levels")
    nm = _count(n_mesh_harmonics, "n_mesh_harmonics")
    ns = _count(n_shaft_harmonics, "n_shaft_harmonics")
    ddof = _count(std_ddof, "std_ddof")
    k = _positive(threshold_sigma, "threshold_sigma")
    rr = _count(reference_records, "reference_records", 1)
    chunk = _count(chunk_size, "chunk_size", 1)
    if method2_reference not in _M2_REFERENCES:
        raise ValueError(
            f"method2_reference must be one of {_M2_REFERENCES}, got {method2_reference!r}"
        )

    def level(i: int, name: str) -> int:
        j = _count(i, name)
        if j >= n_levels:
            raise ValueError(f"{name} {j} is out of range for {n_levels} levels")
        return j

    base = None
    if baseline_indices is not None:
        base = [level(i, "baseline_indices") for i in baseline_indices]
        if len(base) < ddof + 1:
            raise ValueError(f"baseline_indices needs more than std_ddof = {ddof} levels")
    if sigma0_index is None or isinstance(sigma0_index, int | np.integer):
        default = h_idx if sigma0_index is None else level(sigma0_index, "sigma0_index")
        s0_index = dict.fromkeys(NOISY_SIGNALS, default)
    else:
        unknown = set(sigma0_index) - set(NOISY_SIGNALS)
        if unknown:
            raise ValueError(f"sigma0_index has unknown signals {sorted(unknown)}")
        s0_index = {s: level(sigma0_index.get(s, h_idx), "sigma0_index") for s in NOISY_SIGNALS}
    keys = list(range(n_levels)) if level_keys is None else list(level_keys)
    if len(keys) != n_levels or len({_key(kk) for kk in keys}) != n_levels:
        raise ValueError(f"level_keys must hold {n_levels} distinct keys, got {len(keys)}")
    ref_rms = float(ind.rms(x[h_idx]))
    if ref_rms <= 0:
        raise ValueError("the healthy signal is constant: its AC RMS, the SNR reference, is 0")
    angle = tsa_mod.nominal_shaft_angle(n, rate, f1)
    m_rev = (
        math.ceil(rate / f1 - 1e-9)
        if samples_per_revolution is None
        else _count(samples_per_revolution, "samples_per_revolution", 2)
    )
    noise_kw: dict[str, Any] = {"reference_rms": ref_rms, "model": noise_model}
    if noise_model == "bandlimited":
        noise_kw.update(band=band, fs=rate)
    elif band is not None:
        raise ValueError("band is only used with noise_model='bandlimited'")
    m1_kw = {
        "fs": rate,
        "mesh_frequency": fm,
        "shaft_frequency": f1,
        "n_mesh_harmonics": nm,
        "n_shaft_harmonics": ns,
    }

    def derived(rec: FloatArray, ref: FloatArray) -> dict[str, FloatArray]:
        """Every signal kind of records ``rec`` (rc, ..., n) with Method 2 reference (rc, n)."""
        ref_b = ref.reshape(ref.shape[0], *([1] * (rec.ndim - 2)), n)
        avg = tsa_mod.time_synchronous_average(
            rec, angle, samples_per_revolution=m_rev, method=tsa_method
        ).average
        return {
            "original": rec,
            "residual_method1": res.residual_method1(
                rec, **m1_kw, variant=method1_variant, remove_mean=remove_mean
            ),
            "residual_method2": res.residual_method2(rec, ref_b),
            "tsa_residual": tsa_mod.tsa_residual(avg, nm, ns, teeth),
            "tsa_difference": tsa_mod.tsa_difference(avg, nm, ns, teeth),
        }

    n_sig, n_ind = len(NOISY_SIGNALS), len(NOISY_INDICATORS)
    values = np.full((snrs.size, n_real, n_sig, n_ind, n_levels), np.nan)
    sigma0 = np.full((snrs.size, n_real, n_sig), np.nan)
    col = {name: i for i, name in enumerate(NOISY_INDICATORS)}
    s0_levels = sorted(set(s0_index.values()))
    for si, snr in enumerate(snrs.tolist()):
        gen_meas = [noise_rng(seed, _MEASUREMENT, snr, keys[i]) for i in range(n_levels)]
        gen_ref = noise_rng(seed, _REFERENCE, snr)
        gen_s0 = {i: noise_rng(seed, _SIGMA0_BASELINE, snr, keys[i]) for i in s0_levels}
        gen_base = [noise_rng(seed, _SPECTRUM_BASELINE, snr, keys[i]) for i in base or []]
        for start in range(0, n_real, chunk):
            rc = min(chunk, n_real - start)
            meas = np.stack(
                [add_noise(x[i], snr, rc, g, **noise_kw) for i, g in enumerate(gen_meas)], axis=1
            )
            if math.isinf(snr):
                ref = np.broadcast_to(x[h_idx], (rc, n)).copy()
            else:
                ref = add_noise(x[h_idx], snr, rc * rr, gen_ref, **noise_kw)
                ref = ref.reshape(rc, rr, n).mean(axis=1)
            if method2_reference == "synchronous":
                ref = tsa_mod.synchronous_component(ref, angle)
            sig = derived(meas, ref)
            s0_sig = {
                i: derived(add_noise(x[i], snr, rc, gen_s0[i], **noise_kw), ref) for i in s0_levels
            }
            out = values[si, start : start + rc]
            for j, name in enumerate(NOISY_SIGNALS):
                rec = sig[name]
                s0 = np.std(s0_sig[s0_index[name]][name], axis=-1, ddof=ddof)
                sigma0[si, start : start + rc, j] = s0
                row = out[:, j]
                row[:, col["rms"]] = ind.rms(rec)
                row[:, col["kurtosis"]] = ind.kurtosis(rec)
                row[:, col["s_r"]] = ind.s_r(rec)
                row[:, col["s_alpha"]] = ind.s_alpha(rec)
                row[:, col["crest_factor"]] = ind.crest_factor(rec)
                row[:, col["peak"]] = ind.peak(rec)
                row[:, col["fgp"]], row[:, col["fgp1"]] = _fgp_pair(rec, s0, k)
                if name in _DIFFERENCE_ROWS:
                    d = (
                        res.difference_signal(rec, **m1_kw, remove_mean=remove_mean)
                        if name == "original"
                        else rec
                    )
                    row[:, col["fm4"]] = ind.fm4(d)
                    row[:, col["m6a"]] = ind.m6a(d)
                    row[:, col["m8a"]] = ind.m8a(d)
                if name in _NA4_ROWS:
                    row[:, col["na4"]] = ind.na4(rec, run_axis=-2)
            if base is not None:
                recs = np.stack(
                    [
                        add_noise(x[i], snr, rc, g, **noise_kw)
                        for i, g in zip(base, gen_base, strict=True)
                    ],
                    axis=1,
                )
                mean, std = ind.baseline_statistics(ind.fft_magnitude(recs), axis=1, ddof=ddof)
                out[:, 0, col["frequency_fgp"]] = ind.frequency_domain_fgp(
                    ind.fft_magnitude(meas), mean[:, None, :], std[:, None, :], k=k
                )
    settings = {
        "seed": int(seed),
        "realizations": n_real,
        "healthy_index": h_idx,
        "n_mesh_harmonics": nm,
        "n_shaft_harmonics": ns,
        "teeth": teeth,
        "baseline_indices": base,
        "sigma0_index": s0_index,
        "noise_model": noise_model,
        "band": band,
        "method2_reference": method2_reference,
        "reference_records": rr,
        "threshold_sigma": k,
        "std_ddof": ddof,
        "samples_per_revolution": m_rev,
        "tsa_method": tsa_method,
        "method1_variant": method1_variant,
        "remove_mean": bool(remove_mean),
    }
    return NoisyIndicators(
        values=values,
        sigma0=sigma0,
        snr_db=snrs,
        level_keys=tuple(keys),
        reference_rms=ref_rms,
        settings=settings,
    )


def earliest_detection_levels(
    result: NoisyIndicators,
    levels: ArrayLike,
    *,
    healthy_index: int = 0,
    candidates: ArrayLike | None = None,
    false_alarm: float = 0.01,
    required: float = 0.9,
    direction: Direction = "both",
    threshold: Literal["quantile", "gaussian"] = "quantile",
) -> tuple[FloatArray, FloatArray]:
    """Earliest detection level of every (SNR, signal, indicator) of a noisy study.

    For each SNR, signal and indicator, the threshold is set from the healthy level's
    realizations at the false-alarm rate ``false_alarm`` (``"quantile"``:
    :func:`threshold_quantile`; ``"gaussian"``: :func:`threshold_mean_ksigma` with
    ``k = Phi^-1(1 - alpha)``, or ``1 - alpha / 2`` for ``"both"``); the detection probability
    of every level is the fraction of its realizations beyond it; the earliest detection level
    is :func:`earliest_detection` over the ``candidates``.

    Parameters
    ----------
    result
        :func:`noisy_indicators` output.
    levels
        Crack level of every level of ``result`` (e.g. percent), increasing.
    healthy_index
        Level whose realizations set the thresholds.
    candidates
        Boolean mask of the levels eligible for detection; default every level but the healthy
        one.
    false_alarm, required
        False-alarm rate of the threshold and required detection probability.
    direction
        ``"up"``, ``"down"`` or ``"both"`` (the default needs no prior knowledge of which way
        an indicator moves; ``"up"`` at the same ``false_alarm`` is more sensitive for a rising
        indicator).
    threshold
        ``"quantile"`` or ``"gaussian"``.

    Returns
    -------
    first_level : numpy.ndarray of float64
        Dims ``(snr, signal, indicator)``; NaN if never detected.
    probability : numpy.ndarray of float64
        Detection probabilities, dims ``(snr, signal, indicator, level)``.
    """
    v = result.values
    lv = np.asarray(levels, dtype=np.float64)
    if lv.shape != (v.shape[-1],):
        raise ValueError(f"levels must hold the {v.shape[-1]} levels of result, got {lv.shape}")
    h = _count(healthy_index, "healthy_index")
    if h >= lv.size:
        raise ValueError(f"healthy_index {h} is out of range for {lv.size} levels")
    healthy = v[..., h]
    if threshold == "quantile":
        thr = threshold_quantile(healthy, false_alarm, direction=direction, axis=1)
    elif threshold == "gaussian":
        alpha = float(false_alarm)
        if not 0 < alpha < 1:
            raise ValueError(f"false_alarm must lie in (0, 1), got {false_alarm!r}")
        tail = alpha / 2 if direction == "both" else alpha
        z = float(stats.norm.isf(tail))
        thr = threshold_mean_ksigma(healthy, z, direction=direction, axis=1)
    else:
        raise ValueError(f"threshold must be one of {_THRESHOLDS}, got {threshold!r}")
    thr = Threshold(thr.lower[..., None], thr.upper[..., None], thr.direction)
    prob = detection_probability(v, thr, axis=1)
    if candidates is None:
        mask = np.ones(lv.size, dtype=bool)
        mask[h] = False
    else:
        mask = np.asarray(candidates, dtype=bool)
        if mask.shape != lv.shape:
            raise ValueError(f"candidates must be a boolean mask of shape {lv.shape}")
    first = earliest_detection(lv[mask], prob[..., mask], required)
    return first, prob
