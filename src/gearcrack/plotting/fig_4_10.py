"""Figure 4.10: spectrum of y1 at the crack level nearest 78 %, with a zoom between 4fm and 5fm."""

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from gearcrack.plotting._common import (
    NM,
    LevelSpectra,
    alias_orders,
    level_label,
    nearest_level,
    sideband_band,
    spectrum_axes,
)

TARGET = 78.0  # [percent]; the nearest computed level is shown
ZOOM = 4  # the zoom panel spans ZOOM fm .. (ZOOM + 1) fm


def make_figure(signals: xr.Dataset) -> Figure:
    """Whole amplitude spectrum, and the 4fm-5fm band with the f1-spaced sideband grid."""
    spectra = LevelSpectra.of(signals)
    fs, fm, f1 = spectra.fs, spectra.fm, spectra.f1
    frequency, orders = spectra.frequency, spectra.orders
    i = nearest_level(signals, TARGET)
    healthy, amplitude = spectra.healthy * NM, spectra.amplitude(i) * NM
    label = level_label(signals, i)

    fig, (whole, zoom) = plt.subplots(2, 1, figsize=(8, 7.5), layout="constrained")
    spectra.plot(whole, healthy, amplitude, label)
    lo, hi = ZOOM * fm, (ZOOM + 1) * fm
    whole.axvspan(lo, hi, color="C1", alpha=0.12, lw=0, label="zoomed below")
    spectrum_axes(whole, fs)
    k, _ = sideband_band(frequency, amplitude - healthy, fm, f1, len(orders))
    whole.set_title(
        f"{label}: whole spectrum (largest sideband growth between {k}$f_m$ and {k + 1}$f_m$)",
        pad=14,
    )
    whole.legend(loc="upper left")

    band = (frequency >= lo - 1) & (frequency <= hi + 1)
    zoom.vlines(frequency[band], 0, amplitude[band], color="C3", lw=1.2)
    zoom.plot(frequency[band], amplitude[band], "o", color="C3", ms=3, label=label)
    zoom.plot(frequency[band], healthy[band], "_", color="0.3", ms=8, mew=1.5, label="healthy")
    grid = np.arange(lo, hi + f1 / 2, f1)
    zoom.vlines(
        grid,
        0,
        0.06,
        transform=zoom.get_xaxis_transform(),
        color="C0",
        lw=1.5,
        label=rf"sideband grid $k f_m$ ± n$f_1$ ({f1:g} Hz)",
    )
    top = 1.35 * amplitude[(frequency > lo + 1) & (frequency < hi - 1)].max()
    _annotate_zoom(zoom, frequency, amplitude, healthy, fm, fs, top)
    zoom.set_xticks(np.arange(lo, hi + 1, 5 * f1))
    zoom.set(
        xlabel="frequency [Hz]",
        ylabel="amplitude of $y_1$ [nm]",
        title=f"Zoom {ZOOM}$f_m$ – {ZOOM + 1}$f_m$ ({lo:g}–{hi:g} Hz): sidebands every "
        f"$f_1$ = {f1:g} Hz (grid ticks at the bottom)",
        xlim=(lo - f1, hi + f1),
    )
    zoom.set_ylim(0, top)
    zoom.legend(loc="upper left", bbox_to_anchor=(0.02, 0.86))
    fig.suptitle(
        f"Spectrum of $y_1$ with a cracked tooth ({spectra.y1.shape[-1]}-point FFT, "
        f"{frequency[1]:g} Hz bins, single-sided amplitude)"
    )
    return fig


def _annotate_zoom(zoom, frequency, amplitude, healthy, fm: float, fs: float, top: float) -> None:
    """Name the aliases inside the zoomed band, and the mesh lines taller than the panel."""
    lo, hi = ZOOM * fm, (ZOOM + 1) * fm
    # Harmonics above Nyquist fold into the band; name those that carry weight in the healthy
    # spectrum (> 2 % of its largest line) so they are not read as sidebands.
    for order, alias in alias_orders(fm, fs, (lo, hi)):
        b = int(round(alias / frequency[1]))
        if healthy[b] > 0.02 * healthy.max():
            zoom.annotate(
                f"alias of {order}$f_m$\n(also healthy)",
                xy=(alias, amplitude[b]),
                xytext=(0, 0.45 * top),
                textcoords=("offset points", "data"),
                ha="center",
                fontsize=8,
                color="C4",
                arrowprops={"arrowstyle": "->", "color": "C4"},
            )
    for edge in (lo, hi):
        b = int(round(edge / frequency[1]))
        if amplitude[b] > top:
            zoom.annotate(
                f"{round(edge / fm)}$f_m$: {amplitude[b]:.1f} nm ↑\n(healthy {healthy[b]:.1f} nm)",
                xy=(edge, 0.97 * top),
                xytext=(6 if edge == lo else -6, 0),
                textcoords="offset points",
                ha="left" if edge == lo else "right",
                va="top",
                fontsize=8,
            )
