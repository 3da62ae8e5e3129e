"""The study report: each section of ``notebooks/study_report.ipynb`` as a function.

:func:`load` reads a study's result files from ``results_dir/study/`` once (a missing file
becomes a note, not an error); each section function takes the loaded :class:`StudyResults` and
returns the section's :class:`Markdown`, which a notebook cell shows rendered.  The notebook's
code cells are one call each, so the report's logic lies here, linted and tested.

Figures are not embedded: a section links each PNG relative to the study's directory
(``figures/fig_3_2.png``), where the workflow writes ``report.ipynb`` and ``report.html``, so a
redrawn figure shows in the report without rebuilding it.  The readings under the figures
(:mod:`gearcrack.study.report_readings`) and every other number are computed from the result
files; the only numbers typed in are the thesis's, labelled as such.
"""

from __future__ import annotations

import inspect
import math
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import xarray as xr

from gearcrack import io
from gearcrack.level_dim import level_dim
from gearcrack.study import report_readings as rr
from gearcrack.study import report_readings_ch5 as ch5
from gearcrack.study import stages
from gearcrack.study.report_detection import earliest_section
from gearcrack.study.report_noise import noise_section
from gearcrack.study.report_text import Markdown, Rows, figure_image, md_table, note

__all__ = [
    "DATASETS",
    "READINGS",
    "StudyResults",
    "detection_section",
    "earliest_section",
    "figure_reading",
    "figures_section",
    "gearbox_section",
    "load",
    "noise_section",
    "study_section",
    "validation_section",
]

DATASETS = ("stiffness", "signals", "fourier", "residuals", "indicators")
"""The study's NetCDF result files the report reads, ``{name}.nc``, in the order it notes them."""

#: Figure name to its reading; each reading's parameters name the result files it reads
#: (``detection``, the rows of detection.csv, may be missing; the others are required).
READINGS: dict[str, Callable[..., str]] = {
    "fig_3_2": rr.read_fig_3_2,
    "fig_3_7": rr.read_fig_3_7,
    "fig_3_12": rr.read_fig_3_12,
    "fig_4_3": rr.read_fig_4_3,
    "fig_4_4": rr.read_fig_4_4,
    "fig_4_5": rr.read_fig_4_5,
    "fig_4_6": rr.read_fig_4_6,
    "fig_4_7": rr.read_fig_4_7,
    "fig_4_8": rr.read_fig_4_8,
    "fig_4_9": rr.read_fig_4_9,
    "fig_4_10": rr.read_fig_4_10,
    **{f"fig_5_{n}": getattr(ch5, f"read_fig_5_{n}") for n in range(1, 13)},
}
_OPTIONAL = ("detection",)

#: What each dynamics.method does, for the study section (keys: the schema's methods).
METHODS = {
    "periodic": "the periodic steady state computed directly over one shaft revolution "
    "(exponential midpoint rule), then sampled",
    "settle": "integrated from the static equilibrium through a settling time "
    "(exponential midpoint rule)",
    "bdf": "integrated with SciPy's BDF solver and the analytic Jacobian",
    "bdf_absolute": "all 12 states in absolute coordinates integrated with a BDF solver from "
    "t = 0 without settling, as the thesis's ode15s most likely did",
}
_THESIS_FIGURE = re.compile(r"fig_\d+_\d+")  # fig_<chapter>_<number>; noise figures apart


@dataclass(frozen=True, eq=False)
class StudyResults:
    """The result files of one study, read once by :func:`load`.

    Attributes
    ----------
    study
        Study name.
    directory
        ``results_dir/study``, as the report names it.
    datasets
        Each name of :data:`DATASETS` to its dataset, None when the file is missing.
    detection, validation, noise_detection
        Rows of ``detection.csv``, ``validation.csv`` and ``noise_detection.csv`` (None when
        missing).
    detection_md, validation_md
        Text of ``detection.md`` and ``validation.md`` (None when missing).
    noise
        ``noise.nc`` (None when missing).
    figures
        The figures the workflow draws for a study (:data:`gearcrack.study.stages.FIGURES`),
        sorted: linked whether or not drawn yet, so the report does not depend on the figure
        jobs (which may run after it) and is the same however the run was ordered.
    notes
        Notes on the missing files that the whole report needs (shown by the notebook's first
        cell).
    """

    study: str
    directory: Path
    datasets: Mapping[str, xr.Dataset | None]
    detection: Rows | None
    detection_md: str | None
    validation: Rows | None
    validation_md: str | None
    noise: xr.Dataset | None
    noise_detection: Rows | None
    figures: tuple[str, ...]
    notes: tuple[str, ...]

    def data(self) -> dict[str, Any]:
        """Result file name to its content: the datasets and ``detection``."""
        return {**self.datasets, "detection": self.detection}

    def _ipython_display_(self) -> None:
        """Show the notes on missing files in a notebook (nothing when there are none)."""
        if self.notes:
            from IPython.display import display  # noqa: PLC0415 -- only inside IPython

            display(Markdown.of(*self.notes))


def _read_rows(path: Path) -> Rows | None:
    """Rows of the CSV file ``path`` (None when it is missing)."""
    if not path.is_file():
        return None
    return io.read_rows_csv(path)


def _read_text(path: Path) -> str | None:
    """Text of ``path`` (None when it is missing)."""
    return path.read_text(encoding="utf-8") if path.is_file() else None


def _read_dataset(path: Path) -> xr.Dataset | None:
    """``path`` read into memory (None when it is missing)."""
    return xr.load_dataset(path, engine="netcdf4") if path.is_file() else None


def load(study: str, results_dir: str | Path) -> StudyResults:
    """Read the result files of ``study`` in ``results_dir/study/`` that the report shows.

    Parameters
    ----------
    study
        Study name.
    results_dir
        Directory of the studies' results (``results``).

    Returns
    -------
    StudyResults
        Every file read once; a missing one is None, and the datasets and ``detection.csv``
        missing get a note.
    """
    directory = Path(results_dir) / study
    datasets = {name: _read_dataset(directory / f"{name}.nc") for name in DATASETS}
    notes = [
        note(
            f"`{directory / f'{name}.nc'}` is missing: the parts of this report that need it "
            "are skipped."
        )
        for name, dataset in datasets.items()
        if dataset is None
    ]
    detection = _read_rows(directory / "detection.csv")
    if detection is None:
        notes.append(note(f"`{directory / 'detection.csv'}` is missing: no detection summary."))
    return StudyResults(
        study=study,
        directory=directory,
        datasets=datasets,
        detection=detection,
        detection_md=_read_text(directory / "detection.md"),
        validation=_read_rows(directory / "validation.csv"),
        validation_md=_read_text(directory / "validation.md"),
        noise=_read_dataset(directory / "noise.nc"),
        noise_detection=_read_rows(directory / "noise_detection.csv"),
        figures=tuple(sorted(stages.FIGURES)),
        notes=tuple(notes),
    )


def _demoted(text: str) -> str:
    """Markdown of the workflow, its headings demoted below this report's (``#`` -> ``####``)."""
    return re.sub(r"^(#+) ", r"###\1 ", text, flags=re.MULTILINE)


# --- the study and the gearbox -----------------------------------------------------------------
def study_section(results: StudyResults) -> Markdown:
    """The study: how it was simulated, and the provenance of each result file.

    Parameters
    ----------
    results
        The study's result files (:func:`load`).

    Returns
    -------
    Markdown
        A paragraph and the provenance table (file, title, gearcrack version, commit, settings
        hash), or a note when no result file exists.
    """
    datasets = {name: ds for name, ds in results.datasets.items() if ds is not None}
    if not datasets:
        return Markdown(
            note(
                f"No result files in `{results.directory}`: run the workflow for study "
                f"`{results.study}` first."
            )
        )
    signals, indicators = datasets.get("signals"), datasets.get("indicators")
    lines = [f"Study **`{results.study}`**, results in `{results.directory}`."]
    if signals is not None:
        method = signals.attrs.get("method", "?")
        lines.append(
            f"The vibration was simulated with `method = {method}`: "
            f"{METHODS.get(method, 'see the study settings')}."
        )
    if indicators is not None:
        lines.append(
            f"The indicators are computed from `{indicators.attrs['signal_variable']}` at "
            f"{indicators.sizes[level_dim(indicators)]} crack levels."
        )
    rows = [
        (
            f"`{name}.nc`",
            ds.attrs.get("title", ""),
            ds.attrs.get("gearcrack_version", "?"),
            f"`{str(ds.attrs.get('git_commit', '?'))[:12]}`",
            f"`{str(ds.attrs.get('config_sha256', '?'))[:12]}`",
        )
        for name, ds in datasets.items()
    ]
    return Markdown.of(
        " ".join(lines),
        "Provenance of the result files (settings hash: of the settings sections each stage "
        "depends on):\n\n"
        + md_table(["file", "content", "gearcrack", "commit", "settings hash"], rows),
    )


def _stiffness_rows(stiffness: xr.Dataset) -> list[tuple[str, str]]:
    """The gear pair and the crack of ``stiffness.nc`` (thesis Table 3.1, eq 3.26)."""
    a = stiffness.attrs
    n1, n2 = int(a["pinion_teeth"]), int(a["gear_teeth"])
    levels = stiffness[level_dim(stiffness)].to_numpy()
    return [
        ("teeth, pinion / gear", f"{n1} / {n2} (ratio {n2 / n1:.4f})"),
        ("module", f"{a['module'] * rr.MM:g} mm"),
        ("pressure angle", f"{math.degrees(a['pressure_angle']):.2f}°"),
        ("contact ratio", f"{a['contact_ratio']:.4f}"),
        (
            "base radius, pinion / gear",
            f"{a['base_radius_pinion'] * rr.MM:.3f} / {a['base_radius_gear'] * rr.MM:.3f} mm",
        ),
        ("crack angle ν", f"{math.degrees(a['crack_angle']):.1f}°"),
        ("q1,max (eq 3.26)", f"{a['q1_max'] * rr.MM:.3f} mm"),
        ("full crack length 2 q1,max", f"{a['full_crack_length'] * rr.MM:.3f} mm"),
        ("Case 1/2 boundary q1", f"{a['case12_boundary_q1'] * rr.MM:.3f} mm"),
        ("Case 3/4 boundary q2", f"{a['case34_boundary_q2'] * rr.MM:.3f} mm"),
        (
            "cracked pinion tooth",
            f"{int(a['cracked_tooth'])} (enters contact at θ1 = "
            f"{a['cracked_tooth_mesh_start']:.4f} rad)",
        ),
        ("Hertzian contact stiffness", f"{a['hertz_stiffness']:.4g} N/m"),
        ("crack levels", f"{levels.size}, from {levels.min():g} % to {levels.max():.2f} %"),
    ]


def _signals_rows(signals: xr.Dataset) -> list[tuple[str, str]]:
    """The operating point, the record and the modelling switches of ``signals.nc``."""
    a = signals.attrs
    fs = float(a["sample_rate"])
    n = signals.sizes["time"]
    rows = [
        ("mesh frequency fm", f"{a['mesh_frequency']:g} Hz"),
        ("shaft frequency f1", f"{a['shaft_frequency']:g} Hz"),
        (
            "record",
            f"{n} samples at {fs:g} Hz = {n / fs:g} s "
            f"({n / fs * a['shaft_frequency']:g} revolutions)",
        ),
        ("effective load torque", f"{a['effective_load_torque']:g} N m"),
        ("rigid-body acceleration", f"{a['rigid_acceleration']:.1f} rad/s²"),
    ]
    return rows + [
        (f"switch `{key}`", f"`{a[key]}`")
        for key in ("stiffness_model", "mesh_force_sign", "torque", "method")
        if key in a
    ]


def _indicators_rows(indicators: xr.Dataset) -> list[tuple[str, str]]:
    """The residual and threshold settings of ``indicators.nc`` (thesis sections 5.2, 5.3)."""
    a = indicators.attrs
    return [
        (
            "Method 1 removes",
            f"{int(a['n_mesh_harmonics'])} mesh and "
            f"{int(a['n_shaft_harmonics'])} shaft harmonics (`{a['method1_variant']}` variant)",
        ),
        ("FGP threshold", f"r̄ + {a['threshold_sigma']:g} σ0"),
    ]


def gearbox_section(results: StudyResults) -> Markdown:
    """The gear pair, the crack, the operating point and the modelling switches, as a table.

    Parameters
    ----------
    results
        The study's result files (:func:`load`); rows come from ``stiffness.nc``,
        ``signals.nc`` and ``indicators.nc``, each when present.

    Returns
    -------
    Markdown
        The quantity/value table, or a note when neither stiffness nor signals exist.
    """
    describe = {
        "stiffness": _stiffness_rows,
        "signals": _signals_rows,
        "indicators": _indicators_rows,
    }
    rows = [
        row
        for name, rows_of in describe.items()
        if results.datasets[name] is not None
        for row in rows_of(results.datasets[name])
    ]
    if not rows:
        return Markdown(
            note("Neither `stiffness.nc` nor `signals.nc` is available: no gearbox description.")
        )
    return Markdown(md_table(["quantity", "value"], rows))


# --- validation, figures, detection -------------------------------------------------------------
def validation_section(results: StudyResults) -> Markdown:
    """The validation against the thesis: ``validation.md``, else ``validation.csv`` as a table.

    Parameters
    ----------
    results
        The study's result files (:func:`load`).

    Returns
    -------
    Markdown
        ``validation.md`` with its headings demoted; without it a note, and the rows of
        ``validation.csv`` with a count per status when that file exists.
    """
    if results.validation_md is not None:
        return Markdown(_demoted(results.validation_md))
    parts = [
        note(
            f"No validation table for this study: `{results.directory / 'validation.md'}` is "
            "absent (run the validation rule to produce it)."
        )
    ]
    rows = results.validation
    if rows:
        header = list(rows[0])
        parts.append(
            f"From `{results.directory / 'validation.csv'}`:\n\n"
            + md_table(header, [[row[k] for k in header] for row in rows])
        )
    if rows and "status" in rows[0]:
        counts: dict[str, int] = {}
        for row in rows:
            counts[row["status"]] = counts.get(row["status"], 0) + 1
        parts.append(
            f"{len(rows)} compared quantities: "
            + ", ".join(f"{count} {status}" for status, count in sorted(counts.items()))
            + "."
        )
    return Markdown.of(*parts)


def figure_reading(fig: str, data: Mapping[str, Any]) -> str:
    """The reading of figure ``fig`` as Markdown, or a note why there is none.

    Parameters
    ----------
    fig
        Figure name (``fig_3_2``), a key of :data:`READINGS`.
    data
        Result file name to its content (:meth:`StudyResults.data`; None when missing).

    Returns
    -------
    str
        The reading, or an italic note: no reading written, a file missing, or the error the
        reading met (a reading must never stop the report).
    """
    if fig not in READINGS:
        return "*No reading is written for this figure.*"
    func = READINGS[fig]
    names = list(inspect.signature(func).parameters)
    missing = [name for name in names if name not in _OPTIONAL and data.get(name) is None]
    if missing:
        return "*No reading: " + ", ".join(f"`{name}`" for name in missing) + " missing.*"
    try:
        return func(*(data.get(name) for name in names))
    except Exception as error:  # any failure becomes a note: a reading must never stop the report
        return f"*No reading: {type(error).__name__}: {error}*"


def _figure_number(fig: str) -> tuple[int, ...]:
    """Thesis figure number of ``fig_3_12``: (3, 12), for sorting."""
    return tuple(int(part) for part in re.findall(r"\d+", fig))


def figures_section(results: StudyResults) -> Markdown:
    """Every thesis figure of the study in the thesis's order, linked, each with its reading.

    Parameters
    ----------
    results
        The study's result files (:func:`load`).

    Returns
    -------
    Markdown
        Per figure ``fig_<chapter>_<number>.png`` a heading, the image linked relative to the
        report, and its reading (:func:`figure_reading`); a note when there is none.
    """
    figures = sorted(
        (fig for fig in results.figures if _THESIS_FIGURE.fullmatch(fig)), key=_figure_number
    )
    if not figures:
        return Markdown(note(f"No figures in `{results.directory / 'figures'}`."))
    data = results.data()
    parts = []
    for fig in figures:
        number = ".".join(str(part) for part in _figure_number(fig))
        parts += [
            f"### Figure {number}",
            figure_image(fig, results.study),
            figure_reading(fig, data),
        ]
    return Markdown.of(*parts)


def detection_section(results: StudyResults) -> Markdown:
    """Our version of the thesis's Table 5.1: ``detection.md``, headings demoted, or a note."""
    if results.detection_md is None:
        return Markdown(note(f"`{results.directory / 'detection.md'}` is missing."))
    return Markdown(_demoted(results.detection_md))
