"""Indicators under measurement noise (beyond the thesis) -> noise.nc, noise_detection.csv/.md.

Run by Snakemake (rule ``noise``); the noise and analysis settings arrive through
``snakemake.params.settings`` (see :mod:`gearcrack.noise_study`).  The SNRs are computed
``snakemake.threads`` at a time; the results do not depend on it.
"""

import sys

import xarray as xr

from gearcrack import io, noise_study
from gearcrack.settings import StageSettings

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115

params = snakemake.params
stage = StageSettings.from_json(params.study, params.settings)
provenance = stage.provenance()
# Lazily: only the analysed signal (y1 by default) is read, not all 19 variables.
signals = xr.open_dataset(snakemake.input.signals, engine="netcdf4")
dataset = noise_study.noise_dataset(
    signals, stage.noise, stage.analysis, workers=max(1, snakemake.threads)
)
rows = noise_study.noise_detection_table(dataset)
dataset.attrs.update(provenance)
io.write_netcdf(dataset, snakemake.output.noise)
noise_study.write_noise_detection_csv(rows, snakemake.output.detection_csv)
noise_study.write_noise_detection_markdown(
    rows,
    snakemake.output.detection_md,
    title=f"Earliest detection level under measurement noise, study {params.study}",
)
