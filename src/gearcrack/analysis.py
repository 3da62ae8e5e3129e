"""Fault indicators of the simulated signals on xarray Datasets (thesis chapter 5).

This module applies the pure functions of :mod:`gearcrack.residuals` and
:mod:`gearcrack.indicators` to the ``signals.nc`` stage (dims ``crack_level``, ``time``) and
builds the datasets of stage 4:

* :func:`residual_signals` -- Method 1 residual (section 5.2.1), its thesis variant, the
  difference signal (section 2.2.2) and the Method 2 residual (section 5.2.2);
* :func:`time_domain_indicators` -- the indicators of sections 2.2.1, 2.2.2 and 5.1-5.2 on the
  original signal and the two residuals, as values and as percent change from a reference;
* :func:`frequency_domain_indicators` -- spectral kurtosis (eq 5.6) and the frequency-domain
  FGP with its baseline statistics (section 5.3);
* :func:`detection_table` -- the earliest crack level from which each indicator stays beyond a
  threshold (our Table 5.1), with :func:`write_detection_csv` and
  :func:`write_detection_markdown`.

Crack-level sets.  The study's levels (percent of the full crack ``2 q1_max``) are the healthy
gear, the regular grid of 0.1 mm steps (1.28 %, 2.56 %, ...) and extra levels 0.1 %...0.9 % that
section 5.3 adds only to form the frequency-domain baseline.  With the settings'
``baseline_levels_percent`` (healthy + 0.1 %...0.9 % by default):

* *baseline* levels form the section 5.3 baseline (Figures 5.9-5.11);
* *trend* levels are the healthy gear and every level outside the baseline -- the 1 %...80 %
  grid of Figures 5.1-5.7 and 5.12 and of the detection table (the baseline's cracked members
  are "considered to be working normally" and are not trend points);
* *spectral-kurtosis* levels are the trend levels with ``q2 == 0``: healthy + q1 = 0.1...3.9 mm,
  the 40 datasets of Figure 5.8.

Every level gets its indicator values (the datasets keep the full ``crack_level`` dimension);
boolean coordinates ``baseline_member``, ``trend_level`` and ``spectral_kurtosis_member`` mark
the sets.

Settings (:class:`gearcrack.settings.AnalysisSettings`, the ``analysis`` block of a study; the
schema's defaults reproduce the thesis except where noted):

``signal_variable``
    The analysed variable of ``signals`` (``"y1"``, pinion vertical displacement, chapter 5).
``n_mesh_harmonics``, ``n_shaft_harmonics``
    Highest removed orders of fm and f1 in Method 1 and the difference signal (8 and 10).
``method1_variant``
    ``"two_sided"`` (default; exact real residual) or ``"thesis"`` (only positive-frequency
    bins zeroed and the imaginary part dropped, which leaves half of each removed component;
    see :func:`gearcrack.residuals.residual_method1`).
``remove_mean``
    Also zero the DC bin in Method 1 and the difference signal (False, as the thesis).
``baseline_levels_percent``
    Levels of the section 5.3 baseline ([0, 0.1, ..., 0.9]).
``threshold_sigma``
    ``k`` of the one-sided ``r_bar + k sigma0`` threshold of FGP, FGP1 and frequency FGP (3).
``std_ddof``
    Delta degrees of freedom of sigma0 (1, MATLAB's ``std``), time and frequency domain.
``detection``
    Thresholds of :func:`detection_table`: ``change_percent`` (|change from reference| of the
    change-type indicators, 10), ``fgp_percent`` (time-domain FGP and FGP1 value, 1) and
    ``frequency_fgp_percent`` (frequency-domain FGP value, 1).  A one-sided 3 sigma test
    flags 0.135 % of Gaussian points, so 1 % is about seven times the Gaussian rate (five of
    the 500 frequency bins).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from gearcrack import indicators as ind
from gearcrack import io
from gearcrack import residuals as res
from gearcrack.settings import AnalysisSettings

__all__ = [
    "CHANGE_INDICATORS",
    "INDICATORS",
    "PERCENT_INDICATORS",
    "SIGNALS",
    "crack_level_sets",
    "detection_table",
    "frequency_domain_indicators",
    "indicator_dataset",
    "level_nearest",
    "residual_signals",
    "time_domain_indicators",
    "write_detection_csv",
    "write_detection_markdown",
]

SIGNALS = ("original", "residual_method1", "residual_method2")
"""Labels of the ``signal`` dimension."""

INDICATORS = (
    "rms",
    "kurtosis",
    "s_r",
    "s_alpha",
    "fgp",
    "fgp1",
    "peak",
    "crest_factor",
    "fm4",
    "na4",
    "m6a",
    "m8a",
)
"""Labels of the ``indicator`` dimension."""

PERCENT_INDICATORS = ("fgp", "fgp1")
"""Indicators that are percentages already: their "change" is their value (Figure 5.1)."""

CHANGE_INDICATORS = tuple(i for i in INDICATORS if i not in PERCENT_INDICATORS)
"""Indicators reported as percent change from the reference level."""

_UNITS = {
    "rms": "m",
    "peak": "m",
    "fgp": "percent",
    "fgp1": "percent",
}
_LONG_NAMES = {
    "rms": "RMS about the mean (eqs 2.2, 5.1)",
    "kurtosis": "kurtosis (eqs 2.4, 5.2)",
    "s_r": "S_r (eq 5.3)",
    "s_alpha": "S_alpha (eq 5.4)",
    "fgp": "fault growth parameter FGP (eq 2.5)",
    "fgp1": "weighted fault growth parameter FGP1 (eq 2.6)",
    "peak": "peak level (eq 2.1)",
    "crest_factor": "crest factor of the centred signal (eq 2.3)",
    "fm4": "FM4 of the difference signal (eq 2.12)",
    "na4": "NA4 of the residual (Zakrajsek 1993)",
    "m6a": "M6A of the difference signal (Zakrajsek 1993)",
    "m8a": "M8A of the difference signal (Zakrajsek 1993)",
}
_SIGNAL_NAMES = {
    "original": "original signal",
    "residual_method1": "Method 1 residual",
    "residual_method2": "Method 2 residual",
    "frequency_domain": "original signal, frequency domain",
}
# Indicators defined on a derived signal (section 2.2.2): FM4, M6A and M8A on the difference
# signal of the original record, NA4 on a residual.  Elsewhere they are NaN.
_APPLICABLE = {
    "fm4": ("original",),
    "m6a": ("original",),
    "m8a": ("original",),
    "na4": ("residual_method1", "residual_method2"),
}
# A requested baseline level matches a crack level within this many percent (crack ids differ
# by at least 0.1 um = 0.00128 % of the thesis's 7.81 mm full crack).
_LEVEL_TOLERANCE = 5e-4
# Detection measures are compared with their thresholds after rounding to this many decimals.
_ROUND_DECIMALS = 9


# --- settings and level sets ------------------------------------------------------------------
def level_nearest(crack_level: Sequence[float] | np.ndarray, percent: float) -> int:
    """Index of the crack level nearest to ``percent``.

    Parameters
    ----------
    crack_level
        Crack levels [percent].
    percent
        Requested level [percent].

    Returns
    -------
    int
        Position of the nearest level.
    """
    levels = np.asarray(crack_level, dtype=np.float64)
    return int(np.argmin(np.abs(levels - percent)))


def crack_level_sets(signals: xr.Dataset, settings: AnalysisSettings) -> xr.Dataset:
    """Boolean coordinates marking the baseline, trend and spectral-kurtosis levels.

    Parameters
    ----------
    signals
        Dataset with a ``crack_level`` coordinate [percent] (first level healthy, 0) and a ``q2``
        coordinate [m] on it.
    settings
        Analysis settings (``baseline_levels_percent``).

    Returns
    -------
    xarray.Dataset
        Coordinates ``baseline_member``, ``trend_level`` and ``spectral_kurtosis_member`` on
        ``crack_level`` (see the module docstring).

    Raises
    ------
    ValueError
        If the levels are not increasing from a healthy 0 %, or a baseline level is missing.
    """
    cfg = settings
    levels = signals["crack_level"].to_numpy().astype(np.float64)
    if levels.size < 2 or levels[0] != 0 or np.any(np.diff(levels) <= 0):
        raise ValueError("crack_level must increase from the healthy level 0 %")
    baseline = np.zeros(levels.size, dtype=bool)
    for percent in cfg.baseline_levels_percent:
        i = level_nearest(levels, percent)
        if abs(levels[i] - percent) > _LEVEL_TOLERANCE:
            raise ValueError(
                f"baseline level {percent} % is not a crack level of the study (nearest "
                f"{levels[i]:.4f} %); add it to crack.extra_levels_percent"
            )
        baseline[i] = True
    if baseline.sum() < cfg.std_ddof + 1:
        raise ValueError(f"the baseline needs more than std_ddof = {cfg.std_ddof} levels")
    healthy = levels == 0
    trend = healthy | ~baseline
    if "q2" not in signals.coords:
        raise ValueError("signals needs a q2 coordinate on crack_level")
    sk = trend & (signals["q2"].to_numpy() == 0)
    dim = "crack_level"
    return xr.Dataset(
        coords={
            "baseline_member": (
                dim,
                baseline,
                {"long_name": "member of the frequency-domain baseline (section 5.3)"},
            ),
            "trend_level": (
                dim,
                trend,
                {"long_name": "healthy or regular crack level (Figures 5.1-5.7, 5.12)"},
            ),
            "spectral_kurtosis_member": (
                dim,
                sk,
                {"long_name": "dataset of the spectral kurtosis of Figure 5.8 (q2 = 0)"},
            ),
        }
    )


def _level_coords(signals: xr.Dataset) -> dict[str, xr.DataArray]:
    """The coordinates on ``crack_level`` of ``signals`` (crack_level, crack_id, q1, ...)."""
    return {name: coord for name, coord in signals.coords.items() if coord.dims == ("crack_level",)}


def _signal(signals: xr.Dataset, cfg: AnalysisSettings) -> xr.DataArray:
    name = cfg.signal_variable
    if name not in signals:
        raise ValueError(f"signals has no variable {name!r}")
    return signals[name].transpose("crack_level", "time")


def _frequencies(signals: xr.Dataset) -> tuple[float, float, float]:
    attrs = signals.attrs
    try:
        return (
            float(attrs["sample_rate"]),
            float(attrs["mesh_frequency"]),
            float(attrs["shaft_frequency"]),
        )
    except KeyError as err:
        raise ValueError(f"signals needs the attribute {err.args[0]!r}") from None


def _reference_index(sets: xr.Dataset) -> int:
    """Index of the Method 2 reference: the first cracked trend level (NOTES item 17)."""
    trend = sets["trend_level"].to_numpy()
    cracked = np.flatnonzero(trend)[1:]
    if cracked.size == 0:
        raise ValueError("no cracked trend level to serve as the Method 2 reference")
    return int(cracked[0])


# --- residual signals (section 5.2) -----------------------------------------------------------
def residual_signals(signals: xr.Dataset, settings: AnalysisSettings) -> xr.Dataset:
    """Residual and difference signals of every crack level (sections 2.2.2 and 5.2).

    Parameters
    ----------
    signals
        The ``signals.nc`` stage: ``settings["signal_variable"]`` on (crack_level, time), the
        healthy level first, attributes ``sample_rate``, ``mesh_frequency`` and
        ``shaft_frequency`` [Hz].
    settings
        Analysis settings.

    Returns
    -------
    xarray.Dataset
        ``residual_method1`` (``method1_variant``), ``residual_method1_thesis`` (always the
        thesis variant, for Figure 5.2), ``difference_signal`` and ``residual_method2`` =
        signal minus the healthy signal at equal times (the simulations start at the same shaft
        angle), all [m] on (crack_level, time), with the level-set coordinates of
        :func:`crack_level_sets`.  Attributes list the removed frequencies.
    """
    cfg = settings
    x = _signal(signals, cfg)
    fs, fm, f1 = _frequencies(signals)
    data = x.to_numpy()
    n = data.shape[-1]
    nm, ns = cfg.n_mesh_harmonics, cfg.n_shaft_harmonics
    common = {"fs": fs, "mesh_frequency": fm, "shaft_frequency": f1}
    m1 = res.residual_method1(
        data,
        **common,
        n_mesh_harmonics=nm,
        n_shaft_harmonics=ns,
        variant=cfg.method1_variant,
        remove_mean=cfg.remove_mean,
    )
    m1_thesis = res.residual_method1(
        data,
        **common,
        n_mesh_harmonics=nm,
        n_shaft_harmonics=ns,
        variant="thesis",
        remove_mean=cfg.remove_mean,
    )
    diff = res.difference_signal(
        data, **common, n_mesh_harmonics=nm, n_shaft_harmonics=ns, remove_mean=cfg.remove_mean
    )
    if signals["crack_level"].to_numpy()[0] != 0:
        raise ValueError("the first crack level must be the healthy gear (0 %)")
    m2 = res.residual_method2(data, data[0])
    mesh_bins = res.harmonic_bins(n, fs, fm, nm)
    shaft_bins = res.harmonic_bins(n, fs, f1, ns)
    sideband_bins = res.harmonic_bins(n, fs, fm, nm, sideband_spacing=f1, n_sidebands=1)
    bin_hz = fs / n
    dims = ("crack_level", "time")
    coords = {**_level_coords(signals), "time": signals["time"]}
    units = x.attrs.get("units", "m")
    name = x.attrs.get("long_name", cfg.signal_variable)
    variant = cfg.method1_variant
    variant_text = {
        "two_sided": "two-sided removal, exactly real",
        "thesis": "thesis variant: positive-frequency bins zeroed, real part kept",
    }
    out = xr.Dataset(
        {
            "residual_method1": (
                dims,
                m1,
                {
                    "units": units,
                    "long_name": f"Method 1 residual of {name} ({variant_text[variant]})",
                    "variant": cfg.method1_variant,
                },
            ),
            "residual_method1_thesis": (
                dims,
                m1_thesis,
                {
                    "units": units,
                    "long_name": f"Method 1 residual of {name} ({variant_text['thesis']})",
                    "comment": "equals (signal + two-sided residual) / 2 without remove_mean: "
                    "half of every removed component survives",
                    "variant": "thesis",
                },
            ),
            "difference_signal": (
                dims,
                diff,
                {
                    "units": units,
                    "long_name": f"difference signal of {name} (residual without first-order "
                    "sidebands, section 2.2.2)",
                },
            ),
            "residual_method2": (
                dims,
                m2,
                {
                    "units": units,
                    "long_name": f"Method 2 residual of {name} (cracked minus healthy, "
                    "section 5.2.2)",
                    "comment": "identically zero for the healthy gear (NOTES item 17)",
                },
            ),
        },
        coords=coords,
    )
    out = out.assign_coords(crack_level_sets(signals, cfg).coords)
    out.attrs.update(
        {
            "title": "residual and difference signals (thesis section 5.2)",
            "signal_variable": cfg.signal_variable,
            "sample_rate": fs,
            "mesh_frequency": fm,
            "shaft_frequency": f1,
            "n_mesh_harmonics": nm,
            "n_shaft_harmonics": ns,
            "method1_variant": cfg.method1_variant,
            "remove_mean": int(cfg.remove_mean),
            "method1_removed_frequencies_hz": (np.union1d(mesh_bins, shaft_bins) * bin_hz).tolist(),
            "mesh_harmonic_frequencies_hz": (mesh_bins * bin_hz).tolist(),
            "shaft_harmonic_frequencies_hz": (shaft_bins * bin_hz).tolist(),
            "difference_removed_frequencies_hz": (
                np.union1d(sideband_bins, shaft_bins) * bin_hz
            ).tolist(),
        }
    )
    return out


# --- time-domain indicators (sections 2.2.1-2.2.2, 5.1-5.2) --------------------------------------
def _std(x: np.ndarray, ddof: int) -> float:
    return float(np.std(x, ddof=ddof))


def time_domain_indicators(
    signals: xr.Dataset, residuals: xr.Dataset, settings: AnalysisSettings
) -> xr.Dataset:
    """Time-domain indicators of the original signal and both residuals, every crack level.

    Parameters
    ----------
    signals
        The ``signals.nc`` stage.
    residuals
        :func:`residual_signals` of ``signals``.
    settings
        Analysis settings.

    Returns
    -------
    xarray.Dataset
        ``indicator_value`` and ``indicator_change`` on (signal, indicator, crack_level), the
        baseline spread ``sigma0`` [m] on (signal,) and the coordinate ``reference_level``
        [percent] on (signal,).

    Notes
    -----
    Rows (``signal``): the original signal (eqs 5.1-5.4 applied to ``y1``, section 5.1), the
    Method 1 residual (section 5.2.1) and the Method 2 residual (section 5.2.2).

    * RMS, kurtosis, S_r, S_alpha, peak and crest factor are computed on the row's signal.
    * FGP and FGP1 (eqs 2.5-2.6) take ``r_bar`` from the current record and ``sigma0`` from the
      reference record of the same kind (NOTES item 10), ``k = threshold_sigma``.
    * FM4, M6A and M8A are defined on the difference signal, which is derived from the original
      record (section 2.2.2), and are reported in the ``original`` row only; NA4 is defined on a
      residual and is reported in the two residual rows, computed over all crack levels in
      increasing order as the run sequence.  Where not applicable the value is NaN.
    * Reference: the healthy level (0 %) for the original signal and Method 1.  The Method 2
      residual of the healthy gear is identically zero, so its normalized indicators are
      undefined and its sigma0 is 0 (NOTES item 17); the Method 2 row takes the first cracked
      trend level (1.28 % in the thesis study, q1 = 0.1 mm) as its reference instead, both for
      sigma0 and for the change.  The Method 2 healthy values of the normalized indicators are
      NaN; its healthy FGP and FGP1 are 0.
    * ``indicator_change`` is ``100 (value - reference) / reference`` (Figure 5.1) for every
      indicator except FGP and FGP1, which are percentages already: their change is their value.
    """
    cfg = settings
    sets = crack_level_sets(signals, cfg)
    ref_m2 = _reference_index(sets)
    k = float(cfg.threshold_sigma)
    ddof = int(cfg.std_ddof)
    records = {
        "original": _signal(signals, cfg).to_numpy(),
        "residual_method1": residuals["residual_method1"].transpose("crack_level", "time"),
        "residual_method2": residuals["residual_method2"].transpose("crack_level", "time"),
    }
    records = {key: np.asarray(val, dtype=np.float64) for key, val in records.items()}
    difference = residuals["difference_signal"].transpose("crack_level", "time").to_numpy()
    ref_index = {"original": 0, "residual_method1": 0, "residual_method2": ref_m2}
    n_levels = records["original"].shape[0]
    value = np.full((len(SIGNALS), len(INDICATORS), n_levels), np.nan)
    change = np.full_like(value, np.nan)
    sigma0 = np.full(len(SIGNALS), np.nan)
    for s, name in enumerate(SIGNALS):
        x = records[name]
        s0 = _std(x[ref_index[name]], ddof)
        sigma0[s] = s0
        row = {
            "rms": ind.rms(x),
            "kurtosis": ind.kurtosis(x),
            "s_r": ind.s_r(x),
            "s_alpha": ind.s_alpha(x),
            "fgp": ind.fgp(x, s0, k=k),
            "fgp1": ind.fgp1(x, s0, k=k),
            "peak": ind.peak(x),
            "crest_factor": ind.crest_factor(x),
        }
        if name in _APPLICABLE["fm4"]:
            row.update(fm4=ind.fm4(difference), m6a=ind.m6a(difference), m8a=ind.m8a(difference))
        if name in _APPLICABLE["na4"]:
            row["na4"] = ind.na4(x)
        for i, indicator in enumerate(INDICATORS):
            if indicator not in row:
                continue
            v = row[indicator]
            value[s, i] = v
            if indicator in PERCENT_INDICATORS:
                change[s, i] = v
            else:
                change[s, i] = ind.change_from_healthy(v, v[ref_index[name]])
    level_coords = {**_level_coords(signals), **sets.coords}
    reference_level = signals["crack_level"].to_numpy()[[ref_index[n] for n in SIGNALS]]
    coords = {
        "signal": ("signal", list(SIGNALS), {"long_name": "analysed signal"}),
        "indicator": ("indicator", list(INDICATORS), {"long_name": "condition indicator"}),
        "indicator_units": (
            "indicator",
            [_UNITS.get(i, "1") for i in INDICATORS],
            {"long_name": "units of indicator_value per indicator"},
        ),
        "indicator_long_name": (
            "indicator",
            [_LONG_NAMES[i] for i in INDICATORS],
            {"long_name": "description of the indicator"},
        ),
        "reference_level": (
            "signal",
            reference_level,
            {
                "units": "percent",
                "long_name": "crack level of the reference record (sigma0 and change)",
            },
        ),
        **level_coords,
    }
    dims = ("signal", "indicator", "crack_level")
    not_applicable = (
        "fm4, m6a, m8a: original row only (difference signal of the original record); "
        "na4: residual rows only (NA4 of that residual, all crack levels as the run sequence); "
        "NaN elsewhere"
    )
    reference_text = (
        "reference record: the healthy level for original and residual_method1; the first "
        "cracked trend level for residual_method2, whose healthy residual is identically zero "
        "(NOTES item 17); see coordinate reference_level"
    )
    return xr.Dataset(
        {
            "indicator_value": (
                dims,
                value,
                {
                    "units": "various (see coordinate indicator_units)",
                    "long_name": "time-domain condition indicator",
                    "not_applicable": not_applicable,
                    "fgp_threshold": f"one-sided r_bar + {k:g} sigma0, r_bar of the current "
                    "record, sigma0 of the reference record (NOTES item 10)",
                    "reference": reference_text,
                },
            ),
            "indicator_change": (
                dims,
                change,
                {
                    "units": "percent",
                    "long_name": "indicator change from the reference record, "
                    "100 (value - reference) / reference (Figure 5.1); FGP and FGP1: value",
                    "reference": reference_text,
                    "not_applicable": not_applicable,
                },
            ),
            "sigma0": (
                ("signal",),
                sigma0,
                {
                    "units": residuals["residual_method1"].attrs.get("units", "m"),
                    "long_name": f"baseline standard deviation of FGP/FGP1 (ddof = {ddof}) "
                    "of the reference record",
                },
            ),
        },
        coords=coords,
    )


# --- frequency domain (section 5.3) ------------------------------------------------------------
def frequency_domain_indicators(signals: xr.Dataset, settings: AnalysisSettings) -> xr.Dataset:
    """Spectra, spectral kurtosis and the frequency-domain FGP (thesis section 5.3).

    Parameters
    ----------
    signals
        The ``signals.nc`` stage.
    settings
        Analysis settings.

    Returns
    -------
    xarray.Dataset
        ``spectrum_magnitude`` [m] (crack_level, frequency), the one-sided raw FFT magnitude of
        eq 2.8 (``N/2`` bins from 0 Hz, DC kept, unnormalized, as the thesis's 500 components);
        ``spectral_kurtosis`` and ``baseline_spectral_kurtosis`` [1] (frequency), eq 5.6 over
        the spectral-kurtosis levels (Figure 5.8) and over the baseline (Figure 5.10);
        ``baseline_mean`` and ``baseline_std`` [m] (frequency), Figure 5.11; ``frequency_fgp``
        [percent] (crack_level), Figure 5.12.
    """
    cfg = settings
    sets = crack_level_sets(signals, cfg)
    x = _signal(signals, cfg)
    fs, _, _ = _frequencies(signals)
    mag = ind.fft_magnitude(x.to_numpy())
    n = x.sizes["time"]
    freq = np.fft.rfftfreq(n, 1 / fs)[: mag.shape[-1]]
    baseline = sets["baseline_member"].to_numpy()
    sk_members = sets["spectral_kurtosis_member"].to_numpy()
    k = float(cfg.threshold_sigma)
    mean, std = ind.baseline_statistics(mag[baseline], ddof=int(cfg.std_ddof))
    ffgp = ind.frequency_domain_fgp(mag, mean, std, k=k)
    units = x.attrs.get("units", "m")
    fdim = ("frequency",)
    coords = {
        "frequency": ("frequency", freq, {"units": "Hz", "long_name": "frequency"}),
        **_level_coords(signals),
        **sets.coords,
    }
    return xr.Dataset(
        {
            "spectrum_magnitude": (
                ("crack_level", "frequency"),
                mag,
                {
                    "units": units,
                    "long_name": f"FFT magnitude |X(k)| of {cfg.signal_variable} "
                    "(eq 2.8, unnormalized, DC kept)",
                },
            ),
            "spectral_kurtosis": (
                fdim,
                ind.spectral_kurtosis(mag[sk_members]),
                {
                    "units": "1",
                    "long_name": f"spectral kurtosis (eq 5.6) of the {int(sk_members.sum())} "
                    "datasets q1 = 0 ... q1_max, q2 = 0 (Figure 5.8)",
                    "n_datasets": int(sk_members.sum()),
                    "comment": "raw moments of FFT magnitudes across datasets: 2 for complex "
                    "Gaussian spectra, 1 for identical magnitudes (NOTES item 11)",
                },
            ),
            "baseline_spectral_kurtosis": (
                fdim,
                ind.spectral_kurtosis(mag[baseline]),
                {
                    "units": "1",
                    "long_name": "spectral kurtosis (eq 5.6) of the baseline (Figure 5.10)",
                    "n_datasets": int(baseline.sum()),
                },
            ),
            "baseline_mean": (
                fdim,
                mean,
                {"units": units, "long_name": "baseline mean r_bar per bin (Figure 5.11)"},
            ),
            "baseline_std": (
                fdim,
                std,
                {
                    "units": units,
                    "long_name": "baseline standard deviation sigma_0 per bin (Figure 5.11)",
                    "ddof": int(cfg.std_ddof),
                },
            ),
            "frequency_fgp": (
                ("crack_level",),
                ffgp,
                {
                    "units": "percent",
                    "long_name": f"frequency-domain FGP: bins above r_bar + {k:g} sigma_0 "
                    "(section 5.3, Figure 5.12)",
                },
            ),
        },
        coords=coords,
    )


def indicator_dataset(
    signals: xr.Dataset, residuals: xr.Dataset, settings: AnalysisSettings
) -> xr.Dataset:
    """The ``indicators.nc`` stage: time- and frequency-domain indicators merged.

    Parameters
    ----------
    signals
        The ``signals.nc`` stage.
    residuals
        :func:`residual_signals` of ``signals``.
    settings
        Analysis settings.

    Returns
    -------
    xarray.Dataset
        :func:`time_domain_indicators` and :func:`frequency_domain_indicators` merged, with
        the settings recorded in the attributes.
    """
    cfg = settings
    out = xr.merge(
        [
            time_domain_indicators(signals, residuals, cfg),
            frequency_domain_indicators(signals, cfg),
        ],
        compat="no_conflicts",
        join="exact",
        combine_attrs="no_conflicts",
    )
    fs, fm, f1 = _frequencies(signals)
    det = cfg.detection
    out.attrs.update(
        {
            "title": "condition indicators (thesis chapter 5)",
            "signal_variable": cfg.signal_variable,
            "sample_rate": fs,
            "mesh_frequency": fm,
            "shaft_frequency": f1,
            "n_mesh_harmonics": cfg.n_mesh_harmonics,
            "n_shaft_harmonics": cfg.n_shaft_harmonics,
            "method1_variant": cfg.method1_variant,
            "remove_mean": int(cfg.remove_mean),
            "baseline_levels_percent": [float(p) for p in cfg.baseline_levels_percent],
            "threshold_sigma": float(cfg.threshold_sigma),
            "std_ddof": int(cfg.std_ddof),
            "detection_change_percent": float(det.change_percent),
            "detection_fgp_percent": float(det.fgp_percent),
            "detection_frequency_fgp_percent": float(det.frequency_fgp_percent),
        }
    )
    return out


# --- earliest detection (our Table 5.1) ----------------------------------------------------------
def _first_sustained(beyond: np.ndarray) -> int | None:
    """Index of the first entry from which ``beyond`` holds to the end, else None."""
    if beyond.size == 0 or not beyond[-1]:
        return None
    failing = np.flatnonzero(~beyond)
    return 0 if failing.size == 0 else int(failing[-1] + 1)


def detection_table(indicators: xr.Dataset, settings: AnalysisSettings) -> list[dict[str, Any]]:
    """Earliest crack level from which each indicator stays beyond its threshold.

    For each signal and indicator the criterion is evaluated at the cracked trend levels (the
    1 %...80 % grid; the healthy level and the baseline's cracked members are excluded); the
    detection level is the lowest level L such that the criterion holds at L and at every
    higher level ("stays beyond"): a level that crosses the threshold and a later one that dips
    back below it leave only the levels after the dip.  Criteria:

    * change-type indicators: ``|indicator_change| > change_percent`` (change from the
      reference record, :func:`time_domain_indicators`);
    * FGP and FGP1: rise above the reference record's value,
      ``value - value(reference) > fgp_percent`` percentage points.  A rise rather than the
      value itself, because a non-Gaussian reference already has outliers (the Method 1
      residual of the healthy thesis gear has FGP1 = 2 %), which would make a fixed level
      meaningless; for a reference with FGP = 0 (the original healthy signal) they agree;
    * frequency-domain FGP: ``frequency_fgp - frequency_fgp(healthy) > frequency_fgp_percent``
      (the healthy value is 0 by construction, see
      :func:`gearcrack.indicators.baseline_statistics`).

    Measures are rounded to 1e-9 % before the comparison, so that a difference of counts such
    as 3.2 % - 2.2 % is not taken for more than 1 % by round-off.  A NaN value never satisfies
    a criterion; indicators that are not applicable to a signal (all NaN) get no row.

    Parameters
    ----------
    indicators
        The ``indicators.nc`` stage (:func:`indicator_dataset`).
    settings
        Analysis settings (``detection``).

    Returns
    -------
    list of dict
        One row per (signal, indicator): ``signal``, ``indicator``, ``criterion`` (text),
        ``threshold_percent``, ``reference_level_percent``, ``detected`` (bool),
        ``first_level_percent`` (float or None), ``crack_id`` (str or None) and
        ``measure_at_first_level_percent`` (the compared quantity there: change or rise).
    """
    cfg = settings
    det = cfg.detection
    levels_all = indicators["crack_level"].to_numpy()
    trend = indicators["trend_level"].to_numpy() & (levels_all > 0)
    levels = levels_all[trend]
    ids = (
        indicators["crack_id"].to_numpy()[trend].astype(str).tolist()
        if "crack_id" in indicators.coords
        else [None] * levels.size
    )
    series: list[tuple[str, str, np.ndarray, str, float, float]] = []
    for signal in indicators["signal"].to_numpy().tolist():
        ref = float(indicators["reference_level"].sel(signal=signal))
        i_ref = level_nearest(levels_all, ref)
        for indicator in indicators["indicator"].to_numpy().tolist():
            change = indicators["indicator_change"].sel(signal=signal, indicator=indicator)
            change = change.to_numpy()
            if np.all(np.isnan(change[trend])):
                continue
            if indicator in PERCENT_INDICATORS:
                thr = float(det.fgp_percent)
                measure = change - change[i_ref]
                criterion = f"value - reference value > {thr:g} percentage points"
            else:
                thr = float(det.change_percent)
                measure = np.abs(change)
                criterion = f"|change| > {thr:g} %"
            series.append((signal, indicator, measure[trend], criterion, thr, ref))
    if "frequency_fgp" in indicators:
        thr = float(det.frequency_fgp_percent)
        values = indicators["frequency_fgp"].to_numpy()
        series.append(
            (
                "frequency_domain",
                "fgp",
                (values - values[0])[trend],
                f"value - healthy value > {thr:g} percentage points",
                thr,
                float(levels_all[0]),
            )
        )
    rows = []
    for signal, indicator, measure, criterion, thr, ref in series:
        with np.errstate(invalid="ignore"):
            # Rounded so that e.g. 3.2 - 2.2 (counts of 1/1000) does not pass 1 by round-off.
            beyond = np.round(measure, _ROUND_DECIMALS) > thr
        first = _first_sustained(beyond)
        rows.append(
            {
                "signal": signal,
                "indicator": indicator,
                "criterion": criterion,
                "threshold_percent": thr,
                "reference_level_percent": ref,
                "detected": first is not None,
                "first_level_percent": None if first is None else float(levels[first]),
                "crack_id": None if first is None else ids[first],
                "measure_at_first_level_percent": None if first is None else float(measure[first]),
            }
        )
    return rows


_CSV_FIELDS = (
    "signal",
    "indicator",
    "criterion",
    "threshold_percent",
    "reference_level_percent",
    "detected",
    "first_level_percent",
    "crack_id",
    "measure_at_first_level_percent",
)


def write_detection_csv(rows: Sequence[Mapping[str, Any]], path: str | Path) -> None:
    """Write :func:`detection_table` rows as CSV (empty cells where not detected).

    Parameters
    ----------
    rows
        Rows of :func:`detection_table`.
    path
        Output file.
    """
    io.write_rows_csv(rows, path, _CSV_FIELDS)


def write_detection_markdown(
    rows: Sequence[Mapping[str, Any]], path: str | Path, *, title: str | None = None
) -> None:
    """Write :func:`detection_table` rows as a Markdown table grouped by signal.

    Parameters
    ----------
    rows
        Rows of :func:`detection_table`.
    path
        Output file.
    title
        Heading line; a default describing the table if None.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    lines = [
        f"# {title or 'Earliest detection level of each indicator (cf. thesis Table 5.1)'}",
        "",
        "Detection level: the lowest cracked trend level from which the criterion holds at "
        "every higher level (a level that dips back does not count). Change: "
        "100 (value - reference) / reference of the reference record's value; FGP, FGP1 and "
        "frequency FGP: rise of the value (percent) above the reference record's value, in "
        "percentage points. Measure: the compared quantity at the detection level.",
        "",
        "| signal | indicator | criterion | reference [%] | detected from [%] | crack id "
        "| measure there [%] |",
        "|---|---|---|---:|---:|---|---:|",
    ]
    for row in rows:
        first = row["first_level_percent"]
        at = row["measure_at_first_level_percent"]
        lines.append(
            "| {signal} | {indicator} | {criterion} | {ref:.2f} | {first} | {cid} | {at} |".format(
                ref=row["reference_level_percent"],
                signal=_SIGNAL_NAMES.get(row["signal"], row["signal"]),
                indicator=row["indicator"],
                criterion=row["criterion"].replace("|", "\\|"),
                first="not detected" if first is None else f"{first:.2f}",
                cid="" if row["crack_id"] is None else row["crack_id"],
                at="" if at is None else f"{at:.3g}",
            )
        )
    path.write_text("\n".join(lines) + "\n")
