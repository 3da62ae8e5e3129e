"""Bad fault settings: refused before any job runs, naming the key.

As tests/test_bad_inputs.py: one coarse thesis study with a fault kind is given a bad
``fault.<kind>`` setting, which the front office
(:func:`gearcrack.study.front_office.check_workflow`) must refuse with a message naming the key
and the reason; for a case of each check ``snakemake -n`` in a small study tree must exit
non-zero while parsing, without a Python traceback, and write no results.
"""

import copy

import pytest
import yaml

from gearcrack.study import checks, config, front_office, guards

from .conftest import ROOT
from .regression import copy_working_tree, run_snakemake

pytestmark = pytest.mark.workflow

STUDY = "faulty"


def base_config() -> dict:
    """One coarse thesis study with a spall (fillet_foundation), its other settings the thesis's."""
    cfg = config.load_yaml(ROOT / "config/config.yaml")
    study = copy.deepcopy(cfg["study_settings"]["thesis"])
    study["stiffness"]["model"] = "fillet_foundation"
    study["fault"] = {"kind": "spall", "spall": {"levels_percent": [0.5, 20, 40, 60, 80, 100]}}
    study["analysis"]["baseline_levels_percent"] = [0, 0.5]
    study["validation"] = {"against_thesis": False}
    cfg["studies"] = [STUDY]
    cfg["study_settings"] = {STUDY: study}
    cfg["sweep_settings"] = {}
    return cfg


@pytest.fixture(scope="module")
def tree(tmp_path_factory):
    root = tmp_path_factory.mktemp("fault_inputs")
    copy_working_tree(ROOT, root, skip=("tests/reference/", "results/"))
    return root


def fault(kind: str, **values):
    """``fault: {kind: KIND, KIND: values}`` of the study (the other settings the base's)."""

    def edit(study):
        study["fault"] = {
            "kind": kind,
            kind: {"levels_percent": [0.5, 20, 40, 60, 80, 100], **values},
        }

    return edit


CASES = [
    (
        "spall_leaves_the_active_flank",
        fault("spall", start_m=4.0e-3, length_m=3.0e-3),
        "fault.spall.length_m: the spall (start_m + length_m = 7 mm) leaves the active flank",
    ),
    (
        "spall_wider_than_the_face",
        fault("spall", width_m=0.02),
        "fault.spall.width_m: 20 mm is wider than the face (16 mm)",
    ),
    (
        "pits_deeper_than_the_case",
        fault("pitting", depth_m=8.0e-4, case_depth_m=5.0e-4),
        "fault.pitting.depth_m: pits 0.8 mm deep are deeper than the case",
    ),
    (
        "pits_that_do_not_fit",
        fault("pitting", count=40, radius_m=1.0e-3),
        "fault.pitting.count: 40 pits of radius 1 mm",
    ),
    (
        "chip_wider_than_the_tooth",
        fault("chipping", length_m=0.02),
        "fault.chipping.length_m: a chip 20 mm across is larger than the tooth's face",
    ),
    (
        "chip_below_the_active_flank",
        fault("chipping", height_m=6.0e-3),
        "fault.chipping.height_m: a chip 6 mm down the profile reaches below the active flank",
    ),
    (
        "breakage_contact_ratio_below_one",
        fault("breakage", tip_loss_m=3.0e-3),
        "fault.breakage.tip_loss_m: 3 mm leaves the broken tooth a contact ratio of 0.927, below 1",
    ),
    (
        "whole_tooth_missing",
        fault("breakage", tip_loss_m=7.0e-3),
        "fault.breakage.tip_loss_m: 7 mm leaves the broken tooth a contact ratio of 0.000",
    ),
    (
        "unknown_kind",
        lambda study: study.update(fault={"kind": "wear"}),
        "fault.kind: 'wear' is not one of",
    ),
    (
        "level_above_100",
        fault("chipping", levels_percent=[50, 120]),
        "fault.chipping.levels_percent.1: 120 is greater than the maximum of 100",
    ),
]


# Through snakemake as well: a case of each check (the schema, a kind's geometry, the grid).
COMMAND_LINE = {"unknown_kind", "spall_leaves_the_active_flank", "level_above_100"}


def case_config(edit) -> dict:
    cfg = base_config()
    edit(cfg["study_settings"][STUDY])
    return cfg


@pytest.mark.parametrize(
    ("edit", "expected"), [pytest.param(e, x, id=name) for name, e, x in CASES]
)
def test_bad_fault_is_refused_by_the_front_office(edit, expected):
    with pytest.raises(guards.ConfigError) as error:
        front_office.check_workflow(case_config(edit), ROOT)
    assert f"config: study_settings.{STUDY}" in str(error.value)
    assert expected in str(error.value)


@pytest.mark.parametrize(
    ("edit", "expected"),
    [pytest.param(e, x, id=name) for name, e, x in CASES if name in COMMAND_LINE],
)
def test_bad_fault_is_refused_before_any_job(tree, edit, expected):
    (tree / "config/config.yaml").write_text(yaml.safe_dump(case_config(edit), sort_keys=False))
    result = run_snakemake(tree, "-n", "-j2")
    output = result.stdout + result.stderr
    assert result.returncode != 0, output[-2000:]
    assert "Traceback" not in output, output[-3000:]
    assert f"config: study_settings.{STUDY}" in output, output[-2000:]
    assert expected in output, output[-2000:]
    assert "Building DAG of jobs" not in output
    assert not (tree / "results").exists()


def test_good_fault_study_parses(tree):
    (tree / "config/config.yaml").write_text(yaml.safe_dump(base_config(), sort_keys=False))
    result = run_snakemake(tree, "-n", "-j2")
    assert result.returncode == 0, (result.stdout + result.stderr)[-2000:]
    assert not (tree / "results").exists()


# --- config/faults.yaml: the classifier's tooth energy profile --------------------------------
def identification(**changes) -> dict:
    """config/faults.yaml's identification section with ``changes``, schema defaults filled."""
    faults = config.load_yaml(ROOT / "config/faults.yaml")
    faults["identification"].update(changes)
    problems = config.schema_errors(faults, "faults", "config/faults.yaml")
    return {"identification": faults["identification"], "problems": problems}


@pytest.mark.parametrize(
    ("changes", "expected"),
    [
        ({"profile_teeth": 0}, "identification.profile_teeth: 0 is less than the minimum of 1"),
        ({"profile_teeth": float("nan")}, "identification.profile_teeth: nan is not of type"),
        ({"profile_bins_per_tooth": 2.5}, "profile_bins_per_tooth: 2.5 is not of type 'integer'"),
    ],
)
def test_profile_settings_of_the_wrong_type_or_range_are_refused_by_the_schema(changes, expected):
    problems = identification(**changes)["problems"]
    assert any(expected in p for p in problems), problems


def test_a_profile_the_sweeps_pinion_cannot_hold_is_refused():
    study = config.load_study(ROOT / "config/config.yaml", "fault_base", root=ROOT)
    ok = identification(profile_teeth=19, profile_bins_per_tooth=17)  # 323 <= 334 samples
    assert not ok["problems"] and not checks.tooth_profile_problems(ok["identification"], study)
    too_wide = checks.tooth_profile_problems(
        identification(profile_teeth=20)["identification"], study
    )
    assert too_wide == [
        "config/faults.yaml: identification.profile_teeth: 20 is more than the 19 teeth of the "
        "pinion of study 'fault_base'"
    ]
    too_fine = checks.tooth_profile_problems(
        identification(profile_bins_per_tooth=18)["identification"], study
    )
    assert too_fine == [
        "config/faults.yaml: identification.profile_bins_per_tooth: 19 teeth x 18 bins is more "
        "than the 334 samples per revolution of study 'fault_base's record (at most 17 bins per "
        "tooth)"
    ]


@pytest.mark.parametrize(
    ("value", "expected"),
    [
        ("20", "identification.profile_teeth: 20 is more than the 19 teeth"),
        (".nan", "identification.profile_teeth: NaN is not a number a setting can take"),
    ],
)
def test_a_bad_profile_is_refused_before_any_job(tree, value, expected):
    (tree / "config/config.yaml").write_text((ROOT / "config/config.yaml").read_text())
    original = (ROOT / "config/faults.yaml").read_text()
    edited = original.replace("  trees: 200", f"  profile_teeth: {value}\n  trees: 200", 1)
    assert edited != original
    (tree / "config/faults.yaml").write_text(edited)
    try:
        result = run_snakemake(tree, "-n", "-j2", "fault_identification")
    finally:
        (tree / "config/faults.yaml").write_text(original)
    output = result.stdout + result.stderr
    assert result.returncode != 0, output[-2000:]
    assert "Traceback" not in output, output[-3000:]
    assert expected in output, output[-2000:]
    assert "Building DAG of jobs" not in output
    assert not (tree / "results").exists()
