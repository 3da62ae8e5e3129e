"""Writing results: deterministic NetCDF (written whole or not at all), PNG and CSV files.

The provenance attributes of a file come from :meth:`gearcrack.settings.StageSettings.provenance`.
"""

from __future__ import annotations

import csv
import os
from collections.abc import Iterable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import xarray as xr


def write_netcdf(dataset: xr.Dataset, path: str | Path) -> None:
    """Write ``dataset`` to ``path`` via a temporary file, so a failure leaves no partial file."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    dataset.to_netcdf(tmp, engine="netcdf4")
    os.replace(tmp, path)


def write_netcdf_concatenated(parts: Iterable[xr.Dataset], path: str | Path, dim: str) -> None:
    """Write ``xr.concat(parts, dim, data_vars="minimal")`` part by part: memory holds one part.

    The first part is written by xarray with ``dim`` unlimited (so encoding and attributes are
    xarray's, the dataset's attributes the first part's); every later part is appended to the
    variables that have ``dim``.  The variables without ``dim`` are the first part's and must
    be equal in every part.  Written via a temporary file, as :func:`write_netcdf`.

    Raises
    ------
    ValueError
        If ``parts`` is empty, or a part's variables differ from the first part's in name or
        dimensions, or a variable without ``dim`` differs between parts.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    parts = iter(parts)
    first = next(parts, None)
    if first is None:
        raise ValueError("write_netcdf_concatenated: no parts to write")
    first.to_netcdf(tmp, engine="netcdf4", unlimited_dims=[dim])
    try:
        _append_parts(tmp, first, parts, dim)
    except BaseException:
        tmp.unlink()
        raise
    os.replace(tmp, path)


def _append_parts(path: Path, first: xr.Dataset, parts: Iterator[xr.Dataset], dim: str) -> None:
    """Append ``parts`` along ``dim`` to the file ``path`` that holds ``first``."""
    import netCDF4  # noqa: PLC0415 (only the gather job writes this way)

    layout = {name: variable.dims for name, variable in first.variables.items()}
    offset = first.sizes[dim]
    with netCDF4.Dataset(path, "a") as out:
        for number, part in enumerate(parts, start=1):
            if {name: variable.dims for name, variable in part.variables.items()} != layout:
                raise ValueError(f"part {number} has other variables or dimensions than part 0")
            size = part.sizes[dim]
            for name, variable in part.variables.items():
                if dim not in variable.dims:
                    if not variable.equals(first.variables[name]):
                        raise ValueError(f"part {number}: {name} (without {dim}) differs")
                    continue
                values = variable.values
                if values.dtype.kind == "U":  # xarray stores strings as variable-length
                    values = values.astype(object)
                index = tuple(
                    slice(offset, offset + size) if d == dim else slice(None) for d in variable.dims
                )
                out.variables[name][index] = values
            offset += size


def save_figure(figure, path: str | Path) -> None:
    """Save a matplotlib figure as PNG without metadata that changes between runs."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, format="png", metadata={"Software": None})


def write_rows_csv(
    rows: Sequence[Mapping[str, Any]], path: str | Path, fields: Sequence[str]
) -> None:
    """Write table rows as CSV: floats to 6 significant digits, None as an empty cell."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(fields), lineterminator="\n")
        writer.writeheader()
        for row in rows:
            writer.writerow({key: _csv_cell(row[key]) for key in fields})


def write_lines(lines: Sequence[str], path: str | Path) -> None:
    """Write text lines (a Markdown table, say) to ``path``, each ended by a newline."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")


def _csv_cell(value: Any) -> Any:
    if value is None:
        return ""
    return f"{value:.6g}" if isinstance(value, float) else value
