"""The tooth energy profile (gearcrack.signals.tooth_profile): closed forms and invariances."""

import numpy as np
import pytest

from gearcrack.signals.tooth_profile import profile_names, tooth_energy_profile

TEETH, SAMPLES = 19, 304  # 16 samples per tooth period
AROUND, BINS = 3, 8


def profile(x, **kw):
    return tooth_energy_profile(
        x, TEETH, teeth_around=kw.get("around", AROUND), bins_per_tooth=kw.get("bins", BINS)
    )


def test_an_impulse_puts_all_its_energy_in_its_own_bin_of_the_centre_tooth():
    # Sample 100 lies in tooth period 6 (100 * 19 // 304); the window starts at period 5
    # (sample 80) and a bin is 2 samples, so the impulse is in bin 10 (0-based).
    x = np.zeros(SAMPLES)
    x[100] = 3.0
    p = profile(x)
    assert p.shape == (AROUND * BINS + 1,)
    np.testing.assert_array_equal(np.nonzero(p[:-1])[0], [10])
    assert p[10] == 1.0
    assert p[-1] == pytest.approx(TEETH)  # all the energy in one tooth period


def test_shifting_the_revolution_by_whole_teeth_leaves_the_profile_unchanged():
    rng = np.random.default_rng(3)
    x = rng.standard_normal(SAMPLES) * 0.1
    x[200:216] += np.hanning(16)  # one tooth period that stands out
    p = profile(x)
    for teeth in (1, 5, 18):
        np.testing.assert_allclose(profile(np.roll(x, 16 * teeth)), p, rtol=1e-12, atol=0)


def test_even_energy_gives_equal_shares_and_a_peak_ratio_of_one():
    x = np.where(np.arange(SAMPLES) % 2 == 0, 1.0, -1.0)  # every sample the same energy
    p = profile(x)
    np.testing.assert_allclose(p[:-1], 1 / (TEETH * BINS), rtol=1e-12)
    assert p[-1] == pytest.approx(1.0)


def test_the_shares_do_not_depend_on_the_scale_and_sum_to_the_window_share():
    rng = np.random.default_rng(4)
    x = rng.standard_normal((2, 3, SAMPLES))
    p = profile(x)
    np.testing.assert_allclose(profile(7.5 * x), p, rtol=1e-12)
    assert np.all(p[..., :-1].sum(axis=-1) <= 1 + 1e-12)
    # The whole revolution as the window: shares sum to 1.
    whole = profile(x, around=TEETH, bins=1)
    np.testing.assert_allclose(whole[..., :-1].sum(axis=-1), 1.0, rtol=1e-12)


def test_zero_energy_and_bad_shapes():
    p = profile(np.zeros(SAMPLES))
    assert np.all(p[:-1] == 0) and p[-1] == 1.0
    with pytest.raises(ValueError, match="teeth_around"):
        profile(np.ones(SAMPLES), around=TEETH + 1)
    with pytest.raises(ValueError, match="bins_per_tooth"):
        profile(np.ones(SAMPLES), bins=17)  # 19 x 17 bins > 304 samples


def test_names_follow_the_features():
    names = profile_names(AROUND, BINS)
    assert len(names) == AROUND * BINS + 1
    assert names[0] == "tooth_energy_01" and names[-1] == "peak_tooth_ratio"
