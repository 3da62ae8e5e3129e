"""Figure 5.4: kurtosis and S_alpha, original signal against Method 1 residual, up to 60 %.

Besides the study's Method 1 residual the thesis variant (``residual_method1_thesis``: only the
positive-frequency bins zeroed, the imaginary part of the inverse FFT dropped) is shown, its
indicators computed here from the residuals with the same formulas.
"""

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from gearcrack import indicators as ind
from gearcrack.plotting.fig_5_1 import trend

MAX_LEVEL = 60.0
FUNCTIONS = {"kurtosis": ind.kurtosis, "s_alpha": ind.s_alpha}
TITLES = {"kurtosis": "(a) kurtosis", "s_alpha": r"(b) $S_\alpha$"}


def make_figure(indicators: xr.Dataset, residuals: xr.Dataset) -> Figure:
    """Percent change of kurtosis and S_alpha from the healthy record, 0-60 %."""
    data = trend(indicators, MAX_LEVEL)
    levels = data["crack_level"].to_numpy()
    variant = indicators.attrs.get("method1_variant", "two_sided")
    thesis = residuals["residual_method1_thesis"].sel(crack_level=data["crack_level"])
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.8), sharex=True, layout="constrained")
    for ax, (name, func) in zip(axes, FUNCTIONS.items(), strict=True):
        for signal, color, marker, label in (
            ("original", "C0", "o", "original signal"),
            ("residual_method1", "C3", "s", f"Method 1 residual ({variant.replace('_', '-')})"),
        ):
            change = data["indicator_change"].sel(signal=signal, indicator=name)
            ax.plot(levels, change, color=color, marker=marker, ms=3.5, label=label)
        if variant != "thesis":
            values = func(thesis.transpose("crack_level", "time").to_numpy())
            change = ind.change_from_healthy(values, values[np.argmin(levels)])
            ax.plot(
                levels,
                change,
                color="C4",
                marker="^",
                ms=3.5,
                ls="--",
                label="Method 1 residual, thesis variant",
            )
        ax.axhline(0, color="0.3", lw=0.8)
        ax.set(
            xlabel="crack level [%]",
            ylabel="change from healthy [%]",
            title=TITLES[name],
            xlim=(0, MAX_LEVEL),
        )
        ax.legend(loc="upper left")
    fig.suptitle(
        r"Figure 5.4: kurtosis and $S_\alpha$ of the original signals and the Method 1 residuals"
    )
    return fig
