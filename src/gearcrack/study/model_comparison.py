"""The thesis's stiffness model beside ``fillet_foundation``: a section of validation.md.

Beyond the thesis.  For the thesis study and its companion ``thesis_fillet_foundation`` (the
same gearbox and settings, the realistic stiffness model): the healthy mesh stiffness k_t
beside ISO 6336-1's c_gamma_alpha b, the undamped natural frequencies of the 6-DOF model of
eqs 4.1-4.6 at each model's mean healthy k_t, and the earliest-detection tables side by side.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from gearcrack import io
from gearcrack.mechanics import iso6336
from gearcrack.mechanics.geometry import GearPair

if TYPE_CHECKING:
    import xarray as xr

    from gearcrack.dynamics.model import GearboxModel


def natural_frequencies(model: GearboxModel, mesh_stiffness: float) -> np.ndarray:
    """Undamped natural frequencies of eqs 4.1-4.6 at a constant mesh stiffness [Hz].

    sqrt(eig(M^-1 K)) / 2 pi with K = bearings and couplings + k_t g g^T, the mesh coupled as
    Newton's third law has it (symmetric K: real frequencies; the printed sign of modelling note 14
    makes K non-symmetric and pairs two modes into a complex pair); the rigid-body rotation
    (0 Hz) is left out.
    """
    g = model.deflection_vector
    stiffness = model.support_stiffness + mesh_stiffness * np.outer(g, g)
    eigenvalues = np.linalg.eigvalsh(
        np.diag(np.diag(model.mass_matrix) ** -0.5)
        @ stiffness
        @ np.diag(np.diag(model.mass_matrix) ** -0.5)
    )
    frequencies = np.sort(np.sqrt(np.abs(eigenvalues))) / (2 * np.pi)
    return frequencies[1:]


def read_detection(path: str | Path) -> dict[tuple[str, str], str]:
    """(signal, indicator) -> earliest detection level [percent] or '-' from detection.csv."""
    rows = io.read_rows_csv(path)
    return {
        (row["signal"], row["indicator"]): (
            f"{float(row['first_level_percent']):.1f}" if row["first_level_percent"] else "-"
        )
        for row in rows
    }


def comparison_markdown(
    pair: GearPair,
    model: GearboxModel,
    thesis_stiffness: xr.Dataset,
    fillet_stiffness: xr.Dataset,
    detections: dict[str, str | Path],
    companion: str,
) -> str:
    """The section: k_t, natural frequencies, detection tables of both models (Markdown).

    ``detections`` maps a column title to a detection.csv; the first is the thesis model's.
    """
    healthy = {
        "thesis": thesis_stiffness["mesh_stiffness"].isel(crack_level=0).to_numpy(),
        "fillet_foundation": fillet_stiffness["mesh_stiffness"].isel(crack_level=0).to_numpy(),
    }
    iso = iso6336.mesh_stiffness(pair, fillet_stiffness.attrs["dedendum_coefficient"])
    lines = [
        "",
        f"## The thesis's stiffness model beside fillet_foundation ({companion})",
        "",
        "Beyond the thesis: the same gearbox and settings with the realistic mesh stiffness "
        "(the rack-generated tooth with its root fillet on a flexible gear body, "
        "`stiffness.model: fillet_foundation`, gearcrack.mechanics.fillet_stiffness).  Natural "
        "frequencies: the undamped 6-DOF model of eqs 4.1-4.6 at each model's mean healthy k_t, "
        "with the Newton-consistent mesh coupling.",
        "",
        "| quantity | thesis model | fillet_foundation | ratio | unit |",
        "|---|---|---|---|---|",
    ]

    def row(name, a, b, unit, fmt="{:.4g}"):
        lines.append(f"| {name} | {fmt.format(a)} | {fmt.format(b)} | {b / a:.3f} | {unit} |")

    for name, reduce in (("mean", np.mean), ("minimum", np.min), ("maximum", np.max)):
        row(
            f"healthy k_t, {name}",
            reduce(healthy["thesis"]),
            reduce(healthy["fillet_foundation"]),
            "N m-1",
        )
    row(
        "mean k_t / ISO 6336-1 c_gamma_alpha b",
        healthy["thesis"].mean() / iso,
        healthy["fillet_foundation"].mean() / iso,
        "1",
        "{:.3f}",
    )
    thesis_f = natural_frequencies(model, float(healthy["thesis"].mean()))
    fillet_f = natural_frequencies(model, float(healthy["fillet_foundation"].mean()))
    for i, (a, b) in enumerate(zip(thesis_f, fillet_f, strict=True), start=1):
        row(f"natural frequency {i}", a, b, "Hz", "{:.1f}")
    lines += [
        "",
        f"ISO 6336-1 method B gives c_gamma_alpha b = {iso:.4g} N m-1 for this pair.",
        "",
        "Earliest detection level [percent of each model's full crack] (cf. Table 5.1):",
        "",
    ]
    tables = {title: read_detection(path) for title, path in detections.items()}
    keys = list(next(iter(tables.values())))
    lines.append("| signal | indicator | " + " | ".join(tables) + " |")
    lines.append("|---|---|" + "---|" * len(tables))
    for signal, indicator in keys:
        cells = [table.get((signal, indicator), "n/a") for table in tables.values()]
        lines.append(f"| {signal} | {indicator} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"
