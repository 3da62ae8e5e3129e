"""Figure 4.8: pinion vertical displacement y1 at later crack levels (nearest 50-79 %)."""

import xarray as xr
from matplotlib.figure import Figure

from gearcrack.plotting._common import stacked_levels

TARGETS = (50.0, 60.0, 70.0, 79.0)  # [percent]; the nearest computed levels are shown
TITLE = "Pinion vertical displacement $y_1$ with a cracked pinion tooth: later crack levels"


def make_figure(signals: xr.Dataset, stiffness: xr.Dataset) -> Figure:
    """y1 minus its mean at the levels nearest ``TARGETS``, stacked on one y scale."""
    return stacked_levels(signals, stiffness, TARGETS, TITLE)
