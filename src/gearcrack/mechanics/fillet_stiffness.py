"""Mesh stiffness of the real tooth profile on a flexible gear body (``fillet_foundation``).

Beyond the thesis (modelling note 13).  The potential energy method of the thesis (Yang & Lin 1987,
Tian 2004) applied to the rack-generated tooth of :mod:`gearcrack.mechanics.profile`, as Ma et al.
(2014, *Eng. Fail. Anal.* 44, 179) do with the transition curve:

* bending, shear and axial energies (thesis eqs 3.11-3.21 in the form of a non-uniform beam:
  1/k_b = int M^2/(E I), 1/k_s = int 1.2 F_b^2/(G A), 1/k_a = int F_a^2/(E A), per unit load)
  integrated along the tooth's centre line from the root circle, through the fillet and the
  involute, up to the contact; the section at height y has the half thickness h(y) of the
  profile.  The load acts along the line of action at the angle alpha_1 to the normal of the
  centre line, as in the thesis.
* the gear body's deflection under the tooth, the fillet-foundation compliance of Sainsot,
  Velex & Duverger (2004, *J. Mech. Des.* 126, 748), with their polynomial coefficients:

      1/k_f = cos^2(alpha_1) / (E L) [L* (u_f/S_f)^2 + M* (u_f/S_f) + P* (1 + Q* tan^2 alpha_1)]

  with u_f the distance along the centre line from the root circle to where the line of
  action crosses it (at r_b / cos alpha_1 from the centre), S_f = 2 r_f theta_f the tooth
  thickness at the root circle, and X* = A/theta_f^2 + B h_fi^2 + C h_fi/theta_f + D/theta_f
  + E h_fi + F for X* = L*, M*, P*, Q* (h_fi = r_f / r_int) with the coefficients below.
* Hertzian contact as in the thesis (eq 3.2).

The crack (generalising section 3.2 and the four cases of section 3.3) starts on the loaded flank's
fillet at ISO 6336-3's critical section, where the fillet's tangent makes 30 degrees with the centre
line (:meth:`gearcrack.mechanics.profile.ToothProfile.critical_point`; root cracks start at the
point of largest tensile root stress, Lewicki & Ballarini 1997), and runs straight into the tooth at
the angle nu to the centre line, rising towards the tip as the thesis model's crack (Figure 3.7); q1
is its length to the centre line (q1_max = x_0 / sin nu), q2 the length beyond it, and a crack level
is (q1 + q2) / (2 q1_max) of *this* profile.  The ``rules`` (:mod:`.crack_rules`) say what the
crack takes from the tooth, where the deflection is read and how a tapered section shears.  Tian's
section rule (eqs 3.33-3.48): every section above the crack's start has the thickness h(y) +
min(h(y), x_tip) (x_tip < 0 past the centre line), so Cases 1-2 and 3-4 are the signs of x_tip and
whether that line reaches the profile; the axial compliance is unchanged by the crack (section
3.3).  The fillet-foundation term of the cracked tooth is that of the healthy tooth, as Chen &
Shao (2011, *Eng. Fail. Anal.* 18, 2149) apply Sainsot's formula unchanged to the cracked tooth;
the finite-element reference (:mod:`gearcrack.mechanics.cracked_tooth`) measures what it misses.

With ``include_fillet=False`` the tooth is the thesis's involute standing on the base circle, and
with ``include_foundation=False`` the body is rigid: both off, with ``THESIS_RULES``, the thesis's.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gearcrack.mechanics import crack_rules
from gearcrack.mechanics.geometry import GearPair
from gearcrack.mechanics.profile import ToothProfile
from gearcrack.mechanics.stiffness import (
    Crack,
    _gauss_legendre,
    gear_alpha1,
    hertz_stiffness,
)
from gearcrack.mechanics.stiffness import mesh_stiffness as thesis_mesh_stiffness

FloatArray = NDArray[np.float64]

#: Sainsot, Velex & Duverger (2004): rows L*, M*, P*, Q*; columns A_i ... F_i of
#: X*(h_fi, theta_f) = A_i/theta_f^2 + B_i h_fi^2 + C_i h_fi/theta_f + D_i/theta_f + E_i h_fi
#: + F_i.  The same digits appear in several independent public implementations of the
#: formula (searched for this check).
SAINSOT_COEFFICIENTS = np.array(
    [
        [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],
        [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],
        [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],
        [-6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904],
    ]
)

#: The gearbox file's keys of the rack and the body (``gear_pair``; their defaults, ISO 53
#: profile A and a bore of half the root radius, are the gearbox schema's).
RACK_KEYS = ("dedendum_coefficient", "root_fillet_radius_coefficient", "bore_radius_ratio")


@dataclass(frozen=True)
class FilletModel:
    """The ``fillet_foundation`` model of one gear pair: both tooth profiles and switches."""

    pair: GearPair
    pinion: ToothProfile
    gear: ToothProfile
    rules: crack_rules.CrackRules
    include_fillet: bool = True
    include_foundation: bool = True
    energy: Any = None  # the fe_energy rule's crack_energy.EnergySource

    @cached_property
    def _start(self) -> tuple[float, float]:
        if not self.include_fillet:
            rb, a2 = self.pinion.base_radius, self.pinion.alpha2
            return rb * math.sin(a2), rb * math.cos(a2)
        _, x, y = self.pinion.critical_point()
        return x, y

    def crack_start(self) -> tuple[float, float]:
        """(x_0, y_0) of the crack's start on the pinion's loaded flank [m].

        The 30-degree tangent point of the fillet; without the fillet, the thesis's root point
        on the base circle.
        """
        return self._start

    def q1_max(self, angle: float) -> float:
        """Crack length from the start to the centre line, x_0 / sin(nu) [m]."""
        return self.crack_start()[0] / math.sin(angle)

    def full_crack_length(self, angle: float) -> float:
        """2 q1_max: the length a crack level is a percentage of [m]."""
        return 2 * self.q1_max(angle)

    def crack_tip(self, crack: Crack) -> tuple[float, float]:
        """(x, y) of the crack tip: the straight crack from the start at nu to the centre line."""
        x0, y0 = self.crack_start()
        q = crack.q1 + crack.q2
        return x0 - q * math.sin(crack.angle), y0 + q * math.cos(crack.angle)

    def crack_leaves_tooth(self, crack: Crack) -> bool:
        """Whether the crack tip lies outside the tooth (through the opposite flank)."""
        x, y = self.crack_tip(crack)
        return bool(abs(x) >= float(self.pinion.half_thickness_at(np.array(y))))

    def mesh_stiffness(self, cracks: list[Crack], **options) -> tuple[FloatArray, FloatArray]:
        """:func:`mesh_stiffness` of this model."""
        return mesh_stiffness(self, cracks, **options)

    def pair_stiffness(
        self, pinion_alpha1: FloatArray, cracks: list[Crack] | None = None, **quadrature
    ) -> FloatArray:
        """:func:`pair_stiffness` of this model."""
        return pair_stiffness(self, pinion_alpha1, cracks, **quadrature)

    @property
    def tip_half_thickness(self) -> float:
        """Half chordal thickness of the pinion at its tip [m]."""
        x, _, _ = self.pinion.involute(np.array(self.pinion.alpha_tip))
        return float(x)

    def crack_attrs(self, angle: float) -> dict[str, Any]:
        """The crack geometry and profile of this model as stiffness.nc attributes (SI)."""
        x0, y0 = self.crack_start()
        tip = self.tip_half_thickness
        return {
            "stiffness_model": "fillet_foundation",
            "q1_max": self.q1_max(angle),
            "case12_boundary_q1": (x0 - tip) / math.sin(angle),
            "case34_boundary_q2": tip / math.sin(angle),
            "full_crack_length": self.full_crack_length(angle),
            "tip_half_thickness": tip,
            "crack_start_x": x0,
            "crack_start_y": y0,
            "dedendum_coefficient": self.pinion.dedendum_coefficient,
            "root_fillet_radius_coefficient": self.pinion.fillet_radius_coefficient,
            "bore_radius_ratio": self.pinion.bore_radius_ratio,
            **self.rules.attrs(),
            "root_radius_pinion": self.pinion.root_radius,
            "form_radius_pinion": self.pinion.form_radius,
            "root_angle_pinion": self.pinion.root_angle,
        }

    def crack_case(self, crack: Crack) -> int:
        """Case 0 (healthy) or 1-4 of section 3.3, generalised (see the module docstring)."""
        if crack.q1 == 0 and crack.q2 == 0:
            return 0
        x, _ = self.crack_tip(crack)
        _, tip_y, _ = self.pinion.involute(np.array(self.pinion.alpha_tip))
        reaches_profile = abs(x) >= float(self.pinion.half_thickness_at(np.array(tip_y - 1e-12)))
        if crack.q2 > 0:
            return 4 if reaches_profile else 3
        return 1 if reaches_profile else 2


def fillet_model(
    pair: GearPair,
    dedendum_coefficient: float,
    root_fillet_radius_coefficient: float,
    bore_radius_ratio: float,
    *,
    rules: crack_rules.CrackRules,
    include_fillet: bool = True,
    include_foundation: bool = True,
) -> FilletModel:
    """The model of ``pair`` with both gears cut by the same rack (and the same bore ratio).

    ``include_fillet`` and ``include_foundation`` switch the fillet and the body's deflection
    off (for comparisons: with both off, the tooth is the thesis's cantilever).
    """

    def profile(teeth: int) -> ToothProfile:
        return ToothProfile(
            teeth,
            pair.module,
            pair.pressure_angle,
            pair.addendum_coefficient,
            dedendum_coefficient,
            root_fillet_radius_coefficient,
            bore_radius_ratio,
        )

    switches = (include_fillet, include_foundation)
    return FilletModel(pair, profile(pair.n_pinion), profile(pair.n_gear), rules, *switches)


def rack_parameters(gearbox: Mapping[str, Any]) -> dict[str, float]:
    """The rack and body keys (:data:`RACK_KEYS`) of a schema-valid gearbox file's pair."""
    return {key: float(gearbox["gear_pair"][key]) for key in RACK_KEYS}


def model_from_gearbox(
    pair: GearPair, gearbox: Mapping[str, Any], rules: crack_rules.CrackRules
) -> FilletModel:
    """The model of a gearbox file's pair with its rack and body (:func:`rack_parameters`)."""
    return fillet_model(pair, **rack_parameters(gearbox), rules=rules)


# --- the tooth's compliance ---------------------------------------------------------------


def _profile_points(profile: ToothProfile, tau: FloatArray, alpha_start: float, part: str = ""):
    """Section half thickness h, height y and dy/dtau at the unified profile parameter tau.

    tau in [0, 1] runs along the fillet from the root circle to the form point, tau in [1, 2]
    along the involute from ``alpha_start`` to the tip.  ``part`` ("fillet" or "involute")
    says that every tau lies on that part, which spares evaluating the other.
    """
    s_form, s_root = profile.fillet_range
    if part != "involute":
        s = s_root + np.minimum(tau, 1) * (s_form - s_root)
        fx, fy, _, fdy = profile.fillet(s)
        fdy = fdy * (s_form - s_root)
        if part == "fillet":
            return fx, fy, fdy
    alpha = alpha_start + (np.maximum(tau, 1) - 1) * (profile.alpha_tip - alpha_start)
    ix, iy, idy = profile.involute(alpha)
    idy = idy * (profile.alpha_tip - alpha_start)
    if part == "involute":
        return ix, iy, idy
    on_fillet = tau < 1
    return np.where(on_fillet, fx, ix), np.where(on_fillet, fy, iy), np.where(on_fillet, fdy, idy)


def _tau_of_involute(profile: ToothProfile, alpha: FloatArray, alpha_start: float) -> FloatArray:
    return 1 + (alpha - alpha_start) / (profile.alpha_tip - alpha_start)


def _tau_at_half_thickness(
    profile: ToothProfile, half: FloatArray, tau_lo: float, alpha_start: float
) -> FloatArray:
    """The parameter tau where the half thickness equals ``half`` (h decreases with tau).

    Below h at ``tau_lo``: +inf if ``half`` is below the tip's half thickness (never reached).
    """
    half = np.asarray(half, dtype=float)
    lo = np.full_like(half, tau_lo)
    hi = np.full_like(half, 2.0)
    for _ in range(60):
        mid = (lo + hi) / 2
        h, _, _ = _profile_points(profile, mid, alpha_start)
        thicker = h > half
        lo = np.where(thicker, mid, lo)
        hi = np.where(thicker, hi, mid)
    h_tip, _, _ = _profile_points(profile, np.array(2.0), alpha_start)
    return np.where(half < h_tip, np.inf, (lo + hi) / 2)


def tooth_compliance(
    model: FilletModel,
    profile: ToothProfile,
    alpha1: FloatArray,
    youngs_modulus: float,
    face_width: float,
    poisson_ratio: float,
    *,
    crack_tip_x: FloatArray | None = None,
    crack_start_tau: FloatArray | float = 0.0,
    nodes: int,
    min_section_fraction: float,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Bending, shear, axial and fillet-foundation compliance of one tooth [m/N].

    Parameters
    ----------
    model
        Supplies the switches ``include_fillet`` and ``include_foundation``.
    profile
        The tooth (pinion or gear).
    alpha1
        Contact parameters alpha_1 [rad], shape ``(A,)`` or broadcasting with the cracks.
    youngs_modulus, face_width, poisson_ratio
        E [Pa], L [m], nu [-].
    crack_tip_x
        Per crack, shape ``(C, 1)``: the crack tip's distance from the centre line on the
        loaded side (negative beyond it) [m]; ``None`` for a healthy tooth.
    crack_start_tau
        Profile parameter of the crack's start (sections below it are whole).
    nodes
        Gauss-Legendre nodes per sub-interval (four sub-intervals: fillet and involute, each
        split where the crack starts and where its section boundary meets the profile).
    min_section_fraction
        Floor of a cracked section through the centre line, as in the thesis model.
    """
    alpha1 = np.asarray(alpha1, dtype=float)
    alpha_start = profile.alpha_form if model.include_fillet else profile.alpha2
    tau_root = 0.0 if model.include_fillet else 1.0
    healthy = crack_tip_x is None
    # Crack-only arrays keep the crack's shape (C, 1); contact arrays keep (A,).
    tip_x = np.asarray(np.inf if healthy else crack_tip_x, dtype=float)
    start = np.broadcast_to(np.asarray(crack_start_tau, dtype=float), tip_x.shape)
    edges = _sub_interval_edges(profile, None if healthy else tip_x, start, tau_root, alpha_start)
    crack = None if healthy else (start, tip_x, min_section_fraction)
    beam = _ToothBeam.loaded_at(profile, alpha_start, alpha1, poisson_ratio, crack, model.rules)
    shape = np.broadcast_shapes(beam.tau_contact.shape, tip_x.shape)
    bending = np.zeros(shape)
    shear = np.zeros(shape)
    axial = np.zeros(shape)
    severed = np.zeros(shape, dtype=bool)
    for k in range(edges.shape[-1] - 1):
        for part in beam.integrals(edges[..., k], edges[..., k + 1], nodes):
            bending += part[0]
            shear += part[1]
            axial += part[2]
            severed |= part[3]
    e_l = youngs_modulus * face_width
    bending, shear, axial = bending / e_l, shear / e_l, axial / e_l
    bending = np.where(severed, np.inf, bending)
    if model.include_foundation:
        foundation = foundation_compliance(profile, alpha1, youngs_modulus, face_width)
    else:
        foundation = np.zeros(shape)
    return bending, shear, axial, foundation


def _sub_interval_edges(
    profile: ToothProfile,
    tip_x: FloatArray | None,
    start: FloatArray,
    tau_root: float,
    alpha_start: float,
) -> FloatArray:
    """Profile parameters bounding the integration's sub-intervals, per crack ``(C, 1, 5)``.

    The root, the crack's start, its section boundary (where the line from the crack tip
    parallel to the centre line meets the profile; beyond the tip for a healthy tooth,
    ``tip_x`` ``None``), the fillet's end (tau = 1) and the tip (tau = 2), in order.
    """
    shape = start.shape
    if tip_x is None:
        boundary = np.full(shape, np.inf)
    else:
        boundary = _tau_at_half_thickness(profile, np.abs(tip_x), tau_root, alpha_start)
    breaks = np.sort(np.stack([start, boundary, np.ones(shape)], axis=-1), axis=-1)
    return np.concatenate(
        [np.full((*shape, 1), tau_root), np.clip(breaks, tau_root, 2.0), np.full((*shape, 1), 2.0)],
        axis=-1,
    )


@dataclass(frozen=True)
class _ToothBeam:
    """A tooth as a cantilever of varying section loaded at the contacts alpha_1.

    ``crack`` is ``(start, tip_x, min_section_fraction)`` of :func:`tooth_compliance`'s
    cracks, or ``None`` for a healthy tooth.  The lever arm of the section at height y above
    the root circle is a - b y with a = cos(alpha_1) y_F - sin(alpha_1) x_F (``lever_a``, the
    contact at (x_F, y_F)) and b = cos(alpha_1).
    """

    profile: ToothProfile
    alpha_start: float
    tau_contact: FloatArray
    cos1: FloatArray
    sin1: FloatArray
    lever_a: FloatArray
    poisson_ratio: float
    crack: tuple[FloatArray, FloatArray, float] | None
    tapered: bool

    @classmethod
    def loaded_at(
        cls,
        profile: ToothProfile,
        alpha_start: float,
        alpha1: FloatArray,
        poisson_ratio: float,
        crack: tuple[FloatArray, FloatArray, float] | None,
        rules: crack_rules.CrackRules,
    ) -> _ToothBeam:
        """The beam of ``profile`` loaded at each ``alpha1``, read where ``rules`` say."""
        h_f, y_f, _ = profile.involute(-alpha1)
        read = crack_rules.reading_alpha(profile, alpha1, alpha_start, rules)
        tau_contact = _tau_of_involute(profile, read, alpha_start)
        cos1, sin1 = np.cos(alpha1), np.sin(alpha1)
        lever_a = cos1 * (y_f - profile.root_radius) - sin1 * h_f
        args = (cos1, sin1, lever_a, poisson_ratio, crack, rules.shear == "tapered")
        return cls(profile, alpha_start, tau_contact, *args)

    def sections(self, tau: FloatArray, weight: FloatArray, part: str):
        """Half thickness h, height above the root circle y, weighted dy and section at ``tau``.

        The section is the crack-reduced thickness h + min(h, x_tip) above the crack's start
        (floored at ``min_section_fraction`` 2 h once the crack is through the centre line),
        infinite where nothing is left; then a flag per crack and contact of a sub-interval
        with such an empty section (severed), and the taper (dw/dy) / w (0: uniform shear).
        """
        profile = self.profile
        h, y, dy = _profile_points(profile, tau, self.alpha_start, part)
        section = 2 * h
        slope = crack_rules.section_slope(profile, tau, self.alpha_start, part) * 2
        empty = np.zeros(section.shape, dtype=bool)
        if self.crack is not None:
            start, tip_x, min_section_fraction = self.crack
            cracked = tau >= start[..., None]
            reduced = h + np.minimum(h, tip_x[..., None])
            through = tip_x[..., None] < 0
            reduced = np.where(through, np.maximum(reduced, min_section_fraction * 2 * h), reduced)
            empty = cracked & (reduced <= 0) & (weight > 0)
            section = np.where(cracked, np.where(empty, np.inf, reduced), section)
            slope = np.where(cracked & (h > tip_x[..., None]), slope / 2, slope)
        taper = slope / section * self.tapered
        return h, y - profile.root_radius, weight * dy, section, np.any(empty, axis=-1), taper

    def integrals(self, lo: FloatArray, hi: FloatArray, nodes: int):
        """Bending, shear and axial integrals (times E L) and the severed flag on [lo, hi].

        Yields one tuple for the sub-interval's part on the fillet (tau <= 1) and one for its
        part on the involute up to the contact, unless it lies off the involute for every crack.
        """
        lever_a, lever_b = self.lever_a, self.cos1
        # On the fillet the contact enters only through the lever's coefficients: moments of
        # the crack's sections, (C, 1), then combined with the contact's (A,).
        tau, weight = _gauss_legendre(np.minimum(lo, 1), np.minimum(hi, 1), nodes)
        h, y, wdy, section, empty, taper = self.sections(tau, weight, "fillet")
        moments = [np.sum(wdy * y**j / section**3, axis=-1) for j in range(3)]
        bending = 12 * (
            lever_a**2 * moments[0] - 2 * lever_a * lever_b * moments[1] + lever_b**2 * moments[2]
        )
        shear = crack_rules.fillet_shear(wdy / section, taper, y, lever_a, lever_b, self.cos1)
        yield self._with_shear_and_axial(bending, h, wdy, empty, shear)
        # On the involute, up to the contact: (C, A, nodes).
        if np.all(hi <= 1) or np.all(lo >= 2):
            return
        upper = np.minimum(np.maximum(hi, 1), self.tau_contact)
        lower = np.minimum(np.maximum(lo, 1), upper)
        tau, weight = _gauss_legendre(lower, upper, nodes)
        h, y, wdy, section, empty, taper = self.sections(tau, weight, "involute")
        lever = lever_a[..., None] - lever_b[..., None] * y
        bending = np.sum(wdy * 12 * lever**2 / section**3, axis=-1)
        shear = np.sum(wdy / section * (self.cos1[..., None] + lever * taper) ** 2, axis=-1)
        yield self._with_shear_and_axial(bending, h, wdy, empty, shear)

    def _with_shear_and_axial(self, bending, h, wdy, empty, shear):
        """The integrals: ``bending``, ``shear`` (sum of weighted dy V_eff^2 / section), axial."""
        shear = shear * 2.4 * (1 + self.poisson_ratio)
        axial = np.sum(wdy / (2 * h), axis=-1) * self.sin1**2
        return bending, shear, axial, empty


def foundation_compliance(
    profile: ToothProfile, alpha1: FloatArray, youngs_modulus: float, face_width: float
) -> FloatArray:
    """Fillet-foundation compliance of Sainsot, Velex & Duverger (2004) [m/N]."""
    alpha1 = np.asarray(alpha1, dtype=float)
    theta_f, h_fi = profile.root_angle, 1 / profile.bore_radius_ratio
    terms = np.array([1 / theta_f**2, h_fi**2, h_fi / theta_f, 1 / theta_f, h_fi, 1.0])
    l_star, m_star, p_star, q_star = SAINSOT_COEFFICIENTS @ terms
    u_f = profile.base_radius / np.cos(alpha1) - profile.root_radius
    s_f = 2 * profile.root_radius * theta_f
    ratio = u_f / s_f
    return (
        np.cos(alpha1) ** 2
        / (youngs_modulus * face_width)
        * (l_star * ratio**2 + m_star * ratio + p_star * (1 + q_star * np.tan(alpha1) ** 2))
    )


def _crack_arrays(model: FilletModel, cracks: list[Crack]) -> tuple[FloatArray, FloatArray]:
    """Per crack (C, 1): the tip's x and the profile parameter of the crack's start."""
    tip_x = np.array([[model.crack_tip(c)[0]] for c in cracks])
    if model.include_fillet:
        s_crit, _, _ = model.pinion.critical_point()
        s_form, s_root = model.pinion.fillet_range
        start = (s_crit - s_root) / (s_form - s_root)
    else:
        start = 1.0
    healthy = np.array([[c.q1 == 0 and c.q2 == 0] for c in cracks])
    return np.where(healthy, np.inf, tip_x), np.full_like(tip_x, start)


def single_tooth_compliance(
    model: FilletModel,
    alpha1: FloatArray,
    cracks: list[Crack] | None = None,
    *,
    nodes: int,
    min_section_fraction: float,
) -> FloatArray:
    """Pinion tooth compliance (bending + shear + axial + foundation, no Hertz) [m/N].

    The sum of :func:`tooth_compliance`'s four parts for the pinion of ``model``, each crack
    straight from :meth:`FilletModel.crack_start` to :meth:`FilletModel.crack_tip`.

    Parameters
    ----------
    model
        The gear pair, its pinion profile and the fillet / foundation switches.
    alpha1
        Contact positions as the pinion's alpha_1 [rad], shape ``(A,)``.
    cracks
        The pinion tooth's cracks, one row each; ``None`` or empty gives one healthy row.
    nodes
        Gauss-Legendre nodes per sub-interval of :func:`tooth_compliance`'s integrals.
    min_section_fraction
        Floor of a cracked section through the centre line, as a fraction of the healthy
        section (0: no floor), as in :func:`tooth_compliance`.

    Returns the compliance of shape ``(C, A)`` [m/N]: with an energy section rule
    (``crack_rules.ENERGY_RULES``) the whole tooth's plus each crack's own.
    """
    pair = model.pair
    material = (pair.youngs_modulus, pair.face_width, pair.poisson_ratio)
    alpha1 = np.asarray(alpha1, dtype=float)[None, :]
    quadrature = {"nodes": nodes, "min_section_fraction": min_section_fraction}
    if not cracks or model.rules.section_rule in crack_rules.ENERGY_RULES:
        whole = sum(tooth_compliance(model, model.pinion, alpha1, *material, **quadrature))
        return whole + crack_rules.crack_compliance(model, alpha1, cracks) if cracks else whole
    tip_x, start = _crack_arrays(model, cracks)
    crack = {"crack_tip_x": tip_x, "crack_start_tau": start}
    return sum(tooth_compliance(model, model.pinion, alpha1, *material, **crack, **quadrature))


def pair_stiffness(
    model: FilletModel,
    pinion_alpha1: FloatArray,
    cracks: list[Crack] | None = None,
    *,
    nodes: int,
    min_section_fraction: float,
) -> FloatArray:
    """Stiffness of one meshing tooth pair: Hertz, pinion and gear teeth in series [N/m].

    The fillet-foundation counterpart of :func:`gearcrack.mechanics.stiffness.pair_stiffness`; the
    pinion's compliance is :func:`single_tooth_compliance`, the gear tooth is healthy.

    Parameters
    ----------
    model
        The gear pair, both tooth profiles and the fillet / foundation switches.
    pinion_alpha1
        The pinion's alpha_1 at the contact positions [rad], shape ``(A,)``; the gear's follow
        from the mesh (:func:`gearcrack.mechanics.stiffness.gear_alpha1`).
    cracks
        Cracks of the pinion tooth, one row of the result each; ``None`` gives one healthy row.
    nodes
        Gauss-Legendre nodes per sub-interval, for both teeth (:func:`tooth_compliance`).
    min_section_fraction
        As in :func:`single_tooth_compliance` (the pinion only).

    Returns
    -------
    numpy.ndarray
        Shape ``(C, A)`` [N/m].
    """
    pair = model.pair
    material = (pair.youngs_modulus, pair.face_width, pair.poisson_ratio)
    quadrature = {"nodes": nodes, "min_section_fraction": min_section_fraction}
    pinion = single_tooth_compliance(model, pinion_alpha1, cracks, **quadrature)
    gear_a1 = gear_alpha1(pair, np.asarray(pinion_alpha1, dtype=float))[None, :]
    gear = sum(tooth_compliance(model, model.gear, gear_a1, *material, **quadrature))
    return 1 / (1 / hertz_stiffness(pair) + pinion + gear)


def mesh_stiffness(
    model: FilletModel, cracks: list[Crack], *, min_section_fraction: float, **options
) -> tuple[FloatArray, FloatArray]:
    """k_t [N/m] over one pinion revolution, as :func:`.stiffness.mesh_stiffness` computes it.

    ``options`` are that function's (``samples_per_mesh``, ``cracked_tooth``, ``nodes``); the
    tooth pair is this model's :func:`pair_stiffness`.
    """
    return thesis_mesh_stiffness(
        model.pair,
        cracks,
        min_section_fraction=min_section_fraction,
        tooth_pair=functools.partial(pair_stiffness, model),
        **options,
    )
