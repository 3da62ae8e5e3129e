"""The cracked pinion tooth by finite elements: compliance, crack-face contact and K_I, K_II.

Beyond the thesis.  The whole pinion of :mod:`gearcrack.mechanics.fe` (every tooth, the body to
its clamped bore, the loaded tooth finely meshed, the mesh force along the line of action spread
over the Hertzian width) with a crack that is any polyline from the loaded fillet
(:mod:`gearcrack.mechanics.crack_fe`: slit, graded tip, frictionless contact of the faces), and
optionally a thin rim: the body then ends at the rim's inner radius r_f - m_b h_t (backup ratio
m_b, tooth height h_t), where it is clamped.

What is read, per contact position (all per unit load along the line of action, times the face
width L for the stiffness; the model is per unit thickness):

* ``crossing``: the displacement along the line of action of the point where that line crosses
  the tooth's centre line (:mod:`gearcrack.mechanics.fe`'s reading: away from the loaded surface,
  so without the local contact indentation, which the analytical models add as Hertz);
* ``load``: the work-conjugate displacement of the distributed load itself (the pressure-weighted
  mean displacement along the line of action), which includes the indentation.

For a cracked tooth the crossing point can lie on the other side of the crack from the load
(a crack past the centre line), where it no longer moves with the loaded flank, so the cracked
tooth's compliance is the healthy tooth's crossing reading plus what the crack adds to the load's
own displacement: C = C_crossing(healthy) + [C_load(cracked) - C_load(healthy)].  The crack's
addition is the work of the load, exactly the energy the crack releases as it grows
(Delta C = (2 L / E') int (K_I^2 + K_II^2) / F^2 da for an open crack), which
:func:`gearcrack.mechanics.fracture.tooth_sif_rows` checks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from gearcrack.mechanics import crack_energy, crack_fe, fe
from gearcrack.mechanics.fillet_stiffness import FilletModel
from gearcrack.mechanics.fracture import Material, interaction_sifs

FloatArray = NDArray[np.float64]

#: Largest element of the body, in units of the element size along the loaded tooth.
BODY_ELEMENT = 24

#: Thickness of the web that carries a rim, as a fraction of the face width (module docstring).
WEB_THICKNESS = 0.25


@dataclass(frozen=True)
class ToothResponse:
    """Readings of the loaded pinion at each contact position (per unit load, per face width L).

    ``crossing`` and ``load`` are compliances [m/N] of the whole tooth (times L: per metre of
    face, divided back by L here); ``k_i``, ``k_ii`` the stress intensity factors per newton of
    mesh force [Pa m^0.5 / N] (NaN without a crack); ``contacts`` how many face nodes touch.
    """

    crossing: FloatArray
    load: FloatArray
    k_i: FloatArray
    k_ii: FloatArray
    contacts: NDArray[np.int_]
    nodes: int
    elements: int


def rim_inner_radius(model: FilletModel, backup_ratio: float | None) -> float:
    """Inner radius of the rim, r_f - m_b h_t; the bore for a solid gear (``None``) [m]."""
    profile = model.pinion
    if backup_ratio is None:
        return profile.bore_radius
    height = (profile.addendum_coefficient + profile.dedendum_coefficient) * profile.module
    return profile.root_radius - backup_ratio * height


def _circle(radius: float, spacing: float) -> FloatArray:
    count = max(int(2 * math.pi * radius / spacing), 24)
    angle = np.linspace(0, -2 * math.pi, count + 1)[:-1]
    return radius * np.column_stack([np.sin(angle), np.cos(angle)])


def _outline(model, alpha1, half_widths, crack, spacing):
    """Outer loop of the pinion with the crack's mouth and the load zones as vertices."""
    profile = model.pinion
    rb, a2 = profile.base_radius, profile.alpha2
    roll = rb * (a2 + alpha1) ** 2 / 2
    zone = np.concatenate([roll - half_widths, roll, roll + half_widths])
    zone_alpha = -(np.sqrt(np.clip(2 * zone / rb, 0, None)) - a2)
    zone_alpha = np.unique(np.clip(zone_alpha, profile.alpha_tip, profile.alpha_form))
    mouth_s = None
    if crack is not None:
        mouth_s = mouth_parameter(model, crack[0])
    outer, _ = fe.gear_outline(profile, spacing, load_alpha=zone_alpha, mouth_s=mouth_s)
    keep = np.concatenate([[True], np.hypot(*np.diff(outer, axis=0).T) > 1e-9 * spacing])
    return outer[keep]


def mouth_parameter(model: FilletModel, point: FloatArray) -> float:
    """The fillet parameter s of the loaded-fillet point nearest ``point``."""
    s_form, s_root = model.pinion.fillet_range
    s = np.linspace(s_form, s_root, 4001)
    fx, fy, _, _ = model.pinion.fillet(s)
    k = int(np.argmin(np.hypot(fx - point[0], fy - point[1])))
    lo, hi = s[max(k - 1, 0)], s[min(k + 1, len(s) - 1)]
    for _ in range(60):
        a, b = lo + (hi - lo) / 3, hi - (hi - lo) / 3
        da = np.hypot(*(np.array(model.pinion.fillet(np.array(a))[:2]).ravel() - point))
        db = np.hypot(*(np.array(model.pinion.fillet(np.array(b))[:2]).ravel() - point))
        lo, hi = (lo, b) if da < db else (a, hi)
    return (lo + hi) / 2


class LoadedPinion:
    """The meshed pinion (with its crack) and the mesh force at each contact position.

    Built by :func:`loaded_pinion`; :meth:`solve` gives the displacement under the unit mesh
    force (per unit thickness) at position ``i``, :meth:`readings` the crossing and load
    displacements, :meth:`sifs` K_I and K_II (K_I = 0 when the faces touch at the tip).
    """

    def __init__(self, model, alpha1, half_widths, cracked, outer, radii, plane, contact, spacing):
        pair = model.pair
        self.model, self.alpha1, self.half_widths = model, alpha1, half_widths
        self.spacing = spacing
        self.inner_radius, clamp_radius = radii
        self.cracked, self.outer = cracked, outer
        self.mesh = cracked.skfem()
        if self.inner_radius > clamp_radius:
            centroid = np.hypot(*self.mesh.p[:, self.mesh.t].mean(axis=1))
            thickness = np.where(centroid < self.inner_radius, WEB_THICKNESS, 1.0)
            self.basis, stiffness = crack_fe.elasticity_matrix(
                self.mesh, pair.youngs_modulus, pair.poisson_ratio, plane, thickness
            )
        else:
            self.basis, stiffness = fe.elasticity_matrix(
                self.mesh, pair.youngs_modulus, pair.poisson_ratio, plane
            )
        self.facets = self.mesh.boundary_facets()
        self.mid = self.mesh.p[:, self.mesh.facets[:, self.facets]].mean(axis=1)
        clamped = self.facets[np.hypot(*self.mid) < clamp_radius * (1 + 1e-6)]
        self.linear = crack_fe.LinearModel(
            cracked, self.basis, stiffness, self.basis.get_dofs(clamped).all(), contact
        )
        self.material = Material(pair.youngs_modulus, pair.poisson_ratio, plane)

    def load(self, i: int) -> tuple[FloatArray, FloatArray]:
        """Load vector of the unit mesh force at position ``i`` and its direction."""
        a1, b = self.alpha1[i], self.half_widths[i]
        x_f, y_f, _ = self.model.pinion.involute(np.array(-a1))
        direction = np.array([-math.cos(a1), -math.sin(a1)])
        centre = np.array([float(x_f), float(y_f)])
        near = self.facets[np.hypot(*(self.mid - centre[:, None])) < b + 4 * self.spacing]
        return fe._hertz_load_vector(self.basis, near, centre, b, direction), direction

    def solve(self, i: int) -> FloatArray:
        """Displacement (all DOFs) under the unit mesh force at position ``i``."""
        return self.linear.solve(self.load(i)[0])

    def readings(self, i: int, u: FloatArray) -> tuple[float, float]:
        """(crossing, load) displacements along the line of action per unit load [m per N/m]."""
        f, direction = self.load(i)
        reading = np.array([[0.0], [self.model.pinion.base_radius / math.cos(self.alpha1[i])]])
        ux, uy = self.basis.probes(reading) @ u
        return float(ux * direction[0] + uy * direction[1]), float(f @ u)

    def sifs(self, u: FloatArray, radius: float) -> tuple[float, float]:
        """(K_I, K_II) at the tip per unit load per unit thickness [Pa m^0.5 per N/m].

        K_I = 0 where the faces touch at the tip (or the integral says the crack would close).
        """
        k_i, k_ii = interaction_sifs(
            self.basis, u, self.cracked.tip, self.cracked.direction, radius, self.material
        )
        return (0.0 if self.linear.tip_closed else max(k_i, 0.0)), k_ii


def loaded_pinion(
    model: FilletModel,
    alpha1: FloatArray,
    crack: FloatArray | None,
    *,
    spacing: float,
    plane: str,
    backup_ratio: float | None,
    contact: bool = True,
    load_per_width: float = fe.REFERENCE_LOAD_PER_WIDTH,
) -> LoadedPinion:
    """The :class:`LoadedPinion` of ``model`` with ``crack`` (see :func:`tooth_response`)."""
    profile = model.pinion
    alpha1 = np.atleast_1d(np.asarray(alpha1, dtype=float))
    half_widths = np.array([fe.hertz_half_width(model, a, load_per_width) for a in alpha1])
    rim_radius = rim_inner_radius(model, backup_ratio)
    clamp_radius = min(rim_radius, profile.bore_radius)
    if crack is not None:
        crack = np.asarray(crack, dtype=float).copy()
        s = mouth_parameter(model, crack[0])
        crack[0] = np.array(profile.fillet(np.array(s))[:2]).ravel()
    outer = _outline(model, alpha1, half_widths, crack, spacing)
    loops = [(_circle(clamp_radius, 6 * spacing), np.zeros(2))]
    if rim_radius > clamp_radius:  # a rim on a web (module docstring)
        loops.append((_circle(rim_radius, 2 * spacing), None))
    cracked = crack_fe.mesh_cracked_body(
        outer, loops, crack, spacing / 2, 0.5 * (BODY_ELEMENT * spacing) ** 2
    )
    pinion = LoadedPinion(
        model,
        alpha1,
        half_widths,
        cracked,
        outer,
        (rim_radius, clamp_radius),
        plane,
        contact and crack is not None,
        spacing,
    )
    return pinion


def tooth_response(
    model: FilletModel,
    alpha1: FloatArray,
    crack: FloatArray | None,
    *,
    spacing: float,
    plane: str,
    backup_ratio: float | None = None,
    contact: bool = True,
) -> ToothResponse:
    """Compliances and stress intensity factors of the pinion loaded at each alpha_1.

    Parameters
    ----------
    model
        The pair and the pinion's profile.
    alpha1
        Contact positions as the pinion's alpha_1 [rad].
    crack
        Polyline (K, 2) [m] from a point on the loaded fillet (moved onto it) to the tip, or
        ``None`` for the healthy tooth.
    spacing
        Element size along the loaded tooth and the crack [m].
    plane
        ``"stress"`` or ``"strain"``.
    backup_ratio
        Rim thickness over tooth height (``None``: the solid body to the bore).
    contact
        Whether the crack's faces may touch (else they pass through each other).
    """
    pinion = loaded_pinion(
        model,
        alpha1,
        crack,
        spacing=spacing,
        plane=plane,
        backup_ratio=backup_ratio,
        contact=contact,
    )
    radius = None
    if crack is not None:
        radius = domain_radius(pinion.cracked, pinion.outer, spacing)
    rows = []
    for i in range(len(pinion.alpha1)):
        u = pinion.solve(i)
        k = (math.nan, math.nan) if crack is None else pinion.sifs(u, radius)
        rows.append((*pinion.readings(i, u), *k, pinion.linear.contacts))
    crossing, load, k_i, k_ii, contacts = (np.array(c) for c in zip(*rows, strict=True))
    width = model.pair.face_width
    return ToothResponse(
        crossing / width,
        load / width,
        k_i / width,
        k_ii / width,
        contacts.astype(int),
        pinion.mesh.p.shape[1],
        pinion.mesh.t.shape[1],
    )


def boundary_distance(point: FloatArray, loop: FloatArray) -> float:
    """Distance from ``point`` to the closed polygon ``loop`` [m]."""
    closed = np.vstack([loop, loop[:1]])
    d = closed[1:] - closed[:-1]
    t = np.clip(((point - closed[:-1]) * d).sum(axis=1) / (d * d).sum(axis=1), 0, 1)
    return float(np.hypot(*(point - (closed[:-1] + t[:, None] * d)).T).min())


def domain_radius(cracked: crack_fe.CrackedMesh, outer: FloatArray, spacing: float) -> float:
    """Interaction-integral domain radius: within the crack's last straight segment and the body.

    At most 0.8 of the last segment (its faces straight inside the domain), half the distance
    from the tip to the outline, and two element sizes.
    """
    last = cracked.last_segment
    return float(min(0.8 * last, 0.5 * boundary_distance(cracked.tip, outer), 2 * spacing))


def cracked_compliance(healthy: ToothResponse, cracked: ToothResponse) -> FloatArray:
    """C = C_crossing(healthy) + C_load(cracked) - C_load(healthy) [m/N] (module docstring)."""
    return healthy.crossing + cracked.load - healthy.load


def straight_crack(model: FilletModel, crack) -> FloatArray | None:
    """The polyline of a straight crack of :meth:`FilletModel.crack_tip` (None if no length)."""
    if crack is None or crack.q1 + crack.q2 <= 0:
        return None
    return np.array([model.crack_start(), model.crack_tip(crack)])


def sif_table(
    model: FilletModel,
    lengths: FloatArray,
    alpha1: FloatArray,
    angle: float,
    *,
    spacing: float,
    plane: str,
    backup_ratio: float | None,
) -> tuple[FloatArray, FloatArray]:
    """K_I and K_II of the straight crack (from the 30-degree point at ``angle``) per newton.

    Shapes (crack length, contact position) [Pa m^0.5 / N]: the crack of each total length in
    ``lengths`` [m], the unit force on the tooth at each ``alpha1`` [rad]; the faces in contact
    where the load shuts them (K_I = 0 then).
    """
    from gearcrack.mechanics.stiffness import Crack  # noqa: PLC0415

    q1_max = model.q1_max(angle)
    k_i = np.zeros((len(lengths), len(alpha1)))
    k_ii = np.zeros_like(k_i)
    for j, length in enumerate(lengths):
        crack = Crack(min(length, q1_max), max(length - q1_max, 0.0), angle)
        pinion = loaded_pinion(
            model,
            alpha1,
            straight_crack(model, crack),
            spacing=spacing,
            plane=plane,
            backup_ratio=backup_ratio,
        )
        radius = domain_radius(pinion.cracked, pinion.outer, spacing)
        for p in range(len(alpha1)):
            k_i[j, p], k_ii[j, p] = pinion.sifs(pinion.solve(p), radius)
    return k_i / model.pair.face_width, k_ii / model.pair.face_width


def energy_table(model: FilletModel, angle: float) -> crack_energy.EnergyTable:
    """The ``fe_energy`` rule's table of ``model`` (:mod:`gearcrack.mechanics.crack_energy`).

    :func:`sif_table` at the table's crack lengths and contact positions: the solid body,
    plane stress, elements of ``crack_energy.ELEMENT_SIZE_MODULES`` modules.
    """
    pair = model.pair
    lengths = crack_energy.table_lengths(model, angle)
    alpha1 = pair.alpha1_along_path(np.linspace(0, 1, crack_energy.TABLE_POSITIONS))
    spacing = crack_energy.ELEMENT_SIZE_MODULES * pair.module
    k_i, k_ii = sif_table(
        model, lengths, alpha1, angle, spacing=spacing, plane="stress", backup_ratio=None
    )
    weighted = (k_i**2 + k_ii**2) * crack_energy.ligament(model, lengths, angle)[:, None]
    return crack_energy.EnergyTable(
        angle,
        np.concatenate([[0.0], lengths]),
        alpha1,
        np.vstack([np.zeros(len(alpha1)), weighted]),
    )


def energy_source() -> crack_energy.EnergySource:
    """A new source of :func:`energy_table` (a ``fe_energy`` model's ``energy``)."""
    return crack_energy.EnergySource(energy_table)
