"""How ``fillet_foundation``'s beam reads the load and the crack: the three stiffness rules.

Beyond the thesis.  :mod:`gearcrack.mechanics.fillet_stiffness` integrates the potential energy of
a non-uniform cantilever.  Three choices there decide how close it comes to our finite-element
reference (:mod:`gearcrack.mechanics.cracked_tooth`); each is a ``stiffness`` setting:

``reading_point`` (where the tooth's deflection is taken)
    ``contact``: at the contact, the thesis's reading (the integrals run from the root to the
    contact).  ``centre_line``: where the line of action crosses the tooth's centre line, at
    the height y_x = y_F - x_F tan(alpha_1).  That is the point whose displacement the
    fillet-foundation formula of Sainsot et al. (2004) gives (their u_f runs to it) and where
    the FE reads the tooth without the local contact indentation, which the analytical model
    adds as Hertz.  A unit load there along the line of action has the same moment about every
    section below it as the mesh force (same line), so by Castigliano the deflection there is
    the same integral taken only up to y_x when y_x lies below the contact (alpha_1 > 0).
``shear`` (the shear energy of a tapered section)
    ``uniform``: 1.2 V^2 / (G A) with V = F cos(alpha_1), the thesis's eq 3.14.  ``tapered``:
    in a beam whose section changes with height, the inclined free surfaces carry part of the
    shear force through the bending stress (Resal's effect; e.g. Paglietti & Carta 2009,
    *Open Civ. Eng. J.* 3, 28): the section itself carries V_eff = V + M (dw/dy) / w, w the
    section width, M the bending moment.  A wedge loaded at its apex carries no shear at all
    (V_eff = 0, Flamant's radial stress field); the tooth root, which widens fast through the
    fillet, carries much less than V.
``crack_section_rule`` (what a crack takes from the tooth)
    ``tian``: the thesis's (Tian 2004) -- every section above the crack's start loses the
    material beyond the line from the crack tip parallel to the centre line; a deep crack then
    severs the tooth near its tip (modelling note 19).  ``compliance``: the sections stay whole
    and the crack adds its own compliance, from its stress intensity factor through the
    energy-release rate (Irwin; the local flexibility of a cracked beam, Dimarogonas &
    Paipetis 1983, *Analytical Methods in Rotor Dynamics*, ch. 5).  At crack length q the tip
    (x_t, y_t) lies on the section of height y_t, of width W = 2 h(y_t); the material between
    the loaded flank and the crack below the tip is a flap whose lower end is free, so that
    section is an edge-cracked strip (:mod:`gearcrack.mechanics.handbook`) of depth
    d = h(y_t) - x_t, the ligament the rest, under the section's own bending moment M and
    normal force N per unit mesh force:

        K(q) = [6 M / W^2 F_b(d/W) + N / W F_t(d/W)] sqrt(pi d) / L.

    The strip releases G = K^2 / E per unit growth of its depth, and d grows by
    dd/dq = sin(nu) + cos(nu) dh/dy per unit growth of the crack, so an open crack (K > 0)
    releases K^2 dd/dq / E per unit length.  A crack whose K would be negative is closed: its
    frictionless faces carry the load's component normal to the crack, and only the component
    along it, T = cos(alpha_1) sin(nu) - sin(alpha_1) cos(nu) per unit mesh force, passes
    through the ligament b = W - d, which it shears as the neck of a deep crack does: the
    deep-crack limit of the edge-cracked strip in shear (:data:`gearcrack.mechanics.handbook.
    DEEP_SHEAR_FACTOR`, our strip FE checks it in ``sif.csv``),

        K_II = 1.464 T / (L sqrt(b)).

    So

        Delta C = (2 L / E) [int_open K^2 (dd/dq) dq + int_closed K_II^2 dq].

    The loads sit in the section's moment, so a contact near or below the tip's height closes
    the crack there, as the finite-element crack faces do (:mod:`gearcrack.mechanics.
    cracked_tooth`).  Modelling note 32 sets it beside our FE.
    ``fe_energy``: the same Delta C with K_I and K_II from our finite elements of the tooth
    itself instead of the strip (:mod:`gearcrack.mechanics.crack_energy`; an FE table per
    model, about 30 s, needing the verification extra): where the contact lies near or below a
    deep crack's tip, which no section at the tip represents, the strip's K falls short.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from gearcrack.mechanics import crack_energy, handbook

FloatArray = NDArray[np.float64]

SECTION_RULES = ("tian", "compliance", "fe_energy")
#: The section rules that keep the sections whole and add the crack's own compliance.
ENERGY_RULES = ("compliance", "fe_energy")
READING_POINTS = ("contact", "centre_line")
SHEAR_MODELS = ("uniform", "tapered")

#: Gauss-Legendre nodes of each part (open, closed) of the crack's energy integral.
ENERGY_NODES = 24

#: Bisection steps for the length at which the crack closes (2^-40 of the crack's length).
BISECTIONS = 40


@dataclass(frozen=True)
class CrackRules:
    """The three rules of the module docstring (the study's ``stiffness`` settings)."""

    section_rule: Literal["tian", "compliance", "fe_energy"]
    reading_point: Literal["contact", "centre_line"]
    shear: Literal["uniform", "tapered"]

    def __post_init__(self):  # noqa: D105
        for value, allowed in (
            (self.section_rule, SECTION_RULES),
            (self.reading_point, READING_POINTS),
            (self.shear, SHEAR_MODELS),
        ):
            if value not in allowed:
                raise ValueError(f"{value!r} is not one of {allowed}")

    def attrs(self) -> dict[str, str]:
        """The rules as stiffness.nc attributes."""
        return {
            "crack_section_rule": self.section_rule,
            "reading_point": self.reading_point,
            "shear": self.shear,
        }

    @classmethod
    def from_attrs(cls, attrs: Mapping[str, Any]) -> CrackRules:
        """The rules a ``fillet_foundation`` stiffness.nc was computed with (:meth:`attrs`)."""
        return cls(attrs["crack_section_rule"], attrs["reading_point"], attrs["shear"])


#: The thesis's own reading of the beam: Tian's section rule, at the contact, uniform shear.
#: ``fillet_foundation`` without fillet and foundation and with these rules is the thesis model.
THESIS_RULES = CrackRules("tian", "contact", "uniform")


def involute_height_parameter(profile, height: FloatArray, alpha_lo: FloatArray, alpha_hi: float):
    """The involute parameter alpha in [alpha_lo, alpha_hi] at which the flank's y is ``height``.

    y decreases as alpha grows (towards the root); bisection, elementwise.
    """
    lo = np.broadcast_to(np.asarray(alpha_lo, dtype=float), np.shape(height)).copy()
    hi = np.full_like(lo, alpha_hi)
    for _ in range(60):
        mid = (lo + hi) / 2
        _, y, _ = profile.involute(mid)
        above = y > height
        lo = np.where(above, mid, lo)
        hi = np.where(above, hi, mid)
    return (lo + hi) / 2


def reading_alpha(profile, alpha1: FloatArray, alpha_start: float, rules: CrackRules):
    """Involute parameter up to which the beam integrals run: the contact or the crossing point.

    ``centre_line``: the line of action's crossing with the centre line where it lies below the
    contact (alpha_1 > 0), no lower than the start of the involute ``alpha_start``.
    """
    alpha1 = np.asarray(alpha1, dtype=float)
    contact = -alpha1
    if rules.reading_point == "contact":
        return contact
    x_f, y_f, _ = profile.involute(contact)
    crossing = y_f - x_f * np.tan(alpha1)
    found = involute_height_parameter(profile, crossing, contact, alpha_start)
    return np.where(alpha1 > 0, found, contact)


def section_slope(profile, tau: FloatArray, alpha_start: float, part: str) -> FloatArray:
    """dh/dy of the flank at the unified profile parameter ``tau`` (fillet 0-1, involute 1-2).

    The parametrisation of :func:`gearcrack.mechanics.fillet_stiffness._profile_points`: on the
    fillet (dx/ds) / (dy/ds), on the involute tan(alpha).
    """
    if part == "fillet":
        s_form, s_root = profile.fillet_range
        s = s_root + np.minimum(tau, 1) * (s_form - s_root)
        _, _, dx, dy = profile.fillet(s)
        return dx / dy
    alpha = alpha_start + (np.maximum(tau, 1) - 1) * (profile.alpha_tip - alpha_start)
    return np.tan(alpha)


def fillet_shear(u, taper, y, lever_a, lever_b, cos1):
    """Sum of u V_eff^2 over fillet nodes, V_eff = cos1 + (a - b y) taper, per contact.

    ``u`` = weighted dy / section, ``taper`` = (dw/dy) / w and ``y`` of shape (C, 1, nodes);
    ``lever_a``, ``lever_b``, ``cos1`` of shape (A,): the moments over the nodes are taken once
    per crack and combined with each contact's lever.
    """
    powers = ((0, 0), (0, 1), (1, 1), (0, 2), (1, 2), (2, 2))
    moment = {(j, k): np.sum(u * y**j * taper**k, axis=-1) for j, k in powers}
    return (
        cos1**2 * moment[0, 0]
        + 2 * cos1 * (lever_a * moment[0, 1] - lever_b * moment[1, 1])
        + lever_a**2 * moment[0, 2]
        - 2 * lever_a * lever_b * moment[1, 2]
        + lever_b**2 * moment[2, 2]
    )


class TipStrip:
    """The strip at the crack tip of the ``compliance`` rule, per crack length q (module docstring).

    For contacts ``alpha1`` (any shape, broadcast against q): the section at the tip's height
    carries the moment cos(alpha_1) (y_x - y_t) and the normal force -sin(alpha_1) per unit
    mesh force (compression when alpha_1 > 0), y_x where the line of action crosses the centre
    line.
    """

    def __init__(self, model, alpha1: FloatArray):
        alpha1 = np.asarray(alpha1, dtype=float)
        x_f, y_f, _ = model.pinion.involute(-alpha1)
        self.crossing = y_f - x_f * np.tan(alpha1)
        self.cos1, self.normal = np.cos(alpha1), -np.sin(alpha1)
        self.profile = model.pinion
        self.x0, self.y0 = model.crack_start()
        self.face_width = model.pair.face_width

    def at(self, q: FloatArray, angle: float):
        """(K of the open strip, K_II of the closed crack, dd/dq) at crack lengths ``q``.

        Both K per newton of mesh force [Pa m^0.5 / N] (K_II as a magnitude); dd/dq [-].
        """
        opened, tip_y, width, depth = self._opening(q, angle)
        # The mesh force's component along the crack: a closed, frictionless crack carries
        # the rest across its faces, this only through the ligament.
        sliding = self.cos1 * math.sin(angle) + self.normal * math.cos(angle)
        ligament = np.maximum(width - depth, 0.0)
        with np.errstate(divide="ignore"):
            closed = handbook.DEEP_SHEAR_FACTOR * np.abs(sliding) / np.sqrt(ligament)
        growth = math.sin(angle) + math.cos(angle) * self.profile.half_thickness_slope_at(tip_y)
        return opened, closed / self.face_width, growth

    def _opening(self, q: FloatArray, angle: float):
        """(K of the open strip [Pa m^0.5 / N], the tip's y, the strip's W and d) at ``q``."""
        tip_x = self.x0 - q * math.sin(angle)
        tip_y = self.y0 + q * math.cos(angle)
        half = self.profile.half_thickness_at(tip_y)
        width, depth = 2 * half, half - tip_x
        moment = self.cos1 * (self.crossing - tip_y)
        ratio = depth / width
        opened = (
            6 * moment / width**2 * handbook.geometry_factor("bending", ratio)
            + self.normal / width * handbook.geometry_factor("tension", ratio)
        ) * np.sqrt(math.pi * np.maximum(depth, 0.0))
        return opened / self.face_width, tip_y, width, depth

    def release(self, q: FloatArray, angle: float):
        """(E G per unit crack length, open) at crack lengths ``q``: K^2 dd/dq or K_II^2.

        Comparable with the K_I^2 + K_II^2 of a crack's FE [Pa^2 m / N^2];
        Delta C = (2 L / E) int release dq.
        """
        opened, closed, growth = self.at(q, angle)
        is_open = opened > 0
        return np.where(is_open, opened**2 * growth, closed**2), is_open

    def closing_length(self, longest: float, angle: float) -> FloatArray:
        """Crack length q_c in [0, longest] up to which the strip's K is positive (open).

        K changes sign at most once along a straight crack under one load (the moment at the
        tip falls as the tip rises; a test checks it on the shipped gears), so q_c depends on
        the load alone and a shorter crack is open up to min(q_c, its length); bisection.
        """
        hi = np.full(np.shape(self.crossing), longest)
        lo = np.zeros_like(hi)
        open_at_end = self._opening(hi, angle)[0] > 0
        for _ in range(BISECTIONS):
            mid = (lo + hi) / 2
            opened = self._opening(mid, angle)[0] > 0
            lo, hi = np.where(opened, mid, lo), np.where(opened, hi, mid)
        return np.where(open_at_end, longest, (lo + hi) / 2)


def crack_compliance(model, alpha1: FloatArray, cracks) -> FloatArray:
    """The crack compliance per unit mesh force of an energy rule, shape (C, A) [m/N].

    Per crack (C) and contact alpha_1 (A), the module docstring's Delta C.  ``compliance``:
    Gauss-Legendre over the open part [0, q_c] and the closed part [q_c, q] of each straight
    crack; ``fe_energy``: the same integral of the FE's K (:mod:`gearcrack.mechanics.
    crack_energy`).
    """
    pair = model.pair
    alpha1 = np.asarray(alpha1, dtype=float).ravel()
    angles = {c.angle for c in cracks}
    if len(angles) != 1:
        raise ValueError(f"the cracks of one call share one angle, not {sorted(angles)}")
    (angle,) = angles
    length = np.array([[c.q1 + c.q2] for c in cracks])  # (C, 1)
    if model.rules.section_rule == "fe_energy":
        if not np.any(length > 0):  # healthy: no FE table needed
            return np.zeros((len(cracks), len(alpha1)))
        table = crack_energy.table_of(model, angle)
        return crack_energy.crack_compliance(model, table, alpha1, length[:, 0])
    closing = TipStrip(model, alpha1).closing_length(float(length.max()), angle)
    q_c = np.minimum(closing, length)[..., None]  # (C, A, 1)
    ends = length[..., None]
    nodes, weights = np.polynomial.legendre.leggauss(ENERGY_NODES)
    strip = TipStrip(model, alpha1[:, None])
    opened, _, growth = strip.at(q_c * (nodes + 1) / 2, angle)
    _, closed, _ = strip.at(q_c + (ends - q_c) * (nodes + 1) / 2, angle)
    energy = (
        np.sum(weights * opened**2 * growth, axis=-1) * q_c[..., 0] / 2
        + np.sum(weights * closed**2, axis=-1) * (ends - q_c)[..., 0] / 2
    )
    return 2 * pair.face_width / pair.youngs_modulus * energy
