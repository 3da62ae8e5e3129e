"""Checks of a stage's inputs: made by this study, from the settings it depends on, readable.

Every NetCDF file the workflow writes carries :func:`gearcrack.io.provenance` attributes: the
study's name and the SHA-256 of the settings sections its stage depends on (``config_sha256``).
A stage script opens each upstream file through :func:`open_checked`, which refuses a file of
another study (copied in by hand), a stale file (older settings, e.g. after ``touch``) or a
corrupt one, with a one-line message naming the file and how to rebuild it, and no traceback.
"""

from __future__ import annotations

import logging
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from gearcrack.io import config_hash

#: The settings sections each stage's outputs depend on (themselves and upstream); their hash,
#: with the gearbox file's content (``gearbox_file``), is the outputs' ``config_sha256``.
STAGE_SECTIONS: dict[str, tuple[str, ...]] = {
    "stiffness": ("gearbox", "crack", "stiffness"),
    "simulate": ("gearbox", "crack", "stiffness", "fourier", "dynamics", "record"),
    "indicators": ("gearbox", "crack", "stiffness", "fourier", "dynamics", "record", "analysis"),
    "noise": (
        "gearbox",
        "crack",
        "stiffness",
        "fourier",
        "dynamics",
        "record",
        "analysis",
        "noise",
    ),
}

#: The rule that writes a file of each name, and the stage whose settings it records.
PRODUCERS: dict[str, tuple[str, str]] = {
    "stiffness.nc": ("stiffness", "stiffness"),
    "signals.nc": ("gather_signals", "simulate"),
    "fourier.nc": ("gather_signals", "simulate"),
    "residuals.nc": ("indicators", "indicators"),
    "indicators.nc": ("indicators", "indicators"),
    "noise.nc": ("noise", "noise"),
}


class InputError(ValueError):
    """An input file a stage cannot use; the message names the file and how to rebuild it."""


def producer(path: str | Path) -> tuple[str, str]:
    """The rule that writes ``path`` and the stage whose settings it records.

    A chunk ``signals/CHUNK.nc`` is written by ``simulate``; a ``by_signal/VAR/`` file by
    ``indicators_by_signal`` (with the indicators stage's settings).
    """
    path = Path(path)
    if path.parent.name == "signals":
        return "simulate", "simulate"
    rule, stage = PRODUCERS.get(path.name, ("", ""))
    if "by_signal" in path.parts:
        return "indicators_by_signal", stage
    return rule, stage


def stage_hash(settings: Mapping[str, Any], stage: str) -> str | None:
    """The ``config_sha256`` a file of ``stage`` made with ``settings`` carries.

    ``settings`` are a downstream stage's (a superset of the sections ``stage`` depends on,
    with ``gearbox_file``); None when they lack a section ``stage`` depends on.
    """
    keys = (*STAGE_SECTIONS[stage], "gearbox_file")
    if any(key not in settings for key in keys):
        return None
    return config_hash({key: settings[key] for key in keys})


def _rebuild(path: str | Path, rule: str) -> str:
    command = f"snakemake -j2 --forcerun {rule}" if rule else "snakemake -j2"
    return f"delete it (or run `{command}`) to rebuild it"


def provenance_problems(
    attrs: Mapping[str, Any],
    path: str | Path,
    study: str,
    settings: Mapping[str, Any] | None = None,
) -> list[str]:
    """Why the file ``path`` with global attributes ``attrs`` is not an input of ``study``.

    With ``settings`` (the reading stage's), its ``config_sha256`` must also be the hash of
    the sections its stage depends on (:func:`stage_hash`).
    """
    rule, stage = producer(path)
    found = attrs.get("study")
    if found is None or "config_sha256" not in attrs:
        return [f"{path}: has no provenance (not written by this workflow); {_rebuild(path, rule)}"]
    if found != study:
        return [
            f"{path}: made by study {found}, not {study} (copied from another study?); "
            f"{_rebuild(path, rule)}"
        ]
    expected = stage_hash(settings, stage) if settings is not None and stage else None
    if expected is not None and attrs["config_sha256"] != expected:
        return [
            f"{path}: made with other settings than study {study}'s current ones (stale, e.g. "
            f"restored or touched); {_rebuild(path, rule)}"
        ]
    return []


def open_checked(
    path: str | Path,
    study: str,
    settings: Mapping[str, Any] | None = None,
    load: bool = False,
):
    """Open (or with ``load``, read) the NetCDF input ``path`` of ``study``, checked.

    Exits the job with a one-line message (to the terminal and the rule's log), no traceback,
    if the file is corrupt or :func:`provenance_problems` finds it is not this study's.
    """
    try:
        return check_dataset(path, study, settings, load)
    except InputError as err:
        refuse(str(err))


def check_dataset(
    path: str | Path,
    study: str,
    settings: Mapping[str, Any] | None = None,
    load: bool = False,
):
    """:func:`open_checked` raising :class:`InputError` instead of exiting."""
    import xarray as xr  # noqa: PLC0415 (jobs only)

    rule, _ = producer(path)
    try:
        dataset = (xr.load_dataset if load else xr.open_dataset)(path, engine="netcdf4")
    except (OSError, ValueError, RuntimeError, KeyError) as err:
        raise InputError(f"{path}: corrupt ({_reason(err)}): {_rebuild(path, rule)}") from err
    problems = provenance_problems(dataset.attrs, path, study, settings)
    if problems:
        dataset.close()
        raise InputError(problems[0])
    return dataset


def _reason(err: BaseException) -> str:
    text = str(err).strip().splitlines()
    return text[0][:200] if text else type(err).__name__


def refuse(message: str) -> None:
    """End a job with ``message`` on the terminal and in its log, exit status 1."""
    logging.getLogger("gearcrack").error("%s", message)
    print(f"Input error: {message}", file=sys.__stderr__, flush=True)
    raise SystemExit(1)
