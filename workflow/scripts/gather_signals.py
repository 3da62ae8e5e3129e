"""Gather the per-chunk simulations into signals.nc and fourier.nc (dims crack_level, ...).

Run by Snakemake (rule ``gather_signals``).  The signals are written one chunk at a time, so
the job holds one chunk in memory however many crack levels the study has.
"""

import sys
from contextlib import ExitStack

import xarray as xr

from gearcrack import io
from gearcrack.settings import StageSettings

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115

FIT_VARIABLES = [
    "mesh_coefficients_eq48",
    "mesh_coefficients_eq49",
    "shaft_coefficients_eq49",
    "fit_error_eq48",
    "fit_error_eq49",
    "fit_sweeps_eq49",
]
stiffness = xr.load_dataset(snakemake.input.stiffness, engine="netcdf4")
settings = StageSettings.from_json(snakemake.params.study, snakemake.params.settings)
provenance = settings.provenance()


def with_crack_coords(data: xr.Dataset) -> xr.Dataset:
    """The stiffness stage's crack coordinates: crack_level's attributes, q1 and q2."""
    data["crack_level"].attrs = stiffness["crack_level"].attrs
    levels = stiffness.sel(crack_level=data["crack_level"])
    return data.assign_coords(q1=levels["q1"], q2=levels["q2"])


def signal_chunks(chunks, attrs):
    """Each chunk's signals, read one chunk at a time."""
    for chunk in chunks:
        signals = with_crack_coords(chunk.drop_vars(FIT_VARIABLES + ["mesh_term", "shaft_term"]))
        signals.attrs = {**attrs, "title": "simulated gearbox responses (thesis ch. 4)"}
        signals.attrs.update(provenance)
        yield signals.load()


with ExitStack() as files:
    chunks = [
        files.enter_context(xr.open_dataset(path, engine="netcdf4"))
        for path in snakemake.input.chunks
    ]
    # The attributes every chunk agrees on (xr.concat's combine_attrs="drop_conflicts").
    attrs = dict(chunks[0].attrs)
    for chunk in chunks[1:]:
        attrs = {k: v for k, v in attrs.items() if k in chunk.attrs and chunk.attrs[k] == v}
    fits = xr.concat([chunk[FIT_VARIABLES] for chunk in chunks], dim="crack_level")
    fits = with_crack_coords(fits)
    fits.attrs = {"title": "Fourier fits of the mesh stiffness (eqs 4.8-4.9)", **provenance}
    io.write_netcdf(fits, snakemake.output.fourier)
    io.write_netcdf_concatenated(
        signal_chunks(chunks, attrs), snakemake.output.signals, "crack_level"
    )
