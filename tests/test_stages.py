"""The stage graph (gearcrack.study.stages): stated once, and what follows from it."""

import dataclasses
import math

import pytest

from gearcrack.dynamics.variables import signal_variables
from gearcrack.study import code, resources, stages
from gearcrack.study.resources import MEMORY_MARGIN, StudySize

from .conftest import ROOT
from .regression import copy_working_tree, run_snakemake

SIZE = StudySize(
    levels=72,
    levels_per_job=36,
    record_samples=1000,
    samples_per_revolution=10_000 / 30,
    steps_per_sample=64,
    angle_samples=3800,
    sample_cracks=4,
    snrs=4,
    realizations=100,
    also_analyse=0,
    signal_variables=len(signal_variables(friction=False)),
)


def test_a_stage_depends_on_its_own_sections_and_every_upstream_one():
    assert stages.sections("stiffness") == ("gearbox", "crack", "fault", "stiffness")
    assert stages.sections("gather_signals") == (
        "gearbox",
        "crack",
        "fault",
        "stiffness",
        "fourier",
        "dynamics",
        "record",
    )
    assert stages.sections("noise") == (*stages.sections("gather_signals"), "analysis", "noise")
    assert "noise" not in stages.sections("validation")
    assert stages.upstream("indicators") == ("stiffness", "simulate", "gather_signals")


@pytest.mark.parametrize(
    ("path", "rule"),
    [
        ("results/thesis/stiffness.nc", "stiffness"),
        ("results/thesis/signals/c000000-c026000.nc", "simulate"),
        ("results/thesis/signals.nc", "gather_signals"),
        ("results/thesis/fourier.nc", "gather_signals"),
        ("/abs/results/thesis/indicators_thesis_variant.nc", "indicators"),
        ("results/thesis/by_signal/y1_acceleration/indicators.nc", "indicators_by_signal"),
        ("results/thesis/noise.nc", "noise"),
        ("results/sweeps/speed/points/p0123456789ab/signals.nc", "sweep_point"),
        ("results/sweeps/speed/summary.nc", "sweep_summary"),
        ("elsewhere/notes.txt", ""),
    ],
)
def test_the_producer_of_a_path(path, rule):
    assert stages.producer(path) == rule


def test_a_studys_targets_follow_the_table():
    targets = stages.study_targets("s", ["fig_3_2"], ["y1_acceleration"], validated=False)
    assert "results/s/figures/fig_3_2.png" in targets
    assert "results/s/by_signal/y1_acceleration/detection.md" in targets
    assert not any("validation" in t or "/signals/" in t for t in targets)  # chunks: intermediate
    validated = stages.study_targets("s", [], [], validated=True)
    assert {"results/s/validation.csv", "results/s/validation.md"} <= set(validated)


def test_memory_models_keep_the_measured_lines():
    assert stages.mem_mb("report", None, 114) == math.ceil(MEMORY_MARGIN * (305 + 2.85 * 114))
    assert stages.mem_mb("gather_signals", SIZE, 20) == math.ceil(MEMORY_MARGIN * (120 + 27))
    steps = SIZE.samples_per_revolution * SIZE.steps_per_sample
    simulate = 111 + 3.5e-3 * steps + 2.9e-4 * 36 * 1000
    assert stages.peak_mb("simulate", SIZE, 0.0) == pytest.approx(simulate)
    noise_nc = 8.0 * 4 * 100 * 5 * 15 * 72 / 1e6  # 5 noisy signals x 15 indicators
    assert stages.peak_mb("noise", SIZE, 10.0) == pytest.approx(133 + 30 + 3 * noise_nc)


def test_the_rules_are_checked_against_the_table():
    rules = {stage.rule: list(stage.paths().values()) for stage in stages.STAGES}
    assert stages.rule_problems(rules) == []
    missing = dict(rules)
    del missing["noise"]
    assert stages.rule_problems(missing) == ["stage 'noise' of gearcrack.study.stages has no rule"]
    moved = {**rules, "report": ["results/{study}/report.html"]}
    (problem,) = stages.rule_problems(moved)
    assert problem.startswith("rule 'report': outputs ['results/{study}/report.html'], but")


def test_the_code_of_a_stage_is_its_scripts_import_closure():
    closure = code.code_closure([ROOT / "workflow/scripts/noise.py"], ROOT / "src")
    names = {p.removeprefix(str(ROOT / "src") + "/") for p in closure}
    assert "gearcrack/signals/noise_study.py" in names  # imported by the script
    assert "gearcrack/signals/campaign.py" in names  # imported by noise_study
    assert "gearcrack/signals/__init__.py" in names  # its package runs first
    assert "gearcrack/mechanics/fe.py" not in names


@pytest.mark.workflow
def test_a_stage_row_without_its_rule_stops_the_workflow(tmp_path):
    copy_working_tree(ROOT, tmp_path, skip=("tests/reference/",))
    table = tmp_path / "src/gearcrack/study/stages.py"
    text = table.read_text()
    row = '    Stage("orphan", {"x": "orphan.nc"}),\n)\n\nBY_RULE'
    table.write_text(text.replace(")\n\nBY_RULE", row, 1))
    env = {"PYTHONPATH": str(tmp_path / "src")}
    result = run_snakemake(tmp_path, "-n", env=env)
    assert result.returncode != 0
    assert "stage 'orphan' of gearcrack.study.stages has no rule" in result.stderr
    assert "Traceback" not in result.stderr


def test_a_stiffness_job_with_the_fe_table_asks_for_its_memory(thesis_study):
    """The fe_energy rule's FE table (338 MB measured) is in the stiffness and sweep jobs' peak."""
    fe = dataclasses.replace(SIZE, fe_table=True)
    for rule in ("stiffness", "sweep_point"):
        assert stages.peak_mb(rule, fe, 0.0) >= 338 > stages.peak_mb(rule, SIZE, 0.0)
    assert not resources.study_size(thesis_study).fe_table
