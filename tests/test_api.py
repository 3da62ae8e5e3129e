"""The Python API gives the numbers the workflow writes (gearcrack.study.api)."""

import doctest
import os

import pytest
import xarray as xr
import yaml

import gearcrack
from gearcrack.study import api, config
from gearcrack.study.gearbox import shaft_frequency

from .conftest import ROOT, coarse_thesis_config
from .regression import copy_working_tree, run_snakemake

STUDY = "api_check"


@pytest.fixture(scope="module")
def built(tmp_path_factory, workflow_config):
    """A small study (8 crack levels of the thesis gearbox) built by the workflow."""
    root = tmp_path_factory.mktemp("api")
    copy_working_tree(ROOT, root, skip=("tests/", "results/"))
    cfg = coarse_thesis_config(workflow_config, STUDY, levels_per_job=4)
    (root / "config/config.yaml").write_text(yaml.safe_dump(cfg))
    targets = [f"results/{STUDY}/{name}.nc" for name in ("stiffness", "signals", "indicators")]
    result = run_snakemake(root, "-j2", *targets)
    assert result.returncode == 0, result.stderr[-3000:]
    return root, api.Study.from_config(root / "config/config.yaml", STUDY)


def _assert_same_data(ours: xr.Dataset, workflow: xr.Dataset) -> None:
    """Bit for bit the same variables, coordinates and values, and provenance attributes."""
    xr.testing.assert_equal(ours, workflow)
    for key in ("study", "config_sha256", "settings_sections", "settings_sha256"):
        assert ours.attrs[key] == workflow.attrs[key], key


def test_stiffness_is_stiffness_nc(built):
    root, study = built
    workflow = xr.load_dataset(root / f"results/{STUDY}/stiffness.nc", engine="netcdf4")
    _assert_same_data(study.stiffness(), workflow)


def test_simulate_a_level_is_its_row_of_signals_nc(built):
    root, study = built
    workflow = xr.load_dataset(root / f"results/{STUDY}/signals.nc", engine="netcdf4")
    level = float(workflow["crack_level"][5])
    ours = study.simulate(crack_level=level)
    _assert_same_data(ours, workflow.sel(crack_level=[level]))


def test_indicators_of_all_levels_are_indicators_nc(built):
    root, study = built
    signals = study.simulate()
    workflow = xr.load_dataset(root / f"results/{STUDY}/signals.nc", engine="netcdf4")
    _assert_same_data(signals, workflow)
    indicators = xr.load_dataset(root / f"results/{STUDY}/indicators.nc", engine="netcdf4")
    _assert_same_data(study.indicators(signals), indicators)


def test_a_level_between_the_grid_levels(built):
    _, study = built
    grid = [level.percent for level in study.levels]
    below = max(p for p in grid if p < 20.0)
    above = min(p for p in grid if p > 20.0)
    signals = study.simulate(crack_level=[below, 20.0, above])
    assert signals["crack_level"].to_numpy().tolist() == pytest.approx([below, 20.0, above])
    # k_t falls as the crack grows: the extra level's mean stiffness lies between its
    # neighbours' on the grid.
    mean = signals["mesh_stiffness"].mean("time").to_numpy()
    assert mean[0] > mean[1] > mean[2]


@pytest.mark.parametrize("bad", [-1.0, 100.0, float("nan")])
def test_crack_level_outside_zero_to_hundred_is_refused(built, bad):
    _, study = built
    with pytest.raises(ValueError, match="crack_level"):
        study.simulate(crack_level=bad)


def test_from_gearbox_fills_defaults_and_takes_sections():
    path = ROOT / "config/gearboxes/example_metric.yaml"
    study = api.Study.from_gearbox(path, record={"duration_s": 0.08})
    assert study.settings.stiffness.model == "fillet_foundation"  # the schema's default
    assert study.settings.dynamics.mesh_force_sign == "newton"
    # 0.08 s shortened to whole revolutions of the 25 Hz input: 2 revolutions.
    assert study.settings.record.duration_s == pytest.approx(0.08)
    fs, f1 = study.settings.record.sample_rate_hz, shaft_frequency(study.gearbox)
    assert fs / 2 > 8 * study.pair.n_pinion * f1 + f1  # Method 1's band below Nyquist


def test_bad_section_names_the_key():
    path = ROOT / "config/gearboxes/example_metric.yaml"
    with pytest.raises(config.ConfigError, match="record.duration_s"):
        api.Study.from_gearbox(path, record={"duration_s": -1})
    with pytest.raises(config.ConfigError, match="unknown settings sections"):
        api.Study.from_gearbox(path, recrod={"duration_s": 1})


def test_package_exports_the_api():
    assert gearcrack.Study is api.Study and gearcrack.simulate is api.simulate
    with pytest.raises(AttributeError):
        _ = gearcrack.no_such_name


def test_doctests(monkeypatch):
    monkeypatch.chdir(ROOT)  # the examples name config/ relative to the repository
    result = doctest.testmod(api, optionflags=doctest.ELLIPSIS)
    assert result.attempted >= 8 and result.failed == 0
    assert os.getcwd() == str(ROOT)
