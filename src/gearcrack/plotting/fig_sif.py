"""Crack verification figure: our FE's stress intensity factors against the handbook."""

from collections.abc import Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from gearcrack.mechanics import handbook


def make_figure(sif: Sequence[Mapping[str, str]], tooth: Sequence[Mapping[str, str]]) -> Figure:
    """F(a/W) of the edge-cracked strip (FE points, handbook lines); the tooth's energy check.

    ``sif`` and ``tooth`` are the rows of ``sif.csv`` and ``sif_tooth.csv`` (strings).  The
    fourth panel sets the ``compliance`` rule's release rate beside the FE's K_I^2 + K_II^2.
    """
    fig, (left, middle, right, rule) = plt.subplots(1, 4, figsize=(20, 4.8), layout="constrained")
    for i, case in enumerate(handbook.CASES):
        _strip_panels(left, middle, sif, case, f"C{i}")
    left.set(
        xlabel="crack depth a / W [-]",
        ylabel="geometry factor F = K / (sigma sqrt(pi a)) [-]",
        title="edge-cracked strip",
    )
    left.legend(fontsize=8)
    middle.axhspan(-3, 3, color="C2", alpha=0.12, label="target 3 %")
    middle.axhline(0, color="0.4", lw=0.8)
    middle.set(
        xlabel="crack depth a / W [-]",
        ylabel="FE / handbook - 1 [%]",
        title="K_I, and the compliance the crack adds",
    )
    middle.legend(fontsize=8)
    _tooth_panel(right, tooth)
    _rule_panel(rule, tooth)
    for ax in (left, middle, right, rule):
        ax.grid(True, alpha=0.3)
    return fig


def _strip_panels(left, middle, sif, case: str, colour: str) -> None:
    """F(a/W) (handbooks as lines, FE as points) and the relative errors of one case."""
    ratios = np.linspace(0.02, 0.7, 200)
    left.plot(
        ratios,
        handbook.geometry_factor(case, ratios),
        "-",
        color=colour,
        label=f"{case}: Tada, Paris & Irwin",
    )
    if case == "bending":
        short = ratios[ratios <= 0.6]
        left.plot(
            short,
            handbook.brown_srawley_bending(short),
            "--",
            color=colour,
            lw=1,
            label="bending: Brown & Srawley",
        )
    rows = [r for r in sif if r["case"] == f"{case} K_I"]
    a = np.array([float(r["a_over_w"]) for r in rows])
    ratio = np.array([float(r["fe"]) / float(r["handbook"]) for r in rows])
    left.plot(
        a, handbook.geometry_factor(case, a) * ratio, "o", color=colour, label=f"{case}: our FE"
    )
    for name, marker in (("K_I", "o"), ("compliance", "s"), ("K_I (Brown & Srawley)", "^")):
        chosen = [r for r in sif if r["case"] == f"{case} {name}"]
        if chosen:
            middle.plot(
                [float(r["a_over_w"]) for r in chosen],
                [100 * float(r["relative_error"]) for r in chosen],
                marker + "-",
                color=colour,
                label=f"{case}, {name.replace('compliance', 'Delta C')}",
            )


def _tooth_panel(ax, tooth) -> None:
    """The tooth's compliance increase (FE points) and the energy-release integral (lines)."""
    for i, (position, rows) in enumerate(_by_position(tooth)):
        level = [float(r["crack_level"]) for r in rows]
        ax.plot(
            level,
            [1e9 * float(r["fe_compliance_change"]) for r in rows],
            "o",
            color=f"C{i}",
            label=f"position {position:g}",
        )
        ax.plot(
            level, [1e9 * float(r["energy_compliance_change"]) for r in rows], "-", color=f"C{i}"
        )
    ax.plot([], [], "ko", label="FE: cracked - healthy")
    ax.plot([], [], "k-", label="(2 L / E) int (K_I^2 + K_II^2) da")
    ax.set(
        xlabel="crack level [%]",
        ylabel="compliance added by the crack [nm/N]",
        title="cracked pinion tooth: the energy-release identity",
    )
    ax.legend(fontsize=7, ncol=2)


def _rule_panel(ax, tooth) -> None:
    """The compliance rule's release rate over the FE's; filled where the FE's crack is open."""
    for i, (position, rows) in enumerate(_by_position(tooth)):
        level = np.array([float(r["crack_level"]) for r in rows])
        ratio = np.array([float(r["rule_release"]) / float(r["fe_release"]) for r in rows])
        fe_open = np.array([r["fe_open"] == "1" for r in rows])
        ax.semilogy(level, ratio, "-", color=f"C{i}", lw=1, label=f"position {position:g}")
        ax.semilogy(level[fe_open], ratio[fe_open], "o", color=f"C{i}", ms=4)
        ax.semilogy(level[~fe_open], ratio[~fe_open], "o", mfc="none", color=f"C{i}", ms=4)
    ax.plot([], [], "ko", ms=4, label="FE crack open at its tip")
    ax.plot([], [], "ko", mfc="none", ms=4, label="FE crack closed (K_I = 0)")
    ax.axhline(1, color="0.4", lw=0.8)
    ax.set(
        xlabel="crack level [%]",
        ylabel="rule's release / FE's K_I^2 + K_II^2 [-]",
        title="compliance rule against the FE, per unit crack length",
        ylim=(1e-3, 10),
    )
    ax.legend(fontsize=7, ncol=2, loc="lower left")


def _by_position(tooth):
    """(position, rows) of ``sif_tooth.csv``, positions ascending."""
    positions = sorted({float(r["contact_position"]) for r in tooth})
    return [(p, [r for r in tooth if float(r["contact_position"]) == p]) for p in positions]
