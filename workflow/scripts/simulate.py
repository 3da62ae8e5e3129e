"""Simulate one crack level (thesis ch. 4) -> signals/{crack}.nc.

Run by Snakemake (rule ``simulate``); all settings arrive through ``snakemake.params``.
"""

import sys

import xarray as xr

from gearcrack import config, io
from gearcrack.simulation import simulate_level

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115

params = snakemake.params
pair = config.gear_pair(params.gearbox)
stiffness = xr.open_dataset(snakemake.input.stiffness, engine="netcdf4")
level = stiffness.swap_dims(crack_level="crack_id").sel(crack_id=params.crack)
signals = simulate_level(
    config.gearbox_model(params.gearbox, pair, params.dynamics),
    stiffness["theta"].to_numpy(),
    level["mesh_stiffness"].to_numpy(),
    healthy=bool(level["q1"] == 0 and level["q2"] == 0),
    n_pinion=pair.n_pinion,
    shaft_frequency=config.shaft_frequency(params.gearbox),
    dynamics=params.dynamics,
    fourier_settings=params.fourier,
    record=params.record,
)
signals = signals.assign_coords(crack_level=level["crack_level"].item(), crack_id=params.crack)
signals.attrs.update(io.provenance(params.settings, params.study))
io.write_netcdf(signals, snakemake.output[0])
