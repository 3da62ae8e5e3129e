"""Gather the per-chunk simulations into signals.nc and fourier.nc (dims crack_level, ...).

Run by Snakemake (rule ``gather_signals``).
"""

import sys

import xarray as xr

from gearcrack import io

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115

FIT_VARIABLES = [
    "mesh_coefficients_eq48",
    "mesh_coefficients_eq49",
    "shaft_coefficients_eq49",
    "fit_error_eq48",
    "fit_error_eq49",
    "fit_sweeps_eq49",
]
stiffness = xr.open_dataset(snakemake.input.stiffness, engine="netcdf4")
chunks = [xr.load_dataset(path, engine="netcdf4") for path in snakemake.input.chunks]
combined = xr.concat(chunks, dim="crack_level", combine_attrs="drop_conflicts")
combined["crack_level"].attrs = stiffness["crack_level"].attrs
combined = combined.assign_coords(q1=stiffness["q1"], q2=stiffness["q2"])
provenance = io.provenance(snakemake.params.settings, snakemake.params.study)
fits = combined[FIT_VARIABLES]
fits.attrs = {"title": "Fourier fits of the mesh stiffness (eqs 4.8-4.9)", **provenance}
signals = combined.drop_vars(FIT_VARIABLES + ["mesh_term", "shaft_term"])
signals.attrs.update({"title": "simulated gearbox responses (thesis ch. 4)", **provenance})
io.write_netcdf(signals, snakemake.output.signals)
io.write_netcdf(fits, snakemake.output.fourier)
