"""A study's SIF table (sif.nc) and its crack growth by Paris' law (growth.nc and its figure).

Run by Snakemake (rules ``sif`` and ``growth`` in workflow/rules/crack.smk); the settings arrive
through ``snakemake.params.settings``.  ``sif`` needs the verification dependencies (finite
elements); ``growth`` only reads.
"""

import time

from gearcrack import io
from gearcrack.study import crack_stages
from gearcrack.study.provenance import open_checked
from gearcrack.study.settings import StageSettings

log = io.rule_log(snakemake.log[0], snakemake.params.task)
start = time.perf_counter()
params = snakemake.params
stage = StageSettings.from_json(params.study, params.settings)
if params.task == "sif":
    dataset = crack_stages.sif_stage(stage.gearbox, stage.crack, stage.stiffness, stage.growth)
    dataset.attrs.update(stage.provenance())
    io.write_netcdf(dataset, snakemake.output[0])
    log.info(
        "study %s: K of %d crack lengths x %d contact positions; largest K_eq %.4g Pa m0.5/N",
        params.study,
        dataset.sizes["crack_length"],
        dataset.sizes["contact_position"],
        float(dataset["k_eq"].max()),
    )
else:
    inputs = snakemake.input
    sif = open_checked(inputs.sif, params.study, stage, load=True)
    stiffness = open_checked(inputs.stiffness, params.study, stage, load=True)
    signals = open_checked(inputs.signals, params.study, stage)
    detection = io.read_rows_csv(inputs.detection)
    dataset = crack_stages.growth_stage(
        stage.gearbox,
        stage.crack,
        stage.stiffness,
        stage.growth,
        sif,
        stiffness,
        signals,
        detection,
    )
    dataset.attrs.update(stage.provenance())
    io.write_netcdf(dataset, snakemake.output.growth)
    from gearcrack.plotting import fig_growth

    io.save_figure(fig_growth.make_figure(dataset), snakemake.output.figure)
    life = float(dataset["cumulative_hours"].max())
    log.info(
        "study %s: %.4g operating hours from the initial crack to the largest level",
        params.study,
        life,
    )
log.info("done in %.2f s", time.perf_counter() - start)
