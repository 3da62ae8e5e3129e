"""A measurement's settings as typed dataclasses, and the checks run before any job.

``measurement_settings.<name>`` of ``config/config.yaml`` (the packaged schema's
``$defs/measurement`` holds every default) becomes a :class:`MeasurementSettings`.
:func:`load_measurements` finds its records' files (:func:`data_dir`), reads their headers
(:func:`gearcrack.signals.records.inspect`) and refuses, naming the file and the key, what
the settings and the headers already show to be wrong: a rate and speed that do not fit
together, a Nyquist order below the second mesh harmonic, a missing file or column, an empty
or truncated file, a WAV whose rate disagrees with ``sample_rate_hz``, a record shorter than
three revolutions, no healthy record (for any sensor), too few healthy segments for a baseline
spread, and an ``estimate.study`` that is not defined or whose pinion has other teeth.  What
only the samples show (NaN, a truncated CSV, a tachometer with fewer than three pulses) is
refused by the job that reads them, in the same words.
"""

from __future__ import annotations

import copy
import math
import os
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Literal

from gearcrack.dynamics.variables import FRICTION_SIGNALS, signal_variables
from gearcrack.signals import catalogue
from gearcrack.signals import records as rec
from gearcrack.signals.measured import (
    BASELINE_INDICATORS,
    MEASURED_INDICATORS,
    MEASURED_SIGNALS,
    MIN_REVOLUTIONS,
)
from gearcrack.study.settings import ConfigError, from_mapping, provenance

__all__ = [
    "DATA_DIR_VARIABLE",
    "EstimateSettings",
    "Measurement",
    "MeasurementAnalysis",
    "MeasurementSettings",
    "MeasuredRecord",
    "Tacho",
    "data_dir",
    "estimate_studies",
    "load_estimate_studies",
    "load_measurements",
    "measurement_provenance",
    "physical_units",
    "settings_problems",
    "variable_units",
]

DATA_DIR_VARIABLE = "GEARCRACK_DATA_DIR"
"""The environment variable that gives ``data_dir`` where a measurement sets none."""

STANDARD_GRAVITY = 9.80665
"""g [m s-2] (CGPM 1901), the factor of ``units: g``."""


@dataclass(frozen=True)
class MeasuredRecord:
    """One record: a column of a file, its condition and where it belongs."""

    id: str
    file: str
    column: str
    condition: Literal["healthy", "unknown"]
    sensor: str | None
    group: str | None
    time_h: float | None
    samples_per_revolution: float | None
    shaft_speed_hz: float | None

    @property
    def sensor_name(self) -> str:
        """The sensor whose healthy records this one is compared with (default its column)."""
        return self.column if self.sensor is None else self.sensor


@dataclass(frozen=True)
class Tacho:
    """The tachometer column of every record's file."""

    column: str
    pulses_per_revolution: int


@dataclass(frozen=True)
class MeasurementAnalysis:
    """``analysis``: segments, the TSA, the orders removed, the verdict's false-alarm rate."""

    segment_revolutions: int | None
    tsa_method: Literal["fourier", "cubic", "linear"] | None
    tsa_samples_per_revolution: int | None
    n_mesh_harmonics: int | None
    n_shaft_orders: int
    ser_sidebands: int
    threshold_sigma: float
    std_ddof: int
    false_alarm: float


@dataclass(frozen=True)
class EstimateSettings:
    """``estimate``: the study whose simulations explain the records, and the Monte Carlo."""

    study: str
    signal_variable: str
    realizations: int
    seed: int
    features: tuple[str, ...]
    level_step_percent: float
    outlier_probability: float

    def feature_pairs(self) -> list[tuple[str, str]]:
        """The features as ``(signal, indicator)``."""
        return [tuple(f.split(":", 1)) for f in self.features]  # type: ignore[misc]


@dataclass(frozen=True)
class MeasurementSettings:
    """One measurement's validated settings (``measurement_settings.<name>``)."""

    data_dir: str | None
    records: tuple[MeasuredRecord, ...]
    sample_rate_hz: float | None
    shaft_speed_hz: float | None
    samples_per_revolution: float | None
    tacho: Tacho | None
    monitored_teeth: int
    units: Literal["m", "m s-2", "g", "V", "1"]
    sensitivity_v_per_unit: float | None
    sensor_units: Literal["m", "m s-2", "g"]
    analysis: MeasurementAnalysis
    estimate: EstimateSettings | None

    def record_samples_per_revolution(self, record: MeasuredRecord) -> float | None:
        """Samples per revolution of ``record`` from the settings (None with a tachometer)."""
        if self.tacho is not None:
            return None
        if record.samples_per_revolution is not None:
            return record.samples_per_revolution
        if self.samples_per_revolution is not None:
            return self.samples_per_revolution
        speed = record.shaft_speed_hz or self.shaft_speed_hz
        return None if speed is None or self.sample_rate_hz is None else self.sample_rate_hz / speed

    @property
    def tsa_method(self) -> str:
        """The TSA's resampling: the setting, or fourier at constant speed, cubic with a tacho."""
        if self.analysis.tsa_method is not None:
            return self.analysis.tsa_method
        return "cubic" if self.tacho is not None else "fourier"

    @property
    def sequence(self) -> list[MeasuredRecord]:
        """The records with a ``time_h``, in time order (a tracked sequence if two or more)."""
        timed = [r for r in self.records if r.time_h is not None]
        return sorted(timed, key=lambda r: r.time_h)

    def as_json(self) -> dict[str, Any]:
        """The settings as JSON (a job's params)."""
        return asdict(self)


@dataclass(frozen=True)
class Measurement:
    """A loaded measurement: its settings and every record's file."""

    name: str
    settings: MeasurementSettings
    files: tuple[str, ...]
    warnings: tuple[str, ...]

    @property
    def directory(self) -> str:
        """Where its results go, relative to the workflow root."""
        return f"results/measurements/{self.name}"


def physical_units(settings: MeasurementSettings) -> str:
    """The SI units the samples are converted to: ``m``, ``m s-2`` or ``1`` (scale unknown)."""
    units = settings.sensor_units if settings.units == "V" else settings.units
    return "m s-2" if units == "g" else units


def variable_units(name: str) -> str:
    """Units of a simulated signal of ``signals.nc`` by its name."""
    if name in FRICTION_SIGNALS:
        return FRICTION_SIGNALS[name][0]
    if name.endswith("_acceleration"):
        return "m s-2"
    if name.endswith("_velocity"):
        return "rad s-1" if name.startswith("theta") else "m s-1"
    if name.startswith("theta"):
        return "rad"
    return {"mesh_stiffness": "N m-1", "mesh_force": "N"}.get(name, "m")


def data_dir(settings: MeasurementSettings, config_dir: Path) -> tuple[Path, str]:
    """The folder the records' paths start from, and where it came from (for messages)."""
    if settings.data_dir is not None:
        return config_dir / settings.data_dir, "data_dir"
    if os.environ.get(DATA_DIR_VARIABLE):
        return Path(os.environ[DATA_DIR_VARIABLE]), f"data_dir (null: ${DATA_DIR_VARIABLE})"
    return config_dir, "data_dir (null: the config directory)"


# --- loading -------------------------------------------------------------------------------------
def load_measurements(
    config: Mapping[str, Any], root: str | Path, studies: Mapping[str, Any]
) -> dict[str, Measurement]:
    """Every measurement ``measurements`` lists, checked (the config already schema-valid).

    Parameters
    ----------
    config
        The workflow configuration (defaults filled).
    root
        The workflow's working directory; the config directory is ``root/config``.
    studies
        The loaded studies by name (:func:`gearcrack.study.config.load_workflow`), which must
        hold every ``estimate.study``.

    Raises
    ------
    ConfigError
        With one line per problem, each naming the key (and the file) and the reason.
    """
    problems: list[str] = []
    loaded: dict[str, Measurement] = {}
    defined = config.get("measurement_settings", {})
    for name in config.get("measurements", []):
        if name not in defined:
            known = ", ".join(sorted(defined)) or "none"
            problems.append(
                f"config: measurements: '{name}' is not defined in measurement_settings "
                f"(defined: {known})"
            )
            continue
        settings = from_mapping(MeasurementSettings, defined[name])
        where = f"config: measurement_settings.{name}"
        found, files, cautions = measurement_problems(settings, Path(root) / "config", studies)
        problems += [f"{where}.{p}" for p in found]
        if not found:
            loaded[name] = Measurement(name, settings, tuple(files), tuple(cautions))
    if problems:
        raise ConfigError("\n".join(problems))
    return loaded


def load_estimate_studies(
    config: Mapping[str, Any], root: str | Path, studies: Mapping[str, Any]
) -> dict[str, Any]:
    """The studies the listed measurements estimate with that ``studies`` lacks, loaded.

    Built with the measurement (their data stages, not their figures or report), whether
    ``studies`` lists them or not.  A name that ``study_settings`` does not define is left for
    :func:`load_measurements` to report.
    """
    from gearcrack.study import config as study_config  # noqa: PLC0415 (config imports this)

    defined = config.get("study_settings", {})
    missing = [n for n in estimate_studies(config) if n not in studies and n in defined]
    if not missing:
        return {}
    loaded, _ = study_config.load_workflow(
        {**copy.deepcopy(dict(config)), "studies": missing}, root
    )
    return loaded


def measurement_provenance(name: str, settings: MeasurementSettings) -> dict[str, str]:
    """Global attributes of a measurement's files: its name, code version, settings hash."""
    attrs = provenance(name, settings.as_json())
    attrs["measurement"] = attrs.pop("study")
    return attrs


def estimate_studies(config: Mapping[str, Any]) -> list[str]:
    """The studies the listed measurements estimate with (built with them)."""
    defined = config.get("measurement_settings", {})
    names = []
    for name in config.get("measurements", []):
        estimate = defined.get(name, {}).get("estimate")
        if estimate and estimate.get("study") not in names:
            names.append(estimate["study"])
    return names


def measurement_problems(
    settings: MeasurementSettings, config_dir: Path, studies: Mapping[str, Any]
) -> tuple[list[str], list[str], list[str]]:
    """Errors (``key: reason``), the resolved record files, and warnings of one measurement."""
    problems = settings_problems(settings)
    folder, origin = data_dir(settings, config_dir)
    if not folder.is_dir():
        problems.append(f"{origin}: {folder} is not a directory")
        return problems, [], []
    files = [str(folder / r.file) for r in settings.records]
    lengths: dict[int, int | None] = {}
    for i, (record, path) in enumerate(zip(settings.records, files, strict=True)):
        found, lengths[i] = _file_problems(settings, i, record, Path(path))
        problems += found
    if not problems:
        problems += _length_problems(settings, lengths)
    if settings.estimate is not None:
        problems += _estimate_problems(settings, studies)
    return problems, files, _warnings(settings)


def settings_problems(settings: MeasurementSettings) -> list[str]:
    """What the settings alone show to be wrong: rate and speed, units, the list of records."""
    return _rate_problems(settings) + _unit_problems(settings) + _record_list_problems(settings)


def _rate_problems(settings: MeasurementSettings) -> list[str]:
    """The rate and speed must be given by exactly one of the three ways."""
    if settings.tacho is not None:
        return _tacho_problems(settings)
    if settings.samples_per_revolution is not None or any(
        r.samples_per_revolution for r in settings.records
    ):
        return _order_problems(settings)
    return _speed_problems(settings)


def _tacho_problems(settings: MeasurementSettings) -> list[str]:
    per_record = [r for r in settings.records if r.samples_per_revolution or r.shaft_speed_hz]
    if settings.sample_rate_hz is None:
        return ["tacho: a tachometer needs sample_rate_hz (pulse times are in seconds)"]
    if settings.shaft_speed_hz or settings.samples_per_revolution or per_record:
        return [
            "tacho: give the speed by the tachometer alone (no shaft_speed_hz or "
            "samples_per_revolution, here or in the records)"
        ]
    return []


def _order_problems(settings: MeasurementSettings) -> list[str]:
    if settings.sample_rate_hz is not None or settings.shaft_speed_hz is not None:
        return [
            "samples_per_revolution: give it alone (the rate unknown), or sample_rate_hz with "
            "shaft_speed_hz instead"
        ]
    if any(r.shaft_speed_hz for r in settings.records):
        return ["records: shaft_speed_hz goes with sample_rate_hz, not samples_per_revolution"]
    missing = [
        i
        for i, r in enumerate(settings.records)
        if settings.record_samples_per_revolution(r) is None
    ]
    if missing:
        return [
            f"samples_per_revolution: records[{missing[0]}] has none (set samples_per_revolution "
            "for all records, or for each)"
        ]
    return []


def _speed_problems(settings: MeasurementSettings) -> list[str]:
    if settings.sample_rate_hz is None:
        return [
            "sample_rate_hz: give the rate and speed by sample_rate_hz with shaft_speed_hz, "
            "sample_rate_hz with tacho, or samples_per_revolution"
        ]
    records = settings.records
    missing = [
        i for i, r in enumerate(records) if (r.shaft_speed_hz or settings.shaft_speed_hz) is None
    ]
    if missing:
        return [
            f"shaft_speed_hz: records[{missing[0]}] has no shaft speed (set shaft_speed_hz, or "
            "tacho for a varying speed)"
        ]
    if any(r.samples_per_revolution for r in records):
        return ["records: samples_per_revolution goes with samples_per_revolution alone"]
    return []


def _unit_problems(settings: MeasurementSettings) -> list[str]:
    if settings.units == "V" and settings.sensitivity_v_per_unit is None:
        return [
            "sensitivity_v_per_unit: units V need the sensor's sensitivity [V per "
            f"{settings.sensor_units}]"
        ]
    if settings.units != "V" and settings.sensitivity_v_per_unit is not None:
        return [f"sensitivity_v_per_unit: only used with units V, not {settings.units}"]
    return []


def _record_list_problems(settings: MeasurementSettings) -> list[str]:
    problems = []
    ids = [r.id for r in settings.records]
    for i, record in enumerate(settings.records):
        if ids.index(record.id) != i:
            problems.append(
                f"records[{i}].id: '{record.id}' is also records[{ids.index(record.id)}]"
            )
    healthy = {r.sensor_name for r in settings.records if r.condition == "healthy"}
    if not healthy:
        problems.append("records: no record has condition healthy; the baseline needs one")
        return problems
    for i, record in enumerate(settings.records):
        if record.sensor_name not in healthy:
            problems.append(
                f"records[{i}]: no healthy record of its sensor '{record.sensor_name}' to "
                "compare it with (records are compared with their sensor's healthy records)"
            )
    return problems


def _file_problems(
    settings: MeasurementSettings, index: int, record: MeasuredRecord, path: Path
) -> tuple[list[str], int | None]:
    """Header problems of one record's file, and its length where the header tells."""
    key = f"records[{index}]"
    try:
        info = rec.inspect(path)
    except rec.RecordError as err:
        return [f"{key}.file: {err}"], None
    problems = []
    columns = [("column", record.column)]
    if settings.tacho is not None:
        columns.append(("tacho.column", settings.tacho.column))
    for name, column in columns:
        if column not in info.columns:
            problems.append(
                f"{key}.{name}: '{column}' is not a column of {path} (it has "
                f"{', '.join(info.columns) or 'none'})"
            )
    rate = settings.sample_rate_hz
    if info.sample_rate_hz is not None and rate is not None and info.sample_rate_hz != rate:
        problems.append(
            f"{key}.file: {path} is sampled at {info.sample_rate_hz:g} Hz (its WAV header), "
            f"but sample_rate_hz is {rate:g}"
        )
    length = None if info.n_samples is None else info.n_samples.get(record.column)
    return problems, length


def _length_problems(settings: MeasurementSettings, lengths: Mapping[int, int | None]) -> list[str]:
    """Nyquist order, revolutions and segments, where the settings and headers tell."""
    problems = []
    teeth = settings.monitored_teeth
    segment = settings.analysis.segment_revolutions
    healthy_segments: dict[str, int | None] = {}
    for i, record in enumerate(settings.records):
        s = settings.record_samples_per_revolution(record)
        if s is not None and s / 2 < 2 * teeth:
            key = "samples_per_revolution" if settings.sample_rate_hz is None else "sample_rate_hz"
            problems.append(
                f"{key}: records[{i}] has {s:g} samples per revolution, a Nyquist order of "
                f"{s / 2:g}, below the second mesh harmonic (order {2 * teeth})"
            )
            continue
        n = lengths.get(i)
        revolutions = None if (n is None or s is None) else math.floor(n / s + 1e-9)
        if revolutions is not None and revolutions < max(MIN_REVOLUTIONS, segment or 0):
            need = max(MIN_REVOLUTIONS, segment or 0)
            problems.append(
                f"records[{i}]: {settings.records[i].file} holds {n} samples, {n / s:.2f} "
                f"revolutions of the monitored shaft; it needs at least {need}"
            )
        if record.condition == "healthy":
            pieces = None if revolutions is None else revolutions // (segment or revolutions)
            total = healthy_segments.get(record.sensor_name, 0)
            healthy_segments[record.sensor_name] = (
                None if pieces is None or total is None else total + pieces
            )
    for sensor, total in healthy_segments.items():
        if total is not None and total < 2:
            problems.append(
                f"analysis.segment_revolutions: the healthy records of sensor '{sensor}' give "
                f"{total} segment; the baseline spread needs 2 or more (add healthy records, or "
                "set segment_revolutions to cut them into segments)"
            )
    return problems


def _estimate_problems(settings: MeasurementSettings, studies: Mapping[str, Any]) -> list[str]:
    estimate = settings.estimate
    assert estimate is not None
    if estimate.study not in studies:
        known = ", ".join(sorted(studies)) or "none"
        return [
            f"estimate.study: '{estimate.study}' is not defined in study_settings "
            f"(defined: {known})"
        ]
    problems = []
    teeth = studies[estimate.study].pair.n_pinion
    if teeth != settings.monitored_teeth:
        problems.append(
            f"estimate.study: '{estimate.study}''s cracked pinion has {teeth} teeth, but "
            f"monitored_teeth is {settings.monitored_teeth}: not this gearbox"
        )
    # The study's own list: a friction study writes the 8-DOF model's signals too.
    written = signal_variables(friction=studies[estimate.study].settings.dynamics.friction.active)
    if estimate.signal_variable not in written:
        problems.append(
            f"estimate.signal_variable: '{estimate.signal_variable}' is not a signal that study "
            f"'{estimate.study}' simulates ({', '.join(written)})"
        )
    else:
        units, ours = variable_units(estimate.signal_variable), physical_units(settings)
        if ours not in ("1", units):
            problems.append(
                f"estimate.signal_variable: {estimate.signal_variable} is in {units}, the "
                f"records in {ours}: the sensor sees another quantity"
            )
    problems += _feature_problems(estimate)
    return problems


def _feature_problems(estimate: EstimateSettings) -> list[str]:
    problems = []
    kinds = {"tsa": "original", "tsa_residual": "tsa_residual", "tsa_difference": "tsa_difference"}
    for i, (signal, indicator) in enumerate(estimate.feature_pairs()):
        key = f"estimate.features[{i}]"
        if signal not in MEASURED_SIGNALS or indicator not in MEASURED_INDICATORS:
            problems.append(
                f"{key}: '{signal}:{indicator}' names no signal of {MEASURED_SIGNALS} or no "
                "indicator of the catalogue (or ser)"
            )
            continue
        entry = catalogue.INDICATORS.get(indicator)
        applies = signal == "tsa" if entry is None else kinds[signal] in entry.signals
        if not applies:
            problems.append(f"{key}: {indicator} does not apply to the {signal} signal")
        elif indicator in BASELINE_INDICATORS or (entry is not None and entry.units == "signal"):
            problems.append(
                f"{key}: {indicator} depends on the baseline or on the sensor's scale; the "
                "estimate compares dimensionless features of the record alone"
            )
    return problems


def _warnings(settings: MeasurementSettings) -> list[str]:
    cautions = []
    if settings.estimate is not None and physical_units(settings) == "1":
        cautions.append(
            "units 1 (scale unknown): the estimate assumes the records measure "
            f"{settings.estimate.signal_variable}"
        )
    timed = settings.sequence
    if len(timed) == 1:
        cautions.append("one record has time_h: a tracked sequence needs two or more")
    elif len(timed) > 1 and settings.estimate is None:
        cautions.append("records have time_h but no estimate: no trajectory is tracked")
    return cautions
