"""fillet_foundation's rules: the reading point, the tapered shear, the compliance section rule."""

import math

import numpy as np
import pytest

from gearcrack.mechanics import crack_rules, cracked_tooth, handbook, stiffness_models
from gearcrack.mechanics import fillet_stiffness as ff
from gearcrack.mechanics.crack_rules import THESIS_RULES, CrackRules
from gearcrack.mechanics.stiffness import Crack
from gearcrack.mechanics.verification import contact_alpha1, crack_at
from gearcrack.study import config
from gearcrack.study.gearbox import gear_pair
from gearcrack.study.settings import packaged_schema, section

from .conftest import CRACK_ANGLE, ROOT

DEFAULT = crack_rules.CrackRules("compliance", "centre_line", "tapered")


# The rack and body of the shipped gearbox files (ISO 53 profile A, the schema's defaults).
RACK = ff.rack_parameters(config.load_gearbox(ROOT / "config/gearboxes/thesis.yaml"))


# The schema's quadrature (nodes per sub-interval, no section floor).
_STIFFNESS = section("stiffness")
QUADRATURE = {
    "nodes": _STIFFNESS.quadrature_nodes,
    "min_section_fraction": _STIFFNESS.min_section_fraction,
}


def model(pair, rules):
    return ff.fillet_model(pair, **RACK, rules=rules)


def test_schema_choices_are_the_modules():
    stiffness = packaged_schema("config")["$defs"]["study"]["properties"]["stiffness"]
    for key, allowed in (
        ("crack_section_rule", crack_rules.SECTION_RULES),
        ("reading_point", crack_rules.READING_POINTS),
        ("shear", crack_rules.SHEAR_MODELS),
    ):
        assert tuple(stiffness["properties"][key]["enum"]) == allowed
    # stiffness.model: the schema's choices are the rows of the model table.
    assert tuple(stiffness["properties"]["model"]["enum"]) == tuple(stiffness_models.MODELS)
    settings = section("stiffness")
    assert (settings.crack_section_rule, settings.reading_point, settings.shear) == (
        DEFAULT.section_rule,
        DEFAULT.reading_point,
        DEFAULT.shear,
    )
    with pytest.raises(ValueError, match="not one of"):
        CrackRules("parabolic", "contact", "uniform")


def test_centre_line_reading_integrates_up_to_the_crossing(thesis_pair):
    """alpha_1 > 0: the integrals stop where the line of action crosses the centre line."""
    rules = CrackRules("tian", "centre_line", "uniform")
    m, p = model(thesis_pair, rules), thesis_pair
    alpha1 = 0.35
    bending, shear, axial, _ = ff.tooth_compliance(
        m,
        m.pinion,
        np.array([alpha1]),
        p.youngs_modulus,
        p.face_width,
        p.poisson_ratio,
        **QUADRATURE,
    )
    x_f, y_f, _ = m.pinion.involute(np.array(-alpha1))
    crossing = float(y_f - x_f * math.tan(alpha1))
    table_y, table_h = m.pinion.section_table(20001)
    y = np.concatenate([table_y[table_y < crossing], [crossing]])
    h = np.interp(y, table_y, table_h)
    e_l = p.youngs_modulus * p.face_width
    moment = math.cos(alpha1) * (crossing - y)
    assert float(bending[0]) == pytest.approx(
        np.trapezoid(12 * moment**2 / (2 * h) ** 3, y) / e_l, rel=1e-4
    )
    expected_shear = (
        np.trapezoid(2.4 * (1 + p.poisson_ratio) * math.cos(alpha1) ** 2 / (2 * h), y) / e_l
    )
    assert float(shear[0]) == pytest.approx(expected_shear, rel=1e-4)
    assert float(axial[0]) == pytest.approx(
        np.trapezoid(math.sin(alpha1) ** 2 / (2 * h), y) / e_l, rel=1e-4
    )


def test_reading_points_agree_where_the_crossing_lies_above_the_contact(thesis_pair):
    """alpha_1 <= 0 (contact near the root): the crossing is above the contact, same reading."""
    alpha1 = np.array([thesis_pair.alpha1_start, 0.0])
    assert thesis_pair.alpha1_start < 0
    contact = ff.single_tooth_compliance(
        model(thesis_pair, CrackRules("tian", "contact", "uniform")), alpha1, **QUADRATURE
    )
    centre = ff.single_tooth_compliance(
        model(thesis_pair, CrackRules("tian", "centre_line", "uniform")), alpha1, **QUADRATURE
    )
    assert np.allclose(contact, centre, rtol=1e-9)


def test_tapered_shear_vanishes_in_a_wedge_loaded_at_its_apex():
    """Flamant: a wedge loaded at its apex carries no shear, V + M (dw/dy)/w = 0 everywhere."""
    apex, slope, cos1 = 0.03, 0.4, math.cos(0.3)
    y = np.linspace(0.0, 0.02, 50)[None, None, :]
    width = 2 * slope * (apex - y)
    taper = -2 * slope / width  # (dw/dy) / w
    u = np.full_like(width, 1e-3) / width
    # lever a - b y with b = cos(alpha_1) and a = cos(alpha_1) apex: M = cos(alpha_1)(apex - y)
    shear = crack_rules.fillet_shear(
        u, taper, y, np.array([cos1 * apex]), np.array([cos1]), np.array([cos1])
    )
    uniform = crack_rules.fillet_shear(
        u, 0 * taper, y, np.array([cos1 * apex]), np.array([cos1]), np.array([cos1])
    )
    assert abs(float(shear[0, 0])) < 1e-12 * float(uniform[0, 0])


def test_tapered_shear_against_an_independent_quadrature(thesis_pair):
    """The tapered shear integral by the trapezoid rule with dh/dy from a fine table."""
    rules = CrackRules("tian", "contact", "tapered")
    m, p = model(thesis_pair, rules), thesis_pair
    alpha1 = 0.2
    _, shear, _, _ = ff.tooth_compliance(
        m,
        m.pinion,
        np.array([alpha1]),
        p.youngs_modulus,
        p.face_width,
        p.poisson_ratio,
        **QUADRATURE,
    )
    x_f, y_f, _ = m.pinion.involute(np.array(-alpha1))
    table_y, table_h = m.pinion.section_table(40001)
    y = np.concatenate([table_y[table_y < float(y_f)], [float(y_f)]])
    h = np.interp(y, table_y, table_h)
    moment = math.cos(alpha1) * (y_f - y) - math.sin(alpha1) * x_f
    effective = math.cos(alpha1) + moment * np.gradient(h, y) / h
    expected = np.trapezoid(2.4 * (1 + p.poisson_ratio) * effective**2 / (2 * h), y)
    expected /= p.youngs_modulus * p.face_width
    assert float(shear[0]) == pytest.approx(expected, rel=2e-3)
    assert float(shear[0]) < 0.9 * float(
        ff.tooth_compliance(
            model(p, THESIS_RULES),
            m.pinion,
            np.array([alpha1]),
            p.youngs_modulus,
            p.face_width,
            p.poisson_ratio,
            **QUADRATURE,
        )[1][0]
    )


def _tip_strip(m, lengths, alpha1):
    """(d, W, M) of the strip at each crack tip, independently of crack_rules (alpha_1 scalar)."""
    x0, y0 = m.crack_start()
    tip_x = x0 - lengths * math.sin(CRACK_ANGLE)
    tip_y = y0 + lengths * math.cos(CRACK_ANGLE)
    half = m.pinion.half_thickness_at(tip_y)
    x_f, y_f, _ = m.pinion.involute(np.array(-alpha1))
    crossing = float(y_f - x_f * math.tan(alpha1))
    return half - tip_x, 2 * half, math.cos(alpha1) * (crossing - tip_y)


def test_open_crack_releases_the_tip_strips_energy_over_its_depth(thesis_pair):
    """alpha_1 = 0 (no normal force), crack open all along: Delta C = (2L/E) int K(d)^2 dd.

    An independent quadrature over the strip's depth d (the change of variables that dd/dq
    stands for), on 20,001 crack lengths, with the handbook's K of the tip's strip.
    """
    m = model(thesis_pair, DEFAULT)
    crack = Crack(0.4 * m.q1_max(CRACK_ANGLE), 0.0, CRACK_ANGLE)
    added = float(crack_rules.crack_compliance(m, np.array([0.0]), [crack])[0, 0])
    depth, width, moment = _tip_strip(m, np.linspace(0, crack.q1, 20001), 0.0)
    assert np.all(moment > 0) and np.all(np.diff(depth) > 0)
    k = handbook.stress_intensity("bending", depth, width, moment) / thesis_pair.face_width
    expected = 2 * thesis_pair.face_width / thesis_pair.youngs_modulus * np.trapezoid(k**2, depth)
    assert added == pytest.approx(expected, rel=1e-5)
    # The crack projected on the section through its start (the rule this one replaced)
    # releases 3 times as much: the tip's strip is shallower than the projection.
    projected = handbook.compliance(
        "bending", crack.q1 * math.sin(CRACK_ANGLE), 2 * m.crack_start()[0], m.pair.youngs_modulus
    ) * (moment[0] ** 2 / thesis_pair.face_width)
    assert projected > 2 * added


def test_closed_crack_releases_only_the_sliding_mode(thesis_pair):
    """A load below the tip's height closes a deep crack, which then releases mode II only.

    Past the length where the tip strip's K reaches 0: K_II = 1.464 T / (L sqrt(W - d)), T the
    load's component along the crack.
    """
    m = model(thesis_pair, DEFAULT)
    alpha1 = float(contact_alpha1(thesis_pair, np.array([0.0]))[0])
    crack = crack_at(m.q1_max(CRACK_ANGLE), 79, CRACK_ANGLE)
    total = crack.q1 + crack.q2
    lengths = np.linspace(0, total, 200001)
    depth, width, moment = _tip_strip(m, lengths, alpha1)
    normal = -math.sin(alpha1)
    k_open = (
        handbook.stress_intensity("bending", depth, width, moment)
        + handbook.stress_intensity("tension", depth, width, normal)
    ) / thesis_pair.face_width
    closing = int(np.argmax(k_open[1:] <= 0)) + 1
    assert 0 < lengths[closing] < total  # open near the mouth, closed at the tip
    along = math.cos(alpha1) * math.sin(CRACK_ANGLE) - math.sin(alpha1) * math.cos(CRACK_ANGLE)
    k_ii = 1.464 * along / np.sqrt(width - depth) / thesis_pair.face_width
    released = np.trapezoid(k_open[:closing] ** 2, depth[:closing]) + np.trapezoid(
        k_ii[closing:] ** 2, lengths[closing:]
    )
    expected = 2 * thesis_pair.face_width / thesis_pair.youngs_modulus * released
    added = float(crack_rules.crack_compliance(m, np.array([alpha1]), [crack])[0, 0])
    assert added == pytest.approx(expected, rel=1e-3)
    # Ignoring the closure (the open strip all along) would be several times as compliant.
    assert np.trapezoid(k_open[1:-200] ** 2, depth[1:-200]) > 3 * released


def test_compliance_rule_grows_with_the_crack(thesis_pair):
    m = model(thesis_pair, DEFAULT)
    q1_max = m.q1_max(CRACK_ANGLE)
    cracks = [crack_at(q1_max, p, CRACK_ANGLE) for p in (0, 10, 25, 50, 65, 79)]
    alpha1 = contact_alpha1(thesis_pair, np.linspace(0, 1, 11))
    k = 1 / ff.single_tooth_compliance(m, alpha1, cracks, **QUADRATURE)
    assert np.all(np.isfinite(k)) and np.all(k > 0)
    assert np.all(np.diff(k, axis=0) < 0)


def test_healthy_tooth_within_5_percent_of_the_fe(thesis_pair):
    """The issue-24 target: the default rules against our FE, healthy, start to tip of contact.

    With the thesis's rules (contact reading, uniform shear) the model is 6-12 % too soft.
    """
    alpha1 = contact_alpha1(thesis_pair, np.array([0.0, 0.5, 1.0]))
    fe = (
        1
        / cracked_tooth.tooth_response(
            model(thesis_pair, DEFAULT),
            alpha1,
            None,
            spacing=0.05 * thesis_pair.module,
            plane="stress",
        ).crossing
    )
    ours = 1 / ff.single_tooth_compliance(model(thesis_pair, DEFAULT), alpha1, **QUADRATURE)[0]
    old = 1 / ff.single_tooth_compliance(model(thesis_pair, THESIS_RULES), alpha1, **QUADRATURE)[0]
    assert np.all(np.abs(ours / fe - 1) < 0.05)
    assert np.any(np.abs(old / fe - 1) > 0.05)


@pytest.mark.slow
def test_cracked_tooth_against_the_fe(thesis_pair):
    """The issue-24 targets the rule meets on the thesis pinion, and where its crack closes.

    25 % crack: within 10 % of our FE at every position (Tian's rule misses); 50 %: within 10 %
    from 0.4 of the path on (it misses below); 79 %: within 20 % everywhere.  Whether the crack
    is open at its tip agrees with the FE's crack faces (K_I > 0) at 10 of 11 positions at 50 %
    and 79 %.
    """
    m = model(thesis_pair, DEFAULT)
    positions = np.linspace(0, 1, 11)
    alpha1 = contact_alpha1(thesis_pair, positions)
    spacing = 0.05 * thesis_pair.module
    healthy = cracked_tooth.tooth_response(m, alpha1, None, spacing=spacing, plane="stress")
    tip = crack_rules.TipStrip(m, alpha1)
    for percent, tolerance, start in ((25, 0.10, 0.0), (50, 0.10, 0.4), (79, 0.20, 0.0)):
        crack = crack_at(m.q1_max(CRACK_ANGLE), percent, CRACK_ANGLE)
        cracked = cracked_tooth.tooth_response(
            m, alpha1, cracked_tooth.straight_crack(m, crack), spacing=spacing, plane="stress"
        )
        fe = 1 / cracked_tooth.cracked_compliance(healthy, cracked)
        ours = 1 / ff.single_tooth_compliance(m, alpha1, [crack], **QUADRATURE)[0]
        error = np.abs(ours / fe - 1)
        assert np.all(error[positions >= start - 1e-9] < tolerance), (percent, error)
        if percent == 25:
            tian = model(thesis_pair, CrackRules("tian", "centre_line", "tapered"))
            old = 1 / ff.single_tooth_compliance(tian, alpha1, [crack], **QUADRATURE)[0]
            assert np.any(np.abs(old / fe - 1) > 0.10)
            continue
        opened = tip.at(np.full(alpha1.shape, crack.q1 + crack.q2), CRACK_ANGLE)[0] > 0
        assert np.sum(opened == (cracked.k_i > 0)) >= 10


@pytest.mark.parametrize("gearbox", ["thesis", "example_metric"])
def test_a_crack_closes_once_as_it_grows(gearbox):
    """The premise of crack_rules.TipStrip.closing_length: the tip strip's K changes sign once.

    Along a straight crack under one load it is positive, then negative, never back.
    """
    gb = config.load_gearbox(ROOT / f"config/gearboxes/{gearbox}.yaml")
    pair = gear_pair(gb)
    m = ff.model_from_gearbox(pair, gb, DEFAULT)
    alpha1 = np.linspace(pair.alpha1_start, pair.alpha1_end, 200)
    tip = crack_rules.TipStrip(m, alpha1)
    largest = crack_at(m.q1_max(CRACK_ANGLE), 79, CRACK_ANGLE)
    lengths = np.linspace(1e-7, largest.q1 + largest.q2, 2000)
    opened = np.array([tip.at(np.full(alpha1.shape, q), CRACK_ANGLE)[0] > 0 for q in lengths])
    assert np.all(np.diff(opened.astype(int), axis=0) <= 0)
    assert opened[0].all() and not opened[-1].all()  # both states occur
