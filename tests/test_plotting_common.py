"""The workflow's figure job (workflow/scripts/figure.py) draws what ``make_figure`` draws.

The job reads its datasets from NetCDF files opened lazily (xarray reads a variable when the
figure first uses it) and runs without the cyclic garbage collector; neither may change a
pixel.  ``figure_job`` runs the script as Snakemake does, in a fresh interpreter, with a
stand-in for the ``snakemake`` object; the chapter test modules use it on their datasets.
"""

from __future__ import annotations

import importlib
import subprocess
import sys
from pathlib import Path

import matplotlib.pyplot as plt
import xarray as xr

from gearcrack import analysis as an
from gearcrack import io
from tests.test_analysis import SETTINGS, synthetic_signals

from .conftest import ROOT

SCRIPT = ROOT / "workflow" / "scripts" / "figure.py"

# A stand-in for the object Snakemake injects: named inputs (plus the rule's code inputs,
# which the script skips), one output, one log, the figure as a parameter.
RUNNER = """\
import runpy, sys, types
script, figure, output, log, *inputs = sys.argv[1:]
named = dict(item.split("=", 1) for item in inputs)
plotting = "src/gearcrack/plotting"
named |= {"code": f"{plotting}/{figure}.py", "shared": f"{plotting}/_common.py"}
snakemake = types.SimpleNamespace(
    input=named,
    output=[output],
    log=[log],
    params=types.SimpleNamespace(figure=figure),
    wildcards=types.SimpleNamespace(study="test"),
)
runpy.run_path(script, init_globals={"snakemake": snakemake})
"""


def figure_job(figure: str, datasets: dict[str, xr.Dataset], directory: Path) -> bytes:
    """The PNG the workflow's figure job writes for ``datasets`` (saved as NetCDF first)."""
    inputs = []
    for name, dataset in datasets.items():
        # The job checks that its inputs are the study's (gearcrack.provenance).
        io.write_netcdf(dataset.assign_attrs(io.provenance({}, "test")), directory / f"{name}.nc")
        inputs.append(f"{name}={directory / f'{name}.nc'}")
    output, log = directory / f"{figure}_job.png", directory / f"{figure}.log"
    # Run in the repository root: RUNNER names the figure's code relative to it.  The style
    # comes from gearcrack.plotting, not from the working directory.
    result = subprocess.run(
        [sys.executable, "-c", RUNNER, str(SCRIPT), figure, str(output), str(log), *inputs],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 0, result.stderr + (log.read_text() if log.exists() else "")
    return output.read_bytes()


def in_process(figure: str, datasets: dict[str, xr.Dataset], directory: Path) -> bytes:
    """The PNG of ``make_figure`` on the in-memory ``datasets``, saved as the workflow saves."""
    module = importlib.import_module(f"gearcrack.plotting.{figure}")
    fig = module.make_figure(**datasets)
    try:
        io.save_figure(fig, directory / f"{figure}.png")
    finally:
        plt.close(fig)
    return (directory / f"{figure}.png").read_bytes()


def test_figure_job_draws_the_in_memory_figure(tmp_path):
    # Figure 5.2 reads three datasets, with boolean and string coordinates among them.
    levels = [0.0, 0.1, 0.2, 0.3, 2.0, 10.0, 30.0, 50.0, 55.0, 70.0]
    signals = synthetic_signals(levels, [0.0] * 8 + [1e-4, 2e-4])
    residuals = an.residual_signals(signals, SETTINGS)
    datasets = {
        "signals": signals,
        "residuals": residuals,
        "indicators": an.indicator_dataset(signals, residuals, SETTINGS),
    }
    assert figure_job("fig_5_2", datasets, tmp_path) == in_process("fig_5_2", datasets, tmp_path)
