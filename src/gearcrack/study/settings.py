"""A study's settings as typed, frozen dataclasses, validated once against the packaged schema.

The JSON schemas in ``gearcrack/schemas/`` (shipped with the package; ``workflow/schemas/``
links to them) are the one source of every setting's default and bounds.  A configuration
dictionary -- ``config/config.yaml``, a sweep point, a test's partial section -- is checked
against them once (:func:`schema_errors`), which also fills the defaults, and then turned into
the dataclasses below (:func:`from_mapping`); no function of the package has a default for a
setting.

Sections.  A study's settings fall into the sections of :data:`SECTIONS`: the gearbox file's
content (``gearbox``) and the blocks of ``study_settings.<study>`` (``crack``, ``stiffness``,
``fourier``, ``dynamics``, ``record``, ``analysis``, ``noise``, ``validation``).  A workflow
stage receives the sections it depends on -- its own and every upstream stage's -- as JSON
(:meth:`StudySettings.sections_json`, the rules' ``params.settings``), typed again by
:meth:`StageSettings.from_json`.  Every output records which sections it depends on and their
hashes (:meth:`StageSettings.provenance`), so that a later stage can tell a stale or foreign
input from its own settings.  Fields marked :data:`EXECUTION` (``dynamics.levels_per_job``) say
how the work is split, not what is computed: they are left out of the JSON and the hashes.
"""

from __future__ import annotations

import copy
import functools
import hashlib
import json
import subprocess
import types
import typing
from collections.abc import Mapping
from dataclasses import asdict, dataclass, field, fields, is_dataclass
from pathlib import Path
from typing import Any, Literal

from gearcrack._version import __version__
from gearcrack.study.guards import ConfigError
from gearcrack.study.schema import load_yaml, packaged_schema, schema_errors

__all__ = [
    "EXECUTION",
    "SECTIONS",
    "AnalysisSettings",
    "ConfigError",
    "CrackSettings",
    "DetectionSettings",
    "DynamicsSettings",
    "FaultSettings",
    "FourierSettings",
    "GrowthSettings",
    "FrictionSettings",
    "NoiseSettings",
    "RecordSettings",
    "StageSettings",
    "StiffnessSettings",
    "StudySettings",
    "ValidationSettings",
    "from_mapping",
    "load_yaml",
    "packaged_schema",
    "schema_errors",
    "provenance",
    "section",
    "settings_hash",
]

SECTIONS = (
    "gearbox",
    "crack",
    "fault",
    "stiffness",
    "fourier",
    "dynamics",
    "record",
    "analysis",
    "noise",
    "validation",
    "growth",
)
"""The settings sections, in the order of the workflow's stages."""

EXECUTION = {"execution": True}
"""Field metadata of an execution-only setting: not in a stage's settings, not hashed."""


def switched_off(pointer: str) -> dict[str, str]:
    """Field metadata of a model extension that is off unless configured (``dynamics.friction``).

    The section has no default of its own in the schema: a configuration without it stays as it
    was, and :func:`from_mapping` fills the schema's defaults of its keys (at ``pointer``, a
    JSON pointer into the config schema).  While it is off (its ``active`` property false) it
    is left out of a stage's JSON and hashes, so adding the extension changed no existing
    result's provenance (:func:`section_json`).
    """
    return {"off_defaults": pointer}


@functools.cache
def _type_hints(kind: type) -> dict[str, Any]:
    """The resolved annotations of a settings dataclass, computed once per class."""
    return typing.get_type_hints(kind)


# --- the sections ------------------------------------------------------------------------------
@dataclass(frozen=True)
class CrackSettings:
    """``crack``: the crack path and the study's crack levels (section 3.2)."""

    angle_deg: float
    q1_step_m: float
    q2_step_m: float
    q2_max_fraction: float
    extra_levels_percent: tuple[float, ...]
    sample_cracks_m: tuple[tuple[float, float], ...]
    cracked_tooth: int


# --- fault kinds beyond the crack (issue 22) ------------------------------------------------------
@dataclass(frozen=True)
class SpallSettings:
    """``fault.spall``: a rectangular spall of the loaded flank, its sizes at 100 %."""

    start_m: float
    length_m: float
    width_m: float
    depth_m: float
    levels_percent: tuple[float, ...]


@dataclass(frozen=True)
class PittingSettings:
    """``fault.pitting``: circular pits seeded in a band of the flank, their sizes at 100 %."""

    count: int
    radius_m: float
    depth_m: float
    band_start_m: float
    band_length_m: float
    case_depth_m: float
    seed: int
    levels_percent: tuple[float, ...]


@dataclass(frozen=True)
class ChippingSettings:
    """``fault.chipping``: a corner chip at the tip, its sizes at 100 %."""

    length_m: float
    height_m: float
    levels_percent: tuple[float, ...]


@dataclass(frozen=True)
class BreakageSettings:
    """``fault.breakage``: the tooth missing above ``r_a - tip_loss_m`` at 100 %."""

    tip_loss_m: float
    levels_percent: tuple[float, ...]


@dataclass(frozen=True)
class FaultSettings:
    """``fault``: the faulty tooth's fault kind and each kind's settings.

    A crack study (``kind: crack``, the default) takes its crack from the ``crack`` section and
    records no ``fault`` section in its stages' settings or hashes (:func:`active_fault`), so its
    files are those of a study without the section.
    """

    kind: Literal["crack", "spall", "pitting", "chipping", "breakage"]
    spall: SpallSettings
    pitting: PittingSettings
    chipping: ChippingSettings
    breakage: BreakageSettings

    def kind_settings(self) -> Any:
        """The settings of the study's kind (not for ``crack``)."""
        return getattr(self, self.kind)


def _fault_kind(fault: Mapping[str, Any]) -> str:
    """The kind of a ``fault`` mapping, the schema's default where it does not say."""
    if "kind" in fault:
        return fault["kind"]
    return packaged_schema("config")["$defs"]["study"]["properties"]["fault"]["properties"]["kind"][
        "default"
    ]


def fault_json(fault: Mapping[str, Any]) -> dict[str, Any]:
    """A ``fault`` mapping reduced to what its study computes with: ``kind`` and its settings."""
    kind = _fault_kind(fault)
    return {"kind": kind, **({kind: copy.deepcopy(fault[kind])} if kind in fault else {})}


def active_fault(fault: Any) -> bool:
    """Whether a ``fault`` section (typed, a mapping, or None) describes more than a crack."""
    if fault is None:
        return False
    kind = _fault_kind(fault) if isinstance(fault, Mapping) else fault.kind
    return kind != "crack"


@dataclass(frozen=True)
class StiffnessSettings:
    """``stiffness``: the model, sampling and quadrature of the mesh stiffness (chapter 3)."""

    model: Literal["thesis", "fillet_foundation"]
    samples_per_mesh: int
    quadrature_nodes: int
    min_section_fraction: float
    # fillet_foundation's rules (gearcrack.mechanics.crack_rules; issue 24)
    crack_section_rule: Literal["tian", "compliance", "fe_energy"]
    reading_point: Literal["contact", "centre_line"]
    shear: Literal["uniform", "tapered"]


@dataclass(frozen=True)
class FourierSettings:
    """``fourier``: the Fourier fits of k_t (eqs 4.8, 4.9)."""

    mesh_harmonics: int
    shaft_harmonics: int
    max_sweeps: int
    tolerance: float


@dataclass(frozen=True)
class FrictionSettings:
    """``dynamics.friction``: sliding friction on each tooth pair (:mod:`.dynamics.friction`)."""

    coefficient: float

    @property
    def active(self) -> bool:
        """Whether the 8-DOF friction model runs (a coefficient above 0)."""
        return self.coefficient > 0


@dataclass(frozen=True)
class DynamicsSettings:
    """``dynamics``: the 6-DOF model's switches and its solver (chapter 4)."""

    stiffness_model: Literal["fourier", "interpolate"]
    mesh_force_sign: Literal["printed", "newton"]
    torque: Literal["as_printed", "balanced"]
    method: Literal["periodic", "settle", "bdf", "bdf_absolute"]
    steps_per_sample: int
    # Crack levels per simulation job; None in a stage's settings, which leave it out.
    levels_per_job: int | None = field(metadata=EXECUTION)
    settling_time_s: float
    rtol: float
    atol: float
    friction: FrictionSettings = field(
        metadata=switched_off("#/$defs/study/properties/dynamics/properties/friction")
    )


@dataclass(frozen=True)
class RecordSettings:
    """``record``: the sampled record (section 4.2)."""

    sample_rate_hz: float
    duration_s: float
    whole_revolutions: bool


@dataclass(frozen=True)
class DetectionSettings:
    """``analysis.detection``: thresholds of the earliest-detection table (our Table 5.1)."""

    change_percent: float
    fgp_percent: float
    frequency_fgp_percent: float


@dataclass(frozen=True)
class AnalysisSettings:
    """``analysis``: residuals, indicators and detection (ch. 5, :mod:`.signals.analysis`)."""

    signal_variable: str
    n_mesh_harmonics: int
    n_shaft_harmonics: int
    method1_variant: Literal["two_sided", "thesis"]
    remove_mean: bool
    baseline_levels_percent: tuple[float, ...]
    threshold_sigma: float
    std_ddof: int
    detection: DetectionSettings


@dataclass(frozen=True)
class NoiseSettings:
    """``noise``: the measurement-noise campaigns (:mod:`gearcrack.signals.noise_study`)."""

    snr_db: tuple[float, ...]
    realizations: int
    seed: int
    noise_model: Literal["white", "bandlimited"]
    band_hz: tuple[float, float] | None
    method2_reference: Literal["record", "synchronous"]
    reference_records: int
    tsa_method: Literal["fourier", "cubic", "linear"]
    false_alarm: float
    required_probability: float
    threshold: Literal["quantile", "gaussian"]
    rising_indicators: tuple[str, ...] | None
    example_levels_percent: tuple[float, ...]
    figure_snr_db: float


@dataclass(frozen=True)
class ValidationSettings:
    """``validation``: the comparison with the thesis's numbers."""

    against_thesis: bool
    companion: str | None
    stiffness_companion: str | None


@dataclass(frozen=True)
class GrowthSettings:
    """``growth``: Paris-law growth over the FE SIF table (:mod:`gearcrack.mechanics.growth`)."""

    load_factor: float
    initial_crack_length_m: float
    sif_crack_lengths: int
    sif_contact_positions: int
    element_size_modules: float


@dataclass(frozen=True)
class StudySettings:
    """One study's validated settings (``study_settings.<study>`` of ``config/config.yaml``)."""

    gearbox_file: str = field(metadata={"key": "gearbox"})
    also_analyse: tuple[str, ...]
    crack: CrackSettings
    fault: FaultSettings
    stiffness: StiffnessSettings
    fourier: FourierSettings
    dynamics: DynamicsSettings
    record: RecordSettings
    analysis: AnalysisSettings
    noise: NoiseSettings
    validation: ValidationSettings
    growth: GrowthSettings

    @property
    def computes_fe_table(self) -> bool:
        """Whether the stiffness job computes the ``fe_energy`` rule's FE table.

        ``fillet_foundation`` with that rule on a crack; a study of another fault kind uses
        the rules for its healthy beams only.
        """
        stiffness = self.stiffness
        return (
            stiffness.model == "fillet_foundation"
            and stiffness.crack_section_rule == "fe_energy"
            and not active_fault(self.fault)
        )

    def sections_json(self, gearbox: Mapping[str, Any], names: typing.Iterable[str]) -> dict:
        """The sections ``names`` as JSON (``gearbox``: the file's content): a stage's params.

        Keys sorted, execution-only fields left out: equal settings give equal JSON, and
        Snakemake, which compares params as text, reruns a stage only when they differ.
        """
        sections = {
            name: dict(gearbox) if name == "gearbox" else section_json(getattr(self, name))
            for name in sorted(set(names), key=SECTIONS.index)
            if name != "fault" or active_fault(self.fault)
        }
        return json.loads(json.dumps(sections, sort_keys=True))


@dataclass(frozen=True)
class StageSettings:
    """The settings sections one workflow stage depends on (None: not among them)."""

    study: str
    gearbox: dict[str, Any] | None = None
    crack: CrackSettings | None = None
    fault: FaultSettings | None = None
    stiffness: StiffnessSettings | None = None
    fourier: FourierSettings | None = None
    dynamics: DynamicsSettings | None = None
    record: RecordSettings | None = None
    analysis: AnalysisSettings | None = None
    noise: NoiseSettings | None = None
    validation: ValidationSettings | None = None
    growth: GrowthSettings | None = None

    @classmethod
    def from_json(cls, study: str, sections: Mapping[str, Any]) -> StageSettings:
        """The typed sections of a stage's params (:meth:`StudySettings.sections_json`)."""
        hints = _type_hints(StudySettings)
        typed: dict[str, Any] = {}
        for name, values in sections.items():
            if name == "gearbox":
                typed[name] = copy.deepcopy(dict(values))
                continue
            if name not in SECTIONS:
                raise ValueError(f"unknown settings section {name!r}")
            if name == "fault":  # the active kind's settings; the others' from the schema
                typed[name] = section("fault", values)
                continue
            kind = hints[name]
            execution = {f.name: None for f in fields(kind) if f.metadata.get("execution")}
            typed[name] = from_mapping(kind, {**values, **execution})
        return cls(study, **typed)

    @property
    def sections(self) -> tuple[str, ...]:
        """Names of the sections present, in :data:`SECTIONS` order."""
        return tuple(name for name in SECTIONS if getattr(self, name) is not None)

    def as_json(self) -> dict[str, Any]:
        """The sections present as JSON (as :meth:`StudySettings.sections_json`)."""
        out = {}
        for name in self.sections:
            value = getattr(self, name)
            out[name] = dict(value) if name == "gearbox" else section_json(value)
        return json.loads(json.dumps(out, sort_keys=True))

    def provenance(self) -> dict[str, str]:
        """Global attributes recording what produced a file (never a wall-clock time).

        ``config_sha256`` hashes the sections the file depends on, which
        ``settings_sections`` names; ``settings_sha256`` holds each section's own hash (JSON).
        """
        sections = self.as_json()
        return {
            "study": self.study,
            "gearcrack_version": __version__,
            "git_commit": git_commit(),
            "config_sha256": settings_hash(sections),
            "settings_sections": " ".join(self.sections),
            "settings_sha256": json.dumps(
                {name: settings_hash(value) for name, value in sections.items()}, sort_keys=True
            ),
            "Conventions": "CF-1.10",
        }


# --- from dictionaries to dataclasses and back -------------------------------------------------
def from_mapping(kind: type, data: Mapping[str, Any]) -> Any:
    """The dataclass ``kind`` from a schema-validated mapping (every key present).

    Lists become tuples, numbers the field's type; nested sections recurse.

    Raises
    ------
    ValueError
        If a key is missing or unknown (the schema check fills and rejects them first).
    """
    hints = _type_hints(kind)
    keys = {f.metadata.get("key", f.name): f for f in fields(kind)}
    data = {**_off_sections(keys, data), **data}
    unknown = set(data) - set(keys)
    missing = set(keys) - set(data)
    if unknown or missing:
        raise ValueError(
            f"{kind.__name__}: unknown keys {sorted(unknown)}, missing keys {sorted(missing)}"
        )
    return kind(**{f.name: _convert(hints[f.name], data[key]) for key, f in keys.items()})


def _off_sections(keys: Mapping[str, Any], data: Mapping[str, Any]) -> dict[str, Any]:
    """The schema's defaults of the switched-off model extensions that ``data`` lacks."""
    out = {}
    for key, f in keys.items():
        pointer = f.metadata.get("off_defaults")
        if pointer is not None and key not in data:
            out[key] = {}
            schema_errors(out[key], "config", key, pointer)
    return out


def _convert(kind: Any, value: Any) -> Any:
    if is_dataclass(kind):
        return from_mapping(kind, value)
    origin, args = typing.get_origin(kind), typing.get_args(kind)
    if origin in (typing.Union, types.UnionType):
        (inner,) = (arg for arg in args if arg is not type(None))
        return None if value is None else _convert(inner, value)
    if origin is tuple:
        kinds = [args[0]] * len(value) if args[-1] is Ellipsis else args
        return tuple(_convert(k, v) for k, v in zip(kinds, value, strict=True))
    if origin is Literal:
        return str(value)
    return kind(value) if kind in (str, float, int, bool) else copy.deepcopy(value)


def section_json(settings: Any) -> dict[str, Any]:
    """A section as a JSON-able dict without its execution-only fields.

    The ``fault`` section holds only its kind and that kind's settings (:func:`fault_json`).
    """
    if isinstance(settings, FaultSettings):
        return fault_json(asdict(settings))
    out = asdict(settings)
    for f in fields(settings):
        off = f.metadata.get("off_defaults") and not getattr(settings, f.name).active
        if f.metadata.get("execution") or off:
            del out[f.name]
    return out


def section(name: str, values: Mapping[str, Any] | None = None) -> Any:
    """One section from a partial mapping, checked by the schema with its defaults filled.

    For scripts, notebooks and tests that need one section without a whole configuration,
    e.g. ``section("analysis", {"baseline_levels_percent": [0, 0.1, 0.2]})``.

    Raises
    ------
    ConfigError
        Naming every key of ``values`` the schema rejects.
    """
    data = copy.deepcopy(dict(values or {}))
    pointer = f"#/$defs/study/properties/{name}"
    problems = schema_errors(data, "config", name, pointer)
    if problems:
        raise ConfigError("\n".join(problems))
    return from_mapping(_type_hints(StudySettings)[name], data)


def provenance(name: str, content: Any) -> dict[str, str]:
    """Global attributes of a file that no single study's stage writes (a sweep's summary).

    ``content`` is what the file depends on (JSON-able); never a wall-clock time.
    """
    return {
        "study": name,
        "gearcrack_version": __version__,
        "git_commit": git_commit(),
        "config_sha256": settings_hash(content),
        "Conventions": "CF-1.10",
    }


def settings_hash(sections: Any) -> str:
    """SHA-256 of settings as canonical JSON: equal settings give equal hashes."""
    canonical = json.dumps(sections, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(canonical.encode()).hexdigest()


@functools.cache
def git_commit() -> str:
    """The commit of the working tree the code runs from, or ``unknown`` outside git."""
    here = Path(__file__).resolve().parent
    try:
        out = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=here, capture_output=True, text=True, check=True
        )
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return out.stdout.strip()
