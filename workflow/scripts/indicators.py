"""Residual signals, indicators and earliest detection (thesis ch. 5) -> residuals.nc, ...

Also the indicators with the thesis's Method 1 variant (indicators_thesis_variant.nc), which
the validation table and Figure 5.4 set beside the study's.

Run by Snakemake (rule ``indicators``); the analysis settings arrive through
``snakemake.params.settings`` (see :mod:`gearcrack.analysis`).
"""

import sys

import xarray as xr

from gearcrack import analysis, io
from gearcrack.settings import StageSettings

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115

params = snakemake.params
stage = StageSettings.from_json(params.study, params.settings)
settings = stage.analysis
provenance = stage.provenance()
# Lazily: only the analysed signal (y1 by default) is read, not all 19 variables.
signals = xr.open_dataset(snakemake.input.signals, engine="netcdf4")
residuals = analysis.residual_signals(signals, settings)
indicators = analysis.indicator_dataset(signals, residuals, settings)
thesis_variant = analysis.thesis_variant_indicators(signals, residuals, settings)
rows = analysis.detection_table(indicators, settings)
for dataset in (residuals, indicators, thesis_variant):
    dataset.attrs.update(provenance)
io.write_netcdf(residuals, snakemake.output.residuals)
io.write_netcdf(indicators, snakemake.output.indicators)
io.write_netcdf(thesis_variant, snakemake.output.thesis_variant)
analysis.write_detection_csv(rows, snakemake.output.detection_csv)
analysis.write_detection_markdown(
    rows,
    snakemake.output.detection_md,
    title=f"Earliest detection level of each indicator, study {params.study} (cf. Table 5.1)",
)
