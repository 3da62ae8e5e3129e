"""A measurement through the workflow: records in, verdicts, estimates, a trajectory, report out.

A coarse thesis study (8 crack levels) simulates the records (with noise, written as CSV) and
is also the measurement's ``estimate.study``: ``snakemake -j2 measurements`` builds that
study's signals and every output of the measurement, and nothing else.
"""

import math

import numpy as np
import pytest
import xarray as xr
import yaml

from gearcrack.signals import indicators as ind
from gearcrack.signals import noise as nz
from gearcrack.study import api

from .conftest import ROOT, coarse_thesis_config
from .regression import copy_working_tree, run_snakemake

pytestmark = pytest.mark.workflow

STUDY = "coarse"
LEVELS = (31.0, 47.0)  # the cracked records' true levels (between the coarse grid's)


def _config(workflow_config):
    cfg = coarse_thesis_config(workflow_config, STUDY, levels_per_job=8)
    cfg["sweep_settings"] = {}
    return cfg


def _records(root):
    """Two healthy records and two cracked ones (times 0 and 10 h), noisy, as CSV."""
    study = api.Study.from_config(root / "config/config.yaml", STUDY)
    signals = study.simulate(crack_level=[0.0, *LEVELS])["y1"].to_numpy()
    reference = float(ind.rms(signals[0]))
    data = root / "data"
    data.mkdir()
    columns = {}
    for name, x, revolutions, seed in (
        ("h0", signals[0], 30, 1), ("h1", signals[0], 30, 2),
        ("c0", signals[1], 9, 3), ("c1", signals[2], 9, 4),
    ):  # fmt: skip
        rng = nz.noise_rng(seed, 0, 20.0, 0)
        record = nz.add_noise(np.tile(x, revolutions // 3), 20.0, 1, rng,
                              reference_rms=reference, model="white")[0]  # fmt: skip
        (data / f"{name}.csv").write_text("y\n" + "\n".join(map(repr, record.tolist())) + "\n")
        columns[name] = record
    records = [
        {"id": "h0", "file": "h0.csv", "column": "y", "condition": "healthy"},
        {"id": "h1", "file": "h1.csv", "column": "y", "condition": "healthy"},
        {"id": "c0", "file": "c0.csv", "column": "y", "condition": "unknown", "time_h": 0.0},
        {"id": "c1", "file": "c1.csv", "column": "y", "condition": "unknown", "time_h": 10.0},
    ]
    return {
        "data_dir": "../data",
        "records": records,
        "sample_rate_hz": 10000.0,
        "shaft_speed_hz": 30.0,
        "monitored_teeth": 19,
        "units": "m",
        "analysis": {"segment_revolutions": 3, "n_mesh_harmonics": 8},
        "estimate": {"study": STUDY, "signal_variable": "y1", "realizations": 40},
    }


@pytest.fixture(scope="module")
def built(tmp_path_factory, workflow_config):
    root = tmp_path_factory.mktemp("measurement_workflow")
    copy_working_tree(ROOT, root, skip=("tests/", "results/"))
    cfg = _config(workflow_config)
    (root / "config/config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    cfg["measurements"] = ["lab"]
    cfg["measurement_settings"] = {"lab": _records(root)}
    (root / "config/config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    result = run_snakemake(root, "-j2", "measurements")
    assert result.returncode == 0, result.stderr[-3000:]
    return root, result


def test_builds_the_measurement_and_only_what_it_needs(built):
    root, _ = built
    base = root / "results/measurements/lab"
    for name in ("indicators.nc", "tsa.nc", "diagnosis.csv", "estimate.nc", "estimate.csv",
                 "trajectory.csv", "report.md", "figures/fig_zscores.png",
                 "figures/fig_posterior.png", "figures/fig_trajectory.png",
                 "figures/records/fig_tsa_c1.png"):  # fmt: skip
        assert (base / name).stat().st_size > 0, name
    assert (root / f"results/{STUDY}/signals.nc").exists()
    assert not (root / f"results/{STUDY}/figures").exists()  # the study's own targets not built
    again = run_snakemake(root, "-n", "measurements")
    assert again.returncode == 0 and "Nothing to be done" in again.stdout + again.stderr


def test_outputs_say_what_the_records_are(built):
    root, _ = built
    base = root / "results/measurements/lab"
    indicators = xr.load_dataset(base / "indicators.nc", engine="netcdf4")
    assert indicators["faulty"].sel(record=["h0", "h1"]).values.tolist() == [0, 0]
    assert indicators["faulty"].sel(record=["c0", "c1"]).values.tolist() == [1, 1]
    assert indicators.attrs["measurement"] == "lab" and "config_sha256" in indicators.attrs
    for name, variable in indicators.variables.items():
        assert "long_name" in variable.attrs, name
    estimate = xr.load_dataset(base / "estimate.nc", engine="netcdf4")
    median = estimate["crack_level_median"].sel(record=["c0", "c1"]).to_numpy()
    # A coarse grid (13 % steps) of 8 levels: the medians near the truth, not to the last point.
    np.testing.assert_allclose(median, LEVELS, atol=8.0)
    assert estimate["trajectory_median"].to_numpy().tolist() == sorted(
        estimate["trajectory_median"].to_numpy().tolist()
    )
    assert math.isfinite(float(estimate["growth_rate_median"]))
    report = (base / "report.md").read_text()
    assert "## Verdicts" in report and "Growth rate" in report and "fig_tsa_c0.png" in report
