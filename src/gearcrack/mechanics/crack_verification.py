"""The crack verification tables (``snakemake -j2 crack_verification``), beyond the thesis.

``sif.csv``: our FE (:mod:`gearcrack.mechanics.fracture`) against the handbook's edge-cracked
strip (:mod:`gearcrack.mechanics.handbook`) in bending and tension: K_I, and the compliance the
slit adds (cracked minus uncracked) against the energy-release integral of the handbook's K;
in shear, a deep crack's K_II sqrt(b) / Q against the handbook's deep-crack limit.
``sif_convergence.csv``: K_I (K_II in shear) on successively finer meshes.  ``sif_tooth.csv``:
the cracked pinion tooth's compliance increase against the energy-release integral of its own
FE K_I and K_II along the crack (the same identity on the gear), and beside the FE's
K_I^2 + K_II^2 the ``compliance`` rule's release rate at the same crack and load
(:class:`gearcrack.mechanics.crack_rules.TipStrip`).  ``crack_path.csv``: the paths grown by
:mod:`gearcrack.mechanics.crack_path` for the backup ratios of Lewicki & Ballarini (1997) and
for a solid pinion beside its configured straight crack.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from gearcrack.mechanics import crack_path, cracked_tooth, fracture, handbook
from gearcrack.mechanics.crack_rules import TipStrip
from gearcrack.mechanics.fillet_stiffness import FilletModel
from gearcrack.mechanics.verification import contact_alpha1, crack_at

SIF_FIELDS = ("case", "a_over_w", "fe", "handbook", "relative_error", "unit")

#: sif.csv's name of the shear rows: K_II sqrt(b) / Q against the handbook's deep-crack limit.
DEEP_SHEAR_CASE = "shear K_II sqrt(b)/Q"
CONVERGENCE_FIELDS = (
    "case",
    "a_over_w",
    "element_size",
    "nodes",
    "k",
    "change_from_coarser",
    "unit",
)
TOOTH_FIELDS = (
    "crack_level",
    "contact_position",
    "k_i",
    "k_ii",
    "fe_compliance_change",
    "energy_compliance_change",
    "relative_error",
    "fe_release",
    "rule_release",
    "fe_open",
    "rule_open",
    "unit_k",
    "unit_compliance",
    "unit_release",
)


def _material(settings: dict[str, Any]) -> fracture.Material:
    return fracture.Material(
        settings["youngs_modulus_pa"], settings["poisson_ratio"], settings["plane"]
    )


def strip_results(settings: dict[str, Any]) -> dict[tuple[str, float, float], fracture.StripResult]:
    """FE of the strip for every case, a/W (0: uncracked) and element size of ``settings``."""
    material = _material(settings)
    width, half = settings["width_m"], settings["half_length_m"]
    cases = [(case, 0.0) for case in handbook.CASES] + _cracked_cases(settings)
    return {
        (case, ratio, size): fracture.strip_response(
            case, ratio, width, half, size * width, material
        )
        for case, ratio in cases
        for size in settings["element_sizes_of_width"]
    }


def _cracked_cases(settings: dict[str, Any]) -> list[tuple[str, float]]:
    """(case, a/W) of every cracked strip: bending and tension at ``a_over_w``, shear deep."""
    cases = [(case, ratio) for case in handbook.CASES for ratio in settings["a_over_w"]]
    return cases + [(handbook.SHEAR_CASE, ratio) for ratio in settings["shear_a_over_w"]]


def _deep_shear(result: fracture.StripResult, ratio: float, width: float) -> float:
    """K_II sqrt(b) / Q of the strip in shear (Q = 1 N/m), b = W - a the ligament [-]."""
    return result.k_ii * math.sqrt((1 - ratio) * width)


def sif_rows(settings: dict[str, Any], results) -> list[dict[str, Any]]:
    """Rows of sif.csv: K_I and the compliance change of each case and a/W (finest mesh).

    ``results`` from :func:`strip_results`.  Bending K_I also against Brown & Srawley.
    """
    material = _material(settings)
    width = settings["width_m"]
    finest = settings["element_sizes_of_width"][-1]
    rows = []
    for case in handbook.CASES:
        base = results[case, 0.0, finest]
        unit_k = "Pa m0.5 per N/m" if case == "tension" else "Pa m0.5 per N m/m"
        unit_c = "m/N per m" if case == "tension" else "rad/(N m) per m"
        for ratio in settings["a_over_w"]:
            fe = results[case, ratio, finest]
            k = float(handbook.stress_intensity(case, ratio * width, width, 1.0))
            dc = handbook.compliance(case, ratio * width, width, material.e_prime)
            checks = [
                ("K_I", fe.k_i, k, unit_k),
                ("compliance", fe.compliance - base.compliance, dc, unit_c),
            ]
            if case == "bending":
                other = k * float(
                    handbook.brown_srawley_bending(ratio) / handbook.geometry_factor(case, ratio)
                )
                checks.append(("K_I (Brown & Srawley)", fe.k_i, other, unit_k))
            for name, ours, theirs, unit in checks:
                rows.append(
                    {
                        "case": f"{case} {name}",
                        "a_over_w": ratio,
                        "fe": ours,
                        "handbook": theirs,
                        "relative_error": ours / theirs - 1,
                        "unit": unit,
                    }
                )
    for ratio in settings["shear_a_over_w"]:
        ours = _deep_shear(results[handbook.SHEAR_CASE, ratio, finest], ratio, width)
        rows.append(
            {
                "case": DEEP_SHEAR_CASE,
                "a_over_w": ratio,
                "fe": ours,
                "handbook": handbook.DEEP_SHEAR_FACTOR,
                "relative_error": ours / handbook.DEEP_SHEAR_FACTOR - 1,
                "unit": "-",
            }
        )
    return rows


def sif_convergence_rows(settings: dict[str, Any], results) -> list[dict[str, Any]]:
    """Rows of sif_convergence.csv: K_I of each case and a/W (K_II in shear) on each size."""
    width = settings["width_m"]
    rows = []
    for case, ratio in _cracked_cases(settings):
        previous = None
        for size in settings["element_sizes_of_width"]:
            fe = results[case, ratio, size]
            k = fe.k_ii if case == handbook.SHEAR_CASE else fe.k_i
            rows.append(
                {
                    "case": case,
                    "a_over_w": ratio,
                    "element_size": size * width,
                    "nodes": fe.nodes,
                    "k": k,
                    "change_from_coarser": None if previous is None else k / previous - 1,
                    "unit": "Pa m0.5",
                }
            )
            previous = k
    return rows


def tooth_energy_rows(model: FilletModel, settings: dict[str, Any]) -> list[dict[str, Any]]:
    """Rows of sif_tooth.csv: compliance change cracked - healthy against (2L/E) int K^2 da.

    The straight crack of the stiffness verification at ``settings["levels_percent"]``; the K of
    the levels are integrated by the trapezoid rule from the healthy tooth (K^2 ~ a near a = 0).
    ``fe_release`` is K_I^2 + K_II^2, ``rule_release`` the ``compliance`` rule's
    :meth:`~gearcrack.mechanics.crack_rules.TipStrip.release` (both per newton squared), and
    ``fe_open`` / ``rule_open`` whether each has the crack open at its tip (K_I > 0).
    """
    pair = model.pair
    angle = math.radians(settings["crack_angle_deg"])
    positions = np.asarray(settings["contact_positions"], dtype=float)
    alpha1 = contact_alpha1(pair, positions)
    spacing = settings["element_size_modules"] * pair.module
    healthy = cracked_tooth.tooth_response(model, alpha1, None, spacing=spacing, plane="stress")
    levels = np.asarray(settings["levels_percent"], dtype=float)
    lengths = levels / 100 * model.full_crack_length(angle)
    k_i, k_ii, change = [], [], []
    for percent in levels:
        crack = cracked_tooth.straight_crack(model, crack_at(model.q1_max(angle), percent, angle))
        response = cracked_tooth.tooth_response(
            model, alpha1, crack, spacing=spacing, plane="stress"
        )
        k_i.append(response.k_i)
        k_ii.append(response.k_ii)
        change.append(response.load - healthy.load)
    k2 = np.vstack([np.zeros(len(alpha1)), np.array(k_i) ** 2 + np.array(k_ii) ** 2])
    a = np.concatenate([[0.0], lengths])
    integral = np.concatenate(
        [
            np.zeros((1, len(alpha1))),
            np.cumsum(0.5 * (k2[1:] + k2[:-1]) * np.diff(a)[:, None], axis=0),
        ]
    )[1:]
    energy = 2 * pair.face_width / pair.youngs_modulus * integral
    rule_release, rule_open = TipStrip(model, alpha1[None, :]).release(lengths[:, None], angle)
    rows = []
    for j, percent in enumerate(levels):
        for p, position in enumerate(positions):
            rows.append(
                {
                    "crack_level": float(percent),
                    "contact_position": float(position),
                    "k_i": float(k_i[j][p]),
                    "k_ii": float(k_ii[j][p]),
                    "fe_compliance_change": float(change[j][p]),
                    "energy_compliance_change": float(energy[j, p]),
                    "relative_error": float(energy[j, p] / change[j][p] - 1),
                    "fe_release": float(k2[j + 1, p]),
                    "rule_release": float(rule_release[j, p]),
                    "fe_open": int(k_i[j][p] > 0),
                    "rule_open": int(rule_open[j, p]),
                    "unit_k": "Pa m0.5 N-1",
                    "unit_compliance": "m N-1",
                    "unit_release": "Pa2 m N-2",
                }
            )
    return rows


def path_rows(
    case: str,
    model: FilletModel,
    backup_ratio: float | None,
    expected: str,
    settings: dict[str, Any],
) -> list[dict[str, Any]]:
    """Rows of crack_path.csv for one grown path (one row per polyline point)."""
    module = model.pair.module
    height = (model.pinion.addendum_coefficient + model.pinion.dedendum_coefficient) * module
    path = crack_path.grow_crack(
        model,
        spacing=settings["element_size_modules"] * module,
        plane="stress",
        backup_ratio=backup_ratio,
        initial_length=settings["initial_length_of_height"] * height,
        step=settings["step_of_height"] * height,
        max_steps=settings["max_steps"],
    )
    lengths = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(path.points, axis=0).T))])
    rows = []
    for i, (x, y) in enumerate(path.points):
        at_tip = i - 1 if i > 0 else None
        rows.append(
            {
                "case": case,
                "backup_ratio": "solid" if backup_ratio is None else backup_ratio,
                "step": i,
                "x": float(x),
                "y": float(y),
                "crack_length": float(lengths[i]),
                "k_i": None if at_tip is None else float(path.k_i[at_tip]),
                "k_ii": None if at_tip is None else float(path.k_ii[at_tip]),
                "kink_angle": None if at_tip is None else float(path.kink[at_tip]),
                "outcome": path.outcome,
                "expected": expected,
                "unit": "m, Pa m0.5 N-1, rad",
            }
        )
    return rows


def straight_rows(case: str, model: FilletModel, settings: dict[str, Any]) -> list[dict[str, Any]]:
    """The configured straight crack (start, and tip at the largest level) as crack_path rows."""
    angle = math.radians(settings["crack_angle_deg"])
    largest = crack_at(model.q1_max(angle), settings["straight_level_percent"], angle)
    points = np.array([model.crack_start(), model.crack_tip(largest)])
    lengths = [0.0, largest.q1 + largest.q2]
    return [
        {
            "case": case,
            "backup_ratio": "solid",
            "step": i,
            "x": float(x),
            "y": float(y),
            "crack_length": float(lengths[i]),
            "k_i": None,
            "k_ii": None,
            "kink_angle": None,
            "outcome": "configured",
            "expected": "configured",
            "unit": "m, Pa m0.5 N-1, rad",
        }
        for i, (x, y) in enumerate(points)
    ]
