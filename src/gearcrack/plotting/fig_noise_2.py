"""Noise figure 2: indicator distributions against crack level at one SNR, healthy thresholds."""

import math

import matplotlib.pyplot as plt
import matplotlib.ticker as mticker
import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from gearcrack.catalogue import INDICATORS, SIGNAL_NAMES
from gearcrack.noise import nearest_snr

# The thesis's indicators on its three signals, the TSA residual, and its frequency-domain FGP.
PANELS = (
    ("original", "kurtosis"),
    ("residual_method1", "kurtosis"),
    ("residual_method2", "rms"),
    ("tsa_residual", "kurtosis"),
    ("tsa_residual", "na4"),
    ("original", "frequency_fgp"),
)
NM = 1e9


def make_figure(noise: xr.Dataset) -> Figure:
    """Median and 5-95 % band of six indicators against crack level, with the healthy band."""
    snr = nearest_snr(noise["snr_db"], noise.attrs["figure_snr_db"])
    ds = noise.sel(snr_db=snr)
    keep = ds["trend_level"].to_numpy() & (
        ds["detection_candidate"].to_numpy() | (ds["crack_level"].to_numpy() == 0)
    )
    levels = ds["crack_level"].to_numpy()[keep]
    panels = [
        (s, i)
        for s, i in PANELS
        if ds["indicator_value"].sel(signal=s, indicator=i).notnull().any()
    ]
    ncols = 3
    nrows = math.ceil(len(panels) / ncols)
    fig, axes = plt.subplots(
        nrows, ncols, figsize=(13, 3.9 * nrows + 0.9), sharex=True, layout="constrained"
    )
    axes = np.atleast_1d(axes).ravel()
    alpha = float(noise.attrs.get("false_alarm", 0.02))
    required = float(noise.attrs.get("required_probability", 0.9))
    for ax, (signal, name) in zip(axes, panels, strict=False):
        units = str(ds["indicator_units"].sel(indicator=name).item())
        scale, unit_text = (NM, "nm") if units == "m" else (1.0, "" if units == "1" else "%")
        v = ds["indicator_value"].sel(signal=signal, indicator=name)
        v = v.transpose("realization", "crack_level").to_numpy()[:, keep] * scale
        lo5, med, hi95 = np.nanpercentile(v, [5, 50, 95], axis=0)
        lower = float(ds["threshold_lower"].sel(signal=signal, indicator=name)) * scale
        upper = float(ds["threshold_upper"].sel(signal=signal, indicator=name)) * scale
        direction = str(ds["detection_direction"].sel(indicator=name).item())
        ax.fill_between(
            levels, lo5, hi95, color="C0", alpha=0.3, lw=0, label="5–95 % of realizations"
        )
        ax.plot(levels, med, "-", color="C0", lw=1.4, label="median")
        ax.plot(levels[0], med[0], "o", color="k", ms=4, label="healthy level (threshold source)")
        bottom = np.nanmin([np.nanmin(lo5), lower if np.isfinite(lower) else np.nan])
        top = np.nanmax([np.nanmax(hi95), upper])
        if bottom > 0 and top / bottom > 5:
            # A wide positive range: logarithmic, so that the early levels stay visible.
            ax.set_yscale("log")
            plain = mticker.FuncFormatter(lambda value, _: f"{value:g}")
            ax.yaxis.set_major_locator(mticker.LogLocator(base=10, subs=(1.0, 2.0, 3.0, 5.0)))
            ax.yaxis.set_major_formatter(plain)
            ax.yaxis.set_minor_formatter(mticker.NullFormatter())
            ylim = (bottom / 1.15, top * 1.15)
        else:
            pad = 0.06 * (top - bottom if top > bottom else 1.0)
            ylim = (bottom - pad, top + pad)
        ax.set_ylim(*ylim)
        band_lo = lower if np.isfinite(lower) else ylim[0]
        ax.axhspan(band_lo, upper, color="C2", alpha=0.15, lw=0, label="healthy range (no alarm)")
        ax.axhline(upper, color="C2", ls="--", lw=1.0)
        if np.isfinite(lower):
            ax.axhline(lower, color="C2", ls="--", lw=1.0)
        first = float(ds["earliest_detection_level"].sel(signal=signal, indicator=name))
        if math.isfinite(first):
            ax.axvline(first, color="C3", ls=":", lw=1.4, label="earliest detection")
            ax.text(
                first,
                0.97,
                f" {first:.1f} %",
                transform=ax.get_xaxis_transform(),
                color="C3",
                va="top",
                ha="left",
                fontsize=9,
            )
            verdict = f"detected from {first:.2f} %"
        else:
            verdict = "not detected"
        display = INDICATORS[name].display_name
        ylabel = display if not unit_text else f"{display} [{unit_text}]"
        if ax.get_yscale() == "log":
            ylabel += " (log scale)"
        ax.set_ylabel(ylabel)
        tails = "two-sided" if direction == "both" else "one-sided, up"
        ax.set_title(
            f"{display}, {SIGNAL_NAMES.get(signal, signal)}\n{verdict} ({tails})",
            loc="left",
            fontsize=10,
        )
    for ax in axes[len(panels) :]:
        ax.axis("off")
    for ax in axes[: len(panels)]:
        ax.set_xlabel("crack level [%]")
        ax.tick_params(labelbottom=True)
        ax.set_xlim(-1, float(levels.max()) + 1)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncols=len(labels))
    snr_text = "no noise" if math.isinf(snr) else f"SNR {snr:g} dB"
    fig.suptitle(
        f"Indicators of {noise.sizes['realization']} noisy campaigns at {snr_text}: detection "
        f"where ≥ {required:.0%} of the realizations leave the healthy range\n(false-alarm rate "
        f"{alpha:g}: two-sided thresholds {alpha / 2:g} in each tail, one-sided {alpha:g} in the "
        "upper tail)"
    )
    return fig
