"""Render one figure: ``gearcrack.plotting.<fig>.make_figure(**datasets)`` -> PNG.

Run by Snakemake (rule ``figure``); the datasets are the rule's named NetCDF inputs.
"""

import importlib
import sys

import xarray as xr

from gearcrack import io

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821, SIM115

module = importlib.import_module(f"gearcrack.plotting.{snakemake.params.figure}")  # noqa: F821
datasets = {
    name: xr.load_dataset(path, engine="netcdf4")
    for name, path in snakemake.input.items()  # noqa: F821
    if name not in ("code", "shared")
}
io.save_figure(module.make_figure(**datasets), snakemake.output[0])  # noqa: F821
