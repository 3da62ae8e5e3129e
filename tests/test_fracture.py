"""Our FE's SIFs: the handbook strip, the energy identity, crack-face contact, the tooth."""

import math

import numpy as np
import pytest
from skfem import FacetBasis, LinearForm, asm

from gearcrack.mechanics import crack_fe, cracked_tooth, fe, fracture, handbook
from gearcrack.mechanics.verification import contact_alpha1, crack_at

from .conftest import CRACK_ANGLE

MATERIAL = fracture.Material(2.0e11, 0.3, "stress")
WIDTH, HALF = 0.01, 0.03


@pytest.mark.parametrize("case", handbook.CASES)
def test_strip_k_within_3_percent_of_the_handbook_and_converged(case):
    """a/W = 0.3: K_I within 3 % of Tada et al., and the last refinement changes it < 2 %."""
    coarse = fracture.strip_response(case, 0.3, WIDTH, HALF, 0.05 * WIDTH, MATERIAL)
    fine = fracture.strip_response(case, 0.3, WIDTH, HALF, 0.025 * WIDTH, MATERIAL)
    expected = float(handbook.stress_intensity(case, 0.3 * WIDTH, WIDTH, 1.0))
    assert fine.k_i == pytest.approx(expected, rel=0.03)
    assert abs(fine.k_i / coarse.k_i - 1) < 0.02
    assert abs(fine.k_ii) < 1e-3 * fine.k_i  # symmetric loading: no mode II


def test_strip_bending_k_matches_brown_and_srawley_closely():
    """In bending our FE sits on Brown & Srawley's collocation fit (Tada's form is 2 % off)."""
    fine = fracture.strip_response("bending", 0.3, WIDTH, HALF, 0.025 * WIDTH, MATERIAL)
    nominal = handbook.nominal_stress("bending", 1.0, WIDTH) * math.sqrt(math.pi * 0.3 * WIDTH)
    assert fine.k_i / nominal == pytest.approx(
        float(handbook.brown_srawley_bending(0.3)), rel=0.005
    )


def test_slit_compliance_is_the_energy_release_integral():
    """Cracked minus uncracked strip compliance against (2/E) int K^2 da of the handbook K."""
    base = fracture.strip_response("tension", 0.0, WIDTH, HALF, 0.025 * WIDTH, MATERIAL)
    cracked = fracture.strip_response("tension", 0.4, WIDTH, HALF, 0.025 * WIDTH, MATERIAL)
    expected = handbook.compliance("tension", 0.4 * WIDTH, WIDTH, MATERIAL.e_prime)
    assert cracked.compliance - base.compliance == pytest.approx(expected, rel=0.01)


def test_handbook_compliance_by_hand_for_a_short_crack():
    """For a << W, F -> 1.12 (tension): Delta C = (2/E) 1.12^2 pi a^2 / (2 W^2) to first order."""
    a = 1e-5 * WIDTH
    expected = 2 / MATERIAL.e_prime * float(handbook.geometry_factor("tension", 0.0)) ** 2 * math.pi
    expected *= a**2 / (2 * WIDTH**2)
    assert handbook.compliance("tension", a, WIDTH, MATERIAL.e_prime) == pytest.approx(
        expected, rel=1e-3
    )
    assert float(handbook.geometry_factor("tension", 0.0)) == pytest.approx(1.122, abs=0.001)


def test_interaction_integral_is_frame_independent():
    """The strip turned by 90 degrees (mesh, loads and crack): the same K_I, no K_II."""
    result = fracture.strip_response("tension", 0.3, WIDTH, HALF, 0.05 * WIDTH, MATERIAL)
    turned = _turned_strip_k(math.radians(90))
    assert turned[0] == pytest.approx(result.k_i, rel=1e-3)  # the meshes differ in the last bits
    assert abs(turned[1]) < 1e-3 * result.k_i


def _turned_strip_k(angle):
    """K of the tension strip of a/W 0.3 with every coordinate turned by ``angle``."""
    outline = fracture.strip_outline(WIDTH, HALF, 4 * 0.05 * WIDTH)
    crack = np.array([[0.0, 0.0], [0.3 * WIDTH, 0.0]])
    c, s = math.cos(angle), math.sin(angle)
    turn = np.array([[c, -s], [s, c]])
    cracked = crack_fe.mesh_cracked_body(
        outline @ turn.T, [], crack @ turn.T, 0.05 * WIDTH, 0.5 * (4 * 0.05 * WIDTH) ** 2
    )
    mesh = cracked.skfem()
    basis, stiffness = fe.elasticity_matrix(mesh, MATERIAL.youngs_modulus, 0.3, "stress")
    facets = mesh.boundary_facets()
    local = turn.T @ mesh.p[:, mesh.facets[:, facets]].mean(axis=1)
    ends = facets[np.abs(np.abs(local[1]) - HALF) < 1e-9]
    axis = turn @ np.array([0.0, 1.0])

    @LinearForm
    def traction(v, w):
        y = -s * w.x[0] + c * w.x[1]
        return np.sign(y) / WIDTH * (axis[0] * v[0] + axis[1] * v[1])

    load = asm(traction, FacetBasis(mesh, basis.elem, facets=ends))
    points = (turn.T @ mesh.p).T
    lo = int(np.argmin(np.hypot(points[:, 0] - WIDTH, points[:, 1] + HALF)))
    hi = int(np.argmin(np.hypot(points[:, 0] - WIDTH, points[:, 1] - HALF)))
    # lo fixed; hi held only across the strip (the turned x is the global y at 90 degrees).
    fixed = np.array([*basis.nodal_dofs[:, lo], basis.nodal_dofs[1, hi]])
    u = crack_fe.LinearModel(cracked, basis, stiffness, fixed, contact=False).solve(load)
    return fracture.interaction_sifs(
        basis, u, cracked.tip, cracked.direction, 0.1 * WIDTH, MATERIAL
    )


def test_williams_mode_i_field_opens_the_crack():
    """Mode I: the faces (theta = +-pi) open by (kappa + 1) K sqrt(r / 2 pi) / (2 mu) each."""
    r = np.array([1e-4])
    (u1p, u2p), _ = fracture.williams_fields(
        "I", r, np.array([math.pi]), MATERIAL.mu, MATERIAL.kappa
    )
    (u1m, u2m), _ = fracture.williams_fields(
        "I", r, np.array([-math.pi]), MATERIAL.mu, MATERIAL.kappa
    )
    opening = (MATERIAL.kappa + 1) * math.sqrt(r[0] / (2 * math.pi)) / (2 * MATERIAL.mu)
    assert float(u2p[0]) == pytest.approx(opening, rel=1e-12)
    assert float(u2m[0]) == pytest.approx(-opening, rel=1e-12)
    assert float(u1p[0]) == pytest.approx(float(u1m[0]), rel=1e-12)


def test_face_contact_stops_a_pressed_crack_from_overlapping():
    """A strip under compression: open faces would overlap; with contact none do, K_I = 0."""
    outline = fracture.strip_outline(WIDTH, HALF, 0.2 * WIDTH)
    crack = np.array([[0.0, 0.0], [0.3 * WIDTH, 0.0]])
    cracked = crack_fe.mesh_cracked_body(outline, [], crack, 0.05 * WIDTH, 0.5 * (0.2 * WIDTH) ** 2)
    mesh = cracked.skfem()
    basis, stiffness = fe.elasticity_matrix(mesh, MATERIAL.youngs_modulus, 0.3, "stress")
    facets = mesh.boundary_facets()
    mid = mesh.p[:, mesh.facets[:, facets]].mean(axis=1)
    ends = facets[np.abs(np.abs(mid[1]) - HALF) < 1e-9]

    @LinearForm
    def pressure(v, w):
        return -np.sign(w.x[1]) * v[1]

    load = asm(pressure, FacetBasis(mesh, basis.elem, facets=ends))
    lo = int(np.argmin(np.hypot(mesh.p[0] - WIDTH, mesh.p[1] + HALF)))
    hi = int(np.argmin(np.hypot(mesh.p[0] - WIDTH, mesh.p[1] - HALF)))
    fixed = np.array([*basis.nodal_dofs[:, lo], basis.nodal_dofs[0, hi]])
    gaps = []
    for contact in (False, True):
        model = crack_fe.LinearModel(cracked, basis, stiffness, fixed, contact=True)
        if not contact:
            model._gap = None
        u = model.solve(load)
        right, left = cracked.pairs[:, 0], cracked.pairs[:, 1]
        jump = u[basis.nodal_dofs[:, right]] - u[basis.nodal_dofs[:, left]]
        gaps.append(np.einsum("ij,ji->i", cracked.normals, jump))
    assert gaps[0].min() < -1e-3 * np.abs(gaps[0]).max()  # the open faces pass through
    assert gaps[1].min() > -1e-6 * np.abs(gaps[0]).max()  # in contact they do not
    assert model.tip_closed


@pytest.fixture(scope="module")
def tooth(thesis_fillet_model):
    return thesis_fillet_model  # the thesis's rules


def test_tooth_compliance_grows_as_the_energy_release_rate_says(tooth, thesis_pair):
    """Cracked tooth, tip load: dC/da = (2 L / E) (K_I^2 + K_II^2) / F^2 between two cracks."""
    alpha1 = contact_alpha1(thesis_pair, np.array([1.0]))
    spacing = 0.05 * thesis_pair.module
    full = tooth.full_crack_length(CRACK_ANGLE)
    levels = (20.0, 22.0)
    responses = [
        cracked_tooth.tooth_response(
            tooth,
            alpha1,
            cracked_tooth.straight_crack(
                tooth, crack_at(tooth.q1_max(CRACK_ANGLE), p, CRACK_ANGLE)
            ),
            spacing=spacing,
            plane="stress",
        )
        for p in levels
    ]
    da = (levels[1] - levels[0]) / 100 * full
    slope = (responses[1].load - responses[0].load) / da
    k2 = np.mean([r.k_i**2 + r.k_ii**2 for r in responses], axis=0)
    expected = 2 * thesis_pair.face_width / thesis_pair.youngs_modulus * k2
    assert float(slope[0]) == pytest.approx(float(expected[0]), rel=0.05)


def test_deep_crack_in_shear_reaches_the_handbooks_limit():
    """a/W = 0.9 in shear: K_II sqrt(b) / Q within 1 % of the deep-crack limit, no K_I.

    The limit is what the ``compliance`` crack rule takes for a closed crack's ligament.
    """
    result = fracture.strip_response(handbook.SHEAR_CASE, 0.9, WIDTH, HALF, 0.025 * WIDTH, MATERIAL)
    ligament = 0.1 * WIDTH
    assert result.k_ii * math.sqrt(ligament) == pytest.approx(handbook.DEEP_SHEAR_FACTOR, rel=0.01)
    assert abs(result.k_i) < 1e-3 * abs(result.k_ii)
    beta = 1 - 1e-9
    limit = math.sqrt(math.pi * beta * (1 - beta)) * float(handbook.shear_geometry_factor(beta))
    assert handbook.DEEP_SHEAR_FACTOR == pytest.approx(limit, rel=1e-6)
