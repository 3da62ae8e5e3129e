"""The ``fe_energy`` crack rule's energy integral (gearcrack.mechanics.crack_energy).

The integral is checked on a straight-sided tooth (constant half thickness H), whose ligament
b(q) = H + x_0 - q sin(nu) is linear, against closed forms; the FE table itself is checked
against the FE stiffness in the stiffness verification (tests/test_regression.py).
"""

from __future__ import annotations

import dataclasses
import math
import re
from dataclasses import dataclass

import numpy as np
import pytest
import xarray as xr
import yaml

from gearcrack.mechanics import crack_energy, crack_rules
from gearcrack.mechanics.stiffness import Crack
from gearcrack.study import api, checks, crack_stages, pipeline, stages
from gearcrack.study.settings import ConfigError

from .conftest import ROOT, coarse_thesis_config
from .regression import copy_working_tree, run_snakemake

HALF = 3.0e-3  # H [m]
START = (2.5e-3, 0.02)  # (x_0, y_0) [m]
ANGLE = math.pi / 4


@dataclass(frozen=True)
class Pair:
    face_width: float = 0.016
    youngs_modulus: float = 2.0e11


class Profile:
    def half_thickness_at(self, y):
        return np.full(np.shape(y), HALF)


@dataclass(frozen=True)
class StraightTooth:
    pair: Pair = Pair()
    pinion: Profile = Profile()

    def crack_start(self):
        return START

    def full_crack_length(self, angle):
        return 2 * START[0] / math.sin(angle)


def table(weighted, lengths, alpha1=(0.0, 0.5)):
    return crack_energy.EnergyTable(
        ANGLE, np.asarray(lengths, float), np.asarray(alpha1, float), np.asarray(weighted, float)
    )


def factor(model):
    return 2 * model.pair.face_width / model.pair.youngs_modulus


def test_end_length_leaves_the_set_ligament():
    model = StraightTooth()
    # b = H + x_0 - q sin(nu) = END_LIGAMENT * 2 H
    expected = (HALF + START[0] - crack_energy.END_LIGAMENT * 2 * HALF) / math.sin(ANGLE)
    assert crack_energy.end_length(model, ANGLE) == pytest.approx(expected, rel=1e-10)


def test_constant_release_gives_a_compliance_linear_in_the_length():
    """K^2 = K0^2 everywhere (g = K0^2 b, linear here): Delta C = (2L/E) K0^2 q exactly."""
    model = StraightTooth()
    grid = np.linspace(0, 4e-3, 6)
    k0_squared = 7.0e5
    g = k0_squared * crack_energy.ligament(model, grid, ANGLE)
    lengths = np.array([0.3e-3, 1.0e-3, 2.45e-3, 4e-3])
    out = crack_energy.crack_compliance(model, table(np.column_stack([g, g]), grid), [0.0], lengths)
    assert out.shape == (4, 1)
    np.testing.assert_allclose(out[:, 0], factor(model) * k0_squared * lengths, rtol=1e-12)


def test_release_growing_with_the_length_against_its_closed_form():
    """A release growing as g = c s (K^2 = c s / b): its integral in closed form."""
    model = StraightTooth()
    grid = np.linspace(0, 4e-3, 9)
    c = 3.0e8
    lengths = np.array([0.7e-3, 2.0e-3, 3.99e-3])
    out = crack_energy.crack_compliance(
        model, table(np.column_stack([c * grid, c * grid]), grid), [0.2], lengths
    )
    b0, k = HALF + START[0], math.sin(ANGLE)
    exact = c * (-lengths / k - b0 / k**2 * np.log((b0 - k * lengths) / b0))
    np.testing.assert_allclose(out[:, 0], factor(model) * exact, rtol=1e-10)


def test_contact_positions_interpolate_linearly_and_clamp():
    model = StraightTooth()
    grid = np.linspace(0, 4e-3, 5)
    g = np.column_stack([1e8 * grid, 3e8 * grid])
    out = crack_energy.crack_compliance(model, table(g, grid), [-0.1, 0.0, 0.25, 0.5, 0.9], [3e-3])
    low, high = out[0, 1], out[0, 3]
    assert out[0, 0] == low and out[0, 4] == high  # clamped outside the table
    assert high == pytest.approx(3 * low, rel=1e-12)
    assert out[0, 2] == pytest.approx((low + high) / 2, rel=1e-12)


def test_a_crack_beyond_the_table_is_refused():
    model = StraightTooth()
    grid = np.linspace(0, 4e-3, 5)
    with pytest.raises(ValueError, match="fe_energy rule's table"):
        crack_energy.crack_compliance(model, table(np.ones((5, 2)), grid), [0.0], [4.1e-3])


def test_the_healthy_tooth_needs_no_table(thesis_fillet_model):
    """A zero-length crack (the checks' healthy k_t) must not start the FE."""
    calls = []
    source = crack_energy.EnergySource(lambda model, angle: calls.append(angle))
    rules = dataclasses.replace(thesis_fillet_model.rules, section_rule="fe_energy")
    model = dataclasses.replace(thesis_fillet_model, rules=rules, energy=source)
    out = crack_rules.crack_compliance(model, np.array([0.1, 0.3]), [Crack(0.0, 0.0, ANGLE)])
    assert np.all(out == 0) and calls == []


def test_a_source_computes_each_angle_once_and_a_model_without_one_is_refused(
    thesis_fillet_model,
):
    calls = []
    grid = np.linspace(0, 4e-3, 5)

    def compute(model, angle):
        calls.append(angle)
        return table(np.ones((5, 2)), grid)

    source = crack_energy.EnergySource(compute)
    model = dataclasses.replace(thesis_fillet_model, energy=source)
    first = crack_energy.table_of(model, ANGLE)
    assert crack_energy.table_of(model, ANGLE) is first and calls == [ANGLE]
    with pytest.raises(ValueError, match="fe_energy: this model has no FE table source"):
        crack_energy.table_of(thesis_fillet_model, ANGLE)


def test_the_stiffness_stage_hands_the_rule_its_source():
    """pipeline.stiffness_stage: the fe_energy model gets the caller's source, and uses it.

    A source whose table releases nothing leaves every crack level at the healthy k_t; without
    a source the stage refuses, naming the setting.
    """
    study = api.Study.from_gearbox(
        "config/gearboxes/thesis.yaml",
        stiffness={"model": "fillet_foundation", "crack_section_rule": "fe_energy"},
    )
    settings = study.study.stage(stages.sections("stiffness"))
    made = []

    def silent_source():
        def compute(model, angle):
            made.append(angle)
            grid = np.linspace(0, 10 * model.full_crack_length(angle), 3)
            return table(np.zeros((3, 2)), grid, (model.pair.alpha1_start, model.pair.alpha1_end))

        return crack_energy.EnergySource(compute)

    def stage(source):
        return pipeline.stiffness_stage(
            settings.gearbox, settings.crack, settings.stiffness, None, energy_source=source
        )

    dataset = stage(silent_source)
    k_t = dataset["mesh_stiffness"].to_numpy()
    assert len(made) == 1 and k_t.shape[0] > 2
    np.testing.assert_array_equal(k_t, np.broadcast_to(k_t[0], k_t.shape))
    # stiffness.nc keeps the table: the growth stage's model reads it back, no FE
    assert dataset["crack_energy_release"].shape == (3, 2)
    assert dataset.attrs["energy_crack_angle"] == pytest.approx(math.radians(45))
    model = crack_stages.stiffness_model(settings.gearbox, settings.stiffness, dataset)
    kept = crack_energy.table_of(model, dataset.attrs["energy_crack_angle"])
    np.testing.assert_array_equal(kept.lengths, dataset["energy_crack_length"].to_numpy())
    assert len(made) == 1
    with pytest.raises(ValueError, match="keeps the fe_energy table of"):
        crack_energy.table_of(model, 0.5)
    with pytest.raises(ValueError, match="crack_section_rule fe_energy"):
        stage(None)


@pytest.mark.workflow
def test_a_study_with_the_rule_builds_and_the_api_agrees(tmp_path, workflow_config):
    """`crack_section_rule: fe_energy` in a study's YAML: the workflow's stiffness.nc, the API's.

    The same numbers by both (each computes its FE table), and the FE's crack softer at the
    largest level than the tip strip's (the miss of modelling note 32).
    """
    copy_working_tree(ROOT, tmp_path, skip=("tests/", "results/"))
    cfg = coarse_thesis_config(workflow_config, "fe_check", levels_per_job=4)
    stiffness = cfg["study_settings"]["fe_check"]["stiffness"]
    stiffness |= {"model": "fillet_foundation", "crack_section_rule": "fe_energy"}
    (tmp_path / "config/config.yaml").write_text(yaml.safe_dump(cfg))
    result = run_snakemake(tmp_path, "-j2", "results/fe_check/stiffness.nc")
    assert result.returncode == 0, result.stderr[-3000:]
    built = xr.load_dataset(tmp_path / "results/fe_check/stiffness.nc", engine="netcdf4")
    assert built.attrs["crack_section_rule"] == "fe_energy"
    ours = api.Study.from_config(tmp_path / "config/config.yaml", "fe_check").stiffness()
    xr.testing.assert_equal(ours, built)
    stiffness["crack_section_rule"] = "compliance"
    (tmp_path / "config/config.yaml").write_text(yaml.safe_dump(cfg))
    strip = api.Study.from_config(tmp_path / "config/config.yaml", "fe_check").stiffness()
    k_fe, k_strip = built["mesh_stiffness"][-1], strip["mesh_stiffness"][-1]
    assert float(k_fe.min()) < 0.99 * float(k_strip.min())
    # The growth stage's pair stiffness reads the kept table (no second FE table)
    stiffness["crack_section_rule"] = "fe_energy"
    (tmp_path / "config/config.yaml").write_text(yaml.safe_dump(cfg))
    result = run_snakemake(tmp_path, "-j2", "results/fe_check/growth.nc")
    assert result.returncode == 0, result.stderr[-3000:]
    growth = xr.load_dataset(tmp_path / "results/fe_check/growth.nc", engine="netcdf4")
    hours = growth["cumulative_hours"].to_numpy()  # NaN below the initial crack
    grows = np.isfinite(hours)
    assert grows[-1] and hours[grows].max() > 0 and np.all(np.diff(hours[grows]) >= 0)
    log = (tmp_path / "results/fe_check/logs/growth.log").read_text()
    assert "done in" in log


def test_the_rule_without_its_finite_elements_is_refused_naming_the_key():
    study = api.Study.from_gearbox(
        "config/gearboxes/thesis.yaml",
        stiffness={"model": "fillet_foundation", "crack_section_rule": "fe_energy"},
    ).study
    assert checks._fe_energy_problems(study) == []
    (problem,) = checks._fe_energy_problems(study, find_spec=lambda name: None)
    assert problem.startswith("stiffness.crack_section_rule: fe_energy")
    assert "skfem, triangle" in problem and "gearcrack[verification]" in problem
    spall = api.Study.from_gearbox(  # the rules serve its healthy beams only
        "config/gearboxes/thesis.yaml",
        stiffness={"model": "fillet_foundation", "crack_section_rule": "fe_energy"},
        fault={"kind": "spall"},
    ).study
    assert checks._fe_energy_problems(spall, find_spec=lambda name: None) == []


def test_a_crack_beyond_the_rule_s_table_is_refused_before_any_job():
    """A crack inside the tooth but past the table's 1 % ligament: fe_energy refuses it.

    The thesis pinion's table ends at 7.03 mm, the crack leaves its flank past 7.04 mm (the
    compliance rule takes the 7.04 mm crack).
    """

    def study(rule):
        return api.Study.from_gearbox(
            "config/gearboxes/thesis.yaml",
            stiffness={"model": "fillet_foundation", "crack_section_rule": rule},
            crack={"sample_cracks_m": [[4.32e-3, 2.715e-3]]},
        )

    study("compliance")
    with pytest.raises(ConfigError) as refused:
        study("fe_energy")
    assert re.fullmatch(
        r"config: study_settings\.thesis\.crack\.sample_cracks_m\[0\]: a crack of 7\.04 mm "
        r"leaves less than 1 % of the tooth's width beyond its tip, past the fe_energy rule's "
        r"FE table \(7\.03 mm\)",
        str(refused.value),
    )
