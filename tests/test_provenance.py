"""gearcrack.provenance: a stage refuses a foreign, stale or corrupt input."""

import numpy as np
import pytest
import xarray as xr

from gearcrack import io, provenance

SECTIONS = {
    "gearbox": "config/gearboxes/thesis.yaml",
    "crack": {"q1_step_m": 1e-4},
    "stiffness": {"samples_per_mesh": 200},
    "fourier": {"mesh_harmonics": 40},
    "dynamics": {"method": "periodic"},
    "record": {"duration_s": 0.1},
    "analysis": {"signal_variable": "y1"},
    "noise": {"realizations": 100},
    "gearbox_file": {"operation": {"input_speed_hz": 30}},
}


def stage_settings(stage):
    """What common.smk's stage_settings passes a stage: its sections and the gearbox content."""
    keys = (*provenance.STAGE_SECTIONS[stage], "gearbox_file")
    return {key: SECTIONS[key] for key in keys}


@pytest.mark.parametrize("upstream", ["stiffness", "simulate", "indicators"])
def test_a_downstream_stage_computes_its_inputs_hash(upstream):
    written = io.provenance(stage_settings(upstream), "s")["config_sha256"]
    assert provenance.stage_hash(stage_settings("noise"), upstream) == written
    # A section changed upstream changes the hash.
    changed = {**stage_settings("noise"), "crack": {"q1_step_m": 2e-4}}
    assert provenance.stage_hash(changed, upstream) != written


def test_stage_hash_needs_the_sections():
    assert provenance.stage_hash(stage_settings("stiffness"), "simulate") is None


@pytest.mark.parametrize(
    ("path", "rule", "stage"),
    [
        ("results/s/stiffness.nc", "stiffness", "stiffness"),
        ("results/s/signals/c000000-c000391.nc", "simulate", "simulate"),
        ("results/s/signals.nc", "gather_signals", "simulate"),
        ("results/s/by_signal/y2/indicators.nc", "indicators_by_signal", "indicators"),
        ("results/s/noise.nc", "noise", "noise"),
    ],
)
def test_producer(path, rule, stage):
    assert provenance.producer(path) == (rule, stage)


def attrs(study="s", stage="simulate"):
    return io.provenance(stage_settings(stage), study)


def test_provenance_problems():
    path = "results/s/signals.nc"
    assert provenance.provenance_problems(attrs(), path, "s", stage_settings("indicators")) == []
    assert provenance.provenance_problems(attrs(), path, "s") == []
    (foreign,) = provenance.provenance_problems(attrs("t"), path, "s")
    assert foreign == (
        "results/s/signals.nc: made by study t, not s (copied from another study?); delete it "
        "(or run `snakemake -j2 --forcerun gather_signals`) to rebuild it"
    )
    stale = {**attrs(), "config_sha256": "0" * 64}
    (message,) = provenance.provenance_problems(stale, path, "s", stage_settings("indicators"))
    assert "made with other settings than study s's current ones" in message
    (bare,) = provenance.provenance_problems({}, path, "s")
    assert "has no provenance" in bare


@pytest.fixture
def netcdf(tmp_path):
    path = tmp_path / "results/s/stiffness.nc"
    path.parent.mkdir(parents=True)
    data = xr.Dataset({"k": ("theta", np.arange(1000.0))}, attrs=attrs(stage="stiffness"))
    io.write_netcdf(data, path)
    return path


def test_open_checked_reads_a_good_file(netcdf):
    with provenance.open_checked(netcdf, "s", stage_settings("simulate")) as data:
        np.testing.assert_array_equal(data["k"].values, np.arange(1000.0))
    assert provenance.open_checked(netcdf, "s", load=True)["k"].size == 1000


def test_a_truncated_file_is_corrupt_and_says_how_to_rebuild(netcdf):
    netcdf.write_bytes(netcdf.read_bytes()[:2000])
    with pytest.raises(provenance.InputError) as err:
        provenance.check_dataset(netcdf, "s")
    message = str(err.value)
    assert message.startswith(f"{netcdf}: corrupt (")
    assert message.endswith("delete it (or run `snakemake -j2 --forcerun stiffness`) to rebuild it")
    assert "\n" not in message


def test_open_checked_exits_with_one_line(netcdf, capfd):
    with pytest.raises(SystemExit) as exit_:
        provenance.open_checked(netcdf, "other")
    assert exit_.value.code == 1
    err = capfd.readouterr().err
    assert err.startswith(f"Input error: {netcdf}: made by study s, not other")
    assert err.count("\n") == 1
