"""Write validation.csv and validation.md: our numbers beside the thesis's.

Run by Snakemake (rule ``validation``); reads the study's (and the companion study's) results.
"""

import sys

import xarray as xr

from gearcrack import validation
from gearcrack.settings import StageSettings

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115

STAGES = ("stiffness", "signals", "indicators", "indicators_thesis_variant")


def results(prefix, settings):
    datasets = {
        stage: xr.load_dataset(snakemake.input[prefix + stage], engine="netcdf4")
        for stage in STAGES
    }
    return validation.study_results(**datasets, settings=settings)


params = snakemake.params
analysis = StageSettings.from_json(params.study, params.settings).analysis
companion = None
if params.companion:
    companion_analysis = StageSettings.from_json(params.companion, params.companion_settings)
    companion = results("companion_", companion_analysis.analysis)
rows = validation.validation_rows(results("", analysis), companion, params.companion)
validation.write_csv(rows, snakemake.output.csv)
validation.write_markdown(rows, snakemake.output.md, params.study)
