"""Simulate a chunk of crack levels (thesis ch. 4) -> signals/{chunk}.nc.

Run by Snakemake (rule ``simulate``); all settings arrive through ``snakemake.params``.
"""

import sys

import xarray as xr

from gearcrack import config, io
from gearcrack.simulation import simulate_level

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115

params = snakemake.params
pair = config.gear_pair(params.gearbox)
model = config.gearbox_model(params.gearbox, pair, params.dynamics)
stiffness = xr.open_dataset(snakemake.input.stiffness, engine="netcdf4")
by_id = stiffness.swap_dims(crack_level="crack_id")
levels = []
for crack in params.cracks:
    level = by_id.sel(crack_id=crack)
    signals = simulate_level(
        model,
        stiffness["theta"].to_numpy(),
        level["mesh_stiffness"].to_numpy(),
        healthy=bool(level["q1"] == 0 and level["q2"] == 0),
        n_pinion=pair.n_pinion,
        shaft_frequency=config.shaft_frequency(params.gearbox),
        dynamics=params.dynamics,
        fourier_settings=params.fourier,
        record=params.record,
    )
    levels.append(signals.assign_coords(crack_level=level["crack_level"].item(), crack_id=crack))
chunk = xr.concat(levels, dim="crack_level", combine_attrs="override")
chunk.attrs.update(io.provenance(params.settings, params.study))
io.write_netcdf(chunk, snakemake.output[0])
