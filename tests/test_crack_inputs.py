"""Bad crack-growth inputs through the command line: refused before any job runs, naming the key.

As :mod:`tests.test_bad_inputs`, for the settings of issue 24: Paris constants that are not
positive or not finite, a growth load of zero, a rim thinner than the study's crack can reach or
thicker than the gear.  Each case is a dry run of the study's ``growth.nc`` in one copied tree
(no results are built): it must exit non-zero while parsing, without a Python traceback, with a
message that names the key, and write nothing under ``results/``.
"""

import copy

import pytest
import yaml

from gearcrack.study import config

from .conftest import ROOT, gearbox_edit
from .regression import copy_working_tree, run_snakemake

pytestmark = pytest.mark.workflow

STUDY = "quick"
GEARBOX = "config/gearboxes/thesis.yaml"
TARGET = f"results/{STUDY}/growth.nc"


def base_config() -> dict:
    """One coarse fillet_foundation study of the thesis gearbox (7 crack levels)."""
    cfg = config.load_yaml(ROOT / "config/config.yaml")
    study = copy.deepcopy(cfg["study_settings"]["thesis_fillet_foundation"])
    study["crack"] |= {"q1_step_m": 1e-3, "q2_step_m": 1e-3, "extra_levels_percent": [0.5]}
    study["crack"]["sample_cracks_m"] = []
    study["analysis"]["baseline_levels_percent"] = [0, 0.5]
    study["noise"] |= {"snr_db": [20], "realizations": 20, "false_alarm": 0.2}
    study["noise"]["example_levels_percent"] = [0, 40]
    study["validation"] = {"against_thesis": False}
    cfg["studies"] = [STUDY]
    cfg["study_settings"] = {STUDY: study}
    cfg["sweep_settings"] = {}
    return cfg


def growth(key: str, value):
    def edit(cfg):
        cfg["study_settings"][STUDY].setdefault("growth", {})[key] = value

    return edit


def gearbox(path: str, value):
    return gearbox_edit(STUDY, GEARBOX, path, value)


PARIS_C = "material.paris_coefficient_m_per_cycle_mpa_sqrt_m"
CASES = [
    ("paris_c_zero", gearbox(PARIS_C, 0.0), PARIS_C),
    ("paris_c_negative", gearbox(PARIS_C, -1.0e-10), PARIS_C),
    ("paris_c_nan", gearbox(PARIS_C, float("nan")), PARIS_C),
    ("paris_m_zero", gearbox("material.paris_exponent", 0), "material.paris_exponent"),
    ("paris_m_inf", gearbox("material.paris_exponent", float("inf")), "material.paris_exponent"),
    ("load_zero", growth("load_factor", 0), "growth.load_factor"),
    ("load_negative", growth("load_factor", -1.0), "growth.load_factor"),
    ("rim_thinner_than_crack", gearbox("gear_pair.backup_ratio", 0.3), "gear_pair.backup_ratio"),
    ("rim_beyond_the_gear", gearbox("gear_pair.backup_ratio", 10.0), "gear_pair.backup_ratio"),
]


@pytest.fixture(scope="module")
def tree(tmp_path_factory):
    root = tmp_path_factory.mktemp("crack_inputs")
    copy_working_tree(ROOT, root, skip=("tests/reference/", "results/"))
    return root


@pytest.mark.parametrize(("edit", "expected"), [pytest.param(e, x, id=n) for n, e, x in CASES])
def test_bad_crack_input_is_refused_before_any_job(tree, edit, expected):
    cfg = base_config()
    try:
        edit(cfg) if edit.__code__.co_argcount == 1 else edit(cfg, tree)
        (tree / "config/config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
        result = run_snakemake(tree, "-j2", "-n", TARGET)
    finally:
        (tree / "config/gearboxes/bad.yaml").unlink(missing_ok=True)
    output = result.stdout + result.stderr
    assert result.returncode != 0, output[-2000:]
    assert "Traceback" not in output, output[-3000:]
    assert expected in output, output[-2000:]
    assert "Building DAG of jobs" not in output  # refused while parsing
    assert not (tree / "results").exists()


def test_good_crack_inputs_pass(tree):
    """The same study with a thick rim and positive constants: the dry run plans the growth."""
    cfg = base_config()
    gearbox("gear_pair.backup_ratio", 1.5)(cfg, tree)
    (tree / "config/config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    result = run_snakemake(tree, "-j2", "-n", TARGET)
    (tree / "config/gearboxes/bad.yaml").unlink(missing_ok=True)
    assert result.returncode == 0, (result.stdout + result.stderr)[-2000:]
    assert "growth" in result.stdout and "sif" in result.stdout  # the job table
