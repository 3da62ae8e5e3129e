"""Figure 4.9: spectra of y1 at the crack levels nearest 28 % and 53 %, healthy for reference."""

import matplotlib.pyplot as plt
import xarray as xr
from matplotlib.figure import Figure

from gearcrack.plotting._common import (
    NM,
    LevelSpectra,
    level_label,
    nearest_level,
    sideband_band,
    spectrum_axes,
)

TARGETS = (28.0, 53.0)  # [percent]; the nearest computed levels are shown


def make_figure(signals: xr.Dataset) -> Figure:
    """Amplitude spectra of y1, one panel per level, on one scale; the healthy one in grey."""
    spectra = LevelSpectra.of(signals)
    fs, fm, f1 = spectra.fs, spectra.fm, spectra.f1
    frequency, healthy, orders = spectra.frequency, spectra.healthy, spectra.orders
    fig, axes = plt.subplots(
        len(TARGETS), 1, figsize=(8, 7), sharex=True, sharey=True, layout="constrained"
    )
    for ax, target in zip(axes, TARGETS, strict=True):
        i = nearest_level(signals, target)
        amplitude = spectra.amplitude(i)
        spectra.plot(ax, healthy * NM, amplitude * NM, level_label(signals, i))
        k, total = sideband_band(frequency, (amplitude - healthy) * NM, fm, f1, len(orders))
        ax.axvspan(k * fm, (k + 1) * fm, color="C1", alpha=0.12, lw=0)
        ax.axvspan(
            0, 0, color="C1", alpha=0.12, label=f"largest sideband growth: {k}$f_m$–{k + 1}$f_m$"
        )
        spectrum_axes(ax, fs)
        ax.set_title(
            f"{level_label(signals, i)}: sidebands ($k f_m$ ± n$f_1$) grew by {total:.1f} nm "
            f"in total between {k}$f_m$ and {k + 1}$f_m$",
            loc="left",
            pad=14,
        )
        ax.legend(loc="upper left")
    axes[0].set_xlabel("")
    fig.suptitle(
        f"Spectra of $y_1$ with a cracked tooth ({spectra.y1.shape[-1]}-point FFT, "
        f"{frequency[1]:g} Hz bins, single-sided amplitude)"
    )
    return fig
