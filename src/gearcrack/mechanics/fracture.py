"""Stress intensity factors from our finite-element model, and the handbook they are checked by.

Beyond the thesis.  K_I and K_II at a crack tip by the interaction integral (the domain form of
the J-integral with the Williams near-tip fields as auxiliary fields: Yau, Wang & Corten 1980,
*J. Appl. Mech.* 47, 335; domain form by Moran & Shih 1987, *Eng. Fract. Mech.* 27, 615), on the
P2 displacement fields of :mod:`gearcrack.mechanics.crack_fe`:

    I = int_A [sigma_ij du^aux_i/dx_1 + sigma^aux_ij du_i/dx_1 - sigma_ik eps^aux_ik delta_1j]
        dq/dx_j dA,        K = E' I / 2,

in the tip's frame (x_1 along the crack), with the auxiliary field of a pure mode I (K_I^aux = 1)
for K_I and of a pure mode II for K_II, E' = E in plane stress and E / (1 - nu^2) in plane
strain; q is 1 inside a disc about the tip and falls linearly to 0 on an annulus (interpolated by
the P2 basis).  The crack faces inside the disc must be straight and free (an open crack).

The handbook case: the edge-cracked strip of width W (Tada, Paris & Irwin, *The Stress Analysis
of Cracks Handbook*, 3rd ed. 2000, p. 2.10-2.13), K = sigma sqrt(pi a) F(a/W) with, for
beta = a/W and t = pi beta / 2,

    bending (sigma = 6 M / W^2):   F = sqrt(tan t / t) [0.923 + 0.199 (1 - sin t)^4] / cos t
    tension (sigma = P / W):        F = sqrt(tan t / t) [0.752 + 2.02 beta + 0.37 (1 - sin t)^3]
                                        / cos t

(better than 0.5 % for any a/W), and the compliance the crack adds by the energy-release rate
G = K^2 / E' (per unit thickness):

    Delta C(a) = (2 / E') int_0^a (K(s) / P)^2 ds,

which :func:`strip_response` measures on the FE model as the generalised displacement of the
end loads, cracked minus uncracked.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from gearcrack.mechanics import crack_fe, fe, handbook

FloatArray = NDArray[np.float64]

#: Fields of sif.csv.
SIF_FIELDS = ("case", "a_over_w", "quantity", "fe", "handbook", "relative_error", "unit")

#: Interaction-integral domain: inner and outer radius of the annulus where q falls from 1 to
#: 0, as fractions of the domain radius.
DOMAIN_INNER = 0.3
AREA = 4


# --- the interaction integral ---------------------------------------------------------------
def williams_fields(mode: str, r: FloatArray, theta: FloatArray, mu: float, kappa: float):
    """Near-tip displacement (u_1, u_2) and stress (s11, s22, s12) of unit K, tip frame.

    Williams' first terms (mode ``"I"`` or ``"II"``) with Kolosov's kappa (3 - nu)/(1 + nu)
    in plane stress, 3 - 4 nu in plane strain; theta = 0 ahead of the tip, +-pi on the faces.
    """
    c, s = np.cos(theta / 2), np.sin(theta / 2)
    c3, s3 = np.cos(3 * theta / 2), np.sin(3 * theta / 2)
    amp = np.sqrt(r / (2 * math.pi)) / (2 * mu)
    srt = 1 / np.sqrt(2 * math.pi * r)
    if mode == "I":
        u = (amp * c * (kappa - 1 + 2 * s**2), amp * s * (kappa + 1 - 2 * c**2))
        stress = (srt * c * (1 - s * s3), srt * c * (1 + s * s3), srt * s * c * c3)
    else:
        u = (amp * s * (kappa + 1 + 2 * c**2), -amp * c * (kappa - 1 - 2 * s**2))
        stress = (-srt * s * (2 + c * c3), srt * s * c * c3, srt * c * (1 - s * s3))
    return u, stress


def _tip_frame(x: FloatArray, tip: FloatArray, direction: FloatArray):
    """Coordinates (x_1, x_2) in the frame of the tip, x_1 along ``direction``."""
    dx, dy = x[0] - tip[0], x[1] - tip[1]
    return dx * direction[0] + dy * direction[1], -dx * direction[1] + dy * direction[0]


@dataclass(frozen=True)
class Material:
    """Isotropic elasticity in the plane: E [Pa], nu, ``plane`` "stress" or "strain"."""

    youngs_modulus: float
    poisson_ratio: float
    plane: str

    @property
    def mu(self) -> float:
        """Shear modulus [Pa]."""
        return self.youngs_modulus / (2 * (1 + self.poisson_ratio))

    @property
    def kappa(self) -> float:
        """Kolosov's constant."""
        nu = self.poisson_ratio
        return (3 - nu) / (1 + nu) if self.plane == "stress" else 3 - 4 * nu

    @property
    def e_prime(self) -> float:
        """E' of G = K^2 / E' [Pa]."""
        nu = self.poisson_ratio
        return self.youngs_modulus / (1 - nu**2) if self.plane == "strain" else self.youngs_modulus

    def stress(self, strain: tuple[FloatArray, FloatArray, FloatArray]):
        """(s11, s22, s12) from (e11, e22, e12) (tensor shear strain) by Hooke's law."""
        e, nu = self.youngs_modulus, self.poisson_ratio
        if self.plane == "strain":
            e, nu = e / (1 - nu**2), nu / (1 - nu)
        factor = e / (1 - nu**2)
        e11, e22, e12 = strain
        return factor * (e11 + nu * e22), factor * (e22 + nu * e11), e / (1 + nu) * e12


def interaction_sifs(
    basis, u: FloatArray, tip: FloatArray, direction: FloatArray, radius: float, material: Material
) -> tuple[float, float]:
    """(K_I, K_II) at ``tip`` from the P2 displacement ``u`` by the interaction integral.

    ``radius`` is the domain's outer radius: q = 1 within ``DOMAIN_INNER`` of it, 0 beyond it.
    Per unit thickness [Pa m^0.5].
    """
    from skfem import Basis, ElementTriP2  # noqa: PLC0415

    mesh = basis.mesh
    scalar = Basis(mesh, ElementTriP2(), quadrature=basis.quadrature)
    r_nodes = np.hypot(*(scalar.doflocs - tip[:, None]))
    inner = DOMAIN_INNER * radius
    q = np.clip((radius - r_nodes) / (radius - inner), 0.0, 1.0)
    q_field = scalar.interpolate(q)
    ring = np.flatnonzero(np.ptp(q[scalar.element_dofs], axis=0) > 0)
    if len(ring) == 0:
        raise ValueError("the interaction-integral domain holds no element")
    grad_u = basis.interpolate(u).grad[:, :, ring]  # (i, j, elem, qp) global
    grad_q = q_field.grad[:, ring]
    weights = basis.dx[ring]
    x = basis.mapping.F(basis.X)[:, ring]
    rot = np.array([[direction[0], direction[1]], [-direction[1], direction[0]]])
    g = np.einsum("ai,ij...,bj->ab...", rot, grad_u, rot)  # du'_a/dx'_b
    gq = np.einsum("ai,i...->a...", rot, grad_q)
    strain = (g[0, 0], g[1, 1], 0.5 * (g[0, 1] + g[1, 0]))
    s11, s22, s12 = material.stress(strain)
    x1, x2 = _tip_frame(x, tip, direction)
    r, theta = np.hypot(x1, x2), np.arctan2(x2, x1)
    out = []
    for mode in ("I", "II"):
        a11, a22, a12 = williams_fields(mode, r, theta, material.mu, material.kappa)[1]
        du1, du2 = _aux_gradient_x1(mode, x1, x2, material)
        aux_strain_energy = (
            s11 * _aux_strain(a11, a22, a12, material)[0]
            + s22 * _aux_strain(a11, a22, a12, material)[1]
            + 2 * s12 * _aux_strain(a11, a22, a12, material)[2]
        )
        term = (s11 * du1 + s12 * du2 + a11 * g[0, 0] + a12 * g[1, 0] - aux_strain_energy) * gq[
            0
        ] + (s12 * du1 + s22 * du2 + a12 * g[0, 0] + a22 * g[1, 0]) * gq[1]
        out.append(material.e_prime / 2 * float(np.sum(term * weights)))
    return out[0], out[1]


def _aux_strain(s11, s22, s12, material: Material):
    """Strains (e11, e22, e12) of an auxiliary stress field (Hooke's law inverted)."""
    e, nu = material.youngs_modulus, material.poisson_ratio
    if material.plane == "strain":
        e, nu = e / (1 - nu**2), nu / (1 - nu)
    return (s11 - nu * s22) / e, (s22 - nu * s11) / e, (1 + nu) * s12 / e


def _aux_gradient_x1(mode: str, x1: FloatArray, x2: FloatArray, material: Material):
    """d(u^aux_1)/dx_1 and d(u^aux_2)/dx_1 by a central difference of the closed form."""
    step = 1e-6 * np.hypot(x1, x2)

    def field(shift):
        xs = x1 + shift
        return williams_fields(
            mode, np.hypot(xs, x2), np.arctan2(x2, xs), material.mu, material.kappa
        )[0]

    plus, minus = field(step), field(-step)
    return (plus[0] - minus[0]) / (2 * step), (plus[1] - minus[1]) / (2 * step)


# --- the edge-cracked strip ---------------------------------------------------------------
@dataclass(frozen=True)
class StripResult:
    """FE of the edge-cracked strip: K_I, K_II [Pa m^0.5] and the end loads' compliance."""

    k_i: float
    k_ii: float
    compliance: float
    nodes: int


def strip_outline(width: float, half_length: float, spacing: float) -> FloatArray:
    """Counter-clockwise rectangle [0, W] x [-H, H] with a vertex at the mouth (0, 0)."""
    corners = np.array(
        [[0, -half_length], [width, -half_length], [width, half_length], [0, half_length]]
    )
    loop = crack_fe._resample(np.vstack([corners, [[0.0, 0.0]], corners[:1]]), spacing)
    return loop[:-1]


def strip_response(
    case: str,
    a_over_w: float,
    width: float,
    half_length: float,
    spacing: float,
    material: Material,
) -> StripResult:
    """FE of the strip [0, W] x [-H, H] with an edge crack from (0, 0) along x, ends loaded.

    Unit load per unit thickness: ``"tension"`` a uniform end traction of resultant P = 1 N/m,
    ``"bending"`` the linear traction of moment M = 1 N m/m opening the crack, ``"shear"`` the
    beam's parabolic shear traction of resultant Q = 1 N/m along x at y = H and against it at
    y = -H, with the end moments Q H that leave the crack's section (y = 0) without moment.
    The compliance is the work-conjugate end displacement (or rotation) per unit load.
    ``a_over_w`` 0 gives the uncracked strip.
    """
    from skfem import FacetBasis, LinearForm, asm  # noqa: PLC0415

    outline = strip_outline(width, half_length, spacing * 4)
    crack = None
    if a_over_w > 0:
        crack = np.array([[0.0, 0.0], [a_over_w * width, 0.0]])
    # Elements of about ``spacing`` near the crack line, coarser towards the ends.
    cracked = crack_fe.mesh_cracked_body(outline, [], crack, spacing, 0.5 * (AREA * spacing) ** 2)
    mesh = cracked.skfem()
    basis, stiffness = fe.elasticity_matrix(
        mesh, material.youngs_modulus, material.poisson_ratio, material.plane
    )
    facets = mesh.boundary_facets()
    mid = mesh.p[:, mesh.facets[:, facets]].mean(axis=1)
    ends = facets[np.abs(np.abs(mid[1]) - half_length) < 1e-9 * half_length]
    end_basis = FacetBasis(mesh, basis.elem, facets=ends, intorder=4)

    @LinearForm
    def traction(v, w):
        x, y = w.x
        sign = np.sign(y)
        if case == handbook.SHEAR_CASE:
            shear = 6 * x * (width - x) / width**3
            balancing = handbook.nominal_stress("bending", half_length, width)
            return sign * shear * v[0] - balancing * (1 - 2 * x / width) * v[1]
        if case == "tension":
            stress = handbook.nominal_stress(case, 1.0, width) + 0 * x
        else:
            stress = handbook.nominal_stress(case, 1.0, width) * (1 - 2 * x / width)
        return sign * stress * v[1]

    load = asm(traction, end_basis)
    corner_lo = int(np.argmin(np.hypot(mesh.p[0] - width, mesh.p[1] + half_length)))
    corner_hi = int(np.argmin(np.hypot(mesh.p[0] - width, mesh.p[1] - half_length)))
    fixed = np.array(
        [
            basis.nodal_dofs[0, corner_lo],
            basis.nodal_dofs[1, corner_lo],
            basis.nodal_dofs[0, corner_hi],
        ]
    )
    model = crack_fe.LinearModel(cracked, basis, stiffness, fixed, contact=False)
    u = model.solve(load)
    compliance = float(load @ u)
    if crack is None:
        return StripResult(0.0, 0.0, compliance, mesh.p.shape[1])
    a = a_over_w * width
    radius = 0.5 * min(a, width - a)
    k_i, k_ii = interaction_sifs(basis, u, cracked.tip, cracked.direction, radius, material)
    return StripResult(k_i, k_ii, compliance, mesh.p.shape[1])
