"""Verification figure: single-tooth stiffness along the path of contact, FE and both models.

Issue 24 sets the earlier comparison beside the new ones: ``fillet_foundation_tian`` (the
thesis's rules) against ``fe_crossing`` (the earlier FE reading), and ``fillet_foundation``
with the default rules and with the ``fe_energy`` section rule against ``fe``
(:mod:`gearcrack.mechanics.cracked_tooth`).
"""

from collections.abc import Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from gearcrack.mechanics.verification import FE_FIELDS

#: The stiffness columns of ``stiffness_fe.csv``.
MODELS = tuple(f for f in FE_FIELDS if f not in ("gear", "crack_level", "contact_position", "unit"))
#: The error panels below the stiffness: (model column, FE column, title, y limits [%]).
PANELS = (
    (
        "fillet_foundation_fe_energy",
        "fe",
        "fe_energy rule (the FE's own K) against the FE",
        (-30, 30),
    ),
    (
        "fillet_foundation",
        "fe",
        "default rules (compliance: the tip strip) against the FE",
        (-30, 30),
    ),
    (
        "fillet_foundation_tian",
        "fe_crossing",
        "before: Tian's rule, contact reading against the FE at the crossing",
        (-100, 60),
    ),
)


def make_figure(rows: Sequence[Mapping[str, str]]) -> Figure:
    """Per gear: the stiffness (FE points, models) and fillet_foundation's error vs FE, old and new.

    ``rows`` are those of ``stiffness_fe.csv`` (strings, as read by :mod:`csv`).  The thesis
    model's error (up to a hundredfold near the root) is in the table, off this scale.
    """
    gears = list(dict.fromkeys(row["gear"] for row in rows))
    levels = sorted({float(row["crack_level"]) for row in rows})
    fig, axes = plt.subplots(
        1 + len(PANELS),
        len(gears),
        figsize=(5.8 * len(gears), 3.4 + 2.6 * len(PANELS)),
        layout="constrained",
        squeeze=False,
        height_ratios=(3,) + (2,) * len(PANELS),
    )
    for column, gear in enumerate(gears):
        top = axes[0][column]
        for i, level in enumerate(levels):
            chosen = [r for r in rows if r["gear"] == gear and float(r["crack_level"]) == level]
            x = np.array([float(r["contact_position"]) for r in chosen])
            k = {name: np.array([float(r[name]) for r in chosen]) for name in MODELS}
            colour = f"C{i}"
            top.plot(x, k["fe"] / 1e8, "o", color=colour, label=f"FE, {level:g} %")
            top.plot(x, k["fillet_foundation"] / 1e8, "-", color=colour, label="fillet_foundation")
            top.plot(x, k["thesis"] / 1e8, ":", color=colour, lw=1.2, label="thesis model")
            for row, (name, reference, _, _) in enumerate(PANELS, start=1):
                axes[row][column].plot(
                    x,
                    100 * (k[name] / k[reference] - 1),
                    "o-" if reference == "fe" else "s--",
                    color=colour,
                    label=f"crack {level:g} %",
                )
        top.set(
            ylabel=r"single-tooth stiffness, no Hertz [$10^8$ N/m]",
            title=f"{gear} pinion: FE (points) and both models",
            yscale="log",
        )
        top.grid(True, which="both", alpha=0.3)
        for row, (_, _, title, limits) in enumerate(PANELS, start=1):
            ax = axes[row][column]
            ax.axhspan(-5, 5, color="C2", alpha=0.15, label="healthy target 5 %")
            ax.axhspan(-10, 10, color="C2", alpha=0.08, label="target to 50 %: 10 %")
            ax.axhspan(-20, 20, color="C2", alpha=0.04, label="target to the largest: 20 %")
            ax.axhline(0, color="0.4", lw=0.8)
            ax.set(ylabel="fillet_foundation / FE - 1 [%]", title=title, ylim=limits)
            ax.grid(True, alpha=0.3)
        axes[-1][column].set_xlabel(
            "position along the tooth's path of contact (0 = start, 1 = tip) [-]"
        )
    axes[0][-1].legend(fontsize=7, ncols=2, loc="upper right")
    axes[1][-1].legend(fontsize=7, loc="lower left", ncols=2)
    return fig
