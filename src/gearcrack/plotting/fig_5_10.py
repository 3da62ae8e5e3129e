"""Figure 5.10: spectral kurtosis (eq 5.6) of the baseline datasets (section 5.3)."""

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from gearcrack.plotting.fig_5_8 import sk_axes


def make_figure(indicators: xr.Dataset) -> Figure:
    """Baseline spectral kurtosis against frequency, the largest value annotated."""
    values = indicators["baseline_spectral_kurtosis"].to_numpy()
    freq = indicators["frequency"].to_numpy()
    members = indicators["crack_level"].to_numpy()[indicators["baseline_member"]]
    fig, ax = plt.subplots(figsize=(9, 5), layout="constrained")
    sk_axes(ax, freq, values, 1)
    below = np.mean(values[np.isfinite(values)] < 3) * 100
    ax.set_title(
        f"Baseline of {members.size} datasets (crack levels "
        f"{', '.join(f'{p:g}' for p in members)} %); {below:.0f} % of the bins below 3"
    )
    fig.suptitle("Figure 5.10: spectral kurtosis of the baseline")
    return fig
