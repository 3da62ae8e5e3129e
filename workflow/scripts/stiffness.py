"""Mesh stiffness of every crack level of a study (thesis ch. 3) -> stiffness.nc.

Run by Snakemake (rule ``stiffness``); all settings arrive through ``snakemake.params``.
"""

import math
import sys

from gearcrack import config, io
from gearcrack.stiffness import stiffness_dataset

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821, SIM115

params = snakemake.params  # noqa: F821
pair = config.gear_pair(params.gearbox)
levels = config.crack_grid(pair, params.crack)
angle = math.radians(params.crack["angle_deg"])
samples = [
    config.crack_from_length(pair, q1 if q2 == 0 else pair.q1_max(angle) + q2, angle)
    for q1, q2 in params.crack["sample_cracks_m"]
]
dataset = stiffness_dataset(
    pair,
    [level.id for level in levels],
    [level.percent for level in levels],
    [level.crack for level in levels],
    samples,
    samples_per_mesh=params.stiffness["samples_per_mesh"],
    cracked_tooth=params.crack["cracked_tooth"],
    nodes=params.stiffness["quadrature_nodes"],
    min_section_fraction=params.stiffness["min_section_fraction"],
)
dataset.attrs.update(io.provenance(params.settings, params.study))
io.write_netcdf(dataset, snakemake.output[0])  # noqa: F821
