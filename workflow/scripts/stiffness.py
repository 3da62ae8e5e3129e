"""Mesh stiffness of every crack level of a study (thesis ch. 3) -> stiffness.nc.

Run by Snakemake (rule ``stiffness``); the settings arrive through ``snakemake.params``.
"""

import math
import sys

from gearcrack import config, io
from gearcrack.settings import StageSettings
from gearcrack.stiffness import stiffness_dataset

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115

settings = StageSettings.from_json(snakemake.params.study, snakemake.params.settings)
pair = config.gear_pair(settings.gearbox)
crack = settings.crack
levels = config.crack_grid(pair, crack)
angle = math.radians(crack.angle_deg)
samples = [
    config.crack_from_length(pair, q1 if q2 == 0 else pair.q1_max(angle) + q2, angle)
    for q1, q2 in crack.sample_cracks_m
]
dataset = stiffness_dataset(
    pair,
    [level.id for level in levels],
    [level.percent for level in levels],
    [level.crack for level in levels],
    samples,
    samples_per_mesh=settings.stiffness.samples_per_mesh,
    cracked_tooth=crack.cracked_tooth,
    nodes=settings.stiffness.quadrature_nodes,
    min_section_fraction=settings.stiffness.min_section_fraction,
)
dataset.attrs.update(settings.provenance())
io.write_netcdf(dataset, snakemake.output[0])
