"""Bad inputs: refused before any job runs, clearly, harmlessly.

One small study tree is built once (two coarse thesis studies up to their indicators); each bad
config.yaml, gearbox file, sweep setting or command-line override is then given to the
workflow's front office (:func:`gearcrack.study.front_office.check_workflow`, what the
Snakefile calls while it parses), which must refuse it with a message naming the key or file.
A case of each kind also goes to ``snakemake`` in that tree, which must exit non-zero while
parsing, without a Python traceback, and leave ``results/`` byte-identical (no job ran, no log
was written): dry runs (``-n``: the same parse-time checks) but for a few real runs.  Last,
stage scripts refuse a foreign, stale or corrupt input of a real run.
"""

import contextlib
import copy
import hashlib
import json
import os
import shutil
from pathlib import Path

import netCDF4
import pytest
import yaml

from gearcrack.study import config, front_office, guards

from .conftest import ROOT, gearbox_edit
from .regression import copy_working_tree, run_snakemake

pytestmark = pytest.mark.workflow

STUDY, OTHER = "quick", "other"
TARGETS = [f"results/{STUDY}/indicators.nc", f"results/{OTHER}/signals.nc"]
GEARBOX = "config/gearboxes/thesis.yaml"


def base_config() -> dict:
    """Two coarse thesis studies (7 and 5 crack levels), their other settings the thesis's."""
    cfg = config.load_yaml(ROOT / "config/config.yaml")
    study = cfg["study_settings"]["thesis"]
    study["crack"] |= {"q1_step_m": 1e-3, "q2_step_m": 1e-3, "extra_levels_percent": [0.5]}
    study["analysis"]["baseline_levels_percent"] = [0, 0.5]
    study["dynamics"]["levels_per_job"] = 4
    study["noise"] |= {"snr_db": [20], "realizations": 20, "false_alarm": 0.2}
    study["noise"]["example_levels_percent"] = [0, 40]
    study["validation"] = {"against_thesis": False}
    other = copy.deepcopy(study)
    other["crack"] |= {"q1_step_m": 2e-3, "q2_step_m": 2e-3}
    cfg["studies"] = [STUDY, OTHER]
    cfg["study_settings"] = {STUDY: study, OTHER: other}
    cfg["sweep_settings"] = {}
    return cfg


def results_digest(root: Path) -> dict[str, str]:
    """SHA-256 of every file (logs included) under results/, by path."""
    return {
        path.relative_to(root).as_posix(): hashlib.sha256(path.read_bytes()).hexdigest()
        for path in sorted((root / "results").rglob("*"))
        if path.is_file()
    }


@pytest.fixture(scope="module")
def tree(tmp_path_factory):
    root = tmp_path_factory.mktemp("bad_inputs")
    copy_working_tree(ROOT, root, skip=("tests/reference/", "results/"))
    write_config(root, base_config())
    built = run_snakemake(root, "-j2", *TARGETS)
    assert built.returncode == 0, built.stderr[-3000:]
    return root, results_digest(root)


def write_config(root: Path, cfg: dict) -> None:
    (root / "config/config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))


def setting(path: str, value):
    """An edit of config.yaml: ``study_settings.quick.PATH = value``."""

    def edit(cfg, root):
        node = cfg["study_settings"][STUDY]
        *parents, last = path.split(".")
        for key in parents:
            node = node.setdefault(key, {})
        node[last] = value

    return edit


def top(key: str, value):
    """An edit of config.yaml's top level."""

    def edit(cfg, root):
        cfg[key] = value

    return edit


def sweep(**settings):
    """A sweep ``bad`` of the quick study with these settings, listed in ``sweeps``."""

    def edit(cfg, root):
        cfg["sweeps"] = ["bad"]
        cfg["sweep_settings"] = {"bad": {"study": STUDY, **settings}}

    return edit


def gearbox(path: str, value):
    """The quick study's gearbox file with ``PATH = value`` (a copy, config/gearboxes/bad.yaml)."""
    return gearbox_edit(STUDY, GEARBOX, path, value)


def gearbox_file(make):
    """The quick study's gearbox is config/gearboxes/bad.yaml, made by ``make(path)``."""

    def edit(cfg, root):
        make(root / "config/gearboxes/bad.yaml")
        cfg["study_settings"][STUDY]["gearbox"] = "config/gearboxes/bad.yaml"

    return edit


def raw(append: str = "", replace: tuple[str, str] | None = None):
    """config.yaml as text: the written config with ``append`` added (or a replacement)."""

    def edit(cfg, root):
        text = yaml.safe_dump(cfg, sort_keys=False)
        if replace:
            assert replace[0] in text
            text = text.replace(*replace, 1)
        return text + append

    return edit


def replace_config_file(make):
    """config/config.yaml replaced by what ``make(path)`` creates there."""

    def edit(cfg, root):
        path = root / "config/config.yaml"
        path.unlink()
        make(path)

    return edit


def big_file(path: Path) -> None:
    path.write_text("description: x\n" + "# padding\n" * 500_000)


def tag_file(path: Path) -> None:
    path.write_text("gear_pair: !!python/object/apply:os.system ['touch pwned']\n")


def duplicate_key_file(path: Path) -> None:
    text = (ROOT / GEARBOX).read_text()
    path.write_text(text + "\nmesh:\n  damping_factor_s: 1.0e-6\n")


QUICK = f"config: study_settings.{STUDY}"
BAD_BOX = "config/gearboxes/bad.yaml"
# (id, edit, command-line arguments, what the message must contain)
CASES = [
    # Non-finite numbers in config.yaml (NaN passes every schema bound).
    (
        "nan_sample_rate",
        setting("record.sample_rate_hz", float("nan")),
        [],
        "study_settings.quick.record.sample_rate_hz: NaN",
    ),
    (
        "nan_rtol",
        setting("dynamics.rtol", float("nan")),
        [],
        "study_settings.quick.dynamics.rtol: NaN",
    ),
    (
        "inf_change_percent",
        setting("analysis.detection.change_percent", float("inf")),
        [],
        "study_settings.quick.analysis.detection.change_percent: inf is not allowed",
    ),
    (
        "inf_angle",
        setting("crack.angle_deg", float("-inf")),
        [],
        "study_settings.quick.crack.angle_deg: -inf is not allowed",
    ),
    (
        "inf_duration",
        setting("record.duration_s", float("inf")),
        [],
        "study_settings.quick.record.duration_s: inf is not allowed",
    ),
    (
        "nan_false_alarm",
        setting("noise.false_alarm", float("nan")),
        [],
        "study_settings.quick.noise.false_alarm: NaN",
    ),
    (
        "nan_in_list",
        setting("crack.extra_levels_percent", [0.5, float("nan")]),
        [],
        "study_settings.quick.crack.extra_levels_percent[1]: NaN",
    ),
    (
        "nan_snr",
        setting("noise.snr_db", [20, float("nan")]),
        [],
        "study_settings.quick.noise.snr_db[1]: NaN",
    ),
    (
        "nan_sweep_override",
        sweep(overrides={"record.duration_s": float("nan")}),
        [],
        "sweep_settings.bad.overrides.record.duration_s: NaN",
    ),
    (
        "inf_sweep_grid",
        sweep(grid={"gearbox.operation.input_speed_hz": [30, float("inf")]}),
        [],
        "sweep_settings.bad.grid.gearbox.operation.input_speed_hz[1]: inf is not allowed",
    ),
    # Sliding friction (dynamics.friction, the x bearings).
    (
        "friction_nan",
        setting("dynamics.friction.coefficient", float("nan")),
        [],
        "study_settings.quick.dynamics.friction.coefficient: NaN",
    ),
    (
        "friction_negative",
        setting("dynamics.friction.coefficient", -0.1),
        [],
        f"{QUICK}.dynamics.friction.coefficient: -0.1 is less than the minimum of 0",
    ),
    (
        "friction_one",
        setting("dynamics.friction.coefficient", 1),
        [],
        f"{QUICK}.dynamics.friction.coefficient: 1 is greater than or equal to the maximum",
    ),
    (
        "friction_signal",
        setting("analysis.signal_variable", "x1"),
        [],
        f"{QUICK}.analysis.signal_variable: 'x1' is not a variable the simulation writes",
    ),
    (
        "friction_x_bearing",
        gearbox("supports.input_bearing_stiffness_x_n_per_m", 0),
        [],
        f"{BAD_BOX}: supports.input_bearing_stiffness_x_n_per_m: 0 is less than or equal to",
    ),
    # Gearbox files.
    (
        "gearbox_nan_modulus",
        gearbox("material.youngs_modulus_pa", float("nan")),
        [],
        f"{BAD_BOX}: material.youngs_modulus_pa: NaN",
    ),
    (
        "gearbox_inf_speed",
        gearbox("operation.input_speed_hz", float("inf")),
        [],
        f"{BAD_BOX}: operation.input_speed_hz: inf is not allowed",
    ),
    (
        "gearbox_nan_damping",
        gearbox("supports.input_bearing_damping_n_s_per_m", float("nan")),
        [],
        f"{BAD_BOX}: supports.input_bearing_damping_n_s_per_m: NaN",
    ),
    (
        "gearbox_tag",
        gearbox_file(tag_file),
        [],
        f"{BAD_BOX}:1: the tag tag:yaml.org,2002:python/object/apply:os.system is not allowed",
    ),
    (
        "gearbox_directory",
        gearbox_file(lambda p: p.mkdir()),
        [],
        f"{BAD_BOX}: a directory, expected a YAML file",
    ),
    (
        "gearbox_dev_zero",
        gearbox_file(lambda p: p.symlink_to("/dev/zero")),
        [],
        f"{BAD_BOX}: not a regular file",
    ),
    ("gearbox_too_big", gearbox_file(big_file), [], f"{BAD_BOX}: larger than 4 MiB"),
    ("gearbox_duplicate_key", gearbox_file(duplicate_key_file), [], "key 'mesh' appears twice"),
    (
        "gearbox_missing",
        setting("gearbox", "config/gearboxes/none.yaml"),
        [],
        "config/gearboxes/none.yaml: file not found",
    ),
    (
        "gearbox_schema",
        gearbox("gear_pair.pinion_teeth", 3),
        [],
        f"{BAD_BOX}: gear_pair.pinion_teeth: 3 is less than the minimum of 5",
    ),
    # config.yaml itself: our reader, not Snakemake's.
    (
        "config_python_tag",
        raw("evil: !!python/object/apply:os.system ['touch pwned']\n"),
        [],
        "config/config.yaml:",
    ),
    (
        "config_yte",
        raw("__use_yte__: true\n"),
        [],
        "config/config.yaml: __use_yte__: YAML templates are not supported",
    ),
    ("config_duplicate_key", raw("sweeps: []\n"), [], "key 'sweeps' appears twice"),
    ("config_bad_yaml", raw("studies: [quick\n"), [], "config/config.yaml:"),
    (
        "config_directory",
        replace_config_file(lambda p: p.mkdir()),
        [],
        "config/config.yaml: a directory, expected a YAML file",
    ),
    (
        "config_dev_zero",
        replace_config_file(lambda p: p.symlink_to("/dev/zero")),
        [],
        "config/config.yaml: not a regular file",
    ),
    # Cross-field checks.
    (
        "signal_variable",
        setting("analysis.signal_variable", "y3"),
        [],
        f"{QUICK}.analysis.signal_variable: 'y3' is not a variable the simulation writes",
    ),
    (
        "also_analyse",
        setting("also_analyse", ["y9_acceleration"]),
        [],
        f"{QUICK}.also_analyse: 'y9_acceleration' is not a variable",
    ),
    (
        "baseline_level",
        setting("analysis.baseline_levels_percent", [0, 0.25]),
        [],
        f"{QUICK}.analysis.baseline_levels_percent[1]: 0.25 % is not a crack level of the study",
    ),
    (
        "q1_step",
        setting("crack.q1_step_m", 5e-3),
        [],
        f"{QUICK}.crack.q1_step_m: 0.005 m is not smaller than q1_max",
    ),
    (
        "companion",
        setting("validation.companion", "nobody"),
        [],
        f"{QUICK}.validation.companion: 'nobody' is not defined in study_settings",
    ),
    (
        "stiffness_companion",
        setting("validation.stiffness_companion", "nobody"),
        [],
        f"{QUICK}.validation.stiffness_companion: 'nobody' is not defined",
    ),
    (
        "figure_snr",
        setting("noise.figure_snr_db", 15),
        [],
        f"{QUICK}.noise.figure_snr_db: 15 dB is not one of noise.snr_db (20)",
    ),
    (
        "example_level_far",
        setting("noise.example_levels_percent", [0, 99]),
        [],
        f"{QUICK}.noise.example_levels_percent[1]: 99 % is farther than one level spacing",
    ),
    (
        "example_level_twice",
        setting("noise.example_levels_percent", [38, 39]),
        [],
        f"{QUICK}.noise.example_levels_percent[1]: 39 % falls on the same crack level",
    ),
    (
        "sweep_signal_variable",
        sweep(grid={"crack.angle_deg": [40, 45]}, overrides={"analysis.signal_variable": "y3"}),
        [],
        "): settings.analysis.signal_variable: 'y3' is not a variable the simulation writes",
    ),
    # Memory and output size.
    (
        "duration_bomb",
        setting("record.duration_s", 1_000_000),
        [],
        f"{QUICK}: a simulate job would need about",
    ),
    (
        "stiffness_bomb",
        setting("stiffness.samples_per_mesh", 100_000_000),
        [],
        f"{QUICK}: a stiffness job would need about",
    ),
    (
        "noise_bomb",
        setting("noise.realizations", 10_000_000),
        [],
        f"{QUICK}: a noise job would need about",
    ),
    (
        "memory_limit",
        top("limits", {"job_memory_gb": 0.01}),
        [],
        "above the limit of 0.00931 GiB (limits.job_memory_fraction / limits.job_memory_gb)",
    ),
    (
        "output_limit",
        top("limits", {"output_gb": 1e-4}),
        [],
        "config: the outputs would take about",
    ),
    (
        "limits_schema",
        top("limits", {"job_memory": 1}),
        [],
        "config: limits: Additional properties are not allowed ('job_memory' was unexpected)",
    ),
    # Command-line overrides and other names.
    (
        "cli_unknown_study",
        None,
        ["--config", "studies=[nope]"],
        "config: studies: 'nope' is not defined in study_settings",
    ),
    (
        "cli_unknown_sweep",
        None,
        ["--config", "sweeps=[nope]"],
        "config: sweeps: 'nope' is not defined in sweep_settings",
    ),
    (
        "sweep_unknown_key",
        sweep(grid={"record.nothing": [1, 2]}),
        [],
        "record.nothing: 'nothing' is not a key of record",
    ),
    (
        "nyquist",
        setting("record.sample_rate_hz", 1000),
        [],
        f"{QUICK}.record.sample_rate_hz: 1000 Hz does not resolve the mesh frequency",
    ),
]
# Through the command line as well: a case of each kind (YAML, schema, physical, cross-field,
# memory, gearbox file, --config), real runs among them (not dry: nothing is deleted or run
# either).  Every case runs in this process through the front office the Snakefile calls.
COMMAND_LINE = {
    "nan_sample_rate",
    "friction_signal",
    "gearbox_tag",
    "gearbox_dev_zero",
    "config_python_tag",
    "config_directory",
    "signal_variable",
    "duration_bomb",
    "cli_unknown_study",
    "sweep_unknown_key",
    "nyquist",
}
REAL = {"nan_sample_rate", "signal_variable", "duration_bomb", "config_python_tag"}


def apply_edit(root: Path, edit) -> None:
    """Write the case's config.yaml (and gearbox file) into the tree."""
    cfg = base_config()
    text = edit(cfg, root) if edit else None
    if isinstance(text, str):
        (root / "config/config.yaml").write_text(text)
    elif (root / "config/config.yaml").is_file() and not (root / "config/config.yaml").is_symlink():
        write_config(root, cfg)


def overrides(args: list[str]) -> dict:
    """``--config KEY=VALUE ...`` as Snakemake reads them (values as YAML)."""
    values = args[args.index("--config") + 1 :] if "--config" in args else []
    return {k: yaml.safe_load(v) for k, v in (item.split("=", 1) for item in values)}


def front_office_message(root: Path, args: list[str]) -> str:
    """The ConfigError of the workflow's parse-time checks, run in this process ('' if none)."""
    with contextlib.chdir(root):
        try:
            merged = guards.workflow_config("config/config.yaml", [], overrides(args))
            front_office.check_workflow(merged, ".")
        except guards.ConfigError as error:
            return str(error)
    return ""


@pytest.mark.parametrize(
    ("edit", "args", "expected"),
    [pytest.param(edit, args, expected, id=name) for name, edit, args, expected in CASES],
)
def test_bad_input_is_refused_by_the_front_office(tree, edit, args, expected):
    root, digest = tree
    saved = (root / "config/config.yaml").read_text()
    try:
        apply_edit(root, edit)
        message = front_office_message(root, args)
    finally:
        restore(root, saved)
    assert expected in message, message[-2000:]
    assert not (root / "pwned").exists()
    assert results_digest(root) == digest


@pytest.mark.parametrize(
    ("edit", "args", "expected"),
    [
        pytest.param(edit, args, expected, id=name)
        for name, edit, args, expected in CASES
        if name in COMMAND_LINE
    ],
)
def test_bad_input_is_refused_before_any_job(tree, request, edit, args, expected):
    root, digest = tree
    saved = (root / "config/config.yaml").read_text()
    try:
        apply_edit(root, edit)
        dry = [] if request.node.callspec.id in REAL else ["-n"]
        result = run_snakemake(root, "-j2", *dry, *args)
    finally:
        restore(root, saved)
    output = result.stdout + result.stderr
    assert result.returncode != 0, output[-2000:]
    assert "Traceback" not in output, output[-3000:]
    assert expected in output, output[-2000:]
    assert "Building DAG of jobs" not in output  # refused while parsing
    assert not (root / "pwned").exists()
    assert results_digest(root) == digest


def restore(root: Path, saved: str) -> None:
    """The tree's config.yaml and gearbox files as built."""
    path = root / "config/config.yaml"
    if path.is_dir() and not path.is_symlink():
        path.rmdir()
    else:
        path.unlink(missing_ok=True)
    path.write_text(saved)
    bad = root / "config/gearboxes/bad.yaml"
    if bad.is_dir() and not bad.is_symlink():
        bad.rmdir()
    else:
        bad.unlink(missing_ok=True)


def test_suite_covers_forty_inputs():
    assert len(CASES) >= 40
    assert COMMAND_LINE <= {name for name, *_ in CASES} and REAL <= COMMAND_LINE


def test_configfile_with_a_tag_is_refused_by_snakemake_first(tree, tmp_path):
    """A --configfile is read by Snakemake's own loader before the Snakefile runs."""
    root, digest = tree
    extra = tmp_path / "extra.yaml"
    extra.write_text("evil: !!python/object/apply:os.system ['touch pwned']\n")
    result = run_snakemake(root, "-n", "--configfile", str(extra))
    output = result.stdout + result.stderr
    assert result.returncode != 0
    assert "Traceback" not in output
    assert "is not valid JSON or YAML" in output, output[-2000:]
    assert not (root / "pwned").exists()
    assert results_digest(root) == digest


def test_configfile_values_are_guarded_too(tree, tmp_path):
    root, digest = tree
    extra = tmp_path / "extra.yaml"
    extra.write_text(f"study_settings:\n  {STUDY}:\n    record:\n      duration_s: .nan\n")
    result = run_snakemake(root, "-n", "--configfile", str(extra))
    output = result.stdout + result.stderr
    assert result.returncode != 0
    assert f"{extra}: study_settings.{STUDY}.record.duration_s: NaN" in output, output[-2000:]
    assert results_digest(root) == digest


def test_shipped_and_built_settings_pass(tree):
    root, _ = tree
    result = run_snakemake(root, "-n", *TARGETS)
    assert result.returncode == 0, result.stderr[-2000:]
    assert "Nothing to be done" in result.stdout + result.stderr


# --- Inputs of a real run: foreign, stale and corrupt files ------------------------------------


@pytest.fixture
def run_tree(tree, tmp_path):
    """A copy of the built tree (with its Snakemake metadata) to break files in."""
    root, _ = tree
    copy = tmp_path / "run"
    shutil.copytree(root, copy, symlinks=True)
    return copy


def refused(result, message: str) -> None:
    output = result.stdout + result.stderr
    assert result.returncode != 0
    assert f"Input error: {message}" in output, output[-3000:]
    assert "Traceback" not in output


def test_foreign_signals_are_refused(run_tree):
    """The issue's reproduction: another study's signals copied in and touched."""
    signals = run_tree / f"results/{STUDY}/signals.nc"
    shutil.copy(run_tree / f"results/{OTHER}/signals.nc", signals)
    os.utime(signals)
    result = run_snakemake(run_tree, "-j2", *TARGETS)
    refused(
        result,
        f"results/{STUDY}/signals.nc: made by study {OTHER}, not {STUDY} (copied from another "
        "study?); delete it (or run `snakemake -j2 --forcerun gather_signals`) to rebuild it",
    )
    assert not (run_tree / f"results/{STUDY}/indicators.nc").exists()
    # The advice works.
    (run_tree / f"results/{STUDY}/signals.nc").unlink()
    assert run_snakemake(run_tree, "-j2", *TARGETS).returncode == 0


def test_stale_signals_are_refused(run_tree):
    """A signals.nc of other settings (e.g. restored from a backup) and touched."""
    signals = run_tree / f"results/{STUDY}/signals.nc"
    with netCDF4.Dataset(signals, "a") as data:
        hashes = json.loads(data.settings_sha256)
        hashes["record"] = "0" * 64
        data.settings_sha256 = json.dumps(hashes, sort_keys=True)
    result = run_snakemake(run_tree, "-j2", *TARGETS)
    refused(
        result, f"results/{STUDY}/signals.nc: made with other record settings than study {STUDY}'s"
    )


def test_corrupt_stiffness_says_how_to_rebuild(run_tree):
    """A truncated stiffness.nc (no inputs: Snakemake never rebuilds it by itself)."""
    stiffness = run_tree / f"results/{STUDY}/stiffness.nc"
    stiffness.write_bytes(stiffness.read_bytes()[:5000])
    for chunk in (run_tree / f"results/{STUDY}/signals").glob("*.nc"):
        chunk.unlink()  # the simulation reruns (as after an edit of the dynamics settings)
    result = run_snakemake(run_tree, "-j2", *TARGETS)
    refused(result, f"results/{STUDY}/stiffness.nc: corrupt (")
    assert "delete it (or run `snakemake -j2 --forcerun stiffness`) to rebuild it" in (
        result.stdout + result.stderr
    )
    # The advice works.
    stiffness.unlink()
    assert run_snakemake(run_tree, "-j2", *TARGETS).returncode == 0


def test_yaml_12_numbers_in_config_yaml_are_numbers(tree):
    """1e4 is a number in config.yaml too (Snakemake's YAML 1.1 loader read a string)."""
    root, digest = tree
    saved = (root / "config/config.yaml").read_text()
    assert "sample_rate_hz: 10000\n" in saved
    try:
        (root / "config/config.yaml").write_text(
            saved.replace("sample_rate_hz: 10000\n", "sample_rate_hz: 1e4\n")
        )
        result = run_snakemake(root, "-n", *TARGETS)
    finally:
        restore(root, saved)
    assert result.returncode == 0, result.stderr[-2000:]
    assert results_digest(root) == digest
