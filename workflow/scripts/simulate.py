"""Simulate a chunk of crack levels (thesis ch. 4) -> signals/{chunk}.nc.

Run by Snakemake (rule ``simulate``); the settings arrive through ``snakemake.params``.
"""

import sys

import xarray as xr

from gearcrack import config, io
from gearcrack.settings import StageSettings
from gearcrack.simulation import simulate_levels

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115

params = snakemake.params
settings = StageSettings.from_json(params.study, params.settings)
pair = config.gear_pair(settings.gearbox)
model = config.gearbox_model(settings.gearbox, pair, settings.dynamics)
stiffness = xr.open_dataset(snakemake.input.stiffness, engine="netcdf4")
by_id = stiffness.swap_dims(crack_level="crack_id")
rows = [by_id.sel(crack_id=crack) for crack in params.cracks]
levels = simulate_levels(
    model,
    stiffness["theta"].to_numpy(),
    [row["mesh_stiffness"].to_numpy() for row in rows],
    healthy=[bool(row["q1"] == 0 and row["q2"] == 0) for row in rows],
    n_pinion=pair.n_pinion,
    shaft_frequency=config.shaft_frequency(settings.gearbox),
    dynamics=settings.dynamics,
    fourier_settings=settings.fourier,
    record=settings.record,
)
levels = [
    signals.assign_coords(crack_level=row["crack_level"].item(), crack_id=crack)
    for signals, row, crack in zip(levels, rows, params.cracks, strict=True)
]
chunk = xr.concat(levels, dim="crack_level", combine_attrs="override")
chunk.attrs.update(settings.provenance())
io.write_netcdf(chunk, snakemake.output[0])
