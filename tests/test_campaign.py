"""Tests of gearcrack.signals.campaign: indicators of noisy monitoring campaigns."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from gearcrack.signals import analysis, detection, order_residuals, spectral, tsa
from gearcrack.signals import indicators as ind
from gearcrack.signals import residuals as res
from gearcrack.signals.campaign import (
    NOISY_INDICATORS,
    NOISY_SIGNALS,
    PROFILE_SIGNALS,
    Campaign,
    NoisyIndicators,
    noisy_indicators,
)
from gearcrack.signals.noise import Stream, add_noise, noise_rng
from gearcrack.signals.tooth_profile import tooth_energy_profile
from gearcrack.study import settings

FS, F1, FM, N = 10000.0, 30.0, 570.0, 1000  # the thesis record: 3 revolutions
T = np.arange(N) / FS
THETA = 2 * np.pi * F1 * T
# Healthy + the thesis's microcrack baseline 0.1 ... 0.9 %, then four crack levels.
LEVELS = np.array([0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.28, 2.56, 3.84, 5.12])
FAULT_ANGLE = 2.0


def gear_signals(levels: np.ndarray = LEVELS, fault_gain: float = 0.02) -> np.ndarray:
    """Synthetic pinion signals, all synchronous with the pinion.

    A static mean, 8 mesh harmonics, a weak order-23 irregularity (so the healthy Method 1
    residual is not zero) and a once-per-revolution pulse at ``FAULT_ANGLE`` that grows with
    the crack level.
    """
    rng = np.random.default_rng(2024)
    mesh = sum(
        rng.uniform(0.3, 1.0) * np.cos(19 * k * THETA + rng.uniform(0, 2 * np.pi))
        for k in range(1, 9)
    )
    healthy = 5.0 + mesh + 0.02 * np.cos(23 * THETA + 0.4)
    d = np.angle(np.exp(1j * (THETA - FAULT_ANGLE)))
    pulse = np.exp(-0.5 * (d / 0.04) ** 2)
    return healthy + fault_gain * levels[:, None] * pulse


COMMON = {
    "fs": FS,
    "mesh_frequency": FM,
    "shaft_frequency": F1,
    "n_mesh_harmonics": 8,
    "n_shaft_harmonics": 10,
}


# --- noisy indicators ------------------------------------------------------------------------
def clean_dataset(x: np.ndarray) -> xr.Dataset:
    return xr.Dataset(
        {"y1": (("crack_level", "time"), x, {"units": "m"})},
        coords={"crack_level": LEVELS, "q2": ("crack_level", np.zeros(LEVELS.size)), "time": T},
        attrs={"sample_rate": FS, "mesh_frequency": FM, "shaft_frequency": F1},
    )


DESIGN = {
    "n_mesh_harmonics": 8,
    "n_shaft_harmonics": 10,
    "remove_mean": False,
    "shaft_frequency": F1,
    "method1_variant": "two_sided",
    "threshold_sigma": 3.0,
    "std_ddof": 1,
    "tsa_method": "fourier",
    "samples_per_revolution": 334,  # ceil(fs / f1): no loss of angular resolution
    "method2_reference": "record",
    "reference_records": 1,
    "noise_model": "white",
    "band_hz": None,
    "healthy_index": 0,
    "sigma0_index": {},
    "baseline_indices": tuple(range(10)),
}


def design(**changes) -> Campaign:
    """The test campaign: the thesis record, the chapter-5 settings, healthy sigma0."""
    kw = DESIGN | changes
    harmonics = res.Harmonics(
        N,
        FS,
        FM,
        kw.pop("shaft_frequency"),
        kw.pop("n_mesh_harmonics"),
        kw.pop("n_shaft_harmonics"),
        kw.pop("remove_mean"),
    )
    sigma0 = dict.fromkeys(NOISY_SIGNALS, kw["healthy_index"]) | kw.pop("sigma0_index")
    return Campaign(harmonics=harmonics, sigma0_index=sigma0, **kw)


RUN = ("snr_db", "realizations", "seed", "level_keys", "chunk_size")


def run(x: np.ndarray, **kwargs) -> NoisyIndicators:
    args = {"snr_db": [np.inf], "realizations": 2, "seed": 3} | {
        k: v for k, v in kwargs.items() if k in RUN
    }
    campaign = design(**{k: v for k, v in kwargs.items() if k not in RUN})
    return noisy_indicators(x, campaign, **args)


def test_infinite_snr_equals_the_clean_pipeline_exactly():
    x = gear_signals()
    ds = clean_dataset(x)
    defaults = settings.section("analysis")
    td = analysis.time_domain_indicators(ds, analysis.residual_signals(ds, defaults), defaults)
    fd = analysis.frequency_domain_indicators(ds, defaults)
    m2_ref = int(
        np.flatnonzero(LEVELS == float(td["reference_level"].sel(signal="residual_method2")))[0]
    )
    out = run(x, sigma0_index={"residual_method2": m2_ref})
    assert out.values.shape[-2:] == (len(NOISY_INDICATORS), LEVELS.size)
    assert out.values.shape == (1, 2, len(NOISY_SIGNALS), len(NOISY_INDICATORS), LEVELS.size)
    for signal in analysis.SIGNALS:
        for indicator in analysis.INDICATORS:
            clean = td["indicator_value"].sel(signal=signal, indicator=indicator).to_numpy()
            for r in range(2):
                np.testing.assert_array_equal(out.get(signal, indicator)[0, r], clean)
    np.testing.assert_array_equal(out.get("original", "frequency_fgp")[0, 1], fd["frequency_fgp"])
    # The TSA rows are the TSA functions applied to the clean records.
    avg = tsa.time_synchronous_average(
        x, THETA, samples_per_revolution=334, method="fourier"
    ).average
    r = order_residuals.tsa_residual(avg, 8, 10, 19)
    d = order_residuals.tsa_difference(avg, 8, 10, 19)
    np.testing.assert_array_equal(out.get("tsa_residual", "kurtosis")[0, 0], ind.kurtosis(r))
    np.testing.assert_array_equal(out.get("tsa_residual", "na4")[0, 0], ind.na4(r))
    np.testing.assert_array_equal(out.get("tsa_difference", "fm4")[0, 0], ind.fm4(d))
    np.testing.assert_array_equal(out.get("tsa_difference", "rms")[0, 0], ind.rms(d))
    s0 = np.std(r[0], ddof=1)
    np.testing.assert_array_equal(out.get("tsa_residual", "fgp")[0, 0], ind.fgp(r, s0, k=3.0))
    # Not applicable -> NaN.
    assert np.all(np.isnan(out.get("residual_method1", "fm4")))
    assert np.all(np.isnan(out.get("original", "na4")))
    assert np.all(np.isnan(out.get("tsa_residual", "frequency_fgp")))


def test_clean_healthy_method2_fgp_is_nan_not_an_error():
    out = run(gear_signals())  # sigma0 from the healthy level: zero Method 2 residual
    assert np.all(out.sigma0[..., NOISY_SIGNALS.index("residual_method2")] == 0)
    assert np.all(np.isnan(out.get("residual_method2", "fgp")))
    assert np.all(np.isnan(out.get("residual_method2", "kurtosis")[..., 0]))


def test_levels_keep_their_noise_when_levels_are_removed():
    x = gear_signals()
    keep = [0, 3, 11, 13]
    full = run(
        x, snr_db=[20.0, 5.0], realizations=3, level_keys=LEVELS.tolist(), baseline_indices=None
    )
    part = run(
        x[keep],
        snr_db=[5.0],
        realizations=3,
        level_keys=LEVELS[keep].tolist(),
        baseline_indices=None,
    )
    for signal in NOISY_SIGNALS:
        for indicator in ("rms", "kurtosis", "peak", "fgp1"):
            np.testing.assert_array_equal(
                part.get(signal, indicator)[0], full.get(signal, indicator)[1][:, keep]
            )


def test_more_realizations_keep_the_first_and_chunking_does_not_matter():
    x = gear_signals()
    a = run(x, snr_db=[10.0], realizations=3, chunk_size=2)
    b = run(x, snr_db=[10.0], realizations=5, chunk_size=32)
    c = run(x, snr_db=[10.0], realizations=5, chunk_size=1)
    np.testing.assert_array_equal(a.values, b.values[:, :3])
    np.testing.assert_array_equal(a.sigma0, b.sigma0[:, :3])
    np.testing.assert_array_equal(c.values, b.values)
    np.testing.assert_array_equal(c.sigma0, b.sigma0)
    assert not np.array_equal(b.values[:, 0], b.values[:, 1], equal_nan=True)


def campaign(x: np.ndarray, snr: float, r: int, seed: int, **kw) -> tuple[dict, dict]:
    """Realization ``r`` of a campaign one record at a time with the library functions.

    The reference for the batched pipeline of noisy_indicators: the documented noise streams
    (noise_rng(seed, role, snr, level key), realizations drawn in sequence), healthy sigma0
    baselines (level 0) except Method 2 (``m2_level``), the ten baseline levels of ``run``.
    """
    ref_rms = float(ind.rms(x[0]))

    def record(role: int, i: int | None) -> np.ndarray:
        keys = (role, snr) if i is None else (role, snr, float(LEVELS[i]))
        rng = noise_rng(seed, *keys)
        return add_noise(x[i or 0], snr, r + 1, rng, reference_rms=ref_rms, model="white")[r]

    m2_level = kw.get("m2_level", 0)
    variant, remove_mean = kw.get("variant", "two_sided"), kw.get("remove_mean", False)
    meas = np.stack([record(Stream.MEASUREMENT, i) for i in range(x.shape[0])])
    ref = record(Stream.REFERENCE, None)
    if kw.get("method2_reference") == "synchronous":
        ref = tsa.synchronous_component(ref, THETA)
    method = kw.get("tsa_method", "fourier")

    def signals(rec: np.ndarray) -> dict[str, np.ndarray]:
        avg = tsa.time_synchronous_average(
            rec, THETA, samples_per_revolution=334, method=method
        ).average
        m1 = res.residual_method1(rec, **COMMON, variant=variant, remove_mean=remove_mean)
        return {
            "original": rec,
            "residual_method1": m1,
            "residual_method2": res.residual_method2(rec, ref),
            "tsa_residual": order_residuals.tsa_residual(avg, 8, 10, 19),
            "tsa_difference": order_residuals.tsa_difference(avg, 8, 10, 19),
        }

    sig = signals(meas)
    baseline = Stream.SIGMA0_BASELINE
    healthy, m2 = signals(record(baseline, 0)), signals(record(baseline, m2_level))
    values, sigma0 = {}, {}
    for name, rec in sig.items():
        s0 = float(np.std((m2 if name == "residual_method2" else healthy)[name], ddof=1))
        sigma0[name] = s0
        v = {key: getattr(ind, key)(rec) for key in SINGLE_SIGNAL}
        v |= {"fgp": ind.fgp(rec, s0, k=3.0), "fgp1": ind.fgp1(rec, s0, k=3.0)}
        if name in ("original", "tsa_difference"):
            d = rec
            if name == "original":
                d = res.difference_signal(rec, **COMMON, remove_mean=remove_mean)
                h = res.Harmonics(N, FS, FM, F1, 8, 10, remove_mean)
                amplitudes = h.mesh_amplitudes(np.fft.rfft(rec, axis=-1))
                v |= {"fm0": ind.fm0(rec, amplitudes), "er": ind.energy_ratio(d, h.regular(rec))}
            v |= {"fm4": ind.fm4(d), "m6a": ind.m6a(d), "m8a": ind.m8a(d)}
        if name in ("residual_method1", "residual_method2", "tsa_residual"):
            v["na4"] = ind.na4(rec)
        values[name] = v
    base = np.stack([record(Stream.SPECTRUM_BASELINE, i) for i in range(10)])
    mean, std = spectral.baseline_statistics(
        spectral.fft_magnitude(base, remove_mean=False), ddof=1
    )
    values["original"]["frequency_fgp"] = spectral.frequency_domain_fgp(
        spectral.fft_magnitude(meas, remove_mean=False), mean, std, k=3.0
    )
    return values, sigma0


SINGLE_SIGNAL = ("peak", "rms", "crest_factor", "kurtosis", "s_r", "s_alpha")
# Record by record and in batches the moments are summed in another order: round-off apart.
_ROUND_OFF = ("kurtosis", "s_r", "s_alpha", "fm4", "m6a", "m8a", "na4", "er")


@pytest.mark.parametrize(
    "kw",
    [
        {},
        {"m2_level": 11},
        {"variant": "thesis", "remove_mean": True},
        {"tsa_method": "cubic", "method2_reference": "synchronous"},
    ],
)
def test_batched_campaigns_equal_one_record_at_a_time(kw):
    x = gear_signals()
    seed, snr = 11, 6.0
    options = {"sigma0_index": {"residual_method2": kw.get("m2_level", 0)}}
    options |= {"method1_variant": kw.get("variant", "two_sided")}
    options |= {"remove_mean": kw.get("remove_mean", False)}
    options |= {key: kw[key] for key in ("tsa_method", "method2_reference") if key in kw}
    out = run(x, snr_db=[snr], realizations=3, seed=seed, level_keys=LEVELS.tolist(), **options)
    for r in range(3):
        values, sigma0 = campaign(x, snr, r, seed, **kw)
        for name, v in values.items():
            # A cubic spline's round-off depends on the batch it is solved for, and the TSA
            # residual is small beside the averaged revolution (as it was before batching).
            rough = kw.get("tsa_method") == "cubic" and name.startswith("tsa")
            s0 = out.sigma0[0, r, NOISY_SIGNALS.index(name)]
            assert s0 == (pytest.approx(sigma0[name], rel=1e-11) if rough else sigma0[name])
            assert set(v) == {i for i in NOISY_INDICATORS if not np.all(np.isnan(out.get(name, i)))}
            for indicator, expected in v.items():
                got = out.get(name, indicator)[0, r]
                if indicator in _ROUND_OFF or rough:
                    np.testing.assert_allclose(got, expected, rtol=1e-11 if rough else 1e-13)
                else:
                    np.testing.assert_array_equal(got, expected, err_msg=f"{name} {indicator}")


def test_method2_residual_noise_of_the_healthy_gear():
    # Record reference: measurement noise minus independent reference noise, 2 sigma**2.
    # Synchronous reference (a synchronous healthy gear): sigma**2 (1 + 333/1000), the
    # reference keeping only the whole-order bins of its noise.  sigma0 (an independent
    # healthy baseline minus the reference) has the same expected square.
    x = gear_signals()
    snr, reps = 0.0, 300
    sigma2 = float(ind.rms(x[0])) ** 2 * 10 ** (-snr / 10)
    j = NOISY_SIGNALS.index("residual_method2")
    for reference, factor in (("record", 2.0), ("synchronous", 1 + 333 / 1000)):
        out = run(
            x[:2],
            snr_db=[snr],
            realizations=reps,
            baseline_indices=None,
            method2_reference=reference,
        )
        power = out.get("residual_method2", "rms")[0, :, 0] ** 2
        s0 = out.sigma0[0, :, j] ** 2
        for v in (power, s0):
            assert abs(v.mean() - factor * sigma2) < 5 * v.std(ddof=1) / math.sqrt(reps)


def test_noise_floor_is_the_same_at_every_level():
    # rms of the original record: sqrt(clean**2 + sigma**2) at every level, sigma from the
    # healthy signal's AC RMS.
    x = gear_signals(fault_gain=0.5)[[0, 10, 13]]
    snr, reps = 3.0, 200
    out = run(x, snr_db=[snr], realizations=reps, baseline_indices=None)
    sigma2 = float(ind.rms(x[0])) ** 2 * 10 ** (-snr / 10)
    power = out.get("original", "rms")[0] ** 2  # (realization, level)
    expected = ind.rms(x) ** 2 + sigma2 * (N - 1) / N  # the record's own mean is removed
    se = power.std(axis=0, ddof=1) / math.sqrt(reps)
    assert np.all(np.abs(power.mean(axis=0) - expected) < 5 * se)


def test_bandlimited_noise_runs():
    x = gear_signals()
    out = run(x, snr_db=[10.0, np.inf], noise_model="bandlimited", band_hz=(100.0, 4000.0))
    assert np.all(np.isfinite(out.get("residual_method2", "kurtosis")[0]))
    assert out.get("tsa_residual", "rms").shape == (2, 2, LEVELS.size)
    np.testing.assert_array_equal(out.snr_db, [10.0, np.inf])


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"snr_db": [np.nan]}, "snr_db"),
        ({"shaft_frequency": 31.0}, "integer"),
        ({"healthy_index": 20}, "healthy_index"),
        ({"level_keys": [0] * LEVELS.size}, "level_keys"),
        ({"baseline_indices": [0]}, "baseline_indices"),
        ({"sigma0_index": {"bogus": 1}}, "sigma0_index"),
        ({"band_hz": (1.0, 2.0)}, "band"),
        ({"method2_reference": "clean"}, "method2_reference"),
        ({"realizations": 0}, "realizations"),
    ],
)
def test_noisy_indicators_bad_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        run(gear_signals(), **kwargs)


# --- earliest detection of a study ----------------------------------------------------------
def earliest(out: NoisyIndicators, levels: np.ndarray, candidates: np.ndarray) -> np.ndarray:
    """Earliest detection level (snr, signal, indicator): two-sided 1 % thresholds, 90 %."""
    directions = ["both"] * len(NOISY_INDICATORS)
    thr = detection.healthy_thresholds(out.values[..., 0], 0.01, "quantile", directions, axis=1)
    bounds = detection.Threshold(thr.lower[..., None], thr.upper[..., None], "both")
    probability = detection.detection_probability(out.values, bounds, axis=1)
    return detection.earliest_detection(levels[candidates], probability[..., candidates], 0.9)


def test_noisy_study_detects_a_strong_fault_early_and_not_in_heavy_noise():
    pick = [0, 5, 10, 11, 13]  # healthy, 0.5 % (not a candidate), 1.28, 2.56, 5.12 %
    x = gear_signals(fault_gain=0.2)[pick]
    out = run(x, snr_db=[30.0, -30.0], realizations=200, baseline_indices=None)
    candidates = LEVELS[pick] >= 1.0
    first = earliest(out, LEVELS[pick], candidates)
    k = NOISY_INDICATORS.index("rms")
    s = NOISY_SIGNALS.index("tsa_residual")
    assert first[0, s, k] == 1.28
    assert np.isnan(first[1, s, k])


def test_tooth_profiles_come_from_the_records_own_tsa_signals_and_leave_the_values_alone():
    """Asked for, the profiles are each record's own; the indicator values stay the same."""
    x = gear_signals()
    campaign = design()
    args = {"snr_db": [20.0, np.inf], "realizations": 3, "seed": 5}
    plain = noisy_indicators(x, campaign, **args)
    with_profiles = noisy_indicators(x, campaign, **args, profile=(3, 8))
    assert plain.tooth_profiles is None
    np.testing.assert_array_equal(with_profiles.values, plain.values)
    profiles = with_profiles.tooth_profiles
    assert profiles.shape == (2, 3, len(PROFILE_SIGNALS), LEVELS.size, 3 * 8 + 1)
    # At infinite SNR: the clean records' own TSA signals; the pulse's tooth stands out.
    residual, difference = campaign.tsa_signals(x)
    for index, signal in enumerate((residual, difference)):
        expected = tooth_energy_profile(signal, campaign.teeth, teeth_around=3, bins_per_tooth=8)
        for r in range(3):
            np.testing.assert_allclose(profiles[1, r, index], expected, rtol=1e-12, atol=0)
    ratio = profiles[1, 0, 0, :, -1]  # the residual's peak-tooth ratio by level
    assert ratio[0] < 1.2 and ratio[-1] > 1.5  # healthy: even teeth; the pulse's tooth stands out
