"""Render one figure: ``gearcrack.plotting.<fig>.make_figure(**datasets)`` -> PNG.

Run by Snakemake (rule ``figure``); the datasets are the rule's named NetCDF inputs.

A figure job is a short process whose time goes mostly to start-up, so it skips work whose
result it never uses (the PNG does not change):

- the cyclic garbage collector: the imports create some 200 000 objects, which it would scan
  again and again, and the process ends long before its garbage matters; ``gc.freeze`` at the
  end spares the collection that Python runs over every object at exit (together ~0.2 s);
- reading variables the figure does not use: the files are opened lazily, and xarray reads a
  variable (or just the selected slice) when the figure first uses it, e.g. not the 15 MB of
  noisy indicator values in ``noise.nc`` for the noise figures that only need the summaries.
"""

import gc

gc.disable()

import importlib  # noqa: E402
import time  # noqa: E402
from contextlib import ExitStack  # noqa: E402

import matplotlib  # noqa: E402

from gearcrack import io  # noqa: E402
from gearcrack.provenance import open_checked  # noqa: E402

log = io.rule_log(snakemake.log[0], "figure")
start = time.perf_counter()
matplotlib.use("Agg")  # files only; gearcrack.plotting sets the style
figure = snakemake.params.figure
module = importlib.import_module(f"gearcrack.plotting.{figure}")
with ExitStack() as files:
    datasets = {
        # guards: refuses a foreign or corrupt input with a one-line message
        name: files.enter_context(open_checked(path, snakemake.wildcards.study))
        for name, path in snakemake.input.items()
        if name not in ("code", "shared")
    }
    log.info(
        "%s of study %s from %s", figure, snakemake.wildcards.study, ", ".join(sorted(datasets))
    )
    io.save_figure(module.make_figure(**datasets), snakemake.output[0])
log.info("wrote %s in %.2f s", snakemake.output[0], time.perf_counter() - start)
gc.freeze()
