"""Monitoring campaigns under measurement noise: noisy records -> signals -> indicators.

The driver of the noise study ("beyond the thesis"; :mod:`gearcrack.signals.noise_study` builds
``noise.nc`` from it): it draws the noise (:mod:`gearcrack.signals.noise`), turns every record into
the signals of :data:`gearcrack.signals.catalogue.NOISY_SIGNALS`
(:mod:`gearcrack.signals.residuals`, :mod:`gearcrack.signals.tsa`) and evaluates the indicators of
:mod:`gearcrack.signals.catalogue` on them, the same implementation the clean stage uses;
:mod:`gearcrack.signals.detection` then sets the thresholds.

Monitoring campaign.  Realization ``r`` is one independent campaign: a practitioner records the
healthy gearbox first -- a Method 2 reference record, a record for the time-domain baseline
spread ``sigma0`` and the frequency-domain baseline records, each with its own noise -- and
then measures one record at every crack level.  All are noisy: a recorded healthy baseline is
itself a measurement.  The healthy-level measurements of the campaigns give the indicator
distribution from which thresholds are set.

Signals of a campaign (:meth:`Campaign.signals`):

* ``original`` -- the noisy record;
* ``residual_method1`` -- :func:`gearcrack.signals.residuals.residual_method1` (section 5.2.1);
* ``residual_method2`` -- the record minus the campaign's noisy healthy *reference* (section
  5.2.2).  ``method2_reference="record"``: the reference is the mean of ``reference_records``
  independent healthy records (one: what a practitioner who recorded the healthy gearbox once
  has; the residual then holds the noise of both records, ``sqrt 2`` times the measurement
  noise).  ``"synchronous"``: the reference is also reduced to its synchronous part
  (:func:`gearcrack.signals.tsa.synchronous_component`, a tachometer-synchronized average), which
  removes most of its noise and, for the thesis's undersampled records, the aliases of the mesh
  harmonics above fs/2.  The same reference serves every level of a campaign, as a recorded
  baseline would.  Under noise the healthy residual is no longer identically zero (modelling note
  17);
* ``tsa_residual``, ``tsa_difference`` -- :func:`gearcrack.signals.tsa.time_synchronous_average` of
the
  record at the nominal shaft angle ``2 pi f1 t`` (a perfect tachometer), then
  :func:`gearcrack.signals.order_residuals.tsa_residual_and_difference` with ``teeth = fm / f1``.

Indicators: every entry of :data:`gearcrack.signals.catalogue.INDICATORS` on the signals it applies
to (NaN elsewhere).  ``sigma0`` of FGP and FGP1 is the standard deviation (``std_ddof``) of an
independent noisy *baseline* record of level ``sigma0_index[signal]``, processed into the same
signal kind (for Method 2: minus the campaign's reference); where it is exactly 0 (the clean healthy
Method 2 residual) FGP and FGP1 are NaN.  NA4 takes the levels of a campaign, in their order, as its
run sequence.  The frequency-domain FGP compares the record's FFT magnitude with the per-bin mean
and standard deviation of the campaign's *spectral baseline*: one independent noisy record of each
level in ``baseline_indices`` (the thesis: healthy + 0.1 %...0.9 %, section 5.3); NaN without
``baseline_indices``.

With ``snr_db = inf`` no noise is drawn and every value equals the clean stage's
(:func:`gearcrack.signals.analysis.time_domain_indicators` with the same settings and
``sigma0_index`` at its reference levels), bit for bit: the same functions on the same records.

Noise streams: :func:`gearcrack.signals.noise.noise_rng` ``(seed, role, snr_db, level_key)`` with
the roles of :class:`gearcrack.signals.noise.Stream`, one stream per role, SNR and level, the
realizations drawn in sequence; so the noise of a level does not change when levels or SNRs are
added, and asking for more realizations keeps the first ones.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gearcrack._checks import count
from gearcrack.signals import catalogue, order_residuals, spectral
from gearcrack.signals import indicators as ind
from gearcrack.signals import noise as nz
from gearcrack.signals import residuals as res
from gearcrack.signals import tsa as tsa_mod
from gearcrack.signals.tooth_profile import profile_names, tooth_energy_profile

__all__ = [
    "NOISY_INDICATORS",
    "NOISY_SIGNALS",
    "PROFILE_SIGNALS",
    "Campaign",
    "NoisyIndicators",
    "noisy_indicators",
]

FloatArray = NDArray[np.float64]

NOISY_SIGNALS = catalogue.NOISY_SIGNALS
"""Labels of the ``signal`` dimension of :func:`noisy_indicators`."""
NOISY_INDICATORS = tuple(catalogue.INDICATORS)
"""Labels of the ``indicator`` dimension of :func:`noisy_indicators`."""
PROFILE_SIGNALS = ("tsa_residual", "tsa_difference")
"""The signals of one revolution whose tooth energy profiles :func:`noisy_indicators` gives."""

_M2_REFERENCES = ("record", "synchronous")


@dataclass(frozen=True)
class Campaign:
    """What a monitoring campaign records and how it processes the records (not the noise).

    Parameters
    ----------
    harmonics
        The records' regular components (sample rate, fm, f1, removed orders, ``remove_mean``).
    method1_variant
        Method 1 variant (:func:`gearcrack.signals.residuals.residual_method1`).
    threshold_sigma, std_ddof
        ``k`` of the FGP thresholds (time and frequency domain) and ddof of their spreads.
    tsa_method, samples_per_revolution
        Interpolation and grid of the TSA (:func:`gearcrack.signals.tsa.time_synchronous_average`).
    method2_reference, reference_records
        The Method 2 reference (module docstring).
    noise_model, band_hz
        :func:`gearcrack.signals.noise.add_noise` model and band [Hz].
    healthy_index
        Level of the healthy gear: SNR reference, Method 2 reference.
    sigma0_index
        Level of the sigma0 baseline record of every signal of :data:`NOISY_SIGNALS`.
    baseline_indices
        Levels of the spectral baseline (>= ``std_ddof + 1``); None: no frequency-domain FGP.
    """

    harmonics: res.Harmonics
    method1_variant: res.Variant
    threshold_sigma: float
    std_ddof: int
    tsa_method: tsa_mod.Method
    samples_per_revolution: int
    method2_reference: Literal["record", "synchronous"]
    reference_records: int
    noise_model: nz.NoiseModel
    band_hz: tuple[float, float] | None
    healthy_index: int
    sigma0_index: Mapping[str, int]
    baseline_indices: tuple[int, ...] | None

    def __post_init__(self) -> None:
        """Check the campaign's design (a mistake here is a bug of the caller)."""
        count(self.samples_per_revolution, "samples_per_revolution", 2)
        count(self.reference_records, "reference_records", 1)
        count(self.healthy_index, "healthy_index")
        if self.method2_reference not in _M2_REFERENCES:
            raise ValueError(
                f"method2_reference must be one of {_M2_REFERENCES}, got {self.method2_reference!r}"
            )
        if set(self.sigma0_index) != set(NOISY_SIGNALS):
            raise ValueError(f"sigma0_index must name a level for each of {NOISY_SIGNALS}")
        if self.baseline_indices is not None and len(self.baseline_indices) < self.std_ddof + 1:
            raise ValueError(f"baseline_indices needs more than std_ddof = {self.std_ddof} levels")
        if (self.noise_model == "bandlimited") != (self.band_hz is not None):
            raise ValueError("band_hz goes with noise_model='bandlimited', and only with it")
        _ = self.teeth

    @property
    def teeth(self) -> int:
        """Teeth of the averaged shaft's gear, ``fm / f1``."""
        ratio = self.harmonics.mesh_frequency / self.harmonics.shaft_frequency
        teeth = round(ratio)
        if abs(ratio - teeth) > 1e-9 * ratio or teeth < 2:
            raise ValueError(
                f"mesh_frequency / shaft_frequency = {ratio:g} must be an integer >= 2 (the "
                "teeth of the averaged shaft's gear)"
            )
        return teeth

    @functools.cached_property
    def angle(self) -> FloatArray:
        """The nominal shaft angle of a record's samples [rad] (a perfect tachometer)."""
        h = self.harmonics
        return tsa_mod.nominal_shaft_angle(h.n, h.fs, h.shaft_frequency)

    def noise_options(self, reference_rms: float) -> dict[str, Any]:
        """Keyword arguments of :func:`gearcrack.signals.noise.add_noise` for this campaign."""
        options: dict[str, Any] = {"reference_rms": reference_rms, "model": self.noise_model}
        if self.band_hz is not None:
            options.update(band=self.band_hz, fs=self.harmonics.fs)
        return options

    def reference(self, healthy: FloatArray) -> FloatArray:
        """The Method 2 reference from healthy records ``(..., reference_records, n)``."""
        mean = healthy.mean(axis=-2)
        if self.method2_reference == "synchronous":
            return tsa_mod.synchronous_component(mean, self.angle)
        return mean

    def tsa_signals(
        self, records: FloatArray, spectrum: np.ndarray | None = None
    ) -> tuple[FloatArray, FloatArray]:
        """TSA residual and difference signal of ``records`` (one revolution each)."""
        average = tsa_mod.time_synchronous_average(
            records,
            self.angle,
            samples_per_revolution=self.samples_per_revolution,
            method=self.tsa_method,
            spectrum=spectrum if self.tsa_method == "fourier" else None,
        ).average
        h = self.harmonics
        return order_residuals.tsa_residual_and_difference(
            average, h.n_mesh_harmonics, h.n_shaft_harmonics, self.teeth
        )

    def signals(
        self, records: FloatArray, reference: FloatArray, spectrum: np.ndarray | None = None
    ) -> dict[str, FloatArray]:
        """Every signal kind of ``records`` ``(rc, ..., n)``, Method 2 reference ``(rc, n)``."""
        spectrum = self.harmonics.spectrum(records) if spectrum is None else spectrum
        reference = reference.reshape(reference.shape[0], *([1] * (records.ndim - 2)), -1)
        tsa_residual, tsa_difference = self.tsa_signals(records, spectrum)
        method1 = self.harmonics.method1(records, self.method1_variant, spectrum)
        return {
            "original": records,
            "residual_method1": method1,
            "residual_method2": res.residual_method2(records, reference),
            "tsa_residual": tsa_residual,
            "tsa_difference": tsa_difference,
        }

    def values(
        self,
        measured: FloatArray,
        reference: FloatArray,
        sigma0_records: Mapping[int, FloatArray],
        spectral_baseline: FloatArray | None,
        profile: tuple[int, int] | None = None,
    ) -> tuple[FloatArray, FloatArray, FloatArray | None]:
        """Indicator values ``(rc, signal, indicator, level)``, sigma0 ``(rc, signal)``, profiles.

        ``measured`` ``(rc, level, n)`` are the records of a batch of campaigns, ``reference``
        ``(rc, n)`` their Method 2 references, ``sigma0_records`` their sigma0 baseline records
        ``(rc, n)`` by level and ``spectral_baseline`` ``(rc, baseline level, n)`` their
        spectral baselines (None: no frequency-domain FGP).  ``profile`` (``teeth_around``,
        ``bins_per_tooth``) asks for the tooth energy profiles ``(rc, profile signal, level,
        feature)`` of the :data:`PROFILE_SIGNALS`
        (:func:`gearcrack.signals.tooth_profile.tooth_energy_profile`); else the third item is
        None.
        """
        spectrum = self.harmonics.spectrum(measured)
        kinds = self.signals(measured, reference, spectrum)
        baseline_kinds = {i: self.signals(r, reference) for i, r in sigma0_records.items()}
        sigma0 = {
            name: np.std(baseline_kinds[self.sigma0_index[name]][name], axis=-1, ddof=self.std_ddof)
            for name in NOISY_SIGNALS
        }
        statistics = None
        if spectral_baseline is not None:
            magnitudes = spectral.fft_magnitude(spectral_baseline, remove_mean=False)  # eq 2.8
            statistics = spectral.baseline_statistics(magnitudes, axis=1, ddof=self.std_ddof)
        batch = catalogue.Batch(
            kinds,
            harmonics=self.harmonics,
            sigma0=sigma0,
            threshold_sigma=self.threshold_sigma,
            spectrum=spectrum,
            spectral_baseline=statistics,
        )
        values = catalogue.indicator_values(batch, NOISY_SIGNALS, NOISY_INDICATORS)
        profiles = None
        if profile is not None:
            around, bins = profile
            profiles = np.stack(
                [
                    tooth_energy_profile(
                        kinds[name], self.teeth, teeth_around=around, bins_per_tooth=bins
                    )
                    for name in PROFILE_SIGNALS
                ],
                axis=1,
            )
        return values, np.stack([sigma0[name] for name in NOISY_SIGNALS], axis=-1), profiles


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
    tooth_profiles: FloatArray | None = None
    """Tooth energy profiles, dims ``(snr, realization, profile signal, level, feature)``, where
    :func:`noisy_indicators` was asked for them (``profile``); else None."""

    def get(self, signal: str, indicator: str) -> FloatArray:
        """Values of one signal and indicator, dims ``(snr, realization, level)``."""
        if signal not in NOISY_SIGNALS:
            raise ValueError(f"signal must be one of {NOISY_SIGNALS}, got {signal!r}")
        if indicator not in NOISY_INDICATORS:
            raise ValueError(f"indicator must be one of {NOISY_INDICATORS}, got {indicator!r}")
        return self.values[:, :, NOISY_SIGNALS.index(signal), NOISY_INDICATORS.index(indicator)]


def measured_records(
    clean: FloatArray,
    snr_db: float,
    realizations: int,
    generator: np.random.Generator,
    options: Mapping[str, Any],
) -> FloatArray:
    """``realizations`` noisy records of one clean record from its stream (in sequence)."""
    return nz.add_noise(clean, snr_db, realizations, generator, **options)


def noisy_indicators(
    signals: ArrayLike,
    campaign: Campaign,
    *,
    snr_db: Sequence[float] | float,
    realizations: int,
    seed: int,
    level_keys: Sequence[float] | None = None,
    chunk_size: int = 4,
    profile: tuple[int, int] | None = None,
) -> NoisyIndicators:
    """Indicators of every signal kind on noisy realizations of a monitoring campaign.

    Parameters
    ----------
    signals
        Clean records of the levels, shape ``(n_levels, n_time)``, in increasing crack order.
    campaign
        What a campaign records and how it processes the records.
    snr_db
        SNR(s) [dB] (:func:`gearcrack.signals.noise.add_noise`), ``inf`` allowed (no noise).
    realizations
        Number of campaigns per SNR.
    seed
        Study seed.
    level_keys
        Noise key of each level (ints or floats, e.g. the crack level in percent); default the
        level index.  Give stable keys to keep a level's noise when levels are inserted.
    chunk_size
        Realizations processed at once (memory and speed only; results do not depend on it).
        A few realizations of every level fit the CPU cache, which is fastest.
    profile
        ``(teeth_around, bins_per_tooth)``: also the tooth energy profiles of the
        :data:`PROFILE_SIGNALS` of every record (:meth:`Campaign.values`); None: not computed.

    Returns
    -------
    NoisyIndicators
        Values with dims ``(snr, realization, signal, indicator, level)``, the sigma0 used and,
        if asked, the tooth energy profiles.
    """
    x = np.asarray(signals)
    if np.iscomplexobj(x) or x.ndim != 2 or x.shape[1] != campaign.harmonics.n:
        raise ValueError(
            f"signals must be real with shape (n_levels, {campaign.harmonics.n}), got {x.shape}"
        )
    x = x.astype(np.float64, copy=False)
    snrs = _snrs(snr_db)
    keys = _level_keys(level_keys, x.shape[0])
    _check_levels(campaign, x.shape[0])
    count(seed, "seed")
    n_real = count(realizations, "realizations", 1)
    chunk = count(chunk_size, "chunk_size", 1)
    ref_rms = float(ind.rms(x[campaign.healthy_index]))
    if ref_rms <= 0:
        raise ValueError("the healthy signal is constant: its AC RMS, the SNR reference, is 0")
    values = np.full(
        (snrs.size, n_real, len(NOISY_SIGNALS), len(NOISY_INDICATORS), x.shape[0]), np.nan
    )
    sigma0 = np.full((snrs.size, n_real, len(NOISY_SIGNALS)), np.nan)
    profiles = None
    if profile is not None:
        features = len(profile_names(*profile))
        profiles = np.full((snrs.size, n_real, len(PROFILE_SIGNALS), x.shape[0], features), np.nan)
    for si, snr in enumerate(snrs.tolist()):
        if math.isinf(snr):
            # No noise: every campaign is the clean one, computed once.
            values[si], sigma0[si], clean = _clean_campaign(campaign, x, profile)
            if profiles is not None:
                profiles[si] = clean
            continue
        draw = _Draws(campaign, x, snr, seed, keys, ref_rms)
        for start in range(0, n_real, chunk):
            part = slice(start, min(start + chunk, n_real))
            batch = campaign.values(*draw.batch(part.stop - start), profile)
            values[si, part], sigma0[si, part] = batch[0], batch[1]
            if profiles is not None:
                profiles[si, part] = batch[2]
    return NoisyIndicators(values, sigma0, snrs, tuple(keys), ref_rms, profiles)


class _Draws:
    """The noise streams of one SNR, drawn batch by batch in realization order."""

    def __init__(self, campaign, x, snr, seed, keys, reference_rms) -> None:
        self.campaign, self.x, self.snr = campaign, x, snr
        self.options = campaign.noise_options(reference_rms)

        def stream(role: nz.Stream, *key: float) -> np.random.Generator:
            return nz.noise_rng(seed, role, snr, *key)

        self.measured = [stream(nz.Stream.MEASUREMENT, key) for key in keys]
        self.reference = stream(nz.Stream.REFERENCE)
        self.sigma0 = {
            i: stream(nz.Stream.SIGMA0_BASELINE, keys[i])
            for i in sorted(set(campaign.sigma0_index.values()))
        }
        baseline = campaign.baseline_indices or ()
        self.baseline = [(i, stream(nz.Stream.SPECTRUM_BASELINE, keys[i])) for i in baseline]

    def records(self, level: int, count: int, generator: np.random.Generator) -> FloatArray:
        return measured_records(self.x[level], self.snr, count, generator, self.options)

    def batch(self, rc: int) -> tuple:
        """The records of the next ``rc`` campaigns, as :meth:`Campaign.values` takes them."""
        c = self.campaign
        measured = np.stack([self.records(i, rc, g) for i, g in enumerate(self.measured)], 1)
        healthy = self.records(c.healthy_index, rc * c.reference_records, self.reference)
        reference = c.reference(healthy.reshape(rc, c.reference_records, -1))
        sigma0 = {i: self.records(i, rc, g) for i, g in self.sigma0.items()}
        baseline = None
        if self.baseline:
            baseline = np.stack([self.records(i, rc, g) for i, g in self.baseline], axis=1)
        return measured, reference, sigma0, baseline


def _clean_campaign(
    campaign: Campaign, x: FloatArray, profile: tuple[int, int] | None
) -> tuple[FloatArray, FloatArray, FloatArray | None]:
    """The values of the noise-free campaign (every realization the same)."""
    healthy = x[campaign.healthy_index][None, None]
    base = campaign.baseline_indices
    return campaign.values(
        x[None],
        campaign.reference(healthy),
        {i: x[i][None] for i in set(campaign.sigma0_index.values())},
        None if base is None else x[list(base)][None],
        profile,
    )


def _snrs(snr_db: Sequence[float] | float) -> FloatArray:
    snrs = np.atleast_1d(np.asarray(snr_db, dtype=np.float64))
    if snrs.ndim != 1 or snrs.size == 0:
        raise ValueError("snr_db must be a number or a non-empty 1-D sequence")
    if np.any(np.isnan(snrs) | (snrs == -np.inf)):
        raise ValueError(f"snr_db must be numbers or +inf (no noise), got {snrs.tolist()}")
    return snrs


def _level_keys(level_keys: Sequence[float] | None, n_levels: int) -> list[float]:
    keys = list(range(n_levels)) if level_keys is None else list(level_keys)
    if len(keys) != n_levels or len({nz.spawn_key(k) for k in keys}) != n_levels:
        raise ValueError(f"level_keys must hold {n_levels} distinct keys, got {len(keys)}")
    return keys


def _check_levels(campaign: Campaign, n_levels: int) -> None:
    used = {
        "healthy_index": [campaign.healthy_index],
        "sigma0_index": list(campaign.sigma0_index.values()),
        "baseline_indices": list(campaign.baseline_indices or ()),
    }
    for name, indices in used.items():
        for i in indices:
            if not 0 <= count(i, name) < n_levels:
                raise ValueError(f"{name} {i} is out of range for {n_levels} levels")
