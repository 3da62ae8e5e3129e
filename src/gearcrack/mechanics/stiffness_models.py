"""The study's choice of mesh-stiffness model (``stiffness.model``) and its checks.

``thesis``: the thesis's cantilever on the base circle (:mod:`gearcrack.mechanics.stiffness`), the
default of the thesis studies, unchanged.  ``fillet_foundation``: the real rack-generated profile on
a flexible body (:mod:`gearcrack.mechanics.fillet_stiffness`), what any other gearbox gets.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from gearcrack.mechanics import fillet_stiffness, iso6336
from gearcrack.mechanics.crack_rules import THESIS_RULES, CrackRules
from gearcrack.mechanics.geometry import GearPair
from gearcrack.mechanics.stiffness import (
    Crack,
    FloatArray,
    contact_alpha1,
    crack_case,
    mesh_stiffness,
    pair_stiffness,
)

#: Options of a coarse healthy k_t, enough for a mean (the stability check, the cautions): 20
#: samples a mesh period; without a crack, the cracked tooth and the section floor play no part.
COARSE_HEALTHY = {"samples_per_mesh": 20, "cracked_tooth": 0, "min_section_fraction": 0.0}

#: The gear pair of the thesis (Table 3.1): teeth, module [m], pressure angle [deg], face [m].
THESIS_PAIR = (19, 48, 0.0254 / 8, 20.0, 0.016)


def fillet_model(
    pair: GearPair, gearbox: dict[str, Any], rules: CrackRules
) -> fillet_stiffness.FilletModel:
    """The ``fillet_foundation`` model of a gearbox file's pair.

    ``rules`` (the study's ``stiffness`` settings, :func:`crack_rules`) matter only for its
    stiffness; its geometry (crack start, q1_max, profile checks) is the same for any, so the
    checks here build it with :data:`THESIS_RULES`.
    """
    return fillet_stiffness.model_from_gearbox(pair, gearbox, rules)


def with_energy(model, source) -> Any:
    """``model`` with the FE table ``source`` if its crack rule is ``fe_energy`` (else as is).

    ``source`` is a :class:`gearcrack.mechanics.crack_energy.EnergySource` or None.
    """
    rules = getattr(model, "rules", None)
    if source is None or rules is None or rules.section_rule != "fe_energy":
        return model
    return dataclasses.replace(model, energy=source)


def crack_rules(stiffness) -> CrackRules:
    """The rules of :mod:`gearcrack.mechanics.crack_rules` from a study's ``stiffness`` settings."""
    return CrackRules(stiffness.crack_section_rule, stiffness.reading_point, stiffness.shear)


@dataclass(frozen=True)
class ThesisModel:
    """``stiffness.model: thesis``: the thesis's cantilever on the base circle (chapter 3).

    The functions of :mod:`gearcrack.mechanics.stiffness` behind the interface of
    :class:`gearcrack.mechanics.fillet_stiffness.FilletModel` (``q1_max``, ``mesh_stiffness``,
    ``pair_stiffness``, ``crack_case``, ``crack_attrs``), so that the study's code calls the
    chosen model the same way whichever it is (:data:`MODELS`).
    """

    pair: GearPair

    def q1_max(self, angle: float) -> float:
        """Crack length to the tooth's centre line [m] (:meth:`GearPair.q1_max`)."""
        return self.pair.q1_max(angle)

    def mesh_stiffness(self, cracks: list[Crack], **options) -> tuple[FloatArray, FloatArray]:
        """:func:`gearcrack.mechanics.stiffness.mesh_stiffness` of this pair (eqs 3.22, 3.49)."""
        return mesh_stiffness(self.pair, cracks, **options)

    def pair_stiffness(
        self, pinion_alpha1: FloatArray, cracks: list[Crack] | None = None, **quadrature
    ) -> FloatArray:
        """:func:`gearcrack.mechanics.stiffness.pair_stiffness` of this pair (eqs 3.1, 3.49)."""
        return pair_stiffness(self.pair, pinion_alpha1, cracks, **quadrature)

    def crack_case(self, crack: Crack) -> int:
        """:func:`gearcrack.mechanics.stiffness.crack_case` of this pair (section 3.3)."""
        return crack_case(self.pair, crack)

    def crack_attrs(self, angle: float) -> dict[str, float | str]:
        """The crack geometry of this model as stiffness.nc attributes (SI)."""
        return {
            "stiffness_model": "thesis",
            "q1_max": self.pair.q1_max(angle),
            "case12_boundary_q1": self.pair.case12_boundary_q1(angle),
            "case34_boundary_q2": self.pair.case34_boundary_q2(angle),
            "full_crack_length": self.pair.full_crack_length(angle),
            "tip_half_thickness": self.pair.tip_half_thickness,
        }


def stiffness_model(
    name: str, pair: GearPair, gearbox: dict[str, Any], rules: CrackRules
) -> ThesisModel | fillet_stiffness.FilletModel:
    """The model ``stiffness.model: name`` of a gearbox file's pair (:data:`MODELS`).

    ``rules`` (the study's ``stiffness`` settings, :func:`crack_rules`) apply to
    ``fillet_foundation``; the thesis's model has its own, Tian's (:data:`THESIS_RULES`).
    """
    return MODELS[name].build(pair, gearbox, rules)


def q1_max(pair: GearPair, gearbox: dict[str, Any], model: str, angle: float) -> float:
    """Crack length to the tooth's centre line in the chosen model [m]."""
    return stiffness_model(model, pair, gearbox, THESIS_RULES).q1_max(angle)


def mesh_stiffness_of(
    pair: GearPair,
    gearbox: dict[str, Any],
    model: str,
    cracks: list[Crack],
    rules: CrackRules,
    **options,
):
    """k_t over one revolution by the chosen model: (theta, stiffness (C, theta))."""
    return stiffness_model(model, pair, gearbox, rules).mesh_stiffness(cracks, **options)


def healthy_pair_stiffness(
    pair: GearPair,
    gearbox: dict[str, Any],
    model: str,
    rules: CrackRules,
    samples_per_mesh: int,
    nodes: int,
):
    """One healthy tooth pair's stiffness along its contact by the chosen model [N/m].

    At the samples of :func:`gearcrack.mechanics.stiffness.contact_alpha1`, computed as
    :func:`mesh_stiffness_of` computes it (the healthy pair that k_t sums, eq 3.22).
    Without a crack the section floor plays no part (``min_section_fraction`` 0).
    """
    contact = contact_alpha1(pair, samples_per_mesh)
    chosen = stiffness_model(model, pair, gearbox, rules)
    return chosen.pair_stiffness(contact, nodes=nodes, min_section_fraction=0.0)[0]


def is_thesis_pair(pair: GearPair) -> bool:
    """Whether ``pair`` is the thesis's gear pair of Table 3.1."""
    z1, z2, module, angle, face = THESIS_PAIR
    return (
        (pair.n_pinion, pair.n_gear) == (z1, z2)
        and math.isclose(pair.module, module, rel_tol=1e-9)
        and math.isclose(math.degrees(pair.pressure_angle), angle, rel_tol=1e-9)
        and math.isclose(pair.face_width, face, rel_tol=1e-9)
    )


def gearbox_problems(pair: GearPair, gearbox: dict[str, Any], model: str) -> list[str]:
    """``gear_pair.key: reason`` for a gearbox file the chosen model cannot build."""
    return MODELS[model].gearbox_problems(pair, gearbox)


def crack_problems(
    pair: GearPair, gearbox: dict[str, Any], model: str, cracks: dict[str, Crack]
) -> list[str]:
    """``key: reason`` for each crack (keyed by its settings key) the chosen model refuses."""
    return MODELS[model].crack_problems(pair, gearbox, cracks)


def cautions(pair: GearPair, gearbox: dict[str, Any], model: str, nodes: int) -> list[str]:
    """Warnings on the chosen model's use for this gearbox (``nodes``: the study's quadrature)."""
    return MODELS[model].cautions(pair, gearbox, nodes)


def _none(*_args) -> list[str]:
    return []


def _fillet_gearbox_problems(pair: GearPair, gearbox: dict[str, Any]) -> list[str]:
    """``gear_pair.key: reason`` for a rack or body the fillet model cannot generate."""
    found = []
    ff = fillet_model(pair, gearbox, THESIS_RULES)
    addenda = {"pinion": ff.gear.addendum_coefficient, "gear": ff.pinion.addendum_coefficient}
    for name, profile in (("pinion", ff.pinion), ("gear", ff.gear)):
        for key, reason in profile.problems(addenda[name]):
            found.append(f"gear_pair.{key}: {name} ({profile.teeth} teeth): {reason}")
    if found:
        return found
    # The contact must stay on the involutes, above each gear's form circle.
    lowest_pinion = math.hypot(
        pair.base_radius_pinion, pair.line_of_action_length - pair.tip_roll_length_gear
    )
    lowest_gear = math.hypot(
        pair.base_radius_gear, pair.line_of_action_length - pair.tip_roll_length_pinion
    )
    for name, lowest, profile in (
        ("pinion", lowest_pinion, ff.pinion),
        ("gear", lowest_gear, ff.gear),
    ):
        if lowest < profile.form_radius:
            found.append(
                f"gear_pair.dedendum_coefficient: the mating tip reaches the {name}'s root "
                f"fillet (contact at radius {lowest * 1e3:.3f} mm, below the start of the "
                f"involute at {profile.form_radius * 1e3:.3f} mm): fillet interference"
            )
    return found


def _fillet_crack_problems(
    pair: GearPair, gearbox: dict[str, Any], cracks: dict[str, Crack]
) -> list[str]:
    """``key: reason`` for each crack (keyed by its settings key) that leaves the tooth."""
    ff = fillet_model(pair, gearbox, THESIS_RULES)
    found = []
    for key, crack in cracks.items():
        if ff.crack_leaves_tooth(crack):
            x, y = ff.crack_tip(crack)
            found.append(
                f"{key}: the crack (q1 + q2 = {(crack.q1 + crack.q2) * 1e3:.2f} mm from the "
                "fillet's 30-degree point) leaves the tooth through the opposite flank at "
                f"({x * 1e3:.2f}, {y * 1e3:.2f}) mm: the tooth would be severed"
            )
    return found


def _thesis_cautions(pair: GearPair, gearbox: dict[str, Any], nodes: int) -> list[str]:
    """A one-line warning when the thesis's model runs on a gearbox that is not the thesis's.

    ``nodes`` is the study's quadrature (``stiffness.quadrature_nodes``).
    """
    if is_thesis_pair(pair):
        return []
    healthy = [Crack(0.0, 0.0, math.pi / 4)]
    _, k = ThesisModel(pair).mesh_stiffness(healthy, **COARSE_HEALTHY, nodes=nodes)
    rack = gearbox["gear_pair"]["dedendum_coefficient"]
    ratio = float(k.mean()) / iso6336.mesh_stiffness(pair, rack)
    return [
        f"stiffness.model: thesis on a gearbox that is not the thesis's: its cantilever on the "
        f"base circle, on a rigid body, gives a mean mesh stiffness {ratio:.1f} x ISO 6336's "
        "c_gamma_alpha b (about 3 x for standard pairs); fillet_foundation models the fillet "
        "and the gear body"
    ]


@dataclass(frozen=True)
class ModelChoice:
    """One value of ``stiffness.model``: how its model is built and what it checks."""

    build: Callable[[GearPair, dict[str, Any], CrackRules], Any]
    """(pair, gearbox file, rules) -> the model (``q1_max``, ``mesh_stiffness``, ...)."""
    gearbox_problems: Callable[[GearPair, dict[str, Any]], list[str]]
    crack_problems: Callable[[GearPair, dict[str, Any], dict[str, Crack]], list[str]]
    cautions: Callable[[GearPair, dict[str, Any], int], list[str]]


#: The stiffness models, by their ``stiffness.model`` name (the schema's choices): the one place
#: a model is named; a new one is a row here with its builder and checks.
MODELS: dict[str, ModelChoice] = {
    "thesis": ModelChoice(
        build=lambda pair, _gearbox, _rules: ThesisModel(pair),
        gearbox_problems=_none,
        crack_problems=_none,
        cautions=_thesis_cautions,
    ),
    "fillet_foundation": ModelChoice(
        build=fillet_model,
        gearbox_problems=_fillet_gearbox_problems,
        crack_problems=_fillet_crack_problems,
        cautions=_none,
    ),
}
