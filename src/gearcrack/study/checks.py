"""The physical checks of a study: what its schema cannot express, each naming the key.

A crack that severs the tooth or leaves its flank, a record shorter than a revolution or
sampled below the mesh frequency's Nyquist rate, more Fourier harmonics than the stiffness
samples carry, noise settings that do not fit together, torques that do not balance, and a
model that is unstable.  :func:`study_problems` returns the errors and the warnings of a study
(:func:`gearcrack.study.config.build_study` raises the errors).
"""

from __future__ import annotations

import dataclasses
import functools
import importlib.util
import itertools
import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from gearcrack.dynamics.variables import signal_variables
from gearcrack.mechanics import crack_energy, stiffness_models
from gearcrack.mechanics.geometry import GearPair
from gearcrack.mechanics.stiffness import Crack
from gearcrack.signals import catalogue
from gearcrack.study import stages
from gearcrack.study.gearbox import (
    crack_from_length,
    gearbox_model,
    shaft_frequency,
)
from gearcrack.study.guards import LEVEL_TOLERANCE_PERCENT
from gearcrack.study.resources import StudySize, limits, study_size
from gearcrack.study.settings import (
    AnalysisSettings,
    NoiseSettings,
    RecordSettings,
    active_fault,
)

if TYPE_CHECKING:  # a study is built by gearcrack.study.config, which calls these checks
    from gearcrack.study.config import Study


# --- physical checks ------------------------------------------------------------------------------
def study_problems(study: Study) -> tuple[list[str], list[str]]:
    """Physical errors and warnings of a study that its schema cannot express.

    Errors are ``key.path: reason`` relative to the study's settings, or start with the
    gearbox file's name; warnings name the consequence.
    """
    errors: list[str] = []
    warnings: list[str] = []
    for check in (
        _cross_problems,
        _crack_problems,
        _record_problems,
        _fourier_problems,
        _noise_problems,
    ):
        found, cautions = check(study)
        errors += found
        warnings += cautions
    errors += _stability_problems(study) + _friction_problems(study)
    errors += _rim_problems(study) + _fe_energy_problems(study)
    warnings += _torque_warnings(study)
    return errors, warnings


def _fe_energy_problems(study: Study, find_spec=importlib.util.find_spec) -> list[str]:
    """Errors if the ``fe_energy`` crack rule lacks its finite elements or its table's range."""
    if not study.settings.computes_fe_table:
        return []
    missing = [name for name in crack_energy.FE_PACKAGES if find_spec(name) is None]
    if missing:
        return [
            "stiffness.crack_section_rule: fe_energy takes the crack's K from our finite "
            f"elements, which need {', '.join(missing)} (pip install "
            "'gearcrack[verification]'); or choose compliance"
        ]
    model = stiffness_models.fillet_model(study.pair, study.gearbox, stiffness_models.THESIS_RULES)
    angle = math.radians(study.settings.crack.angle_deg)
    end = crack_energy.end_length(model, angle)
    lengths = {key: crack.q1 + crack.q2 for key, crack in _study_cracks(study, angle).items()}
    return [
        f"{key}: a crack of {length * 1e3:.2f} mm leaves less than "
        f"{100 * crack_energy.END_LIGAMENT:g} % of the tooth's width beyond its tip, past the "
        f"fe_energy rule's FE table ({end * 1e3:.2f} mm)"
        for key, length in lengths.items()
        if length > end
    ]


def _study_cracks(study: Study, angle: float) -> dict[str, Crack]:
    """The study's largest crack level and its sample cracks, by the key each comes from."""
    pair, model = study.pair, study.settings.stiffness.model
    q1_max = stiffness_models.q1_max(pair, study.gearbox, model, angle)
    samples = {
        f"crack.sample_cracks_m[{i}]": crack_from_length(
            pair, q1 if q2 == 0 else q1_max + q2, angle, q1_max
        )
        for i, (q1, q2) in enumerate(study.settings.crack.sample_cracks_m)
    }
    return {"crack.q2_max_fraction": study.levels[-1].crack, **samples}


def _friction_problems(study: Study) -> list[str]:
    """An error if the friction model is asked of a solver that does not carry it."""
    dynamics = study.settings.dynamics
    if not dynamics.friction.active or dynamics.method == "periodic":
        return []
    return [
        f"dynamics.method: '{dynamics.method}' does not carry the friction model "
        f"(dynamics.friction.coefficient = {dynamics.friction.coefficient:g}): its kinematic "
        "switching is solved as a periodic steady state; use method: periodic"
    ]


# --- issue 24: the rim (gear_pair.backup_ratio) ---------------------------------------------------
def _rim_problems(study: Study) -> list[str]:
    """A rim thinner than the study's longest crack, or with nothing left inside it."""
    backup = study.gearbox["gear_pair"].get("backup_ratio")
    if backup is None:
        return []
    model = stiffness_models.fillet_model(study.pair, study.gearbox, stiffness_models.THESIS_RULES)
    profile = model.pinion
    height = (profile.addendum_coefficient + profile.dedendum_coefficient) * profile.module
    rim = backup * height
    key = f"{study.settings.gearbox_file}: gear_pair.backup_ratio"
    if rim >= profile.root_radius:
        return [
            f"{key}: {backup:g} makes the rim {rim * 1e3:.2f} mm thick, more than the root radius "
            f"{profile.root_radius * 1e3:.2f} mm: nothing is left inside it (leave it out, null, "
            "for a solid gear)"
        ]
    deepest = study.levels[-1]
    length = deepest.crack.q1 + deepest.crack.q2
    if rim <= length:
        return [
            f"{key}: {backup:g} makes the rim {rim * 1e3:.2f} mm thick ({backup:g} x the tooth "
            f"height {height * 1e3:.2f} mm), not thicker than the study's longest crack "
            f"({length * 1e3:.2f} mm at {deepest.percent:.2f} %): a crack that long could run "
            "through the rim, which the straight crack of the stiffness model does not describe"
        ]
    return []


def _crack_problems(study: Study) -> tuple[list[str], list[str]]:
    """Cracks that sever the tooth, leave its flank, or sit on a tooth the pinion lacks.

    A study of another fault kind (checked when its levels are built) is checked only for the
    faulty tooth (``crack.cracked_tooth``).
    """
    crack, pair, gearbox = study.settings.crack, study.pair, study.gearbox
    if active_fault(study.settings.fault):
        return _tooth_problems(crack.cracked_tooth, pair), []
    model = study.settings.stiffness.model
    angle = math.radians(crack.angle_deg)
    q1_max = stiffness_models.q1_max(pair, gearbox, model, angle)
    deepest = max(level.crack.q2 for level in study.levels)
    errors, warnings = [], []
    cracks = [("crack", deepest)] + [
        (f"crack.sample_cracks_m[{i}]", q2) for i, (_, q2) in enumerate(crack.sample_cracks_m)
    ]
    for key, q2 in cracks:
        if q2 >= q1_max:
            errors.append(
                f"{key}: q2 = {q2 * 1e3:.2f} mm reaches q1_max = {q1_max * 1e3:.2f} mm: the "
                "cracked section h_x - h_c2 (eq 3.43) vanishes everywhere and the tooth is "
                "severed, beyond what the crack model describes"
            )
    errors += stiffness_models.crack_problems(pair, gearbox, model, _study_cracks(study, angle))
    warnings += stiffness_models.cautions(
        pair, gearbox, model, study.settings.stiffness.quadrature_nodes
    )
    if model == "thesis" and 0 < deepest < q1_max and pair.crack_leaves_tooth(deepest, angle):
        warnings.append(
            f"the straight crack path at q2 = {deepest * 1e3:.2f} mm would end outside the "
            "tooth flank; the model (like the thesis's) tracks only the crack's depth across "
            "the tooth, h_c2 = q2 sin(nu), not its height, so it still runs"
        )
    for i, (q1, q2) in enumerate(crack.sample_cracks_m):
        if q2 == 0 and q1 > q1_max:
            errors.append(
                f"crack.sample_cracks_m[{i}]: q1 = {q1 * 1e3:.2f} mm exceeds q1_max = "
                f"{q1_max * 1e3:.2f} mm (give q2 > 0 for a longer crack)"
            )
    return errors + _tooth_problems(crack.cracked_tooth, pair), warnings


def _tooth_problems(tooth: int, pair: GearPair) -> list[str]:
    """An error if the faulty tooth ``crack.cracked_tooth`` is not a tooth of the pinion."""
    if tooth < pair.n_pinion:
        return []
    return [
        f"crack.cracked_tooth: {tooth} is not a tooth of a {pair.n_pinion}-tooth pinion (0 to "
        f"{pair.n_pinion - 1})"
    ]


def _record_problems(study: Study) -> tuple[list[str], list[str]]:
    """A record shorter than a revolution, under-sampled, or not whole in samples."""
    record = study.settings.record
    f1 = shaft_frequency(study.gearbox)
    fm = study.pair.n_pinion * f1
    fs = record.sample_rate_hz
    errors, warnings = [], []
    if record.duration_s < 1 / f1:
        errors.append(
            f"record.duration_s: {record.duration_s:g} s is shorter than one shaft revolution "
            f"(1/f1 = {1 / f1:.4g} s): a once-per-revolution crack would be missed"
        )
    if fm >= fs / 2:
        errors.append(
            f"record.sample_rate_hz: {fs:g} Hz does not resolve the mesh frequency "
            f"f_m = {fm:.4g} Hz (Nyquist {fs / 2:.4g} Hz)"
        )
    errors += _residual_band_problems(study.settings.analysis, fm, f1, fs)
    samples = record.duration_s * fs
    if not math.isclose(samples, round(samples), abs_tol=1e-6):
        errors.append(f"record: duration_s x sample_rate_hz = {samples:g} is not a whole number")
    revolutions = record.duration_s * f1
    if not math.isclose(revolutions, round(revolutions), rel_tol=0, abs_tol=1e-6):
        warnings.append(
            f"the record holds {revolutions:.3f} shaft revolutions, not a whole number: "
            "spectra leak between bins and shaft-order sidebands smear"
        )
    return errors, warnings


def _fourier_problems(study: Study) -> tuple[list[str], list[str]]:
    """More Fourier harmonics than the stiffness samples can carry."""
    harmonics, samples = study.settings.fourier, study.settings.stiffness.samples_per_mesh
    errors = []
    if 2 * harmonics.mesh_harmonics + 1 > samples:
        errors.append(
            f"fourier.mesh_harmonics: {harmonics.mesh_harmonics} mesh harmonics need more "
            f"than {2 * harmonics.mesh_harmonics} stiffness samples per mesh period "
            f"(stiffness.samples_per_mesh = {samples})"
        )
    if 2 * harmonics.shaft_harmonics + 1 > study.pair.n_pinion * samples:
        errors.append(
            f"fourier.shaft_harmonics: {harmonics.shaft_harmonics} shaft harmonics need more "
            f"than {2 * harmonics.shaft_harmonics} stiffness samples per revolution"
        )
    return errors, []


def _noise_problems(study: Study) -> tuple[list[str], list[str]]:
    """Noise settings whose combination the schema cannot check."""
    found = noise_problems(study.settings.noise, study.settings.record)
    return [f"noise.{problem}" for problem in found], []


def noise_problems(settings: NoiseSettings, record: RecordSettings) -> list[str]:
    """What the schema cannot check of the noise settings: ``key: reason`` messages.

    A NaN or ``-inf`` SNR, a figure SNR that is not one of them, a band that does not fit the
    model or the record's Nyquist frequency, an unknown rising indicator, and too few
    realizations for an empirical-quantile threshold at the false-alarm rate (``1 / alpha - 1``,
    ``2 / alpha - 1`` two-sided).
    """
    problems = []
    if any(math.isnan(s) or s == -math.inf for s in settings.snr_db):
        problems.append(f"snr_db: {list(settings.snr_db)}: SNRs are numbers or .inf (no noise)")
    if settings.figure_snr_db not in settings.snr_db:
        problems.append(
            f"figure_snr_db: {settings.figure_snr_db:g} dB is not one of noise.snr_db "
            f"({', '.join(f'{s:g}' for s in settings.snr_db)})"
        )
    if settings.noise_model == "bandlimited":
        lo, hi = settings.band_hz or (math.nan, math.nan)
        if not 0 <= lo < hi <= record.sample_rate_hz / 2:
            problems.append(
                f"band_hz: {settings.band_hz} must be [f_lo, f_hi] with 0 <= f_lo < f_hi <= "
                f"fs/2 = {record.sample_rate_hz / 2:g} Hz for noise_model: bandlimited"
            )
    elif settings.band_hz is not None:
        problems.append("band_hz: only used with noise_model: bandlimited")
    unknown = sorted(set(settings.rising_indicators or ()) - set(catalogue.INDICATORS))
    if unknown:
        known = ", ".join(catalogue.INDICATORS)
        problems.append(f"rising_indicators: unknown indicators {unknown} (known: {known})")
    if settings.threshold == "quantile":
        alpha = settings.false_alarm
        both = "both" in catalogue.directions(settings.rising_indicators).values()
        tail = alpha / 2 if both else alpha
        n_min = math.ceil((1 - tail) / tail - 1e-9)
        if settings.realizations < n_min:
            problems.append(
                f"realizations: false_alarm = {alpha:g} with a "
                f"{'two-sided' if both else 'one-sided'} quantile threshold needs >= {n_min} "
                f"realizations, got {settings.realizations}: raise noise.realizations or "
                "noise.false_alarm"
            )
    return problems


def _torque_warnings(study: Study) -> list[str]:
    """A warning if the gearbox's torques do not balance through the gear ratio."""
    operation, pair = study.gearbox["operation"], study.pair
    balanced = operation["motor_torque_n_m"] * pair.gear_ratio
    if math.isclose(operation["load_torque_n_m"], balanced, rel_tol=0.01):
        return []
    consequence = (
        "the drive decelerates uniformly (dynamics.torque: as_printed adds its d'Alembert "
        "loads, changing the transmitted load)"
        if study.settings.dynamics.torque == "as_printed"
        else "dynamics.torque: balanced replaces it by M1 N2/N1"
    )
    return [
        f"{study.settings.gearbox_file}: operation: load torque {operation['load_torque_n_m']} "
        f"N m does not balance the motor torque through the ratio {pair.n_gear}/{pair.n_pinion}"
        f" ({balanced:.4g} N m): {consequence}"
    ]


def _stability_problems(study: Study) -> list[str]:
    """An error if the model is unstable at the pair's mean healthy mesh stiffness."""
    from gearcrack.dynamics.model import linear_system  # noqa: PLC0415 (keeps the Snakefile light)

    system = linear_system(gearbox_model(study.gearbox, study.pair, study.settings.dynamics))
    rack = json.dumps(study.gearbox["gear_pair"], sort_keys=True)
    model = study.settings.stiffness.model
    rules = stiffness_models.crack_rules(study.settings.stiffness)
    nodes = study.settings.stiffness.quadrature_nodes
    rate = system.growth_rate(_mean_healthy_stiffness(study.pair, model, rack, rules, nodes))
    if rate < 0:
        return []
    return [
        f"dynamics.mesh_force_sign: with '{study.settings.dynamics.mesh_force_sign}' the "
        f"model of {study.settings.gearbox_file} is unstable (a mode grows at {rate:.3g} 1/s at "
        "the mean mesh stiffness): the printed sign makes the mesh force non-conservative, "
        "which only strong damping (like the thesis's Table 4.1) keeps stable; use 'newton'"
    ]


@functools.cache
def _mean_healthy_stiffness(
    pair: GearPair, model: str, gear_pair_json: str, rules, nodes: int
) -> float:
    """Mean healthy mesh stiffness on a coarse grid (enough for the stability check) [N/m].

    By the study's stiffness model and quadrature; ``gear_pair_json`` is the gearbox file's
    ``gear_pair`` (its rack and body keys), as JSON so that the result is cached per gear pair.
    """
    gearbox = {"gear_pair": json.loads(gear_pair_json)}
    crack = [Crack(0.0, 0.0, math.pi / 4)]
    _, k = stiffness_models.mesh_stiffness_of(
        pair, gearbox, model, crack, rules, **stiffness_models.COARSE_HEALTHY, nodes=nodes
    )
    return float(k.mean())


def _residual_band_problems(
    analysis: AnalysisSettings, fm: float, f1: float, fs: float
) -> list[str]:
    """Errors if Method 1 would remove components above the Nyquist frequency (section 5.2.1).

    The difference signal also removes the first-order sidebands, so the highest removed
    component is ``n_mesh_harmonics f_m + f_1``.
    """
    nyquist = fs / 2 * (1 + 1e-9)
    mesh, shaft = analysis.n_mesh_harmonics, analysis.n_shaft_harmonics
    errors = []
    if mesh and mesh * fm + f1 > nyquist:
        errors.append(
            f"analysis.n_mesh_harmonics: Method 1 removes {mesh} mesh harmonics and their "
            f"sidebands, up to {mesh} f_m + f_1 = {mesh * fm + f1:.6g} Hz, above the Nyquist "
            f"frequency {fs / 2:.6g} Hz (record.sample_rate_hz = {fs:g}); use at most "
            f"{int((fs / 2 - f1) // fm)} or sample faster"
        )
    if shaft * f1 > nyquist:
        errors.append(
            f"analysis.n_shaft_harmonics: {shaft} f_1 = {shaft * f1:.6g} Hz lies above the "
            f"Nyquist frequency {fs / 2:.6g} Hz"
        )
    return errors


# --- Cross-field checks: settings against what the study computes ----------------------------


def _cross_problems(study: Study) -> tuple[list[str], list[str]]:
    """Settings that contradict the study's own crack grid or the signals it simulates.

    A grid of the healthy level only, a first q1 step as long as the whole q1, an analysed
    signal the simulation does not write, baseline levels that are not crack levels, and
    example levels of the noise figures that do not pick distinct nearby levels.
    """
    settings = study.settings
    percents = [level.percent for level in study.levels]
    errors = []
    fault = active_fault(settings.fault)
    if len(study.levels) < 2:
        errors.append("crack: the grid holds the healthy level only; it needs cracked levels")
    angle = math.radians(settings.crack.angle_deg)
    q1_max = stiffness_models.q1_max(study.pair, study.gearbox, settings.stiffness.model, angle)
    if not fault and settings.crack.q1_step_m >= q1_max * (1 - 1e-9):
        errors.append(
            f"crack.q1_step_m: {settings.crack.q1_step_m:g} m is not smaller than q1_max = "
            f"{q1_max:.4g} m: q1 would jump from 0 to its maximum in one step"
        )
    # The setting that adds a level to the study: the crack's, or its fault kind's.
    add_to = (
        f"fault.{settings.fault.kind}.levels_percent" if fault else "crack.extra_levels_percent"
    )
    analysed = {"analysis.signal_variable": [settings.analysis.signal_variable]}
    analysed["also_analyse"] = list(settings.also_analyse)
    written = signal_variables(friction=settings.dynamics.friction.active)
    for key, names in analysed.items():
        errors += [
            f"{key}: '{name}' is not a variable the simulation writes ({', '.join(written)})"
            for name in names
            if name not in written
        ]
    for i, percent in enumerate(settings.analysis.baseline_levels_percent):
        key = f"analysis.baseline_levels_percent[{i}]"
        problem = _level_problem(key, percent, percents, add_to)
        errors += [problem] if problem else []
    errors += _example_problems(settings.noise.example_levels_percent, percents)
    return errors, []


def _level_problem(key: str, percent: float, levels: Sequence[float], add_to: str) -> str | None:
    """Why ``percent`` is not one of ``levels`` (the study's levels), or None.

    ``add_to`` is the setting that adds a level (``crack.extra_levels_percent``, or a fault
    kind's ``levels_percent``).
    """
    nearest = min(levels, key=lambda level: abs(level - percent))
    if abs(nearest - percent) <= LEVEL_TOLERANCE_PERCENT:
        return None
    return (
        f"{key}: {percent:g} % is not a {add_to.partition('.')[0]} level of the study "
        f"(nearest {nearest:.4f} %); "
        f"add it to {add_to}"
    )


def _example_problems(examples: Sequence[float], levels: Sequence[float]) -> list[str]:
    """Errors of noise.example_levels_percent, which are drawn at the nearest crack level.

    The nearest level must lie within one level spacing (its wider gap to a neighbour) of the
    entry, and no two entries may fall on the same level (the figure would silently show
    fewer examples).
    """
    problems, drawn = [], {}
    ordered = sorted(levels)
    for i, percent in enumerate(examples):
        key = f"noise.example_levels_percent[{i}]"
        at = min(range(len(ordered)), key=lambda j: abs(ordered[j] - percent))
        nearest = ordered[at]
        neighbours = ordered[max(at - 1, 0) : at + 2]
        gaps = [b - a for a, b in itertools.pairwise(neighbours)]
        spacing = max(gaps, default=0.0)
        rule = "examples are drawn at the nearest crack level"
        if abs(percent - nearest) > spacing + LEVEL_TOLERANCE_PERCENT:
            problems.append(
                f"{key}: {percent:g} % is farther than one level spacing ({spacing:.4g} %) from "
                f"the nearest crack level ({nearest:.4f} %); {rule}"
            )
        elif nearest in drawn:
            problems.append(
                f"{key}: {percent:g} % falls on the same crack level ({nearest:.4f} %) as entry "
                f"[{drawn[nearest]}]; {rule}, so each must pick another level"
            )
        drawn.setdefault(nearest, i)
    return problems


# --- The workflow's entry point -----------------------------------------------------------------


def tooth_profile_problems(identification: Mapping[str, Any], study: Study) -> list[str]:
    """``identification.profile_*`` of ``config/faults.yaml`` against the sweep's study.

    The tooth energy profile (:func:`gearcrack.signals.tooth_profile.tooth_energy_profile`)
    spans at most the teeth of the averaged (pinion) shaft's gear, in bins no finer than the
    TSA's samples per revolution, ceil(fs / f1) (:mod:`gearcrack.signals.noise_study`).
    """
    where = "config/faults.yaml: identification"
    teeth = study.pair.n_pinion
    around, bins = identification["profile_teeth"], identification["profile_bins_per_tooth"]
    samples = math.ceil(
        study.settings.record.sample_rate_hz / shaft_frequency(study.gearbox) - 1e-9
    )
    problems = []
    if around > teeth:
        problems.append(
            f"{where}.profile_teeth: {around} is more than the {teeth} teeth of the pinion "
            f"of study '{study.name}'"
        )
    if teeth * bins > samples:
        problems.append(
            f"{where}.profile_bins_per_tooth: {teeth} teeth x {bins} bins is more than the "
            f"{samples} samples per revolution of study '{study.name}'s record "
            f"(at most {samples // teeth} bins per tooth)"
        )
    return problems


def workflow_problems(
    config: Mapping[str, Any],
    studies: Mapping[str, Any],
    sweeps: Mapping[str, Any],
    results: str | Path = "results",
) -> list[str]:
    """The resource errors of the loaded studies and sweep points, before any job runs.

    Every study's and point's settings were checked where they were built
    (:func:`study_problems`); what is left needs them all at once: each job's estimated peak
    memory and the total output against the configuration's ``limits``.  ``studies`` maps names
    to :class:`gearcrack.study.config.Study`; ``sweeps`` to objects with ``points`` (each with
    ``id`` and ``study``).  Messages name ``config: study_settings.NAME`` or
    ``config: sweep_settings.NAME: point ID``.
    """
    defined = config.get("study_settings", {})
    sizes = {}
    for name, study in studies.items():
        where = f"config: study_settings.{name}" if name in defined else f"config: {name}"
        sizes[where] = study_size(study)
    for name, sweep in sweeps.items():
        for point in sweep.points:
            if point.study.name not in studies:
                where = f"config: sweep_settings.{name}: point {point.id}"
                sizes[where] = dataclasses.replace(study_size(point.study), full=False)
    memory, output = limits(config["limits"], results)
    return resource_problems(sizes, memory, output)


def _gib(value: float) -> str:
    return f"{value / 2**30:.3g} GiB"


def resource_problems(
    sizes: Mapping[str, StudySize], memory_limit: float, output_limit: float
) -> list[str]:
    """Errors for jobs whose estimated peak exceeds ``memory_limit``, and a too large output.

    ``memory_limit`` and ``output_limit`` (the total of every study's files) in bytes;
    ``sizes`` by study name (the messages' prefix).
    """
    problems = []
    total = 0.0
    largest: list[tuple[float, str]] = []
    for name, size in sizes.items():
        files = stages.output_bytes(size)
        total += sum(files.values())
        largest += [
            (value, f"{file} of {name.removeprefix('config: ')}") for file, value in files.items()
        ]
        for rule, peak_mb in stages.job_peaks_mb(size).items():
            if peak_mb * 1e6 > memory_limit:
                problems.append(
                    f"{name}: a {rule} job would need about {_gib(peak_mb * 1e6)} of memory "
                    f"({_size_text(size)}), above the limit of {_gib(memory_limit)} "
                    "(limits.job_memory_fraction / limits.job_memory_gb)"
                )
    if total > output_limit:
        value, what = max(largest)
        problems.append(
            f"config: the outputs would take about {_gib(total)} on disk, above the limit of "
            f"{_gib(output_limit)} (limits.output_gb / limits.output_disk_fraction); the "
            f"largest: {what} ({_gib(value)})"
        )
    return problems


def _size_text(size: StudySize) -> str:
    return (
        f"{size.levels} crack levels, {size.levels_per_job} per job, {size.record_samples} "
        f"record samples, {size.angle_samples} stiffness samples per revolution, "
        f"{size.realizations} noise realizations x {size.snrs} SNRs"
    )
