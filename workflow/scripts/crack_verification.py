"""Crack verification tables and figures (rules in workflow/rules/crack.smk).

``params.task`` says which: ``sif_strip`` (sif.csv and sif_convergence.csv), ``sif_tooth``,
``crack_path`` (one case), ``crack_path_table``, ``figures``.  The FE jobs need the verification
dependencies (scikit-fem, triangle).
"""

import sys
import time

from gearcrack import io
from gearcrack.mechanics import crack_path, crack_verification
from gearcrack.mechanics.crack_rules import THESIS_RULES
from gearcrack.mechanics.fillet_stiffness import model_from_gearbox
from gearcrack.study.gearbox import gear_pair

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115
start = time.perf_counter()
params = snakemake.params
task = params.task


def pinion(gearbox):
    # The FE models use the fillet model's geometry only (its rules change no geometry).
    return model_from_gearbox(gear_pair(gearbox), gearbox, THESIS_RULES)


if task == "sif_strip":
    results = crack_verification.strip_results(params.settings)
    rows = crack_verification.sif_rows(params.settings, results)
    io.write_rows_csv(rows, snakemake.output.table, crack_verification.SIF_FIELDS)
    rows = crack_verification.sif_convergence_rows(params.settings, results)
    io.write_rows_csv(rows, snakemake.output.convergence, crack_verification.CONVERGENCE_FIELDS)
elif task == "sif_tooth":
    rows = crack_verification.tooth_energy_rows(pinion(params.gearbox), params.settings)
    io.write_rows_csv(rows, snakemake.output[0], crack_verification.TOOTH_FIELDS)
elif task == "crack_path":
    case = params.case_settings
    if params.case.startswith("solid_"):
        model = pinion(case["gearbox"])
        rows = crack_verification.path_rows(params.case, model, None, "tooth", params.settings)
        rows += crack_verification.straight_rows(
            f"{params.case} configured", model, params.settings
        )
    else:
        model = pinion(case["gearbox"])
        rows = crack_verification.path_rows(
            params.case, model, case["backup_ratio"], case["expected"], params.settings
        )
    io.write_rows_csv(rows, snakemake.output[0], crack_path.PATH_FIELDS)
    print(f"{params.case}: {rows[0]['outcome']} ({len(rows)} points)", file=sys.stderr)
elif task == "crack_path_table":
    rows = [row for path in snakemake.input.paths for row in io.read_rows_csv(path)]
    io.write_rows_csv(rows, snakemake.output[0], crack_path.PATH_FIELDS)
elif task == "figures":
    from gearcrack.plotting import fig_crack_path, fig_sif

    sif, tooth = io.read_rows_csv(snakemake.input.sif), io.read_rows_csv(snakemake.input.tooth)
    io.save_figure(fig_sif.make_figure(sif, tooth), snakemake.output.sif)
    models = {case: pinion(gearbox) for case, gearbox in params.gearboxes.items()}
    paths = io.read_rows_csv(snakemake.input.paths)
    io.save_figure(fig_crack_path.make_figure(paths, models), snakemake.output.paths)
else:
    raise ValueError(f"unknown crack verification task {task!r}")
print(f"{task}: {time.perf_counter() - start:.1f} s", file=sys.stderr)
