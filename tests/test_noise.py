"""Tests of gearcrack.noise (measurement noise, noisy indicators, detection statistics)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr
from scipy import stats

from gearcrack import analysis, settings, tsa
from gearcrack import indicators as ind
from gearcrack import residuals as res
from gearcrack.noise import (
    NOISY_INDICATORS,
    NOISY_SIGNALS,
    NoisyIndicators,
    Threshold,
    add_noise,
    detection_probability,
    earliest_detection,
    earliest_detection_levels,
    noise_rng,
    noise_std,
    noisy_indicators,
    roc_auc,
    threshold_mean_ksigma,
    threshold_quantile,
)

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


COMMON = {"fs": FS, "mesh_frequency": FM, "shaft_frequency": F1}


# --- noise_rng -------------------------------------------------------------------------------
def test_noise_rng_reproducible_and_independent_per_key():
    a = noise_rng(7, 0, 20.0, 3).standard_normal(5)
    np.testing.assert_array_equal(a, noise_rng(7, 0, 20.0, 3).standard_normal(5))
    for other in [
        (8, 0, 20.0, 3),
        (7, 1, 20.0, 3),
        (7, 0, 10.0, 3),
        (7, 0, 20.0, 4),
        (7, 0, 20, 3),
    ]:
        assert not np.array_equal(a, noise_rng(*other).standard_normal(5)), other
    # Negative SNRs and float crack levels are valid keys.
    noise_rng(7, 0, -5.0, 1.28).standard_normal()


@pytest.mark.parametrize(("seed", "keys"), [(-1, ()), (1.5, ()), (1, (-2,)), (1, ("a",))])
def test_noise_rng_bad_keys(seed, keys):
    with pytest.raises(ValueError, match="seed|keys"):
        noise_rng(seed, *keys)


# --- add_noise -------------------------------------------------------------------------------
def test_infinite_snr_returns_the_signal_and_draws_nothing():
    x = gear_signals()[:3]
    rng = np.random.default_rng(1)
    state = rng.bit_generator.state
    out = add_noise(x, np.inf, 4, rng, reference_rms=1.0)
    assert out.shape == (4, *x.shape)
    assert all(np.array_equal(o, x) for o in out)
    assert rng.bit_generator.state == state
    assert noise_std(2.0, np.inf) == 0.0


@pytest.mark.parametrize("snr_db", [40.0, 10.0, 0.0, -6.0])
def test_white_noise_has_the_requested_snr(snr_db):
    x = gear_signals()[0]
    ref = float(ind.rms(x))
    reps = 400
    out = add_noise(x, snr_db, reps, np.random.default_rng(5), reference_rms=ref)
    power = np.mean((out - x) ** 2, axis=-1)  # per realization, about the known zero mean
    se = power.std(ddof=1) / math.sqrt(reps)
    sigma2 = (ref * 10 ** (-snr_db / 20)) ** 2
    assert abs(power.mean() - sigma2) < 5 * se
    measured_db = 10 * math.log10(ref**2 / power.mean())
    assert abs(measured_db - snr_db) < 5 * (10 / math.log(10)) * se / sigma2
    # White: neighbouring samples uncorrelated (correlation SE 1/sqrt(reps * N)).
    e = (out - x).ravel()
    assert abs(np.corrcoef(e[:-1], e[1:])[0, 1]) < 5 / math.sqrt(e.size)


def test_noise_does_not_depend_on_the_signal():
    # Same generator state, same reference: the same noise on a healthy and a cracked record.
    x = gear_signals()
    a = add_noise(x[0], 10.0, 3, np.random.default_rng(9), reference_rms=0.5) - x[0]
    b = add_noise(x[-1], 10.0, 3, np.random.default_rng(9), reference_rms=0.5) - x[-1]
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-14)


def test_noise_is_deterministic_and_extends_with_more_realizations():
    x = gear_signals()[:2]
    a = add_noise(x, 3.0, 3, np.random.default_rng(4), reference_rms=1.0)
    b = add_noise(x, 3.0, 5, np.random.default_rng(4), reference_rms=1.0)
    np.testing.assert_array_equal(a, b[:3])
    c = add_noise(x, 3.0, 3, np.random.default_rng(5), reference_rms=1.0)
    assert not np.allclose(a, c)


def test_bandlimited_noise_has_no_power_outside_the_band():
    x = gear_signals()[0]
    band = (1000.0, 2500.0)
    reps, snr = 400, 6.0
    out = add_noise(
        x,
        snr,
        reps,
        np.random.default_rng(3),
        reference_rms=1.0,
        model="bandlimited",
        band=band,
        fs=FS,
    )
    e = out - x
    power = np.abs(np.fft.rfft(e, axis=-1)) ** 2
    freq = np.fft.rfftfreq(N, 1 / FS)
    inside = (freq >= band[0]) & (freq <= band[1])
    assert power[:, ~inside].sum() < 1e-20 * power[:, inside].sum()
    # In-band spectrum flat: lower and upper half of the band carry equal mean power.
    lo, hi = np.array_split(power[:, inside], 2, axis=1)
    ratio = lo.mean() / hi.mean()
    assert abs(ratio - 1) < 5 * math.sqrt(2 / (reps * lo.shape[1]))
    # Scaled to the requested RMS (expected variance sigma**2).
    var = np.mean(e**2, axis=-1)
    se = var.std(ddof=1) / math.sqrt(reps)
    assert abs(var.mean() - 10 ** (-snr / 10)) < 5 * se


def test_bandlimited_full_band_is_white():
    x = np.zeros(N)
    a = add_noise(x, 0.0, 2, np.random.default_rng(1), reference_rms=2.0)
    b = add_noise(
        x,
        0.0,
        2,
        np.random.default_rng(1),
        reference_rms=2.0,
        model="bandlimited",
        band=(0.0, FS / 2),
        fs=FS,
    )
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-12)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"reference_rms": 0.0}, "reference_rms"),
        ({"snr_db": np.nan}, "snr_db"),
        ({"snr_db": -np.inf}, "snr_db"),
        ({"realizations": 0}, "realizations"),
        ({"model": "pink"}, "model"),
        ({"model": "bandlimited"}, "band"),
        ({"model": "bandlimited", "band": (100.0, 6000.0), "fs": FS}, "band"),
        ({"model": "bandlimited", "band": (500.0, 100.0), "fs": FS}, "band"),
        ({"model": "bandlimited", "band": (101.0, 109.0), "fs": FS}, "no FFT bin"),
        ({"band": (1.0, 2.0)}, "bandlimited"),
    ],
)
def test_add_noise_bad_arguments(kwargs, match):
    args = {"snr_db": 10.0, "realizations": 2, "reference_rms": 1.0} | kwargs
    rng = np.random.default_rng(0)
    with pytest.raises(ValueError, match=match):
        add_noise(np.zeros(N), args.pop("snr_db"), args.pop("realizations"), rng, **args)


def test_add_noise_needs_a_generator():
    with pytest.raises(TypeError, match="rng"):
        add_noise(np.zeros(4), 10.0, 1, 42, reference_rms=1.0)  # type: ignore[arg-type]


# --- thresholds ------------------------------------------------------------------------------
def test_threshold_mean_ksigma_closed_form():
    h = np.array([1.0, 2.0, 3.0, 4.0])
    std = math.sqrt(5 / 3)
    up = threshold_mean_ksigma(h, 2.0)
    assert up.upper == pytest.approx(2.5 + 2 * std) and up.lower == -np.inf
    down = threshold_mean_ksigma(h, 2.0, direction="down")
    assert down.lower == pytest.approx(2.5 - 2 * std) and down.upper == np.inf
    both = threshold_mean_ksigma(h, 2.0, direction="both")
    assert (both.lower, both.upper) == (pytest.approx(down.lower), pytest.approx(up.upper))
    # Reduces the realization axis only.
    assert threshold_mean_ksigma(np.ones((5, 3, 2)), 1.0, axis=0).upper.shape == (3, 2)


def fresh_false_alarm(thr: Threshold, fresh: np.ndarray) -> float:
    return float(detection_probability(fresh, thr))


@pytest.mark.parametrize("alpha", [0.05, 0.01])
@pytest.mark.parametrize("direction", ["up", "down", "both"])
def test_quantile_threshold_false_alarm_rate(alpha, direction):
    rng = np.random.default_rng(int(alpha * 1000) + len(direction))
    train = rng.standard_normal(20000)
    fresh = rng.standard_normal(2000)
    rate = fresh_false_alarm(threshold_quantile(train, alpha, direction=direction), fresh)
    # Binomial SE of the fresh count, plus the spread of the true rate of an estimated quantile.
    se = math.sqrt(alpha * (1 - alpha) / fresh.size + alpha * (1 - alpha) / train.size)
    assert abs(rate - alpha) < 4 * se


@pytest.mark.parametrize("direction", ["up", "down", "both"])
def test_mean_ksigma_false_alarm_rate_for_gaussian_values(direction):
    rng = np.random.default_rng(len(direction))
    k = 2.326
    alpha = (2 if direction == "both" else 1) * stats.norm.sf(k)
    train = 3.0 + 0.5 * rng.standard_normal(20000)
    fresh = 3.0 + 0.5 * rng.standard_normal(2000)
    rate = fresh_false_alarm(threshold_mean_ksigma(train, k, direction=direction), fresh)
    se = math.sqrt(alpha * (1 - alpha) / fresh.size)
    assert abs(rate - alpha) < 4 * se


def test_quantile_threshold_is_unbiased_from_few_realizations():
    # With n = 1/alpha - 1 = 99 values the threshold is their maximum, whose exceedance
    # probability 1 - F(max) has mean 1/(n + 1) = alpha exactly (any continuous F).  numpy's
    # default linear quantile would give ~0.0198 here.
    rng = np.random.default_rng(17)
    reps, n, alpha = 4000, 99, 0.01
    train = rng.standard_normal((n, reps))
    thr = threshold_quantile(train, alpha, axis=0)
    true_rate = stats.norm.sf(thr.upper)
    se = true_rate.std(ddof=1) / math.sqrt(reps)
    assert abs(true_rate.mean() - alpha) < 5 * se
    np.testing.assert_array_equal(thr.upper, train.max(axis=0))


def test_quantile_threshold_needs_enough_realizations():
    with pytest.raises(ValueError, match=">= 99 healthy"):
        threshold_quantile(np.zeros(98), 0.01)
    with pytest.raises(ValueError, match=">= 199 healthy"):
        threshold_quantile(np.zeros(198), 0.01, direction="both")
    threshold_quantile(np.zeros(199), 0.01, direction="both")
    with pytest.raises(ValueError, match="false_alarm"):
        threshold_quantile(np.zeros(10), 1.5)
    with pytest.raises(ValueError, match="direction"):
        threshold_quantile(np.zeros(200), 0.1, direction="sideways")


def test_nan_healthy_values_give_nan_threshold_and_probability():
    h = np.array([[1.0, np.nan], [2.0, np.nan], [3.0, np.nan]] * 10)
    thr = threshold_quantile(h, 0.1)
    assert np.isfinite(thr.upper[0]) and np.isnan(thr.upper[1]) and np.isnan(thr.lower[1])
    p = detection_probability(np.full((4, 2), 100.0), thr)
    assert p[0] == 1.0 and np.isnan(p[1])


# --- detection probability -------------------------------------------------------------------
def test_detection_probability_closed_form():
    v = np.arange(10.0)[:, None] * np.ones((1, 3))
    up = Threshold(np.array([-np.inf] * 3), np.array([6.5, 6.0, 9.0]), "up")
    np.testing.assert_array_equal(detection_probability(v, up), [0.3, 0.3, 0.0])  # strict
    both = Threshold(np.array([2.5] * 3), np.array([6.5] * 3), "both")
    np.testing.assert_array_equal(detection_probability(v, both), [0.6] * 3)
    assert detection_probability(np.arange(10.0), 2.5, "down") == 0.3
    assert detection_probability(np.arange(10.0), 6.5, "up") == 0.3
    # A NaN value is no detection.
    assert detection_probability(np.array([np.nan, 10.0]), 5.0, "up") == 0.5
    # Realizations on another axis.
    assert detection_probability(np.arange(10.0)[None, :], np.array([6.5]), "up", axis=1) == 0.3


def test_detection_probability_bad_arguments():
    with pytest.raises(ValueError, match="direction"):
        detection_probability(np.zeros(3), 1.0)
    with pytest.raises(ValueError, match="direction"):
        detection_probability(np.zeros(3), 1.0, "both")
    thr = threshold_quantile(np.arange(100.0), 0.1)
    with pytest.raises(ValueError, match="contradicts"):
        detection_probability(np.zeros(3), thr, "down")
    with pytest.raises(ValueError, match="axes"):
        detection_probability(np.zeros((3, 2)), np.zeros((2, 2)), "up")


# --- earliest detection ----------------------------------------------------------------------
def test_earliest_detection_a_dip_resets():
    levels = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    p = np.array([0.1, 0.95, 0.5, 0.92, 0.99, 1.0])
    assert earliest_detection(levels, p, 0.9) == 4.0
    assert earliest_detection(levels, np.ones(6), 0.9) == 1.0
    assert earliest_detection(levels, np.full(6, 0.9), 0.9) == 1.0  # >= counts
    assert np.isnan(earliest_detection(levels, [1, 1, 1, 1, 1, 0.89], 0.9))
    assert earliest_detection(levels, [1, 1, 1, np.nan, 1, 1], 0.9) == 5.0  # NaN fails
    many = np.stack([p, np.ones(6), np.zeros(6)])[:, None, :]
    out = earliest_detection(levels, many, 0.9)
    assert out.shape == (3, 1)
    np.testing.assert_array_equal(out[:, 0], [4.0, 1.0, np.nan])


def test_earliest_detection_bad_arguments():
    with pytest.raises(ValueError, match="increasing"):
        earliest_detection([1.0, 1.0], [1.0, 1.0], 0.9)
    with pytest.raises(ValueError, match="last axis"):
        earliest_detection([1.0, 2.0], [1.0, 1.0, 1.0], 0.9)
    with pytest.raises(ValueError, match="required"):
        earliest_detection([1.0, 2.0], [1.0, 1.0], 0.0)


# --- ROC area --------------------------------------------------------------------------------
def test_roc_auc_closed_forms():
    rng = np.random.default_rng(0)
    h = rng.integers(0, 5, 300).astype(float)  # with many ties
    assert roc_auc(h, h) == 0.5
    assert roc_auc(np.zeros(7), np.ones(4)) == 1.0
    assert roc_auc(np.ones(7), np.zeros(4)) == 0.0
    assert roc_auc(np.ones(7), np.zeros(4), direction_agnostic=True) == 1.0
    assert roc_auc([0.0, 1.0], [1.0]) == 0.75  # one win, one tie
    assert np.isnan(roc_auc([0.0, np.nan], [1.0]))


def test_roc_auc_matches_mann_whitney():
    rng = np.random.default_rng(1)
    h = rng.integers(0, 8, (50, 3)).astype(float)
    c = rng.integers(2, 10, (70, 3)).astype(float)
    u = stats.mannwhitneyu(c, h, axis=0).statistic
    np.testing.assert_allclose(roc_auc(h, c), u / (50 * 70), rtol=1e-12)


def rank_auc(h: np.ndarray, c: np.ndarray) -> np.ndarray:
    """The AUC from the cracked mid-ranks in the pooled sample (samples on axis 0)."""
    lead = np.broadcast_shapes(h.shape[1:], c.shape[1:])
    pooled = np.concatenate(
        [np.broadcast_to(h, (h.shape[0], *lead)), np.broadcast_to(c, (c.shape[0], *lead))]
    )
    ranks = stats.rankdata(pooled, axis=0)  # NaN slices stay NaN
    u = ranks[h.shape[0] :].sum(axis=0) - c.shape[0] * (c.shape[0] + 1) / 2
    return u / (h.shape[0] * c.shape[0])


def test_roc_auc_equals_the_rank_sum_with_ties_nan_and_broadcasting():
    rng = np.random.default_rng(4)
    for trial in range(30):
        shape = (int(rng.integers(1, 40)), 3, 1)
        h = rng.integers(0, 5, shape).astype(float)  # many ties
        c = rng.integers(0, 6, (int(rng.integers(1, 40)), 3, 4)).astype(float)
        if trial % 2:
            h, c = rng.standard_normal(h.shape), rng.standard_normal(c.shape)
        if trial % 3 == 0:
            h[0, 1, 0] = np.nan
            c[-1, 2, 3] = np.nan
        if trial % 5 == 0:
            h[0, 0, 0] = c[0, 0, 0] = np.inf
        # A healthy sample shared by the cracked samples beside it, and one per sample.
        for hh in (h, np.broadcast_to(h, (h.shape[0], 3, 4)).copy()):
            np.testing.assert_array_equal(roc_auc(hh, c), rank_auc(hh, c))
        np.testing.assert_array_equal(
            roc_auc(np.moveaxis(h, 0, 2), np.moveaxis(c, 0, 2), axis=2), rank_auc(h, c)
        )


@pytest.mark.parametrize("d", [0.0, 0.5, 1.5])
def test_roc_auc_of_normal_shift(d):
    # AUC = Phi(d / sqrt 2); variance of the U-statistic from the exact pair probabilities
    # P(Y > X, Y' > X) = P(Y > X, Y > X') = Phi2(d/sqrt2, d/sqrt2; rho = 1/2).
    n1 = n2 = 2000
    a = stats.norm.cdf(d / math.sqrt(2))
    q = stats.multivariate_normal(mean=[0, 0], cov=[[1, 0.5], [0.5, 1]]).cdf([d / math.sqrt(2)] * 2)
    se = math.sqrt((a * (1 - a) + (n1 - 1 + n2 - 1) * (q - a * a)) / (n1 * n2))
    rng = np.random.default_rng(int(10 * d))
    auc = roc_auc(rng.standard_normal(n1), d + rng.standard_normal(n2))
    assert abs(auc - a) < 4 * se


# --- noisy indicators ------------------------------------------------------------------------
def clean_dataset(x: np.ndarray) -> xr.Dataset:
    return xr.Dataset(
        {"y1": (("crack_level", "time"), x, {"units": "m"})},
        coords={"crack_level": LEVELS, "q2": ("crack_level", np.zeros(LEVELS.size)), "time": T},
        attrs={"sample_rate": FS, "mesh_frequency": FM, "shaft_frequency": F1},
    )


def run(x: np.ndarray, **kwargs) -> NoisyIndicators:
    args = {
        "snr_db": [np.inf],
        "realizations": 2,
        "seed": 3,
        "baseline_indices": list(range(10)),
        **COMMON,
    } | kwargs
    return noisy_indicators(x, **args)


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
    assert out.values.shape == (1, 2, len(NOISY_SIGNALS), len(NOISY_INDICATORS), LEVELS.size)
    for signal in analysis.SIGNALS:
        for indicator in analysis.INDICATORS:
            clean = td["indicator_value"].sel(signal=signal, indicator=indicator).to_numpy()
            for r in range(2):
                np.testing.assert_array_equal(out.get(signal, indicator)[0, r], clean)
    np.testing.assert_array_equal(out.get("original", "frequency_fgp")[0, 1], fd["frequency_fgp"])
    # The TSA rows are the TSA functions applied to the clean records.
    avg = tsa.time_synchronous_average(x, THETA, samples_per_revolution=334).average
    r = tsa.tsa_residual(avg, 8, 10, 19)
    d = tsa.tsa_difference(avg, 8, 10, 19)
    np.testing.assert_array_equal(out.get("tsa_residual", "kurtosis")[0, 0], ind.kurtosis(r))
    np.testing.assert_array_equal(out.get("tsa_residual", "na4")[0, 0], ind.na4(r))
    np.testing.assert_array_equal(out.get("tsa_difference", "fm4")[0, 0], ind.fm4(d))
    np.testing.assert_array_equal(out.get("tsa_difference", "rms")[0, 0], ind.rms(d))
    s0 = np.std(r[0], ddof=1)
    np.testing.assert_array_equal(out.get("tsa_residual", "fgp")[0, 0], ind.fgp(r, s0))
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
        return add_noise(x[i or 0], snr, r + 1, noise_rng(seed, *keys), reference_rms=ref_rms)[r]

    m2_level = kw.get("m2_level", 0)
    variant, remove_mean = kw.get("variant", "two_sided"), kw.get("remove_mean", False)
    meas = np.stack([record(0, i) for i in range(x.shape[0])])
    ref = record(1, None)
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
            "tsa_residual": tsa.tsa_residual(avg, 8, 10, 19),
            "tsa_difference": tsa.tsa_difference(avg, 8, 10, 19),
        }

    sig = signals(meas)
    healthy, m2 = signals(record(2, 0)), signals(record(2, m2_level))
    values, sigma0 = {}, {}
    for name, rec in sig.items():
        s0 = float(np.std((m2 if name == "residual_method2" else healthy)[name], ddof=1))
        sigma0[name] = s0
        v = {key: f(rec) for key, f in ind.TIME_DOMAIN_INDICATORS.items()}
        v |= {"fgp": ind.fgp(rec, s0), "fgp1": ind.fgp1(rec, s0)}
        if name in ("original", "tsa_difference"):
            d = rec
            if name == "original":
                d = res.difference_signal(rec, **COMMON, remove_mean=remove_mean)
            v |= {"fm4": ind.fm4(d), "m6a": ind.m6a(d), "m8a": ind.m8a(d)}
        if name in ("residual_method1", "residual_method2", "tsa_residual"):
            v["na4"] = ind.na4(rec)
        values[name] = v
    base = np.stack([record(3, i) for i in range(10)])
    mean, std = ind.baseline_statistics(ind.fft_magnitude(base))
    values["original"]["frequency_fgp"] = ind.frequency_domain_fgp(
        ind.fft_magnitude(meas), mean, std
    )
    return values, sigma0


# The batched moments are sums of products instead of powers: round-off apart.
_ROUND_OFF = ("kurtosis", "s_r", "s_alpha", "fm4", "m6a", "m8a", "na4")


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


def test_fgp_of_huge_excesses_and_zero_sigma0():
    # Excesses beyond 2**53 / n take the literal sums; sigma0 = 0 gives NaN.
    from gearcrack.noise import _fgp_pair  # noqa: PLC0415 -- a private helper

    x = np.random.default_rng(3).standard_normal((3, 2, 50))
    x[1, 0, 7] = 1e20
    s0 = np.array([0.5, 1e-3, 0.0])
    f, f1 = _fgp_pair(x - x.mean(axis=-1, keepdims=True), s0, 3.0)
    for i in (0, 1):
        np.testing.assert_array_equal(f[i], ind.fgp(x[i], s0[i]))
        np.testing.assert_array_equal(f1[i], ind.fgp1(x[i], s0[i]))
    assert np.all(np.isnan(f[2])) and np.all(np.isnan(f1[2]))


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


def test_bandlimited_noise_runs_and_to_xarray():
    x = gear_signals()
    out = run(x, snr_db=[10.0, np.inf], noise_model="bandlimited", band=(100.0, 4000.0))
    assert np.all(np.isfinite(out.get("residual_method2", "kurtosis")[0]))
    da = out.to_xarray()
    assert da.dims == ("snr", "realization", "signal", "indicator", "level")
    assert da.sel(signal="tsa_residual", indicator="rms").shape == (2, 2, LEVELS.size)
    np.testing.assert_array_equal(da["snr"], [10.0, np.inf])


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"snr_db": [np.nan]}, "snr_db"),
        ({"shaft_frequency": 31.0}, "integer"),
        ({"healthy_index": 20}, "healthy_index"),
        ({"level_keys": [0] * LEVELS.size}, "level_keys"),
        ({"baseline_indices": [0]}, "baseline_indices"),
        ({"sigma0_index": {"bogus": 1}}, "sigma0_index"),
        ({"band": (1.0, 2.0)}, "band"),
        ({"method2_reference": "clean"}, "method2_reference"),
        ({"realizations": 0}, "realizations"),
    ],
)
def test_noisy_indicators_bad_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        run(gear_signals(), **kwargs)


# --- earliest detection of a study ----------------------------------------------------------
def test_earliest_detection_levels_on_constructed_values():
    # Healthy N(0, 1); levels shifted by 0 or by 20 sigma: detected exactly where shifted, and
    # the unshifted level 3 (a dip) resets the run.
    rng = np.random.default_rng(8)
    reps = 400
    shifts = np.array([0.0, 20.0, 0.0, 20.0, 20.0])
    v = np.full((1, reps, len(NOISY_SIGNALS), len(NOISY_INDICATORS), shifts.size), np.nan)
    v[:, :, 0, 0] = rng.standard_normal((1, reps, shifts.size)) + shifts
    v[:, :, 0, 1] = rng.standard_normal((1, reps, shifts.size)) - shifts  # falls
    result = NoisyIndicators(v, np.zeros((1, reps, 5)), np.array([10.0]), tuple(range(5)), 1.0)
    levels = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
    first, prob = earliest_detection_levels(result, levels, false_alarm=0.01, required=0.9)
    assert first[0, 0, 0] == 3.0 and first[0, 0, 1] == 3.0
    assert np.isnan(first[0, 1, 0])  # all-NaN indicator
    np.testing.assert_array_equal(prob[0, 0, 0, [1, 3, 4]], 1.0)
    # False alarms at the unshifted levels: about 1 %.
    assert prob[0, 0, 0, 2] < 0.01 + 4 * math.sqrt(0.01 * 0.99 / reps)
    up, _ = earliest_detection_levels(result, levels, direction="up", threshold="gaussian")
    assert up[0, 0, 0] == 3.0 and np.isnan(up[0, 0, 1])  # a falling indicator never goes up


def test_noisy_study_detects_a_strong_fault_early_and_not_in_heavy_noise():
    pick = [0, 5, 10, 11, 13]  # healthy, 0.5 % (not a candidate), 1.28, 2.56, 5.12 %
    x = gear_signals(fault_gain=0.2)[pick]
    out = run(x, snr_db=[30.0, -30.0], realizations=200, baseline_indices=None)
    candidates = LEVELS[pick] >= 1.0
    first, _ = earliest_detection_levels(out, LEVELS[pick], candidates=candidates)
    k = NOISY_INDICATORS.index("rms")
    s = NOISY_SIGNALS.index("tsa_residual")
    assert first[0, s, k] == 1.28
    assert np.isnan(first[1, s, k])
