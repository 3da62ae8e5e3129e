"""Gather the per-chunk simulations into signals.nc and fourier.nc (dims crack_level, ...).

Run by Snakemake (rule ``gather_signals``).  The signals are written one chunk at a time, so
the job holds one chunk in memory however many crack levels the study has.
"""

import time
from contextlib import ExitStack

import xarray as xr

from gearcrack import io, pipeline
from gearcrack.provenance import open_checked

log = io.rule_log(snakemake.log[0], "gather_signals")
start = time.perf_counter()
# guards: refuses a foreign, stale or corrupt input with a one-line message
stiffness = open_checked(
    snakemake.input.stiffness, snakemake.params.study, snakemake.params.settings, load=True
)
provenance = io.provenance(snakemake.params.settings, snakemake.params.study)


def signal_chunks(chunks, attrs):
    """Each chunk's signals, read one chunk at a time."""
    for number, (path, chunk) in enumerate(zip(snakemake.input.chunks, chunks, strict=True), 1):
        signals = pipeline.signals_part(chunk, stiffness)
        signals.attrs = {**attrs, "title": "simulated gearbox responses (thesis ch. 4)"}
        signals.attrs.update(provenance)
        yield signals.load()
        log.info(
            "chunk %d of %d: %s, %d levels %.2f-%.2f %%",
            number,
            len(chunks),
            path,
            signals.sizes["crack_level"],
            float(signals["crack_level"][0]),
            float(signals["crack_level"][-1]),
        )


with ExitStack() as files:
    chunks = [
        # guards: each chunk checked like the stiffness
        files.enter_context(open_checked(path, snakemake.params.study, snakemake.params.settings))
        for path in snakemake.input.chunks
    ]
    # The attributes every chunk agrees on (xr.concat's combine_attrs="drop_conflicts").
    attrs = dict(chunks[0].attrs)
    for chunk in chunks[1:]:
        attrs = {k: v for k, v in attrs.items() if k in chunk.attrs and chunk.attrs[k] == v}
    fits = xr.concat([chunk[pipeline.FIT_VARIABLES] for chunk in chunks], dim="crack_level")
    fits = pipeline.fits_part(fits, stiffness)
    fits.attrs = {"title": "Fourier fits of the mesh stiffness (eqs 4.8-4.9)", **provenance}
    io.write_netcdf(fits, snakemake.output.fourier)
    worst = fits["fit_error_eq49"].where(fits["crack_level"] > 0)
    log.info(
        "wrote %s: %d levels; relative fit error eq 4.8 healthy %.3g, eq 4.9 cracked at most "
        "%.3g (%.2f %%)",
        snakemake.output.fourier,
        fits.sizes["crack_level"],
        float(fits["fit_error_eq48"][0]),
        float(worst.max()),
        float(worst.idxmax()),
    )
    io.write_netcdf_concatenated(
        signal_chunks(chunks, attrs), snakemake.output.signals, "crack_level"
    )
log.info("wrote %s in %.1f s", snakemake.output.signals, time.perf_counter() - start)
