"""A chunk of crack levels simulated together equals the levels simulated one by one."""

import dataclasses

import pytest
import xarray as xr

from gearcrack import config
from gearcrack.simulation import simulate_level, simulate_levels
from gearcrack.stiffness import mesh_stiffness

from .conftest import ROOT


def _study(name: str) -> config.Study:
    return config.load_study(ROOT / "config" / "config.yaml", name, root=ROOT)


@pytest.mark.parametrize("name", ["thesis", "thesis_ode15s"])
def test_chunk_equals_levels_one_by_one(name):
    study = _study(name)
    settings = study.settings
    levels = [study.levels[0], study.levels[40], study.levels[-1]]
    theta, k = mesh_stiffness(
        study.pair,
        [level.crack for level in levels],
        samples_per_mesh=settings.stiffness.samples_per_mesh,
        cracked_tooth=settings.crack.cracked_tooth,
    )
    record = dataclasses.replace(settings.record, duration_s=0.04)  # 1.2 revolutions: quick
    common = dict(
        n_pinion=study.pair.n_pinion,
        shaft_frequency=config.shaft_frequency(study.gearbox),
        dynamics=settings.dynamics,
        fourier_settings=settings.fourier,
        record=record,
    )
    model = config.gearbox_model(study.gearbox, study.pair, settings.dynamics)
    healthy = [level.percent == 0 for level in levels]
    together = simulate_levels(model, theta, list(k), healthy=healthy, **common)
    assert len(together) == 3
    for row, is_healthy, chunk_member in zip(k, healthy, together, strict=True):
        alone = simulate_level(model, theta, row, healthy=is_healthy, **common)
        # Every level is computed on its own (also inside the batched BDF): bit for bit.
        xr.testing.assert_identical(chunk_member, alone)
        assert chunk_member.attrs["method"] == settings.dynamics.method
        assert chunk_member.sizes["time"] == round(0.04 * record.sample_rate_hz)
