"""Simulate a chunk of crack levels (thesis ch. 4) -> signals/{chunk}.nc.

Run by Snakemake (rule ``simulate``); all settings arrive through ``snakemake.params``.
"""

import time

from gearcrack import io, pipeline
from gearcrack.provenance import open_checked

log = io.rule_log(snakemake.log[0], "simulate")
start = time.perf_counter()
params = snakemake.params
log.info("study %s, chunk %s", params.study, snakemake.wildcards.chunk)
# guards: refuses a foreign, stale or corrupt input with a one-line message
stiffness = open_checked(snakemake.input.stiffness, params.study, params.settings)
chunk = pipeline.simulate_stage(
    params.gearbox, params.dynamics, params.fourier, params.record, stiffness, params.cracks
)
chunk.attrs.update(io.provenance(params.settings, params.study))
io.write_netcdf(chunk, snakemake.output[0])
log.info(
    "wrote %s: %d levels x %d samples in %.1f s",
    snakemake.output[0],
    chunk.sizes["crack_level"],
    chunk.sizes["time"],
    time.perf_counter() - start,
)
