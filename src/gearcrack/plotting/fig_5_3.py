"""Figure 5.3: the indicators of Figure 5.1 on the Method 1 residuals (section 5.2.1)."""

import xarray as xr
from matplotlib.figure import Figure

from gearcrack.plotting.fig_5_1 import indicator_figure


def make_figure(indicators: xr.Dataset) -> Figure:
    """S_alpha, S_r, kurtosis, RMS (% change) and FGP, FGP1 of the Method 1 residuals."""
    variant = indicators.attrs.get("method1_variant", "two_sided").replace("_", "-")
    return indicator_figure(
        indicators,
        "residual_method1",
        rf"Figure 5.3: indicators of the Method 1 residuals ({variant}; "
        rf"{indicators.attrs.get('n_mesh_harmonics', 8)} $f_m$, "
        rf"{indicators.attrs.get('n_shaft_harmonics', 10)} $f_1$ harmonics removed)",
        split_rms=False,
    )
