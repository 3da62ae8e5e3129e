"""Stiffness verification tables and figures (rules in workflow/rules/verification.smk).

``params.task`` says which: ``fe`` (one gear), ``convergence``, ``gather``, ``iso6336``,
``figures``.  The FE jobs need the verification dependencies (scikit-fem, triangle).
"""

import sys

from gearcrack import io
from gearcrack.mechanics import verification
from gearcrack.mechanics.fillet_stiffness import model_from_gearbox
from gearcrack.mechanics.stiffness_models import crack_rules
from gearcrack.study.gearbox import gear_pair
from gearcrack.study.settings import section

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115

params = snakemake.params
task = params.task
# The models' sampling, quadrature and fillet_foundation's rules: a study's stiffness settings
# (the packaged schema's defaults).
stiffness = section("stiffness")
models = {
    "samples_per_mesh": stiffness.samples_per_mesh,
    "nodes": stiffness.quadrature_nodes,
    "min_section_fraction": stiffness.min_section_fraction,
}
rules = crack_rules(stiffness)


if task in ("fe", "convergence"):
    pair = gear_pair(params.gearbox)
    model = model_from_gearbox(pair, params.gearbox, rules)
    if task == "fe":
        rows = verification.fe_rows(params.gear, pair, model, params.settings, models)
        io.write_rows_csv(rows, snakemake.output[0], verification.FE_FIELDS)
    else:
        rows = verification.convergence_rows(params.gear, pair, model, params.settings)
        io.write_rows_csv(rows, snakemake.output[0], verification.CONVERGENCE_FIELDS)
elif task == "gather":
    rows = [row for path in snakemake.input for row in io.read_rows_csv(path)]
    io.write_rows_csv(rows, snakemake.output[0], verification.FE_FIELDS)
elif task == "iso6336":
    base = gear_pair(params.gearbox)
    rows = verification.iso_rows(
        base, [tuple(p) for p in params.pairs], params.gearbox, models, rules
    )
    io.write_rows_csv(rows, snakemake.output[0], verification.ISO_FIELDS)
elif task == "figures":
    from gearcrack.plotting import fig_stiffness_fe, fig_stiffness_iso

    io.save_figure(
        fig_stiffness_fe.make_figure(io.read_rows_csv(snakemake.input.fe)), snakemake.output.fe
    )
    io.save_figure(
        fig_stiffness_iso.make_figure(io.read_rows_csv(snakemake.input.iso)), snakemake.output.iso
    )
else:
    raise ValueError(f"unknown verification task {task!r}")
