"""Regenerate the default study from scratch and compare it with tests/reference/.

Also the workflow's incremental behaviour (a second run does nothing; touching one figure's
code reruns that figure alone; a dynamics edit reruns the dynamics and what follows, not the
stiffness), determinism, and that the comparison does fail on a perturbed parameter.  The
study is regenerated in a temporary copy of the working tree, so it runs from scratch
wherever the tests run.  When a change is meant to alter results, `make references`.
"""

import copy
import csv
import re
import shutil
import subprocess
from pathlib import Path

import pytest
import xarray as xr
import yaml

from gearcrack.study import config

from .conftest import ROOT
from .regression import (
    REFERENCE,
    STUDY,
    compare_data,
    compare_figures,
    copy_working_tree,
    extract,
    run_snakemake,
)

pytestmark = [pytest.mark.slow, pytest.mark.workflow]
OUTPUT = ROOT / "tests" / "_output"
# UDUNITS products of the SI symbols the results use, e.g. "N m-1", "rad s-2", "1", "percent".
UDUNITS = re.compile(
    r"1|percent|(?:(?:m|s|N|rad|Hz|kg)(?:-?[0-9])?)(?: (?:m|s|N|rad|Hz|kg)(?:-?[0-9])?)*"
)


def _planned_jobs(result: subprocess.CompletedProcess) -> dict[str, int]:
    """Job counts per rule from a dry run's job-stats table."""
    counts = {}
    for line in result.stdout.splitlines():
        match = re.fullmatch(r"(\w+)\s+(\d+)", line.strip())
        if match and match.group(1) not in ("total", "job"):
            counts[match.group(1)] = int(match.group(2))
    return counts


@pytest.fixture(scope="module")
def workdir(tmp_path_factory) -> Path:
    """A copy of the working tree with the default study regenerated from scratch."""
    copy_root = tmp_path_factory.mktemp("study")
    copy_working_tree(ROOT, copy_root, skip=("tests/reference/",))
    result = run_snakemake(copy_root, "-j2")
    assert result.returncode == 0, result.stderr[-4000:]
    return copy_root


def test_data_matches_reference(workdir):
    reference = xr.load_dataset(REFERENCE / f"{STUDY}_extract.nc", engine="netcdf4")
    problems = compare_data(extract(workdir / "results", STUDY), reference)
    assert not problems, "\n".join(problems)


def test_figures_match_reference(workdir):
    problems = compare_figures(
        workdir / "results" / STUDY / "figures", REFERENCE, OUTPUT / "figures"
    )
    assert not problems, "\n".join(problems)


def test_every_figure_of_the_study_has_a_reference(workdir):
    made = {p.name for p in (workdir / "results" / STUDY / "figures").glob("fig_*.png")}
    assert made == {p.name for p in REFERENCE.glob("fig_*.png")}


def test_validation_table_is_complete(workdir):
    with open(workdir / "results" / STUDY / "validation.csv", newline="") as handle:
        rows = list(csv.reader(handle))
    assert rows[0][:7] == ["quantity", "thesis", "ours", "unit", "tolerance", "status", "note"]
    assert len(rows) > 25
    assert all(row[5] in ("pass", "fail") for row in rows[1:])


def test_second_run_does_nothing(workdir):
    result = run_snakemake(workdir, "-n")
    assert result.returncode == 0
    assert "Nothing to be done" in result.stdout + result.stderr


def test_editing_one_figure_reruns_that_figure_alone(workdir):
    # An edit, not a touch: Snakemake 9 compares checksums of small inputs.
    with open(workdir / "src/gearcrack/plotting/fig_3_2.py", "a") as code:
        code.write("# edited\n")
    result = run_snakemake(workdir, "-n")
    # The figure of each study; the study reports link it, so they stay as they are.
    assert _planned_jobs(result) == {"figure": 3, "all": 1}
    figures = set(re.findall(r"Figure (fig_\w+) of study (\w+)", result.stdout))
    assert figures == {
        ("fig_3_2", STUDY),
        ("fig_3_2", "thesis_ode15s"),
        ("fig_3_2", "thesis_fillet_foundation"),
    }
    assert run_snakemake(workdir, "-j2").returncode == 0


@pytest.mark.parametrize(
    ("module", "importers", "reports"),
    [
        # A figure's own module: no other figure imports it (tests/test_code_shape.py).
        ("fig_5_1", {"fig_5_1"}, False),
        # The chapter-5 panel helpers: imported by these figures of chapter 5, by no other, and
        # by the report, whose reading of Figure 5.2 computes with fig_5_2.
        ("_chapter5", {f"fig_5_{i}" for i in (1, 2, 3, 4, 5, 6, 7, 8, 10)}, True),
        # The fillet-tooth drawing: Figure 3.7 alone.
        ("_fillet_tooth", {"fig_3_7"}, False),
    ],
)
def test_editing_shared_figure_code_reruns_its_importers_alone(workdir, module, importers, reports):
    path = workdir / f"src/gearcrack/plotting/{module}.py"
    original = path.read_text()
    path.write_text(original + "# edited\n")
    try:
        result = run_snakemake(workdir, "-n")
    finally:
        path.write_text(original)
    figures = set(re.findall(r"Figure (fig_\w+) of study (\w+)", result.stdout))
    studies = config.load_yaml(workdir / "config/config.yaml")["studies"]
    assert figures == {(fig, study) for fig in importers for study in studies}
    expected = {"figure": len(studies) * len(importers), "all": 1}
    expected |= {"report": len(studies)} if reports else {}
    assert _planned_jobs(result) == expected


def test_dynamics_edit_reruns_dynamics_and_after_not_stiffness(workdir):
    cfg = config.load_yaml(workdir / "config/config.yaml")
    cfg = copy.deepcopy(cfg)
    cfg["study_settings"][STUDY]["dynamics"]["steps_per_sample"] = 80
    edited = workdir / "edited.yaml"
    edited.write_text(yaml.safe_dump(cfg))
    jobs = _planned_jobs(run_snakemake(workdir, "-n", "--configfile", str(edited)))
    assert "stiffness" not in jobs
    settings = cfg["study_settings"][STUDY]
    levels = len(config.load_study(edited, STUDY, root=workdir).levels)
    chunks = -(-levels // settings["dynamics"]["levels_per_job"])
    assert chunks > 1 and jobs["simulate"] == chunks and jobs["gather_signals"] == 1
    assert jobs["indicators"] == 1 and jobs["validation"] == 1
    # Figures of chapters 4-5 and the 4 noise figures of this study, not chapter 3's.
    assert jobs["figure"] == 8 + 12 + 4 and jobs["report"] == 1 and jobs["noise"] == 1


def test_rerun_gives_identical_numbers(workdir, tmp_path):
    """The simulation rerun (in a copy of the tree, which stays as built) gives the same file."""
    before = xr.load_dataset(workdir / "results" / STUDY / "signals.nc", engine="netcdf4")
    rerun = tmp_path / "rerun"
    shutil.copytree(workdir, rerun, symlinks=True)
    again = ["-R", "simulate", "--until", "gather_signals", "--config", f"studies=[{STUDY}]"]
    result = run_snakemake(rerun, "-j2", *again)
    assert result.returncode == 0, result.stderr[-2000:]
    assert "Simulate crack levels" in result.stdout + result.stderr  # it did rerun
    after = xr.load_dataset(rerun / "results" / STUDY / "signals.nc", engine="netcdf4")
    xr.testing.assert_identical(before, after)


def test_comparison_reports_a_perturbed_parameter(workdir):
    """Regenerate with E raised by 2 %: the data and the figure comparison must both fail."""
    gearbox = config.load_yaml(workdir / "config/gearboxes/thesis.yaml")
    gearbox["material"]["youngs_modulus_pa"] *= 1.02
    (workdir / "config/gearboxes/perturbed.yaml").write_text(yaml.safe_dump(gearbox))
    cfg = copy.deepcopy(config.load_yaml(workdir / "config/config.yaml"))
    # A study of its own, so that the built thesis study stays as it is for the other tests.
    cfg["studies"] = ["perturbed"]
    cfg["study_settings"]["perturbed"] = copy.deepcopy(cfg["study_settings"][STUDY])
    cfg["study_settings"]["perturbed"]["gearbox"] = "config/gearboxes/perturbed.yaml"
    perturbed = workdir / "perturbed.yaml"
    perturbed.write_text(yaml.safe_dump(cfg))
    target = "results/perturbed/figures/fig_3_2.png"
    result = run_snakemake(workdir, target, "-j2", "--configfile", str(perturbed))
    assert result.returncode == 0, result.stderr[-2000:]
    reference = xr.load_dataset(REFERENCE / f"{STUDY}_extract.nc", engine="netcdf4")
    stiffness = xr.load_dataset(workdir / "results/perturbed/stiffness.nc", engine="netcdf4")
    actual = reference.copy()
    actual["mesh_stiffness"] = (
        stiffness["mesh_stiffness"]
        .isel(crack_level=[0, -1])
        .rename({"crack_level": "mesh_stiffness_level"})
        .drop_vars([c for c in stiffness.coords if c not in ("theta",)], errors="ignore")
    )
    problems = compare_data(actual, reference)
    assert len(problems) == 1 and problems[0].startswith("mesh_stiffness:")
    assert "differ beyond rtol=1e-05" in problems[0]
    only_fig_3_2 = workdir / "only_fig_3_2"
    only_fig_3_2.mkdir()
    shutil.copyfile(REFERENCE / "fig_3_2.png", only_fig_3_2 / "fig_3_2.png")
    figure_problems = compare_figures(
        workdir / "results/perturbed/figures", only_fig_3_2, OUTPUT / "perturbed"
    )
    assert len(figure_problems) == 1 and figure_problems[0].startswith("fig_3_2.png: RMS")
    assert (OUTPUT / "perturbed" / "fig_3_2-failed-diff.png").exists()


def test_failing_study_destroys_nothing(workdir):
    """A broken study stops before any job runs; every existing result stays as it was."""
    before = {p: p.stat().st_mtime_ns for p in (workdir / "results").rglob("*") if p.is_file()}
    cfg = copy.deepcopy(config.load_yaml(workdir / "config/config.yaml"))
    broken = copy.deepcopy(cfg["study_settings"]["example_metric"])
    broken["record"]["duration_s"] = 0.01  # shorter than a revolution
    cfg["study_settings"]["broken"] = broken
    cfg["studies"] = [STUDY, "broken"]
    bad = workdir / "broken.yaml"
    bad.write_text(yaml.safe_dump(cfg))
    result = run_snakemake(workdir, "-j2", "--configfile", str(bad))
    assert result.returncode != 0
    assert "study_settings.broken.record.duration_s" in result.stderr
    after = {p: p.stat().st_mtime_ns for p in (workdir / "results").rglob("*") if p.is_file()}
    assert after == before


def test_example_gearbox_end_to_end(workdir):
    """The second shipped gearbox, on its coarse grid: every stage, figure and report."""
    result = run_snakemake(workdir, "-j2", "--config", "studies=[example_metric]")
    assert result.returncode == 0, result.stderr[-3000:]
    base = workdir / "results" / "example_metric"
    figures = {p.name for p in (base / "figures").glob("fig_*.png")}
    assert figures == {p.name for p in REFERENCE.glob("fig_*.png")}
    assert (base / "report.html").stat().st_size > 100_000
    signals = xr.load_dataset(base / "signals.nc", engine="netcdf4")
    assert signals.attrs["mesh_frequency"] == 25 * 25.0  # N1 f1, derived, not copied
    assert signals.attrs["mesh_stiffness_model"] == "fillet_foundation"
    assert signals["y1_acceleration"].attrs["units"] == "m s-2"
    assert signals.sizes["time"] == 2400  # 0.12 s at 20 kHz: three revolutions
    indicators = xr.load_dataset(base / "indicators.nc", engine="netcdf4")
    original = indicators["indicator_value"].sel(signal="original")
    # The deepest crack stands out in the eighth moment (813 against 230 healthy), and the
    # kurtosis grows with the crack, if only a little in the original signal (9.41 against 9.28:
    # the compliance rule's deep crack is as stiff as the FE's; the rule's first version, 45-85 %
    # too soft there, gave 15.2; modelling note 32).
    m8a = original.sel(indicator="m8a")
    assert float(m8a[-1]) > 2 * float(m8a[0])
    for name in ("m8a", "kurtosis"):
        assert bool((original.sel(indicator=name).diff("crack_level")[-5:] > 0).all()), name


def _result_files(workdir: Path) -> list[Path]:
    """Every NetCDF file of every study of the regenerated results, chunk files included."""
    files = sorted((workdir / "results").rglob("*.nc"))
    assert {p.name for p in files} >= {f"{stage}.nc" for stage in ("stiffness", "noise")}
    return files


def _data_layout_section() -> str:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    start = text.index("## Data layout")
    return text[start : text.index("\n## ", start)]


def test_readme_data_layout_names_every_variable(workdir):
    documented = set(re.findall(r"`([A-Za-z_][A-Za-z0-9_]*)`", _data_layout_section()))
    undocumented = {}
    for path in _result_files(workdir):
        with xr.open_dataset(path, engine="netcdf4") as dataset:
            names = set(dataset.variables) - documented
        if names:
            undocumented[str(path.relative_to(workdir))] = sorted(names)
    assert not undocumented, f"variables the README's data layout does not name: {undocumented}"


def test_every_variable_has_long_name_and_udunits_units(workdir):
    problems = []
    for path in _result_files(workdir):
        with xr.open_dataset(path, engine="netcdf4") as dataset:
            for name, variable in dataset.variables.items():
                where = f"{path.name}: {name}"
                if not variable.attrs.get("long_name"):
                    problems.append(f"{where}: no long_name")
                if variable.dtype.kind not in "biuf":
                    continue
                units = variable.attrs.get("units")
                if units is None:
                    per = dataset.coords.get(variable.attrs.get("units_coordinate", ""))
                    if per is None or not set(per.dims) <= set(variable.dims):
                        problems.append(f"{where}: no units and no units_coordinate")
                    else:
                        entries = sorted(set(per.to_numpy().astype(str)))
                        bad = [u for u in entries if not UDUNITS.fullmatch(u)]
                        problems += [f"{where}: per-indicator units {u!r}" for u in bad]
                elif not UDUNITS.fullmatch(units):
                    problems.append(f"{where}: units {units!r}")
    assert not problems, "\n".join(problems)


def test_no_setting_is_recorded_twice(workdir):
    for path in _result_files(workdir):
        with xr.open_dataset(path, engine="netcdf4") as dataset:
            keys = set(dataset.attrs)
        twice = {k for k in keys for p in ("noise_", "analysis_") if k.startswith(p)}
        twice = {k for k in twice if k.split("_", 1)[1] in keys}
        assert not twice, f"{path.name}: {sorted(twice)} repeat unprefixed attributes"
        assert "settings_json" not in keys


def test_companion_study_with_the_fillet_model(workdir):
    """thesis_fillet_foundation: its model recorded, acceleration indicators, the comparison."""
    # The earlier tests left the default study as built (nothing to do; a no-op otherwise).
    result = run_snakemake(workdir, "-j2")
    assert result.returncode == 0, result.stderr[-3000:]
    base = workdir / "results" / "thesis_fillet_foundation"
    stiffness = xr.load_dataset(base / "stiffness.nc", engine="netcdf4")
    thesis = xr.load_dataset(workdir / "results" / STUDY / "stiffness.nc", engine="netcdf4")
    assert stiffness.attrs["stiffness_model"] == "fillet_foundation"
    assert thesis.attrs["stiffness_model"] == "thesis"
    signals = xr.open_dataset(base / "signals.nc", engine="netcdf4")
    assert signals.attrs["mesh_stiffness_model"] == "fillet_foundation"
    signals.close()
    ratio = float(
        thesis["mesh_stiffness"].isel(crack_level=0).mean()
        / stiffness["mesh_stiffness"].isel(crack_level=0).mean()
    )
    assert 2 < ratio < 3.5
    with open(base / "by_signal" / "y1_acceleration" / "detection.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) > 20 and any(row["detected"] == "True" for row in rows)
    indicators = xr.load_dataset(
        base / "by_signal" / "y1_acceleration" / "indicators.nc", engine="netcdf4"
    )
    assert indicators.attrs["signal_variable"] == "y1_acceleration"
    validation = (workdir / "results" / STUDY / "validation.md").read_text()
    assert "The thesis's stiffness model beside fillet_foundation" in validation
    assert "natural frequency 5" in validation
    assert "fillet_foundation, y1_acceleration" in validation


def test_stiffness_verification(workdir):
    """The target stiffness_verification: FE beside both models, convergence, ISO 6336."""
    result = run_snakemake(workdir, "-j2", "stiffness_verification")
    assert result.returncode == 0, result.stderr[-3000:]
    out = workdir / "results" / "verification"

    def rows(name):
        with open(out / name, newline="") as handle:
            return list(csv.DictReader(handle))

    fe = rows("stiffness_fe.csv")
    assert list(fe[0]) == [
        "gear", "crack_level", "contact_position", "fe", "fe_crossing", "thesis",
        "fillet_foundation", "fillet_foundation_fe_energy", "fillet_foundation_tian", "unit",
    ]  # fmt: skip
    assert {r["gear"] for r in fe} == {"thesis", "example_metric"}
    levels = {float(r["crack_level"]) for r in fe}
    assert 0 in levels and len(levels - {0}) >= 3 and max(levels) == 79
    assert len({r["contact_position"] for r in fe}) >= 10
    healthy = [r for r in fe if float(r["crack_level"]) == 0]
    error = [abs(float(r["fillet_foundation"]) / float(r["fe"]) - 1) for r in healthy]
    before = [
        abs(float(r["fillet_foundation_tian"]) / float(r["fe_crossing"]) - 1) for r in healthy
    ]
    thesis_error = [abs(float(r["thesis"]) / float(r["fe"]) - 1) for r in healthy]
    # Measured: within 2.8 % with the default rules (issue 24's 5 % target), 6-12 % with the
    # thesis's; the thesis's cantilever on a rigid body is 2-95 x too stiff.
    assert max(error) < 0.05 and max(before) > 0.05 and min(thesis_error) > 1
    # Issue 24's cracked targets (10 % up to 50 % crack, 20 % up to the largest level) by the
    # fe_energy rule, on both pinions at every position; measured within 2.5 %.
    for row in fe:
        level = float(row["crack_level"])
        error = abs(float(row["fillet_foundation_fe_energy"]) / float(row["fe"]) - 1)
        assert error < (0.05 if level == 0 else 0.10 if level <= 50 else 0.20), row
    convergence = rows("stiffness_fe_convergence.csv")
    finest = min(float(r["element_size"]) for r in convergence)
    last = [abs(float(r["change_from_coarser"])) for r in convergence
            if float(r["element_size"]) == finest]  # fmt: skip
    assert last and max(last) < 0.02
    iso = rows("stiffness_iso6336.csv")
    assert len(iso) >= 6
    assert min(int(r["pinion_teeth"]) for r in iso) <= 18
    assert max(int(r["pinion_teeth"]) for r in iso) == 100
    # 1.04-1.26 x with the default rules (0.97-1.15 x with the thesis's; README)
    assert all(0.75 <= float(r["fillet_foundation_mean_over_iso"]) <= 1.3 for r in iso)
    for figure in ("fig_stiffness_fe.png", "fig_stiffness_iso.png"):
        assert (out / figure).stat().st_size > 20_000
