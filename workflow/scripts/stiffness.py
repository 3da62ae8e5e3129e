"""Compute the mesh stiffness of every crack level of a study (thesis ch. 3) -> stiffness.nc.

Run by Snakemake (rule ``stiffness``); the settings arrive through ``snakemake.params.settings``.
``stiffness.model`` chooses the thesis's model or ``fillet_foundation``.
"""

import time

from gearcrack import io
from gearcrack.level_dim import level_dim
from gearcrack.mechanics import cracked_tooth
from gearcrack.study import pipeline
from gearcrack.study.settings import StageSettings

log = io.rule_log(snakemake.log[0], "stiffness")
start = time.perf_counter()
params = snakemake.params
settings = StageSettings.from_json(params.study, params.settings)
log.info("study %s", params.study)
dataset = pipeline.stiffness_stage(
    settings.gearbox,
    settings.crack,
    settings.stiffness,
    settings.fault,
    energy_source=cracked_tooth.energy_source,  # the fe_energy rule's FE table
)
dataset.attrs.update(settings.provenance())
io.write_netcdf(dataset, snakemake.output[0])
log.info(
    "wrote %s: %d levels x %d angles in %.2f s",
    snakemake.output[0],
    dataset.sizes[level_dim(dataset)],
    dataset.sizes["theta"],
    time.perf_counter() - start,
)
