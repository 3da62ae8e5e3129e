"""Verification figure: mean mesh stiffness of both models against ISO 6336-1 method B."""

from collections.abc import Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure


def make_figure(rows: Sequence[Mapping[str, str]]) -> Figure:
    """Mean k_t over ISO's c_gamma_alpha b per pair, and the stiffnesses themselves.

    ``rows`` are those of ``stiffness_iso6336.csv`` (strings, as read by :mod:`csv`).
    """
    labels = [f"{r['pinion_teeth']}/{r['gear_teeth']}" for r in rows]
    x = np.arange(len(rows))

    def column(name):
        return np.array([float(r[name]) for r in rows])

    # Both panels: one tick per gear pair along x.
    pair_axis = {"xticks": x, "xticklabels": labels, "xlabel": "pair (pinion/gear teeth)"}
    fig, (ratio, absolute) = plt.subplots(1, 2, figsize=(11, 4.5), layout="constrained")
    ratio.axhspan(0.75, 1.2, color="C2", alpha=0.12, label="target 0.75-1.2")
    ratio.axhline(1, color="0.4", lw=0.8)
    ratio.plot(x, column("thesis_mean_over_iso"), "s--", color="C3", label="thesis model")
    ratio.plot(
        x, column("fillet_foundation_mean_over_iso"), "o-", color="C0", label="fillet_foundation"
    )
    ratio.set(
        **pair_axis,
        ylabel=r"mean $k_t$ / ISO $c_{\gamma\alpha} b$ [-]",
        title="Mean mesh stiffness over ISO 6336-1 method B",
    )
    ratio.legend(fontsize=8)
    for name, style, label in (
        ("iso_mesh_stiffness", "^-", r"ISO $c_{\gamma\alpha} b$ (mean)"),
        ("iso_single_stiffness", "^:", r"ISO $c' b$ (single pair)"),
        ("thesis_mean", "s--", "thesis model, mean"),
        ("fillet_foundation_mean", "o-", "fillet_foundation, mean"),
        ("fillet_foundation_single_pair_max", "o:", "fillet_foundation, single-pair max"),
    ):
        colour = "C3" if name.startswith("thesis") else "C0" if name.startswith("fillet") else "k"
        absolute.plot(x, column(name) / 1e8, style, color=colour, label=label)
    absolute.set(
        **pair_axis,
        ylabel=r"stiffness [$10^8$ N/m]",
        title="Module, face and material of the thesis pair",
        yscale="log",
    )
    absolute.grid(True, which="both", alpha=0.3)
    absolute.legend(fontsize=8)
    return fig
