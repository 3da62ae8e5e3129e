"""One sweep point's data stages in one process -> results/sweeps/{sweep}/points/{point}/.

Run by Snakemake (rule ``sweep_point``): stiffness, Fourier fits and simulation of every crack
level, indicators and detection table, and the model's modes, written like a study's files.
A point whose model has no periodic steady state (a parametric instability of the mesh) is a
result, not a failure: its files say so (gearcrack.study.sweep_summary.unstable_point) and the
summary marks it.
"""

import time

from gearcrack import io
from gearcrack.dynamics.model import UnstableError
from gearcrack.level_dim import level_id
from gearcrack.mechanics import cracked_tooth
from gearcrack.signals import detection_table
from gearcrack.study import pipeline, sweep_summary
from gearcrack.study.settings import StageSettings

log = io.rule_log(snakemake.log[0], "sweep_point")
start = time.perf_counter()

params = snakemake.params
out = snakemake.output
settings = StageSettings.from_json(params.study, params.settings)
gearbox = settings.gearbox
provenance = settings.provenance()
log.info("%s: all stages of the point in one process", params.study)

stiffness = pipeline.stiffness_stage(
    gearbox,
    settings.crack,
    settings.stiffness,
    settings.fault,
    energy_source=cracked_tooth.energy_source,  # the fe_energy rule's FE table
)
modes = pipeline.modes_stage(gearbox, settings.dynamics, stiffness)
try:
    chunk = pipeline.simulate_stage(
        gearbox,
        settings.dynamics,
        settings.fourier,
        settings.record,
        stiffness,
        stiffness[level_id(stiffness)].to_numpy().tolist(),
    )
except UnstableError as error:
    log.warning("no periodic steady state, recorded as such: %s", error)
    signals, fits, indicators = sweep_summary.unstable_point(stiffness, str(error))
    rows = []
else:
    signals = pipeline.signals_part(chunk, stiffness)
    fits = pipeline.fits_part(chunk, stiffness)
    _, indicators, rows = pipeline.indicator_stage(signals, settings.analysis)
for dataset, path in (
    (stiffness, out.stiffness),
    (signals, out.signals),
    (fits, out.fourier),
    (indicators, out.indicators),
    (modes, out.modes),
):
    dataset.attrs.update(provenance)
    io.write_netcdf(dataset, path)
detection_table.write_detection_csv(rows, out.detection_csv)
detection_table.write_detection_markdown(
    rows, out.detection_md, title=f"Earliest detection level of each indicator, {params.study}"
)
detected = [row for row in rows if row["detected"]]
log.info(
    "%d of %d indicator rows detect the crack; wrote %d files in %.1f s",
    len(detected),
    len(rows),
    len(out),
    time.perf_counter() - start,
)
