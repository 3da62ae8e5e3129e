"""The workflow's stage graph, declared once: every stage, what it writes, reads and depends on.

A stage is one Snakemake rule.  Its row (:class:`Stage`) holds the rule's name, its outputs
(paths under its family's directory, e.g. ``results/{study}/``), the settings sections its own
code reads, the stages whose outputs it reads, the code it runs (a script of
``workflow/scripts/`` or a package module) and its memory model.  From the table alone follow:

* the settings a stage depends on: its own sections and every upstream stage's
  (:func:`sections`), which the rule's params carry, the outputs record and hash
  (:mod:`gearcrack.study.provenance`) and the Python API computes with;
* the rule that writes a file (:func:`producer`), for the messages that say how to rebuild it;
* a study's default targets (:func:`study_targets`), what `snakemake -j2` builds of it;
* each job's memory (:func:`peak_mb`) and each study's output size (:func:`output_bytes`),
  which the rules request from a cluster and the front office checks before any job runs;
* the code a job runs (its row's script or modules, followed through the package by
  :func:`gearcrack.study.code.code_closure`), which the rules take as inputs, so that editing
  package code reruns exactly the stages that run it.

The Snakefile checks its rules against the table when it is read (:func:`rule_problems`): a
stage without its rule, or a rule whose outputs differ from its row, stops the workflow.

Adding a stage: a row here, a rule in ``workflow/rules/`` that takes its outputs, params,
inputs, code and resources from the row (``stage_outputs``, ``stage_settings`` and the other
helpers of ``common.smk``), and a thin script that calls the package.
"""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from gearcrack.signals.campaign import NOISY_INDICATORS, NOISY_SIGNALS
from gearcrack.study.resources import (
    MEMORY_MARGIN,
    StudySize,
    simulate_peak_mb,
    stiffness_peak_mb,
)
from gearcrack.study.settings import SECTIONS

#: Where each family's files live (the root of a stage's output paths).
ROOTS = {
    "study": "results/{study}",
    "sweep_point": "results/sweeps/{sweep}/points/{point}",
    "sweep": "results/sweeps/{sweep}",
    "measurement": "results/measurements/{measurement}",
}

Memory = Callable[[StudySize | None, float], float]
"""A memory model: the peak [MB] of a job from its study's sizes (None for a job of no single
study, such as a sweep's summary) and its inputs' size [MB]."""


def line(fixed_mb: float, per_input: float) -> Memory:
    """The memory model ``fixed_mb + per_input x input MB`` (measured lines, see below)."""
    return lambda _size, input_mb: fixed_mb + per_input * input_mb


def fixed(peak_mb: float) -> Memory:
    """A memory model that does not grow with the study: the measured peak."""
    return lambda _size, _input_mb: peak_mb


@dataclass(frozen=True)
class Stage:
    """One stage of the workflow: one rule (see the module docstring)."""

    rule: str
    """The Snakemake rule's name."""
    outputs: Mapping[str, str]
    """Output name -> path under the family's root (``ROOTS``), wildcards in braces."""
    sections: tuple[str, ...] = ()
    """The settings sections the stage's own code reads (:data:`SECTIONS`)."""
    reads: tuple[str, ...] = ()
    """The stages whose outputs it reads (rule names)."""
    script: str | None = None
    """Its script in ``workflow/scripts/``, or None."""
    modules: tuple[str, ...] = ()
    """The package modules it runs besides its script's imports (a ``python -m`` job; modules
    imported by name)."""
    memory: Memory = field(default=fixed(200.0))
    """Its memory model (peak MB; the rule requests :data:`MEMORY_MARGIN` times it)."""
    family: str = "study"
    """Which directory it writes to (``ROOTS``)."""
    default_target: bool = True
    """Whether its outputs are among a study's default targets (not intermediate files, not a
    family with a target of its own)."""

    @property
    def root(self) -> str:
        """The directory pattern its output paths are relative to."""
        return ROOTS[self.family]

    def paths(self) -> dict[str, str]:
        """The output patterns with their root, by output name."""
        return {name: f"{self.root}/{path}" for name, path in self.outputs.items()}


# --- memory models --------------------------------------------------------------------------
# Measured from the rules' benchmark files (max_rss) and each job's peak RSS (VmHWM) in studies
# whose signals are 5-83 MB (thesis, thesis_ode15s, example_metric, and the thesis with 144 crack
# levels or a 1 s record), on 2 loaded cores: where memory grows with the input, a line through
# the smallest peak measured (fixed) rising as steeply as the steepest measurement (per input MB).


def _stiffness_memory(size: StudySize, _input_mb: float) -> float:
    return stiffness_peak_mb(size.angle_samples, size.levels + size.sample_cracks, size.fe_table)


def _simulate_memory(size: StudySize, _input_mb: float) -> float:
    steps = size.samples_per_revolution * size.steps_per_sample
    return simulate_peak_mb(steps, size.levels_per_job * size.record_samples)


_INDICATORS_LINE = (107.0, 0.7)  # peak 107-164 MB for 5-83 MB of signals


def _noise_memory(size: StudySize, input_mb: float) -> float:
    # The campaign also holds every realization's indicator values, ~3 copies at once.
    return 133.0 + 3.0 * input_mb + 3 * output_bytes(size)["noise.nc"] / 1e6


def _sweep_point_memory(size: StudySize, _input_mb: float) -> float:
    # Every stage in one process: the simulation of all levels at once, then the indicators.
    whole = dataclasses.replace(size, levels_per_job=size.levels)
    signals_mb = output_bytes(size)["signals.nc"] / 1e6
    fixed_mb, per_input = _INDICATORS_LINE
    indicators = _simulate_memory(whole, 0.0) + per_input * signals_mb
    return max(_stiffness_memory(size, 0.0), indicators)


# --- the table ------------------------------------------------------------------------------
STAGES: tuple[Stage, ...] = (
    Stage(
        "stiffness",
        {"stiffness": "stiffness.nc"},
        ("gearbox", "crack", "fault", "stiffness"),
        script="stiffness.py",
        memory=_stiffness_memory,
    ),
    Stage(
        "simulate",
        {"chunk": "signals/{chunk}.nc"},
        ("gearbox", "fourier", "dynamics", "record"),
        ("stiffness",),
        script="simulate.py",
        memory=_simulate_memory,
        default_target=False,
    ),
    Stage(
        "gather_signals",
        {"signals": "signals.nc", "fourier": "fourier.nc"},
        (),
        ("stiffness", "simulate"),
        script="gather_signals.py",
        memory=line(120.0, 1.35),  # peak 119-231 MB for 6-85 MB of chunk files
    ),
    Stage(
        "indicators",
        {
            "residuals": "residuals.nc",
            "indicators": "indicators.nc",
            "indicators_thesis_variant": "indicators_thesis_variant.nc",
            "detection_csv": "detection.csv",
            "detection_md": "detection.md",
        },
        ("analysis",),
        ("gather_signals",),
        script="indicators.py",
        memory=line(*_INDICATORS_LINE),
    ),
    Stage(
        "indicators_by_signal",
        {
            "residuals": "by_signal/{variable}/residuals.nc",
            "indicators": "by_signal/{variable}/indicators.nc",
            "detection_csv": "by_signal/{variable}/detection.csv",
            "detection_md": "by_signal/{variable}/detection.md",
        },
        ("analysis",),
        ("gather_signals",),
        script="indicators.py",
        memory=line(*_INDICATORS_LINE),
    ),
    Stage(
        "noise",
        {
            "noise": "noise.nc",
            "detection_csv": "noise_detection.csv",
            "detection_md": "noise_detection.md",
        },
        ("analysis", "noise"),
        ("gather_signals",),
        script="noise.py",
        memory=_noise_memory,
    ),
    Stage(
        "validation",
        {"csv": "validation.csv", "md": "validation.md"},
        ("analysis", "validation"),
        ("stiffness", "gather_signals", "indicators"),
        script="validation.py",
        memory=line(140.0, 2.1),  # peak 140-325 MB for 20-88 MB of inputs
    ),
    Stage(
        "figure",
        {"png": "figures/{fig}.png"},
        modules=("gearcrack.figure_job", "gearcrack.plotting.server"),
        memory=fixed(209.0),  # peak 106-209 MB
    ),
    Stage(
        "report",
        {"notebook": "report.ipynb", "html": "report.html"},
        (),
        ("stiffness", "gather_signals", "indicators", "noise"),
        script="render_report.py",
        memory=line(305.0, 2.85),  # papermill and its kernel: 305-474 MB for 12-114 MB
    ),
    Stage(
        "sweep_point",
        {
            "stiffness": "stiffness.nc",
            "signals": "signals.nc",
            "fourier": "fourier.nc",
            "indicators": "indicators.nc",
            "modes": "modes.nc",
            "detection_csv": "detection.csv",
            "detection_md": "detection.md",
        },
        SECTIONS,
        script="sweep_point.py",
        memory=_sweep_point_memory,
        family="sweep_point",
    ),
    Stage(
        "sweep_modes",  # a full sweep's point: a study whose stiffness.nc it reads
        {"modes": "modes.nc"},
        SECTIONS,  # a point's files record every section (as sweep_point's)
        script="sweep_modes.py",
        family="sweep_point",
    ),
    Stage(
        "sweep_summary",
        {"points": "points.csv", "summary": "summary.nc", "csv": "summary.csv"},
        (),
        ("sweep_point",),
        script="sweep_summary.py",
        memory=line(150.0, 2.0),  # holds every point's indicator changes
        family="sweep",
    ),
    Stage(
        "sweep_figure",
        {"png": "figures/fig_sweep_{kind}.png"},
        (),
        ("sweep_summary",),
        script="sweep_figure.py",
        memory=fixed(209.0),
        family="sweep",
    ),
    Stage(
        "sweep_report",
        {"md": "report.md"},
        (),
        ("sweep_summary", "sweep_figure"),
        script="sweep_report.py",
        family="sweep",
    ),
)

# Crack mechanics (gearcrack.study.crack_stages; `snakemake -j2 crack_growth`, not the default
# target): the FE table of stress intensity factors and the growth by Paris' law.
STAGES += (
    Stage(
        "sif",
        {"sif": "sif.nc"},
        ("gearbox", "crack", "stiffness", "growth"),
        script="growth.py",
        memory=fixed(263.0),  # 85 s (thesis_fillet_foundation, 8 x 7)
        default_target=False,
    ),
    Stage(
        "growth",
        {"growth": "growth.nc", "figure": "figures/fig_growth.png"},
        ("growth",),
        ("sif", "stiffness", "gather_signals", "indicators"),
        script="growth.py",
        memory=fixed(147.0),  # 3.6 s
        default_target=False,
    ),
)

# Measured records (gearcrack.study.measurements): peaks measured on the spectraquest example (80
# records of 0.1 M samples, 32 MB of gzipped CSV) and a simulated measurement against the thesis
# study.  A job holds each sample about four times (the record, its angle-domain copy, an FFT's
# work arrays); a file holds a sample in 2 bytes at least (16-bit WAV): 16 x the input's MB.
STAGES += (
    Stage(
        "measurement_indicators",
        {
            "indicators": "indicators.nc",
            "tsa": "tsa.nc",
            "diagnosis": "diagnosis.csv",
        },
        script="measurement_indicators.py",
        memory=line(150.0, 16.0),  # 159-203 MB for the spectraquest records
        family="measurement",
    ),
    Stage(
        "measurement_estimate",
        {
            "estimate": "estimate.nc",
            "csv": "estimate.csv",
            "trajectory": "trajectory.csv",
        },
        reads=("gather_signals",),  # the estimate study's signals.nc
        script="measurement_estimate.py",
        memory=line(350.0, 16.0),  # the Monte Carlo's arrays besides the records: 180 MB
        family="measurement",
    ),
    Stage(
        "measurement_figure",
        {"png": "figures/fig_{mfig}.png"},
        reads=("measurement_indicators", "measurement_estimate"),
        script="measurement_figure.py",
        modules=tuple(  # the figures, imported by name
            f"gearcrack.plotting.fig_measurement_{name}"
            for name in ("zscores", "posterior", "trajectory")
        ),
        memory=fixed(229.0),  # 135-229 MB
        family="measurement",
    ),
    Stage(
        "measurement_record_figures",
        {"directory": "figures/records"},
        reads=("measurement_indicators",),
        script="measurement_record_figures.py",
        memory=fixed(174.0),
        family="measurement",
    ),
    Stage(
        "measurement_report",
        {"md": "report.md"},
        reads=("measurement_indicators", "measurement_figure", "measurement_record_figures"),
        script="measurement_report.py",
        memory=fixed(101.0),
        family="measurement",
    ),
)

# Sliding friction (gearcrack.dynamics.friction; a study with dynamics.friction on and a sweep
# over its coefficient have their own targets): the report and figure of a friction study, the
# loss and vibration summary of a friction sweep.  Each holds signals.nc as gather_signals does.
STAGES += (
    Stage(
        "friction_report",
        {"md": "friction.md", "csv": "friction.csv"},
        reads=("stiffness", "gather_signals", "indicators", "indicators_by_signal"),
        script="friction_report.py",
        memory=line(120.0, 1.35),
        default_target=False,
    ),
    Stage(
        "friction_figure",
        {"png": "figures/fig_friction.png"},
        reads=("stiffness", "gather_signals"),
        script="friction_figure.py",
        memory=line(120.0, 1.35),
        default_target=False,
    ),
    Stage(
        "friction_sweep",
        {
            "summary": "friction_summary.nc",
            "csv": "friction_summary.csv",
            "md": "friction_summary.md",
            "figure": "figures/fig_friction_sweep.png",
        },
        reads=("sweep_point",),
        script="friction_sweep.py",
        memory=line(150.0, 2.0),  # every point's signals, as sweep_summary's
        family="sweep",
    ),
)

BY_RULE: dict[str, Stage] = {stage.rule: stage for stage in STAGES}
"""The stages by rule name."""

#: The NetCDF stages each thesis figure reads (rule ``figure``; dataset names are the stages'
#: output names), in the report's order.
FIGURES: dict[str, tuple[str, ...]] = {
    "fig_3_2": ("stiffness",),
    "fig_3_7": ("stiffness",),
    "fig_3_12": ("stiffness",),
    "fig_4_3": ("stiffness", "signals", "fourier"),
    "fig_4_4": ("signals",),
    "fig_4_5": ("signals",),
    "fig_4_6": ("signals", "fourier"),
    "fig_4_7": ("signals", "stiffness"),
    "fig_4_8": ("signals", "stiffness"),
    "fig_4_9": ("signals",),
    "fig_4_10": ("signals",),
    "fig_5_1": ("indicators",),
    "fig_5_2": ("signals", "residuals", "indicators"),
    "fig_5_3": ("indicators",),
    "fig_5_4": ("indicators", "indicators_thesis_variant"),
    "fig_5_5": ("signals", "residuals"),
    "fig_5_6": ("indicators",),
    "fig_5_7": ("indicators",),
    "fig_5_8": ("indicators",),
    "fig_5_9": ("indicators",),
    "fig_5_10": ("indicators",),
    "fig_5_11": ("indicators",),
    "fig_5_12": ("indicators",),
    "fig_noise_1": ("noise",),
    "fig_noise_2": ("noise",),
    "fig_noise_3": ("noise",),
    "fig_noise_4": ("noise", "stiffness"),
}


# --- what follows from the table ----------------------------------------------------------
def upstream(rule: str) -> tuple[str, ...]:
    """Every stage ``rule`` reads, directly or through others (upstream first, no repeats)."""
    found: list[str] = []
    for read in BY_RULE[rule].reads:
        for name in (*upstream(read), read):
            if name not in found:
                found.append(name)
    return tuple(found)


def sections(rule: str) -> tuple[str, ...]:
    """The settings sections the outputs of ``rule`` depend on: its own and its upstream's."""
    names = {s for stage in (*upstream(rule), rule) for s in BY_RULE[stage].sections}
    return tuple(name for name in SECTIONS if name in names)


def output_stage(output: str) -> str:
    """The study stage that writes a study's one output called ``output`` (e.g. ``signals``).

    Outputs of a stage with wildcards of its own (``by_signal/{variable}/indicators.nc``) are
    not a study's one file of that name.
    """
    (rule,) = (
        s.rule for s in STAGES if s.family == "study" and "{" not in s.outputs.get(output, "{")
    )
    return rule


def _pattern(path: str) -> re.Pattern[str]:
    """A regex matching the end of a path to an output pattern (a wildcard: one path part)."""
    parts = re.split(r"(\{[^}]+\})", path)
    body = "".join("[^/]+" if p.startswith("{") else re.escape(p) for p in parts)
    return re.compile(rf"(^|/){body}$")


def producer(path: str | Path) -> str:
    """The rule that writes ``path`` (a study's file, a sweep point's ...), or ``""``.

    The most specific output pattern that matches the path's end wins: a sweep point's
    ``points/ID/signals.nc`` is ``sweep_point``'s (whose files a data sweep's point writes; the
    points of a full sweep are studies, whose rules write the same names), a study's
    ``signals.nc`` ``gather_signals``'.
    """
    text = Path(path).as_posix()
    matches = [
        (len(stage.root) + len(out), stage.rule)
        for stage in STAGES
        for out in stage.paths().values()
        if _pattern(re.sub(r"\{(study|sweep)\}", "{_}", out)).search(text)
        and (stage.family != "sweep_point" or "/points/" in text)
    ]
    return max(matches)[1] if matches else ""


def study_targets(
    study: str, figures: Iterable[str], variables: Iterable[str], validated: bool
) -> list[str]:
    """The default targets of a study: every such study stage's outputs, wildcards filled.

    ``figures`` fills ``{fig}``, ``variables`` (``also_analyse``) ``{variable}``; the
    validation's files only where the study is ``validated`` against the thesis.
    """
    fills = {"fig": list(figures), "variable": list(variables)}
    targets = []
    for stage in STAGES:
        if stage.family != "study" or not stage.default_target:
            continue
        if stage.rule == "validation" and not validated:
            continue
        for pattern in stage.paths().values():
            path = pattern.replace("{study}", study)
            wildcard = re.search(r"\{(\w+)\}", path)
            if wildcard is None:
                targets.append(path)
            else:
                targets += [path.replace(wildcard[0], v) for v in fills[wildcard[1]]]
    return targets


def peak_mb(rule: str, size: StudySize | None, input_mb: float) -> float:
    """The estimated peak memory of a job of ``rule`` [MB] (its memory model)."""
    return BY_RULE[rule].memory(size, input_mb)


def mem_mb(rule: str, size: StudySize | None, input_mb: float) -> int:
    """The memory a job of ``rule`` requests [MB]: :data:`MEMORY_MARGIN` times its peak."""
    return math.ceil(MEMORY_MARGIN * peak_mb(rule, size, input_mb))


def output_bytes(size: StudySize) -> dict[str, float]:
    """Estimated size of each kind of output file of a study [bytes] (float64 values).

    The counts come from where the variables are defined: signals.nc's
    (:func:`gearcrack.dynamics.simulation.signal_variables`) and noise.nc's signals and
    indicators (:mod:`gearcrack.signals.campaign`).  A chunk holds the signals and per-level
    Fourier fits, which are small.  Checked against a measured study (7 levels, 1000 samples):
    stiffness 0.40 MB (0.39 measured), chunks 0.95 (1.18), signals 0.95 (1.04), residuals 0.22
    (0.26).
    """
    level_samples = size.levels * size.record_samples
    signals = 8.0 * size.signal_variables * level_samples
    sizes = {
        "stiffness.nc": 8.0 * size.angle_samples * (size.levels + size.sample_cracks + 2),
        "signals/*.nc": signals,
        "signals.nc": signals,
        "residuals.nc": 8.0 * 4 * level_samples * (1 + size.also_analyse),
        "indicators.nc": 8.0 * 1.5 * level_samples * (1 + size.also_analyse),
    }
    if not size.full:  # a sweep point's job writes no chunks and keeps no residuals
        return {k: sizes[k] for k in ("stiffness.nc", "signals.nc", "indicators.nc")}
    noisy = len(NOISY_SIGNALS) * len(NOISY_INDICATORS)
    sizes["noise.nc"] = 8.0 * size.snrs * size.realizations * noisy * size.levels
    return sizes


def job_peaks_mb(size: StudySize) -> dict[str, float]:
    """Estimated peak memory of a study's data jobs [MB], their inputs' size estimated too."""
    files = {name: value / 1e6 for name, value in output_bytes(size).items()}
    if not size.full:
        return {"sweep_point": peak_mb("sweep_point", size, 0.0)}
    inputs = {
        "stiffness": 0.0,
        "simulate": files["stiffness.nc"],
        "gather_signals": files["signals/*.nc"] + files["stiffness.nc"],
        "indicators": files["signals.nc"],
        "noise": files["signals.nc"],
    }
    return {rule: peak_mb(rule, size, input_mb) for rule, input_mb in inputs.items()}


# --- the workflow's rules against the table --------------------------------------------------
def rule_problems(rules: Mapping[str, Sequence[str]]) -> list[str]:
    """Why the workflow's rules do not match the table: ``rules`` maps names to outputs.

    Every stage needs a rule of its name whose outputs are the row's paths; the outputs of
    the rules that are not stages are not this table's business.
    """
    problems = []
    for stage in STAGES:
        if stage.rule not in rules:
            problems.append(f"stage {stage.rule!r} of gearcrack.study.stages has no rule")
            continue
        ours, theirs = sorted(stage.paths().values()), sorted(rules[stage.rule])
        if ours != theirs:
            problems.append(
                f"rule {stage.rule!r}: outputs {theirs}, but the stage table says {ours}"
            )
    return problems
