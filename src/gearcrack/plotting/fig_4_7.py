"""Figure 4.7: pinion vertical displacement y1 at early crack levels (nearest 0-40 %).

At these levels a cracked signal differs from the healthy one by a few nanometres, so the healthy
trace would hide under it; a bottom panel shows the change from healthy of each level instead.
"""

import xarray as xr
from matplotlib.figure import Figure

from gearcrack.plotting._common import stacked_levels

TARGETS = (0.0, 10.0, 20.0, 30.0, 40.0)  # [percent]; the nearest computed levels are shown
TITLE = "Pinion vertical displacement $y_1$ with a cracked pinion tooth: early crack levels"


def make_figure(signals: xr.Dataset, stiffness: xr.Dataset) -> Figure:
    """y1 minus its mean at the levels nearest ``TARGETS``, stacked on one y scale."""
    return stacked_levels(signals, stiffness, TARGETS, TITLE, change_panel=True)
