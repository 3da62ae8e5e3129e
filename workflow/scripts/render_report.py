"""Execute the study report notebook with papermill and render it to self-contained HTML.

Run by Snakemake (rule ``report``).  The notebook runs in the kernel ``python3``: the kernel of
the Python that runs this script (ipykernel installed in the same environment provides it).
Papermill records wall-clock times in the notebook's metadata and has no option to leave them
out, and gives the cell it injects a random id: the times are removed and the id fixed, so
report.ipynb (and report.html) change only when their content does.
"""

import logging
import sys
from pathlib import Path

import nbformat
import papermill
from nbconvert import HTMLExporter

log = open(snakemake.log[0], "w")  # noqa: SIM115
sys.stderr = log
logging.basicConfig(stream=log, level=logging.INFO, format="%(name)s %(levelname)s %(message)s")

TIMES = ("start_time", "end_time", "duration")
notebook, html = snakemake.output.notebook, snakemake.output.html
results_dir = str(Path(notebook).parents[1])  # results/{study}/report.ipynb -> results
papermill.execute_notebook(
    snakemake.input.notebook,
    notebook,
    parameters={"study": snakemake.params.study, "results_dir": results_dir},
    kernel_name="python3",
    progress_bar=False,
    record_timing=False,  # nbclient's per-cell timestamps
    # Written once at the end, not after every cell (with its images, ~7 MB each time), and the
    # kernel stopped without the graceful shutdown's wait: the same notebook, ~1 s sooner.
    request_save_on_cell_execute=False,
    shutdown_kernel="immediate",
)

nb = nbformat.read(notebook, as_version=4)
for key in TIMES:
    nb.metadata.get("papermill", {}).pop(key, None)
for cell in nb.cells:
    if "injected-parameters" in cell.metadata.get("tags", []):
        cell.id = "injected-parameters"
    cell.metadata.pop("execution", None)
    for key in TIMES:
        cell.metadata.get("papermill", {}).pop(key, None)
nbformat.write(nb, notebook)

# The HTML is a report for readers: outputs and Markdown only, images embedded.
exporter = HTMLExporter(
    template_name="lab",
    embed_images=True,
    exclude_input=True,
    exclude_input_prompt=True,
    exclude_output_prompt=True,
)
body, _ = exporter.from_notebook_node(
    nb, resources={"metadata": {"name": f"gearcrack study {snakemake.params.study}"}}
)
Path(html).write_text(body, encoding="utf-8")
