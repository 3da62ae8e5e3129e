"""The measurement-noise study on xarray Datasets ("beyond the thesis").

This module runs :func:`gearcrack.noise.noisy_indicators` on the ``signals.nc`` stage and
builds the ``noise.nc`` dataset and the noisy earliest-detection table:

* :func:`noise_dataset` -- indicator values of many noisy monitoring campaigns at several SNRs,
  with the healthy thresholds at a false-alarm rate, the detection probability and the ROC
  area of every crack level, the earliest detection level, and an example of the TSA residual;
* :func:`noise_detection_table` -- the earliest crack level from which each indicator is
  detected with the required probability, per SNR and signal, with
  :func:`write_noise_detection_csv` and :func:`write_noise_detection_markdown`.

Conventions follow :mod:`gearcrack.analysis`: the crack levels are the study's (healthy first,
the regular grid, the section 5.3 baseline levels 0.1 %...0.9 %); every level gets its values;
detection is decided on the cracked *trend* levels (the baseline's cracked members are not
candidates).  Each level's noise is keyed by its crack level in percent, so adding levels
leaves the noise of the others unchanged (:func:`gearcrack.noise.noise_rng`).

Campaigns (:func:`gearcrack.noise.noisy_indicators`): in realization ``r`` every level is
measured once with its own noise; the campaign's Method 2 reference, sigma0 baseline records
and spectral baseline (one record of each ``analysis.baseline_levels_percent`` level) are noisy
measurements too.  The sigma0 of the Method 2 FGP comes from the first cracked trend level, as
in :mod:`gearcrack.analysis` (its clean healthy Method 2 residual is identically zero, NOTES
item 17), so that at ``snr_db = inf`` every value equals stage 4's exactly; under noise the
healthy residual is noise and the choice hardly matters.

Thresholds and detection.  For each SNR, signal and indicator the healthy level's
realizations set the threshold at the false-alarm rate ``false_alarm``: the empirical Weibull
quantiles (``threshold: quantile``, :func:`gearcrack.noise.threshold_quantile`) or
``mean +- z std`` (``gaussian``).  Direction: ``"up"`` for the indicators listed in
``rising_indicators`` -- by default FGP, FGP1 and the frequency-domain FGP, which *count*
exceedances of a healthy band, so that only a rise means more outliers than healthy -- and
``"both"`` (``alpha / 2`` in each tail) for every other indicator, whose direction is not known
before the crack is seen (the thesis's S_alpha of the Method 2 residual falls, most others
rise).  The detection probability of a level is the fraction of its realizations beyond the
threshold (at the healthy level it is the in-sample false-alarm rate; at the baseline's near-
healthy members an out-of-sample check of it); the earliest detection level is the lowest
candidate level from which the probability stays at least ``required_probability``
(:func:`gearcrack.noise.earliest_detection`).

Realizations and false alarms.  An empirical tail quantile at ``alpha`` needs ``1 / alpha - 1``
healthy realizations (``2 / alpha - 1`` for ``"both"``), otherwise it lies beyond the largest
value.  The defaults, 100 realizations at ``false_alarm = 0.02``, meet the two-sided bound
(99); ``false_alarm = 0.01`` would need 199 realizations and twice the run time.

Settings (:class:`gearcrack.settings.NoiseSettings`, the ``noise`` block of a study):

``snr_db``
    SNRs [dB] of the study, ``20 log10(healthy AC RMS / noise std)``; ``.inf`` means no noise.
``realizations``, ``seed``
    Campaigns per SNR and the study seed.
``noise_model``, ``band_hz``
    ``white`` or ``bandlimited`` (``band_hz = [f_lo, f_hi]``), :func:`gearcrack.noise.add_noise`.
``method2_reference``, ``reference_records``
    Method 2 reference: one noisy healthy ``record`` (mean of ``reference_records`` records) or
    its ``synchronous`` part.
``tsa_method``
    Interpolation of the time synchronous average (``fourier``, ``cubic``, ``linear``).
``false_alarm``, ``required_probability``, ``threshold``, ``rising_indicators``
    Detection (above).
``example_levels_percent``
    Crack levels (nearest) of the TSA-residual example.
``figure_snr_db``
    SNR (nearest) of the single-SNR figures (distributions, ROC areas).

The analysis settings (``analysis`` block) give the signal variable, the removed harmonics, the
Method 1 variant, the baseline levels and ``threshold_sigma`` / ``std_ddof`` of the FGPs.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, fields
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from gearcrack import analysis as an
from gearcrack import io, noise
from gearcrack import tsa as tsa_mod
from gearcrack.settings import AnalysisSettings, NoiseSettings, RecordSettings

__all__ = [
    "SIGNAL_NAMES",
    "indicator_directions",
    "nearest_snr",
    "noise_dataset",
    "noise_detection_table",
    "rising_indicators",
    "settings_problems",
    "write_noise_detection_csv",
    "write_noise_detection_markdown",
]

SIGNAL_NAMES = {
    "original": "original signal",
    "residual_method1": "Method 1 residual",
    "residual_method2": "Method 2 residual",
    "tsa_residual": "TSA residual",
    "tsa_difference": "TSA difference signal",
}
"""Readable names of the ``signal`` labels."""

_UNITS = {"rms": "m", "peak": "m", "fgp": "percent", "fgp1": "percent", "frequency_fgp": "percent"}
_LONG_NAMES = {
    "rms": "RMS about the mean (eqs 2.2, 5.1)",
    "kurtosis": "kurtosis (eqs 2.4, 5.2)",
    "s_r": "S_r (eq 5.3)",
    "s_alpha": "S_alpha (eq 5.4)",
    "crest_factor": "crest factor of the centred signal (eq 2.3)",
    "peak": "peak level (eq 2.1)",
    "fgp": "fault growth parameter FGP (eq 2.5)",
    "fgp1": "weighted fault growth parameter FGP1 (eq 2.6)",
    "fm4": "FM4 of the difference signal (eq 2.12)",
    "na4": "NA4 of the residual (Zakrajsek 1993)",
    "m6a": "M6A of the difference signal (Zakrajsek 1993)",
    "m8a": "M8A of the difference signal (Zakrajsek 1993)",
    "frequency_fgp": "frequency-domain FGP of the original signal (section 5.3)",
}
_LEVEL = "crack_level"


# --- settings --------------------------------------------------------------------------------
# Indicators that count exceedances of a healthy band: only a rise means a fault.
_RISING = ("fgp", "fgp1", "frequency_fgp")


def rising_indicators(settings: NoiseSettings) -> list[str]:
    """The indicators tested one-sided (up), in indicator order; the others both ways."""
    rising = _RISING if settings.rising_indicators is None else settings.rising_indicators
    return [i for i in noise.NOISY_INDICATORS if i in rising]


def indicator_directions(settings: NoiseSettings) -> dict[str, str]:
    """Detection direction of each indicator: ``"up"`` if rising, else ``"both"``."""
    rising = set(rising_indicators(settings))
    return {i: ("up" if i in rising else "both") for i in noise.NOISY_INDICATORS}


def settings_problems(settings: NoiseSettings, record: RecordSettings) -> list[str]:
    """What the schema cannot check of the noise settings: ``key: reason`` messages.

    A NaN or ``-inf`` SNR, a band that does not fit the model or the record's Nyquist
    frequency, an unknown rising indicator, and too few realizations for an empirical-quantile
    threshold at the false-alarm rate (``1 / alpha - 1``, ``2 / alpha - 1`` two-sided).
    """
    problems = []
    if any(math.isnan(s) or s == -math.inf for s in settings.snr_db):
        problems.append(f"snr_db: {list(settings.snr_db)}: SNRs are numbers or .inf (no noise)")
    if settings.noise_model == "bandlimited":
        lo, hi = settings.band_hz or (math.nan, math.nan)
        if not 0 <= lo < hi <= record.sample_rate_hz / 2:
            problems.append(
                f"band_hz: {settings.band_hz} must be [f_lo, f_hi] with 0 <= f_lo < f_hi <= "
                f"fs/2 = {record.sample_rate_hz / 2:g} Hz for noise_model: bandlimited"
            )
    elif settings.band_hz is not None:
        problems.append("band_hz: only used with noise_model: bandlimited")
    unknown = sorted(set(settings.rising_indicators or ()) - set(noise.NOISY_INDICATORS))
    if unknown:
        known = ", ".join(noise.NOISY_INDICATORS)
        problems.append(f"rising_indicators: unknown indicators {unknown} (known: {known})")
    if settings.threshold == "quantile":
        alpha = settings.false_alarm
        both = "both" in indicator_directions(settings).values()
        tail = alpha / 2 if both else alpha
        n_min = math.ceil((1 - tail) / tail - 1e-9)
        if settings.realizations < n_min:
            problems.append(
                f"realizations: false_alarm = {alpha:g} with a "
                f"{'two-sided' if both else 'one-sided'} quantile threshold needs >= {n_min} "
                f"realizations, got {settings.realizations}: raise noise.realizations or "
                "noise.false_alarm"
            )
    return problems


def nearest_snr(dataset: xr.Dataset, snr_db: float | None = None) -> float:
    """The SNR of ``dataset`` nearest ``snr_db`` (default: its ``figure_snr_db`` attribute)."""
    target = float(dataset.attrs.get("figure_snr_db", 20.0) if snr_db is None else snr_db)
    return _nearest(dataset["snr_db"].to_numpy(), target)


def _nearest(snrs: np.ndarray, target: float) -> float:
    """The entry of ``snrs`` nearest ``target``; ``inf`` matches only ``inf``."""
    snrs = np.asarray(snrs, dtype=np.float64)
    if math.isinf(target):
        hits = np.flatnonzero(snrs == target)
        return float(snrs[hits[0]] if hits.size else snrs.max())
    distance = np.where(np.isinf(snrs), np.inf, np.abs(snrs - target))
    if np.all(np.isinf(distance)):
        return float(snrs[0])
    return float(snrs[int(np.argmin(distance))])


# --- helpers ---------------------------------------------------------------------------------
def _frequencies(signals: xr.Dataset) -> tuple[float, float, float]:
    try:
        return tuple(
            float(signals.attrs[key])
            for key in ("sample_rate", "mesh_frequency", "shaft_frequency")
        )
    except KeyError as err:
        raise ValueError(f"signals needs the attribute {err.args[0]!r}") from None


def _level_coords(signals: xr.Dataset) -> dict[str, xr.DataArray]:
    return {name: c for name, c in signals.coords.items() if c.dims == (_LEVEL,)}


def _json(value: Any) -> Any:
    """A setting as JSON would hold it (tuples as lists)."""
    return list(value) if isinstance(value, tuple) else value


def _attr(value: Any) -> Any:
    """A NetCDF-friendly attribute value."""
    if value is None:
        return "none"
    if isinstance(value, bool):
        return int(value)
    if isinstance(value, list | tuple):
        if all(isinstance(v, str) for v in value):
            return ", ".join(value)
        return [float(v) for v in value]
    return value


def _run_snrs(
    x: np.ndarray, snrs: Sequence[float], kwargs: Mapping[str, Any], workers: int
) -> list[noise.NoisyIndicators]:
    """:func:`gearcrack.noise.noisy_indicators` per SNR, ``workers`` SNRs at a time.

    Each SNR has its own noise streams, so the values do not depend on how the SNRs are
    split; numpy releases the GIL in the array work, so threads run in parallel.
    """

    def one(snr: float) -> noise.NoisyIndicators:
        return noise.noisy_indicators(x, snr_db=[snr], **kwargs)

    if workers <= 1 or len(snrs) == 1:
        return [one(s) for s in snrs]
    with ThreadPoolExecutor(max_workers=min(workers, len(snrs))) as pool:
        return list(pool.map(one, snrs))


def _thresholds(
    healthy: np.ndarray, cfg: NoiseSettings, directions: Sequence[str]
) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper thresholds (snr, signal, indicator) from healthy (snr, real, sig, ind)."""
    lower = np.full(np.delete(healthy.shape, 1), np.nan)
    upper = np.full_like(lower, np.nan)
    alpha = cfg.false_alarm
    for direction in ("up", "both"):
        cols = [j for j, d in enumerate(directions) if d == direction]
        if not cols:
            continue
        h = healthy[..., cols]
        if cfg.threshold == "quantile":
            thr = noise.threshold_quantile(h, alpha, direction=direction, axis=1)
        else:
            tail = alpha / 2 if direction == "both" else alpha
            from scipy import stats  # noqa: PLC0415 -- slow to import, only this branch needs it

            z = float(stats.norm.isf(tail))
            thr = noise.threshold_mean_ksigma(h, z, direction=direction, axis=1)
        lower[..., cols] = thr.lower
        upper[..., cols] = thr.upper
    return lower, upper


# --- the dataset -----------------------------------------------------------------------------
def noise_dataset(
    signals: xr.Dataset,
    settings: NoiseSettings,
    analysis_settings: AnalysisSettings,
    *,
    workers: int = 1,
) -> xr.Dataset:
    """The ``noise.nc`` stage: indicators of noisy campaigns and their detection statistics.

    Parameters
    ----------
    signals
        The ``signals.nc`` stage: the analysis signal variable on (crack_level, time), healthy
        level first, attributes ``sample_rate``, ``mesh_frequency``, ``shaft_frequency`` [Hz].
    settings
        The study's noise settings.
    analysis_settings
        The study's analysis settings (signal, harmonics, baseline, FGP threshold).
    workers
        SNRs computed at once (threads); the result does not depend on it.

    Returns
    -------
    xarray.Dataset
        ``indicator_value`` (snr_db, realization, signal, indicator, crack_level);
        ``sigma0`` (snr_db, realization, signal) of the FGPs; ``noise_std`` (snr_db);
        ``threshold_lower`` / ``threshold_upper`` (snr_db, signal, indicator);
        ``detection_probability``, ``roc_auc`` and ``roc_auc_signed``
        (snr_db, signal, indicator, crack_level); ``earliest_detection_level``
        (snr_db, signal, indicator) [percent, NaN if not detected]; and the TSA-residual example
        ``tsa_residual_example`` (noise-free) and ``tsa_residual_example_noisy`` (realization 0
        at the SNR nearest ``figure_snr_db``) on (crack_level_example, angle).  Every variable has
        ``units`` and ``long_name``; global attributes record the settings.
    """
    cfg, acfg = settings, analysis_settings
    sets = an.crack_level_sets(signals, acfg)
    name = acfg.signal_variable
    if name not in signals:
        raise ValueError(f"signals has no variable {name!r}")
    signal = signals[name].transpose(_LEVEL, "time")
    x = signal.to_numpy().astype(np.float64)
    fs, fm, f1 = _frequencies(signals)
    levels = signals[_LEVEL].to_numpy().astype(np.float64)
    trend = sets["trend_level"].to_numpy()
    baseline = np.flatnonzero(sets["baseline_member"].to_numpy())
    cracked_trend = np.flatnonzero(trend)[1:]
    if cracked_trend.size == 0:
        raise ValueError("the study has no cracked trend level")
    m2_sigma0 = int(cracked_trend[0])
    directions = indicator_directions(cfg)
    dir_list = [directions[i] for i in noise.NOISY_INDICATORS]
    kwargs = {
        "realizations": cfg.realizations,
        "seed": cfg.seed,
        "fs": fs,
        "mesh_frequency": fm,
        "shaft_frequency": f1,
        "healthy_index": 0,
        "n_mesh_harmonics": int(acfg.n_mesh_harmonics),
        "n_shaft_harmonics": int(acfg.n_shaft_harmonics),
        "baseline_indices": baseline.tolist(),
        "sigma0_index": {"residual_method2": m2_sigma0},
        "level_keys": levels.tolist(),
        "noise_model": cfg.noise_model,
        "band": None if cfg.band_hz is None else tuple(cfg.band_hz),
        "method2_reference": cfg.method2_reference,
        "reference_records": cfg.reference_records,
        "threshold_sigma": float(acfg.threshold_sigma),
        "std_ddof": int(acfg.std_ddof),
        "tsa_method": cfg.tsa_method,
        "method1_variant": acfg.method1_variant,
        "remove_mean": bool(acfg.remove_mean),
    }
    parts = _run_snrs(x, cfg.snr_db, kwargs, workers)
    values = np.concatenate([p.values for p in parts], axis=0)
    sigma0 = np.concatenate([p.sigma0 for p in parts], axis=0)
    used = parts[0].settings
    ref_rms = parts[0].reference_rms
    snrs = np.asarray(cfg.snr_db, dtype=np.float64)

    # Thresholds from the healthy realizations, detection probabilities, ROC areas.
    lower, upper = _thresholds(values[..., 0], cfg, dir_list)
    thr = noise.Threshold(lower[..., None], upper[..., None], "both")
    prob = noise.detection_probability(values, thr, axis=1)
    auc = noise.roc_auc(values[..., :1], values, axis=1)
    auc_any = np.maximum(auc, 1 - auc)
    candidates = trend & (levels > 0)
    first = noise.earliest_detection(
        levels[candidates], prob[..., candidates], cfg.required_probability
    )

    # The TSA residual example: noise-free, and realization 0 at the figure SNR.
    ex_idx = list(dict.fromkeys(an.level_nearest(levels, p) for p in cfg.example_levels_percent))
    angle = tsa_mod.nominal_shaft_angle(x.shape[1], fs, f1)
    m_rev, teeth = int(used["samples_per_revolution"]), int(used["teeth"])
    nm, ns = kwargs["n_mesh_harmonics"], kwargs["n_shaft_harmonics"]

    def residual(rec: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        avg = tsa_mod.time_synchronous_average(
            rec, angle, samples_per_revolution=m_rev, method=cfg.tsa_method
        )
        return tsa_mod.tsa_residual(avg.average, nm, ns, teeth), avg.angle

    clean_ex, grid = residual(x[ex_idx])
    # The noisy example at the SNR of the single-SNR figures (nearest figure_snr_db).
    ex_snr = _nearest(snrs, cfg.figure_snr_db)
    noise_kw: dict[str, Any] = {"reference_rms": ref_rms, "model": cfg.noise_model}
    if cfg.noise_model == "bandlimited":
        noise_kw.update(band=tuple(cfg.band_hz), fs=fs)
    # Realization 0 of the study's measurement stream of each level (noise.noisy_indicators
    # draws the measurement noise of (seed, role, snr, level key) first, realization by
    # realization), so the example is the record behind indicator_value[..., 0, ...].
    noisy_rec = np.stack(
        [
            noise.add_noise(
                x[i],
                ex_snr,
                1,
                noise.noise_rng(cfg.seed, noise._MEASUREMENT, ex_snr, float(levels[i])),
                **noise_kw,
            )[0]
            for i in ex_idx
        ]
    )
    noisy_ex, _ = residual(noisy_rec)

    units = signal.attrs.get("units", "m")
    sig_name = signal.attrs.get("long_name", name)
    ind_units = [
        units if _UNITS.get(i) == "m" else _UNITS.get(i, "1") for i in noise.NOISY_INDICATORS
    ]
    various = "various (see coordinate indicator_units)"
    dims5 = ("snr_db", "realization", "signal", "indicator", _LEVEL)
    dims4 = ("snr_db", "signal", "indicator", _LEVEL)
    dims3 = ("snr_db", "signal", "indicator")
    ex_dims = ("crack_level_example", "angle")
    alpha = cfg.false_alarm
    kind = cfg.threshold
    thr_text = (
        "Weibull empirical quantile of the healthy realizations"
        if kind == "quantile"
        else "mean +- z std of the healthy realizations, z = Phi^-1(1 - tail)"
    )
    coords = {
        "snr_db": (
            "snr_db",
            snrs,
            {
                "units": "dB",
                "long_name": "signal-to-noise ratio, 20 log10(healthy AC RMS / noise std)",
            },
        ),
        "realization": (
            "realization",
            np.arange(cfg.realizations),
            {"units": "1", "long_name": "monitoring campaign (independent noise)"},
        ),
        "signal": ("signal", list(noise.NOISY_SIGNALS), {"long_name": "analysed signal"}),
        "signal_long_name": (
            "signal",
            [SIGNAL_NAMES[s] for s in noise.NOISY_SIGNALS],
            {"long_name": "description of the analysed signal"},
        ),
        "indicator": ("indicator", list(noise.NOISY_INDICATORS), {"long_name": "indicator"}),
        "indicator_units": (
            "indicator",
            ind_units,
            {"long_name": "units of indicator_value and thresholds per indicator"},
        ),
        "indicator_long_name": (
            "indicator",
            [_LONG_NAMES[i] for i in noise.NOISY_INDICATORS],
            {"long_name": "description of the indicator"},
        ),
        "detection_direction": (
            "indicator",
            dir_list,
            {"long_name": "direction of the detection threshold (up: one-sided; both: two tails)"},
        ),
        **_level_coords(signals),
        **sets.coords,
        "detection_candidate": (
            _LEVEL,
            candidates,
            {"long_name": "cracked trend level eligible for detection"},
        ),
        "crack_level_example": (
            "crack_level_example",
            levels[ex_idx],
            {"units": "percent", "long_name": "crack level of the TSA-residual example"},
        ),
        "crack_id_example": (
            "crack_level_example",
            signals["crack_id"].to_numpy()[ex_idx].astype(str)
            if "crack_id" in signals.coords
            else [f"level{i}" for i in ex_idx],
            {"long_name": "crack id of the TSA-residual example"},
        ),
        "angle": (
            "angle",
            grid,
            {"units": "rad", "long_name": "shaft angle of the averaged revolution (theta_1)"},
        ),
    }
    data = {
        "indicator_value": (
            dims5,
            values,
            {
                "units": various,
                "long_name": "condition indicator of noisy realizations",
                "not_applicable": "NaN: fm4, m6a, m8a on original (its difference signal) and "
                "tsa_difference only; na4 on the residual rows only; frequency_fgp on "
                "original only",
            },
        ),
        "sigma0": (
            ("snr_db", "realization", "signal"),
            sigma0,
            {
                "units": units,
                "long_name": "baseline spread sigma0 of FGP and FGP1 (a noisy baseline record)",
                "comment": "healthy record; Method 2: the first cracked trend level "
                f"({levels[m2_sigma0]:.4g} %), as gearcrack.analysis",
            },
        ),
        "noise_std": (
            ("snr_db",),
            np.array([noise.noise_std(ref_rms, s) for s in snrs]),
            {"units": units, "long_name": f"standard deviation of the added noise on {name}"},
        ),
        "threshold_lower": (
            dims3,
            lower,
            {
                "units": various,
                "long_name": f"lower detection threshold ({thr_text}); -inf for direction up",
                "false_alarm": alpha,
            },
        ),
        "threshold_upper": (
            dims3,
            upper,
            {
                "units": various,
                "long_name": f"upper detection threshold ({thr_text})",
                "false_alarm": alpha,
            },
        ),
        "detection_probability": (
            dims4,
            prob,
            {
                "units": "1",
                "long_name": "fraction of realizations beyond the healthy threshold",
                "comment": "at the healthy level: the in-sample false-alarm rate",
            },
        ),
        "roc_auc": (
            dims4,
            auc_any,
            {
                "units": "1",
                "long_name": "area under the ROC curve against healthy, direction-agnostic "
                "max(A, 1 - A)",
            },
        ),
        "roc_auc_signed": (
            dims4,
            auc,
            {
                "units": "1",
                "long_name": "area under the ROC curve against healthy, "
                "P(cracked > healthy) + P(tie) / 2 (below 0.5: the indicator falls)",
            },
        ),
        "earliest_detection_level": (
            dims3,
            first,
            {
                "units": "percent",
                "long_name": "lowest candidate crack level from which the detection "
                f"probability stays >= {cfg.required_probability:g} (NaN: not detected)",
            },
        ),
        "tsa_residual_example": (
            ex_dims,
            clean_ex,
            {
                "units": units,
                "long_name": f"TSA residual of {sig_name} over one revolution, noise-free",
            },
        ),
        "tsa_residual_example_noisy": (
            ex_dims,
            noisy_ex,
            {
                "units": units,
                "long_name": f"TSA residual of {sig_name} over one revolution, realization 0 "
                f"at SNR {ex_snr:g} dB",
                "snr_db": ex_snr,
            },
        ),
    }
    out = xr.Dataset(data, coords=coords)
    for var in out.data_vars.values():
        var.encoding.update(zlib=True, complevel=4)
    analysis_used = {
        key: _json(getattr(acfg, key))
        for key in (
            "signal_variable",
            "n_mesh_harmonics",
            "n_shaft_harmonics",
            "method1_variant",
            "remove_mean",
            "baseline_levels_percent",
            "threshold_sigma",
            "std_ddof",
        )
    }
    noise_used = {
        key: _json(value) for key, value in asdict(cfg).items() if key != "rising_indicators"
    }
    noise_used["rising_indicators"] = rising_indicators(cfg)
    noise_used = {f.name: noise_used[f.name] for f in fields(cfg)}
    out.attrs.update(
        {
            "title": "condition indicators under measurement noise (beyond the thesis)",
            "signal_variable": name,
            "sample_rate": fs,
            "mesh_frequency": fm,
            "shaft_frequency": f1,
            "reference_rms": ref_rms,
            "teeth": teeth,
            "samples_per_revolution": m_rev,
            "method2_sigma0_level_percent": float(levels[m2_sigma0]),
            "threshold_kind": kind,
            **{f"noise_{k}": _attr(v) for k, v in noise_used.items()},
            "false_alarm": alpha,
            "required_probability": cfg.required_probability,
            "figure_snr_db": cfg.figure_snr_db,
            **{f"analysis_{k}": _attr(v) for k, v in analysis_used.items()},
            "settings_json": json.dumps(
                {"noise": noise_used, "analysis": analysis_used}, sort_keys=True
            ),
        }
    )
    return out


# --- the detection table ---------------------------------------------------------------------
def noise_detection_table(ds: xr.Dataset) -> list[dict[str, Any]]:
    """Earliest crack level detected with the required probability, per SNR/signal/indicator.

    The detection level is the lowest candidate level (cracked trend level) from which the
    detection probability at the healthy threshold stays at least ``required_probability``
    (a level that reaches it followed by one that dips below does not count).  Pairs of signal
    and indicator without values at an SNR (not applicable) get no row.

    Parameters
    ----------
    ds
        :func:`noise_dataset` output (its attributes record the detection settings).

    Returns
    -------
    list of dict
        Rows with ``snr_db``, ``signal``, ``indicator``, ``direction``, ``false_alarm``,
        ``required_probability``, ``threshold_kind``, ``detected`` (bool),
        ``first_level_percent`` (float or None) and ``crack_id`` (str or None), in the order of
        the dataset's SNRs, signals and indicators.
    """
    cfg = {
        "false_alarm": float(ds.attrs["false_alarm"]),
        "required_probability": float(ds.attrs["required_probability"]),
        "threshold": str(ds.attrs["threshold_kind"]),
    }
    levels = ds[_LEVEL].to_numpy()
    cand = ds["detection_candidate"].to_numpy().astype(bool)
    ids = (
        ds["crack_id"].to_numpy()[cand].astype(str).tolist()
        if "crack_id" in ds.coords
        else [None] * int(cand.sum())
    )
    prob = ds["detection_probability"].transpose("snr_db", "signal", "indicator", _LEVEL)
    prob = prob.to_numpy()
    first = noise.earliest_detection(levels[cand], prob[..., cand], cfg["required_probability"])
    value = ds["indicator_value"].transpose("snr_db", "realization", "signal", "indicator", _LEVEL)
    applicable = ~np.all(np.isnan(value.to_numpy()), axis=(1, 4))
    directions = ds["detection_direction"].to_numpy().astype(str)
    rows = []
    for si, snr in enumerate(ds["snr_db"].to_numpy().tolist()):
        for gi, signal in enumerate(ds["signal"].to_numpy().astype(str).tolist()):
            for ii, indicator in enumerate(ds["indicator"].to_numpy().astype(str).tolist()):
                if not applicable[si, gi, ii]:
                    continue
                f = float(first[si, gi, ii])
                detected = not math.isnan(f)
                j = int(np.flatnonzero(levels[cand] == f)[0]) if detected else None
                rows.append(
                    {
                        "snr_db": float(snr),
                        "signal": signal,
                        "indicator": indicator,
                        "direction": directions[ii],
                        "false_alarm": cfg["false_alarm"],
                        "required_probability": cfg["required_probability"],
                        "threshold_kind": cfg["threshold"],
                        "detected": detected,
                        "first_level_percent": f if detected else None,
                        "crack_id": ids[j] if detected else None,
                    }
                )
    return rows


_CSV_FIELDS = (
    "snr_db",
    "signal",
    "indicator",
    "direction",
    "false_alarm",
    "required_probability",
    "threshold_kind",
    "detected",
    "first_level_percent",
    "crack_id",
)


def write_noise_detection_csv(rows: Sequence[Mapping[str, Any]], path: str | Path) -> None:
    """Write :func:`noise_detection_table` rows as CSV (empty cells where not detected).

    Parameters
    ----------
    rows
        Rows of :func:`noise_detection_table`.
    path
        Output file.
    """
    io.write_rows_csv(rows, path, _CSV_FIELDS)


def _snr_text(snr: float) -> str:
    return "no noise" if math.isinf(snr) else f"{snr:g} dB"


def write_noise_detection_markdown(
    rows: Sequence[Mapping[str, Any]], path: str | Path, *, title: str | None = None
) -> None:
    """Write :func:`noise_detection_table` rows as a Markdown table, one column per SNR.

    Parameters
    ----------
    rows
        Rows of :func:`noise_detection_table`.
    path
        Output file.
    title
        Heading line; a default describing the table if None.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    snrs = list(dict.fromkeys(row["snr_db"] for row in rows))
    pairs = list(dict.fromkeys((row["signal"], row["indicator"]) for row in rows))
    cell = {(row["snr_db"], row["signal"], row["indicator"]): row for row in rows}
    lines = [f"# {title or 'Earliest detection level under measurement noise'}", ""]
    if rows:
        r0 = rows[0]
        lines += [
            "Detection level [% crack]: the lowest cracked trend level from which at least "
            f"{r0['required_probability']:.0%} of the noisy realizations lie beyond the healthy "
            f"threshold set at a false-alarm rate of {r0['false_alarm']:g} "
            f"({r0['threshold_kind']} threshold; direction up: one-sided, both: "
            f"{r0['false_alarm'] / 2:g} in each tail). -: not detected at any level.",
            "",
        ]
    lines += [
        "| signal | indicator | direction | " + " | ".join(_snr_text(s) for s in snrs) + " |",
        "|---|---|---|" + "---:|" * len(snrs),
    ]
    for signal, indicator in pairs:
        cells = []
        direction = ""
        for snr in snrs:
            row = cell.get((snr, signal, indicator))
            if row is None:
                cells.append("")
                continue
            direction = row["direction"]
            first = row["first_level_percent"]
            cells.append("-" if first is None else f"{first:.2f}")
        lines.append(
            f"| {SIGNAL_NAMES.get(signal, signal)} | {indicator} | {direction} | "
            + " | ".join(cells)
            + " |"
        )
    lines.append("")
    for snr in snrs:
        found = [r for r in rows if r["snr_db"] == snr and r["detected"]]
        if not found:
            lines.append(f"- {_snr_text(snr)}: no indicator detects the crack.")
            continue
        best = min(r["first_level_percent"] for r in found)
        who = ", ".join(
            f"{r['indicator']} ({SIGNAL_NAMES.get(r['signal'], r['signal'])})"
            for r in found
            if r["first_level_percent"] == best
        )
        lines.append(f"- {_snr_text(snr)}: earliest {best:.2f} % by {who}.")
    path.write_text("\n".join(lines) + "\n")
