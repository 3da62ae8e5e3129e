"""Writing results: deterministic files (NetCDF, PNG, CSV, Markdown) written atomically.

Every output is written to a temporary file beside it (``NAME.tmp.PID``) and renamed into
place when complete, so a crash or ``kill -9`` never leaves a partial file at an output's path;
:func:`remove_stale_temporaries` deletes what a killed process left behind.  The provenance
attributes of a file come from :meth:`gearcrack.study.settings.StageSettings.provenance`.
"""

from __future__ import annotations

import csv
import logging
import os
import re
import sys
from collections.abc import Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # xarray only in annotations: the workflow's parse stays light
    import xarray as xr

#: A rule log's lines: milliseconds since the job started, level, logger, message.
LOG_FORMAT = "%(relativeCreated)7.0f ms  %(levelname)s  %(name)s: %(message)s"


def rule_log(path: str | Path, name: str) -> logging.Logger:
    """A workflow script's logger, writing to its rule's log file ``path``.

    INFO and above, each line stamped with the milliseconds since the process started; Python
    warnings and uncaught tracebacks (``sys.stderr``) go to the same file, so the log shows
    what the job computed and anything that went wrong.  The science modules log through
    ``logging.getLogger(__name__)`` and appear here too.
    """
    stream = open(path, "w", buffering=1, encoding="utf-8")  # noqa: SIM115 (lives as long as the job)
    sys.stderr = stream
    logging.basicConfig(
        stream=stream,
        level=logging.INFO,
        format=LOG_FORMAT,
        force=True,
    )
    logging.captureWarnings(True)
    return logging.getLogger(name)


_TEMPORARY = re.compile(r"^(?P<name>.+)\.tmp\.(?P<pid>\d+)$")


def temporary_path(path: str | Path) -> Path:
    """Where ``path`` is written before it is renamed into place (same directory)."""
    path = Path(path)
    return path.with_name(f"{path.name}.tmp.{os.getpid()}")


@contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """A temporary path beside ``path`` to write it through.

    The file is renamed to ``path`` when the block completes and deleted if it raises; the
    directory is created.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = temporary_path(path)
    try:
        yield tmp
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    os.replace(tmp, path)


def write_text(path: str | Path, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")


def stale_temporaries(root: str | Path) -> list[Path]:
    """Temporary files under ``root`` whose writing process no longer runs (sorted)."""
    stale = []
    for candidate in Path(root).rglob("*.tmp.*"):
        match = _TEMPORARY.match(candidate.name)
        if match and candidate.is_file() and not _running(int(match.group("pid"))):
            stale.append(candidate)
    return sorted(stale)


def remove_stale_temporaries(root: str | Path) -> list[Path]:
    """Delete :func:`stale_temporaries` under ``root``; returns what was deleted."""
    stale = stale_temporaries(root)
    for path in stale:
        path.unlink(missing_ok=True)
    return stale


def _running(pid: int) -> bool:
    """Whether a process with id ``pid`` exists."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def write_netcdf(dataset: xr.Dataset, path: str | Path) -> None:
    """Write ``dataset`` to ``path`` atomically (a failure leaves no partial file)."""
    with atomic_path(path) as tmp:
        dataset.to_netcdf(tmp, engine="netcdf4")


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
    parts = iter(parts)
    first = next(parts, None)
    if first is None:
        raise ValueError("write_netcdf_concatenated: no parts to write")
    with atomic_path(path) as tmp:
        first.to_netcdf(tmp, engine="netcdf4", unlimited_dims=[dim])
        _append_parts(tmp, first, parts, dim)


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
    with atomic_path(path) as tmp:
        figure.savefig(tmp, format="png", metadata={"Software": None})


def write_rows_csv(
    rows: Sequence[Mapping[str, Any]], path: str | Path, fields: Sequence[str]
) -> None:
    """Write table rows as CSV: floats to 6 significant digits, None as an empty cell."""
    with atomic_path(path) as tmp, tmp.open("w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(fields), lineterminator="\n")
        writer.writeheader()
        for row in rows:
            writer.writerow({key: _csv_cell(row[key]) for key in fields})


def read_rows_csv(path: str | Path) -> list[dict[str, str]]:
    """The rows of a CSV file with a header (:func:`write_rows_csv`'s), as strings by column."""
    with open(path, newline="", encoding="utf-8") as handle:
        return list(csv.DictReader(handle))


def write_lines(lines: Sequence[str], path: str | Path) -> None:
    """Write text lines (a Markdown table, say) to ``path`` atomically, each ended by a newline."""
    write_text(path, "\n".join(lines) + "\n")


def _csv_cell(value: Any) -> Any:
    if value is None:
        return ""
    return f"{value:.6g}" if isinstance(value, float) else value
