# Configuration: validation before any job runs, per-study settings for params, targets.
import json
import math
import sys
from pathlib import Path

from snakemake.utils import validate

from gearcrack import config as gc
from gearcrack import guards, provenance
from gearcrack import io as gio

# A user's mistake is reported before any job runs: each problem with the file, the key and
# the reason, no traceback, non-zero exit; gc.load_workflow also fills the schema's defaults.
try:
    # Schemas from the workflow's source tree, gearbox files from the working directory.
    STUDIES, CONFIG_WARNINGS = gc.load_workflow(config, workflow.basedir, workdir=".")
    validate(config, "../schemas/config.schema.yaml")
    SWEEPS = gc.load_sweeps(
        config, ".", Path(workflow.basedir).resolve() / "workflow/schemas", CONFIG_WARNINGS
    )
    # guards: cross-field checks and memory / output-size estimates of every study and point.
    guards.raise_problems(guards.workflow_problems(config, STUDIES, SWEEPS))
except (gc.ConfigError, guards.GuardError) as error:
    sys.exit(f"Configuration error:\n{error}")
# The points of sweeps with outputs: full are studies of their own.
STUDIES |= {
    point.study.name: point.study
    for sweep in SWEEPS.values()
    if sweep.outputs == "full"
    for point in sweep.points
}
for warning in CONFIG_WARNINGS:
    print(f"Configuration warning: {warning}", file=sys.stderr)


onstart:
    # Temporary files of jobs that were killed (every output is written via NAME.tmp.PID).
    for leftover in gio.remove_stale_temporaries("results"):
        print(f"Removed {leftover}, left by an interrupted job", file=sys.stderr)


wildcard_constraints:
    study="|".join(STUDIES),
    chunk=r"c\d{6}-c\d{6}",


def all_targets():
    """Every final output of every listed study."""
    targets = []
    for study in STUDIES:
        targets += [f"results/{study}/{stage}.nc" for stage in ("stiffness", "signals")]
        targets += [
            f"results/{study}/{name}"
            for name in ("residuals.nc", "indicators.nc", "detection.csv", "detection.md")
        ]
        targets += [
            f"results/{study}/{name}"
            for name in ("noise.nc", "noise_detection.csv", "noise_detection.md")
        ]
        targets += [f"results/{study}/figures/{fig}.png" for fig in FIGURES]
        if STUDIES[study].settings["validation"]["against_thesis"]:
            targets += [f"results/{study}/validation.{ext}" for ext in ("csv", "md")]
        targets += [f"results/{study}/report.{ext}" for ext in ("ipynb", "html")]
        targets += [
            f"results/{study}/by_signal/{variable}/detection.md"
            for variable in STUDIES[study].settings["also_analyse"]
        ]
    return targets


# The settings sections each stage's outputs depend on (themselves and upstream): their hash
# is recorded in the outputs, and as params they make Snakemake rerun exactly the stages
# downstream of a config edit.
UPSTREAM = provenance.STAGE_SECTIONS  # guards: one table, also used to check inputs


def stage_settings(stage):
    """A params function: the study's settings sections that ``stage`` depends on."""

    def sections(wildcards):
        study = STUDIES[wildcards.study]
        chosen = {key: study.settings[key] for key in UPSTREAM[stage]}
        return canonical(chosen | {"gearbox_file": study.gearbox})

    return sections


def canonical(settings):
    """Settings with sorted keys: Snakemake compares params as text, so order must not matter."""
    return json.loads(json.dumps(settings, sort_keys=True))


def gearbox(wildcards):
    return canonical(STUDIES[wildcards.study].gearbox)


def crack_settings(wildcards):
    return canonical(STUDIES[wildcards.study].settings["crack"])


def stiffness_settings(wildcards):
    return canonical(STUDIES[wildcards.study].settings["stiffness"])


def dynamics_settings(wildcards):
    return canonical(STUDIES[wildcards.study].settings["dynamics"])


def fourier_settings(wildcards):
    return canonical(STUDIES[wildcards.study].settings["fourier"])


def record_settings(wildcards):
    return canonical(STUDIES[wildcards.study].settings["record"])


def analysis_settings(wildcards):
    """The study's chapter-5 analysis settings (gearcrack.analysis)."""
    return canonical(STUDIES[wildcards.study].settings["analysis"])


def noise_settings(wildcards):
    """The study's measurement-noise settings (gearcrack.noise_study)."""
    return canonical(STUDIES[wildcards.study].settings["noise"])


def validation_inputs(wildcards):
    """The study's results and, when it is built too, the companion study's."""
    inputs = {
        stage: f"results/{wildcards.study}/{stage}.nc"
        for stage in ("stiffness", "signals", "indicators")
    }
    companion = STUDIES[wildcards.study].settings["validation"].get("companion")
    if companion in STUDIES:
        inputs |= {
            f"companion_{stage}": f"results/{companion}/{stage}.nc"
            for stage in ("stiffness", "signals", "indicators")
        }
    stiffness_companion = stiffness_companion_study(wildcards)
    if stiffness_companion:
        base = f"results/{stiffness_companion}"
        inputs["detection"] = f"results/{wildcards.study}/detection.csv"
        inputs["fillet_stiffness"] = f"{base}/stiffness.nc"
        inputs["fillet_detection"] = f"{base}/detection.csv"
        for variable in STUDIES[stiffness_companion].settings["also_analyse"]:
            inputs[f"fillet_detection_{variable}"] = f"{base}/by_signal/{variable}/detection.csv"
    return inputs


def stiffness_companion_study(wildcards):
    """The study with the other stiffness model set beside this one, or an empty string."""
    name = STUDIES[wildcards.study].settings["validation"].get("stiffness_companion", "")
    return name if name in STUDIES else ""


def by_signal_analysis(wildcards):
    """The study's analysis settings with another signal variable (rule indicators_by_signal)."""
    analysis = STUDIES[wildcards.study].settings["analysis"]
    return canonical(analysis | {"signal_variable": wildcards.variable})


def companion_study(wildcards):
    """Name of the companion study in the validation table, or an empty string."""
    companion = STUDIES[wildcards.study].settings["validation"].get("companion", "")
    return companion if companion in STUDIES else ""


def companion_analysis(wildcards):
    companion = companion_study(wildcards)
    return canonical(STUDIES[companion].settings["analysis"]) if companion else {}


def chunks(study):
    """The study's crack ids in jobs of dynamics.levels_per_job, keyed by chunk name."""
    ids = STUDIES[study].crack_ids
    size = STUDIES[study].settings["dynamics"]["levels_per_job"]
    return {
        f"{ids[i]}-{ids[min(i + size, len(ids)) - 1]}": ids[i : i + size]
        for i in range(0, len(ids), size)
    }


def chunk_signals(wildcards):
    """Per-chunk signal files of a study, healthy first (the gather order)."""
    return [f"results/{wildcards.study}/signals/{chunk}.nc" for chunk in chunks(wildcards.study)]


def chunk_cracks(wildcards):
    """The crack ids a simulation job computes."""
    return chunks(wildcards.study)[wildcards.chunk]


# Figures: the NetCDF stages each figure reads (rule figure in figures.smk).
FIGURE_DATA = {
    "fig_3_2": ["stiffness"],
    "fig_3_7": ["stiffness"],
    "fig_3_12": ["stiffness"],
    "fig_4_3": ["stiffness", "signals", "fourier"],
    "fig_4_4": ["signals"],
    "fig_4_5": ["signals"],
    "fig_4_6": ["signals", "fourier"],
    "fig_4_7": ["signals", "stiffness"],
    "fig_4_8": ["signals", "stiffness"],
    "fig_4_9": ["signals"],
    "fig_4_10": ["signals"],
    "fig_5_1": ["indicators"],
    "fig_5_2": ["signals", "residuals", "indicators"],
    "fig_5_3": ["indicators"],
    "fig_5_4": ["indicators", "residuals"],
    "fig_5_5": ["signals", "residuals"],
    "fig_5_6": ["indicators"],
    "fig_5_7": ["indicators"],
    "fig_5_8": ["indicators"],
    "fig_5_9": ["indicators"],
    "fig_5_10": ["indicators"],
    "fig_5_11": ["indicators"],
    "fig_5_12": ["indicators"],
    "fig_noise_1": ["noise"],
    "fig_noise_2": ["noise"],
    "fig_noise_3": ["noise"],
    "fig_noise_4": ["noise", "stiffness"],
}
FIGURES = list(FIGURE_DATA)


wildcard_constraints:
    fig="|".join(FIGURES),


def figure_data(wildcards):
    """The NetCDF files a figure reads, by stage name."""
    return {stage: f"results/{wildcards.study}/{stage}.nc" for stage in FIGURE_DATA[wildcards.fig]}


def all_figures(wildcards):
    """Every figure of the study, in FIGURES order (the inputs of the study report)."""
    return [f"results/{wildcards.study}/figures/{fig}.png" for fig in FIGURES]


# Categories of the figures in `snakemake --report`: the thesis chapter of each.
CHAPTERS = {
    "3": "Chapter 3: mesh stiffness",
    "4": "Chapter 4: dynamic simulation",
    "5": "Chapter 5: fault detection",
    "noise": "Beyond the thesis: measurement noise",
}


def figure_category(wildcards):
    """The report category of a figure: its thesis chapter (fig_3_12 -> chapter 3)."""
    return CHAPTERS[wildcards.fig.split("_")[1]]


def figure_labels(wildcards):
    """The figure's labels in the report: its thesis number (fig_3_12 -> 3.12) and study."""
    return {"figure": ".".join(wildcards.fig.split("_")[1:]), "study": wildcards.study}


def report_validation(wildcards):
    """validation.md/.csv of a study validated against the thesis (the report notes absence)."""
    if STUDIES[wildcards.study].settings["validation"]["against_thesis"]:
        return [f"results/{wildcards.study}/validation.{ext}" for ext in ("md", "csv")]
    return []


# Cluster resources (workflow/profiles/slurm): every rule declares threads, mem_mb [MB] and
# runtime [min].  Measured from the rules' benchmark files (max_rss, s) and each job process's
# peak RSS (VmHWM) in studies whose signals are 5-83 MB (thesis, thesis_ode15s, example_metric,
# and the thesis with 144 crack levels or a 1 s record), on 2 loaded cores (load 4-10):
# mem_mb is 1.5 x the measured peak; runtime at least 10 x the slowest wall time, 5 min at least.
# Where memory grows with the input, the peak is bounded by a line through the smallest peak
# measured (fixed) rising as steeply as the steepest measurement (per_input), and
# MB = 1.5 x (fixed + per_input x input MB).  guards: the model lives in gearcrack.guards, which
# also refuses, before any job runs, a study whose jobs would not fit in memory.
MEMORY_MARGIN = guards.MEMORY_MARGIN


def simulate_mem_mb(wildcards):
    """Peak 150-526 MB: 111 MB + 3.5 kB per integration step over a shaft revolution (one level's
    step propagators) + 0.29 kB per recorded level-sample (the chunk's 12 states); measured at
    21 333-128 000 steps per revolution and 29 000-360 000 level-samples per job."""
    return simulation_mem_mb(STUDIES[wildcards.study], len(chunk_cracks(wildcards)))


def simulation_mem_mb(study, levels):
    """The simulate rule's memory model for ``levels`` crack levels of ``study`` [MB]."""
    record, dynamics = study.settings["record"], study.settings["dynamics"]
    samples_per_revolution = record["sample_rate_hz"] / gc.shaft_frequency(study.gearbox)
    steps_per_revolution = samples_per_revolution * dynamics["steps_per_sample"]
    level_samples = levels * record["sample_rate_hz"] * record["duration_s"]
    return guards.simulate_mem_mb(steps_per_revolution, level_samples)


def gather_signals_mem_mb(wildcards, input):
    """Peak 119-231 MB for 6-85 MB of chunk files: 120 MB + 1.35 x input."""
    return guards.mem_mb("gather_signals", input.size_mb)


def indicators_mem_mb(wildcards, input):
    """Peak 107-164 MB for 5-83 MB of signals: 107 MB + 0.7 x input."""
    return guards.mem_mb("indicators", input.size_mb)


def noise_mem_mb(wildcards, input):
    """Peak 133-358 MB for 5-83 MB of signals: 133 MB + 3.0 x input."""
    return guards.mem_mb("noise", input.size_mb)


def validation_mem_mb(wildcards, input):
    """Peak 140-325 MB for 20-88 MB of stiffness, signals, indicators: 140 MB + 2.1 x input."""
    return guards.mem_mb("validation", input.size_mb)


def report_mem_mb(wildcards, input):
    """papermill + its kernel, peak 305-474 MB for 12-114 MB of inputs: 305 MB + 2.85 x input."""
    return guards.mem_mb("report", input.size_mb)


def noise_runtime(wildcards, input):
    """Minutes: 174 s for 83 MB of signals (2.1 s per MB, loaded cores), x 10; 10 min at least."""
    return max(10, math.ceil(10 * 2.1 * input.size_mb / 60))
