"""A sweep's points gathered -> points.csv, summary.nc, summary.csv (gearcrack.study.sweep).

Run by Snakemake (rule ``sweep_summary``); the axes and the points' positions arrive through
``snakemake.params.layout``.
"""

from pathlib import Path

import xarray as xr

from gearcrack import io
from gearcrack.study import sweep, sweep_summary
from gearcrack.study.provenance import open_checked
from gearcrack.study.settings import provenance

log = io.rule_log(snakemake.log[0], "sweep_summary")

layout = snakemake.params.layout
axes = [
    sweep.Axis(a["name"], tuple(a["keys"]), tuple(tuple(v) for v in a["values"]))
    for a in layout["axes"]
]
points = [(p["id"], tuple(p["index"])) for p in layout["points"]]
inputs = snakemake.input


def point_study(path):
    """The study a point's file belongs to: sweeps/SWEEP/points/ID."""
    return Path(path).parent.relative_to("results").as_posix()


def trend_changes(path):
    """The indicator changes of a point (only the attributes of a point without steady state)."""
    with open_checked(path, point_study(path)) as data:
        if not data.attrs.get("steady_state", 1):
            return xr.Dataset(attrs=data.attrs)
        return data[["indicator_change", "trend_level"]].load()


def modes(path):
    with open_checked(path, point_study(path)) as data:
        mesh = int(data.attrs["mesh_mode"])
        return {
            "mesh_frequency": float(data.attrs["mesh_frequency"]),
            "natural_frequency": data["natural_frequency"].to_numpy(),
            "damping_ratio": data["damping_ratio"].to_numpy(),
            "mesh_mode": None if mesh < 0 else mesh,
        }


summary = sweep_summary.summary_dataset(
    axes,
    points,
    [io.read_rows_csv(path) for path in inputs.detection],
    [trend_changes(path) for path in inputs.indicators],
    [modes(path) for path in inputs.modes],
)
summary.attrs = {
    "title": f"sweep {snakemake.params.sweep}: earliest detection and indicator trends",
    "sweep": snakemake.params.sweep,
    **provenance(f"sweeps/{snakemake.params.sweep}", layout),
}
io.write_netcdf(summary, snakemake.output.summary)
rows = sweep.points_rows(axes, points)
io.write_rows_csv(rows, snakemake.output.points, list(rows[0]))
rows = sweep_summary.summary_rows(summary)
io.write_rows_csv(rows, snakemake.output.csv, list(rows[0]))
log.info(
    "%d points on axes %s; %d without a steady state; wrote %s, %s, %s",
    len(points),
    ", ".join(f"{a.name} ({len(a)})" for a in axes),
    int((~summary["steady_state"]).sum()),
    snakemake.output.points,
    snakemake.output.summary,
    snakemake.output.csv,
)
