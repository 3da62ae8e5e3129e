"""The stiffness verification tables: both models against our FE and against ISO 6336.

Beyond the thesis.  ``stiffness_fe.csv``: the single-tooth stiffness (no Hertz) of a pinion tooth
along its path of contact by the FE reference, the thesis's model
(:mod:`gearcrack.mechanics.stiffness`) and ``fillet_foundation``
(:mod:`gearcrack.mechanics.fillet_stiffness`), healthy and cracked.  A crack level is a percentage
of each model's own full crack length; the FE meshes the ``fillet_foundation`` crack (a slit from
the fillet's 30-degree point). ``stiffness_iso6336.csv``: ISO 6336-1 method B c' b and c_gamma_alpha
b beside both models' single-pair maximum and mean k_t.

Two FE readings and two sets of ``fillet_foundation`` rules stand side by side (issue 24):
``fe`` is :mod:`gearcrack.mechanics.cracked_tooth` (the healthy tooth read where the line of
action crosses the centre line, plus what the crack adds to the load's own displacement, the
crack's faces in frictionless contact), ``fe_crossing`` the earlier reference
(:func:`gearcrack.mechanics.fe.tooth_stiffness`: read at the crossing point also when cracked,
faces free to pass through each other); ``fillet_foundation`` has the study default rules
(:mod:`gearcrack.mechanics.crack_rules`), ``fillet_foundation_fe_energy`` the same rules with
the ``fe_energy`` section rule (the crack's compliance from the FE's own stress intensity
factors, :mod:`gearcrack.mechanics.crack_energy`), ``fillet_foundation_tian`` the thesis's
(:data:`~gearcrack.mechanics.crack_rules.THESIS_RULES`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from gearcrack.mechanics import cracked_tooth, fe, iso6336
from gearcrack.mechanics import fillet_stiffness as ff
from gearcrack.mechanics import stiffness as th
from gearcrack.mechanics.crack_rules import THESIS_RULES
from gearcrack.mechanics.geometry import GearPair
from gearcrack.mechanics.stiffness import Crack

#: The quadrature options both models take (a study's ``stiffness.quadrature_nodes`` and
#: ``stiffness.min_section_fraction``, by the models' own names).
QUADRATURE = ("nodes", "min_section_fraction")

FE_FIELDS = (
    "gear",
    "crack_level",
    "contact_position",
    "fe",
    "fe_crossing",
    "thesis",
    "fillet_foundation",
    "fillet_foundation_fe_energy",
    "fillet_foundation_tian",
    "unit",
)
CONVERGENCE_FIELDS = (
    "gear",
    "crack_level",
    "element_size",
    "nodes",
    "elements",
    "contact_position",
    "fe",
    "change_from_coarser",
    "unit",
)
ISO_FIELDS = (
    "pinion_teeth",
    "gear_teeth",
    "contact_ratio",
    "iso_single_stiffness",
    "iso_mesh_stiffness",
    "thesis_single_pair_max",
    "thesis_mean",
    "fillet_foundation_single_pair_max",
    "fillet_foundation_mean",
    "thesis_mean_over_iso",
    "fillet_foundation_mean_over_iso",
    "unit",
)


def contact_alpha1(pair: GearPair, positions: np.ndarray) -> np.ndarray:
    """Pinion alpha_1 at fractions 0-1 of the single tooth's path of contact [rad]."""
    return pair.alpha1_along_path(positions)


def crack_at(q1_max: float, percent: float, angle: float) -> Crack:
    """The crack at ``percent`` of the full length 2 q1_max, split into q1 and q2."""
    total = percent / 100 * 2 * q1_max
    return Crack(min(total, q1_max), max(total - q1_max, 0.0), angle)


def analytical(
    pair: GearPair,
    model: ff.FilletModel,
    alpha1,
    percent: float,
    angle: float,
    quadrature: Mapping[str, Any],
):
    """Single-tooth stiffness of the pinion (no Hertz) by both models at one crack level.

    ``fillet_foundation`` with ``model``'s own rules; ``quadrature`` holds ``nodes`` and
    ``min_section_fraction`` (a study's ``stiffness`` settings, :data:`QUADRATURE`).
    """
    options = {key: quadrature[key] for key in QUADRATURE}
    thesis_crack = crack_at(pair.q1_max(angle), percent, angle)
    offset, through, alpha_g = th.crack_parameters(pair, thesis_crack)
    thesis = 1 / sum(
        th.tooth_compliance(
            alpha1,
            pair.alpha2_pinion,
            pair.youngs_modulus,
            pair.face_width,
            pair.poisson_ratio,
            crack_offset=offset,
            crack_through=through,
            alpha_g=alpha_g,
            **options,
        )
    )
    fillet_crack = crack_at(model.q1_max(angle), percent, angle)
    fillet = 1 / ff.single_tooth_compliance(model, alpha1, [fillet_crack], **options)[0]
    return thesis, fillet, fillet_crack


def fe_rows(
    gear: str,
    pair: GearPair,
    model: ff.FilletModel,
    settings: dict[str, Any],
    quadrature: Mapping[str, Any],
) -> list[dict[str, Any]]:
    """Rows of stiffness_fe.csv for one gear: every crack level and contact position.

    ``settings`` are the verification's ``fe`` settings, ``quadrature`` the models' (see
    :func:`analytical`); ``model`` carries the rules of the ``fillet_foundation`` column, the
    ``_fe_energy`` column has them with the ``fe_energy`` section rule, the ``_tian`` column
    the thesis's rules.
    """
    angle = math.radians(settings["crack_angle_deg"])
    positions = np.linspace(0, 1, settings["contact_positions"])
    alpha1 = contact_alpha1(pair, positions)
    spacing = settings["element_size_modules"] * pair.module
    tian = ff.FilletModel(pair, model.pinion, model.gear, THESIS_RULES)
    fe_energy = ff.FilletModel(
        pair,
        model.pinion,
        model.gear,
        dataclasses.replace(model.rules, section_rule="fe_energy"),
        energy=cracked_tooth.energy_source(),
    )
    healthy = cracked_tooth.tooth_response(
        model, alpha1, None, spacing=spacing, plane=settings["plane"]
    )
    rows = []
    for percent in settings["crack_levels_percent"]:
        thesis, fillet, crack = analytical(pair, model, alpha1, percent, angle, quadrature)
        _, fillet_tian, _ = analytical(pair, tian, alpha1, percent, angle, quadrature)
        _, fillet_fe, _ = analytical(pair, fe_energy, alpha1, percent, angle, quadrature)
        cracked = crack if percent > 0 else None
        old = fe.tooth_stiffness(model, alpha1, cracked, spacing=spacing, plane=settings["plane"])
        new = tooth_reference(model, alpha1, cracked, spacing, settings["plane"], healthy)
        for i, position in enumerate(positions):
            rows.append(
                {
                    "gear": gear,
                    "crack_level": float(percent),
                    "contact_position": float(position),
                    "fe": float(new.stiffness[i]),
                    "fe_crossing": float(old.stiffness[i]),
                    "thesis": float(thesis[i]),
                    "fillet_foundation": float(fillet[i]),
                    "fillet_foundation_fe_energy": float(fillet_fe[i]),
                    "fillet_foundation_tian": float(fillet_tian[i]),
                    "unit": "N m-1",
                }
            )
    return rows


def tooth_reference(model, alpha1, crack, spacing, plane, healthy=None) -> fe.FEResult:
    """The FE single-tooth stiffness of :mod:`gearcrack.mechanics.cracked_tooth` [N/m].

    ``healthy`` (the healthy tooth's :class:`~gearcrack.mechanics.cracked_tooth.ToothResponse`
    on the same positions) is solved when not given.
    """
    if healthy is None:
        healthy = cracked_tooth.tooth_response(model, alpha1, None, spacing=spacing, plane=plane)
    if crack is None:
        compliance, response = healthy.crossing, healthy
    else:
        polyline = cracked_tooth.straight_crack(model, crack)
        response = cracked_tooth.tooth_response(
            model, alpha1, polyline, spacing=spacing, plane=plane
        )
        compliance = cracked_tooth.cracked_compliance(healthy, response)
    return fe.FEResult(1 / compliance, response.nodes, response.elements, spacing)


def convergence_rows(
    gear: str, pair: GearPair, model: ff.FilletModel, settings: dict[str, Any]
) -> list[dict[str, Any]]:
    """Rows of stiffness_fe_convergence.csv: the FE stiffness on successively finer meshes."""
    angle = math.radians(settings["crack_angle_deg"])
    positions = np.linspace(0, 1, settings["contact_positions"])
    alpha1 = contact_alpha1(pair, positions)
    rows = []
    for percent in settings["convergence_crack_levels_percent"]:
        crack = crack_at(model.q1_max(angle), percent, angle) if percent > 0 else None
        previous = None
        for size in settings["convergence_element_sizes_modules"]:
            result = tooth_reference(model, alpha1, crack, size * pair.module, settings["plane"])
            labels = {"gear": gear, "crack_level": float(percent)}
            rows += mesh_rows(labels, result, positions, previous)
            previous = result.stiffness
    return rows


def mesh_rows(
    labels: dict[str, Any],
    result: fe.FEResult,
    positions: np.ndarray,
    previous: np.ndarray | None,
) -> list[dict[str, Any]]:
    """One row of a convergence table per contact position.

    Each holds ``labels``, the mesh, the FE stiffness and its relative change from the next
    coarser mesh's (``previous``; None on the coarsest).
    """
    rows = []
    for i, position in enumerate(positions):
        change = None if previous is None else result.stiffness[i] / previous[i] - 1
        rows.append(
            {
                **labels,
                "element_size": result.spacing,
                "nodes": result.nodes,
                "elements": result.elements,
                "contact_position": float(position),
                "fe": float(result.stiffness[i]),
                "change_from_coarser": None if change is None else float(change),
                "unit": "N m-1",
            }
        )
    return rows


def iso_rows(
    base: GearPair,
    pairs: list[tuple[int, int]],
    gearbox: dict[str, Any],
    stiffness: Mapping[str, Any],
    rules,
) -> list[dict[str, Any]]:
    """Rows of stiffness_iso6336.csv: each pair with ``base``'s module, face and material.

    ``stiffness`` holds the models' ``samples_per_mesh`` and :data:`QUADRATURE` (a study's
    ``stiffness`` settings); ``fillet_foundation`` with the
    :class:`~gearcrack.mechanics.crack_rules.CrackRules` ``rules``.
    """
    options = {key: stiffness[key] for key in QUADRATURE}
    samples = stiffness["samples_per_mesh"]
    rows = []
    for z1, z2 in pairs:
        pair = GearPair(
            z1,
            z2,
            base.module,
            base.pressure_angle,
            base.face_width,
            base.youngs_modulus,
            base.poisson_ratio,
            base.addendum_coefficient,
        )
        model = ff.model_from_gearbox(pair, gearbox, rules)
        healthy = [Crack(0.0, 0.0, math.pi / 4)]
        contact = th.contact_alpha1(pair, samples)
        whole = {"samples_per_mesh": samples, "cracked_tooth": 0, **options}
        _, thesis_k = th.mesh_stiffness(pair, healthy, **whole)
        _, fillet_k = model.mesh_stiffness(healthy, **whole)
        iso_single = iso6336.single_stiffness(pair, model.pinion.dedendum_coefficient)
        iso_mesh = iso6336.mesh_stiffness(pair, model.pinion.dedendum_coefficient)
        rows.append(
            {
                "pinion_teeth": z1,
                "gear_teeth": z2,
                "contact_ratio": pair.contact_ratio,
                "iso_single_stiffness": iso_single,
                "iso_mesh_stiffness": iso_mesh,
                "thesis_single_pair_max": float(th.pair_stiffness(pair, contact, **options).max()),
                "thesis_mean": float(thesis_k.mean()),
                "fillet_foundation_single_pair_max": float(
                    ff.pair_stiffness(model, contact, **options).max()
                ),
                "fillet_foundation_mean": float(fillet_k.mean()),
                "thesis_mean_over_iso": float(thesis_k.mean()) / iso_mesh,
                "fillet_foundation_mean_over_iso": float(fillet_k.mean()) / iso_mesh,
                "unit": "N m-1",
            }
        )
    return rows
