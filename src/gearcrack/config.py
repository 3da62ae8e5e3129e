"""From validated configuration dictionaries to model objects.

The workflow validates ``config/config.yaml`` and each gearbox file against the JSON schemas in
``workflow/schemas/`` first; these functions then build the objects the science modules use
and run the physical checks that a schema cannot express.
"""

from __future__ import annotations

import copy
import dataclasses
import functools
import json
import math
from pathlib import Path
from typing import Any

from gearcrack import guards, stiffness_models
from gearcrack.geometry import GearPair, module_from_diametral_pitch
from gearcrack.stiffness import Crack


class ConfigError(ValueError):
    """A user's configuration that cannot be run; the message names the field and the reason."""


def load_yaml(path: str | Path) -> dict[str, Any]:
    """Read a YAML mapping, with a :class:`ConfigError` naming the file if it is not one."""
    # guards: the one YAML rule (regular file, size cap, no tags, YAML 1.2, finite numbers).
    try:
        return guards.read_yaml(path)
    except guards.GuardError as err:
        raise ConfigError(str(err)) from err


def gear_pair(gearbox: dict[str, Any]) -> GearPair:
    """The :class:`GearPair` of a gearbox file (module taken from ``module_m`` or pitch)."""
    gp, material = gearbox["gear_pair"], gearbox["material"]
    if "module_m" in gp:
        module = float(gp["module_m"])
    else:
        module = module_from_diametral_pitch(float(gp["diametral_pitch_per_inch"]))
    return GearPair(
        n_pinion=int(gp["pinion_teeth"]),
        n_gear=int(gp["gear_teeth"]),
        module=module,
        pressure_angle=math.radians(gp["pressure_angle_deg"]),
        face_width=float(gp["face_width_m"]),
        youngs_modulus=float(material["youngs_modulus_pa"]),
        poisson_ratio=float(material["poisson_ratio"]),
        addendum_coefficient=float(gp.get("addendum_coefficient", 1.0)),
    )


@dataclasses.dataclass(frozen=True)
class CrackLevel:
    """One crack of the study's grid.

    ``id`` is stable and safe as a file name and Snakemake wildcard: ``c`` and the total crack
    length q1 + q2 in units of 0.1 micrometre, six digits (``c001000`` is 0.1 mm).
    """

    id: str
    percent: float
    crack: Crack


def crack_id(total_length: float) -> str:
    """Stable identifier of a crack of total length ``total_length`` [m]."""
    return f"c{round(total_length * 1e7):06d}"


def crack_from_length(
    pair: GearPair, total: float, angle: float, q1_max: float | None = None
) -> Crack:
    """Split a total crack length into q1 (to the centre line) and q2 (beyond it).

    ``q1_max`` is the stiffness model's (the thesis's eq 3.26 when ``None``).
    """
    q1_max = pair.q1_max(angle) if q1_max is None else q1_max
    if total <= q1_max:
        return Crack(q1=total, q2=0.0, angle=angle)
    return Crack(q1=q1_max, q2=total - q1_max, angle=angle)


def crack_grid(
    pair: GearPair, crack_settings: dict[str, Any], q1_max: float | None = None
) -> list[CrackLevel]:
    """The study's crack levels, healthy first, sorted by crack length (section 3.2).

    q1 grows in ``q1_step_m`` steps up to q1_max (eq 3.26), then the crack turns and q2 grows
    in ``q2_step_m`` steps up to ``q2_max_fraction`` q1_max; ``extra_levels_percent`` adds
    levels given as percent of the full crack length 2 q1_max (modelling note 9).  ``q1_max`` is
    the stiffness model's (the thesis's eq 3.26 when ``None``).
    """
    angle = math.radians(crack_settings["angle_deg"])
    q1_max = pair.q1_max(angle) if q1_max is None else q1_max
    full = 2 * q1_max
    lengths = [0.0]
    lengths += _steps(crack_settings["q1_step_m"], q1_max)
    lengths += [
        q1_max + q2
        for q2 in _steps(crack_settings["q2_step_m"], crack_settings["q2_max_fraction"] * q1_max)
    ]
    lengths += [p / 100 * full for p in crack_settings.get("extra_levels_percent", [])]
    levels = {}
    for total in sorted(lengths):
        level = CrackLevel(
            crack_id(total), 100 * total / full, crack_from_length(pair, total, angle, q1_max)
        )
        if level.id in levels:
            raise ConfigError(
                f"crack: two crack levels ({levels[level.id].percent:.4f} % and "
                f"{level.percent:.4f} %) are closer than 0.1 micrometre"
            )
        levels[level.id] = level
    return list(levels.values())


def _steps(step: float, maximum: float) -> list[float]:
    """step, 2 step, ... up to maximum (inclusive within 1e-9 of a step)."""
    count = math.floor(maximum / step + 1e-9)
    return [step * i for i in range(1, count + 1)]


@dataclasses.dataclass(frozen=True)
class Study:
    """A study's validated settings, its gearbox file's content and the objects built from them."""

    name: str
    settings: dict[str, Any]
    gearbox: dict[str, Any]
    pair: GearPair
    levels: list[CrackLevel]

    @property
    def crack_ids(self) -> list[str]:
        """Ids of the crack levels, healthy first."""
        return [level.id for level in self.levels]


def schema_errors(
    data: dict[str, Any],
    schema_path: str | Path,
    source: str,
    definition: str | None = None,
) -> list[str]:
    """Messages ``source: key.path: reason`` for every violation of a JSON schema (YAML file).

    Missing optional keys are filled in ``data`` with the schema's defaults.  ``definition``
    validates against ``#/$defs/DEFINITION`` of the schema instead of the whole.
    """
    validator = _validator(str(schema_path), definition)
    messages = []
    for error in sorted(validator.iter_errors(data), key=lambda e: list(map(str, e.path))):
        where = ".".join(str(p) for p in error.absolute_path) or "(top level)"
        messages.append(f"{source}: {where}: {error.message}")
    return messages


@functools.cache
def _validator(schema_path: str, definition: str | None):
    """A JSON-schema validator that fills defaults, built once per schema (and definition)."""
    import jsonschema  # noqa: PLC0415 (only needed when loading a workflow configuration)

    schema = load_yaml(schema_path)
    if definition is not None:
        schema = {"$defs": schema["$defs"], "$ref": f"#/$defs/{definition}"}
    base = jsonschema.Draft202012Validator
    check_properties = base.VALIDATORS["properties"]

    def fill_defaults(validator, properties, instance, schema):
        if isinstance(instance, dict):
            for key, sub in properties.items():
                if isinstance(sub, dict) and "default" in sub:
                    instance.setdefault(key, copy.deepcopy(sub["default"]))
        yield from check_properties(validator, properties, instance, schema)

    return jsonschema.validators.extend(base, {"properties": fill_defaults})(schema)


def check_config(data: dict[str, Any], source: str, schema_path: str | Path) -> None:
    """Raise :class:`ConfigError` listing every schema violation of ``data``."""
    problems = schema_errors(data, schema_path, source)
    if problems:
        raise ConfigError("\n".join(problems))


def load_workflow(
    workflow_config: dict[str, Any], root: str | Path, workdir: str | Path | None = None
) -> tuple[dict[str, Study], list[str]]:
    """The workflow's entry point: check ``config.yaml``'s content and load every listed study.

    The schemas are read from the workflow's source tree ``root``, the gearbox files relative to
    the working directory ``workdir`` (default ``root``), where ``config/`` lives.  Returns the
    studies and the warnings; raises :class:`ConfigError` with every problem.
    """
    schemas = Path(root).resolve() / "workflow/schemas"
    check_config(workflow_config, "config", schemas / "config.schema.yaml")
    warnings: list[str] = []
    workdir = Path(root if workdir is None else workdir)
    return load_studies(workflow_config, workdir, schemas, warnings), warnings


def load_studies(
    workflow_config: dict[str, Any],
    root: str | Path,
    schema_dir: str | Path,
    warnings: list[str] | None = None,
) -> dict[str, Study]:
    """Load, validate and check every study listed in ``studies``.

    Legal but suspicious inputs are appended to ``warnings`` (when given), each naming its
    consequence.

    Raises
    ------
    ConfigError
        With one line per problem, each naming the file, the key and the reason.
    """
    root = Path(root)
    problems: list[str] = []
    studies: dict[str, Study] = {}
    for name in workflow_config["studies"]:
        if name not in workflow_config["study_settings"]:
            known = ", ".join(sorted(workflow_config["study_settings"]))
            problems.append(
                f"config: studies: '{name}' is not defined in study_settings (defined: {known})"
            )
            continue
        settings = workflow_config["study_settings"][name]
        try:
            gearbox = load_yaml(root / settings["gearbox"])
        except ConfigError as err:
            problems.append(f"config: study_settings.{name}.gearbox: {err}")
            continue
        found = schema_errors(
            gearbox, Path(root) / schema_dir / "gearbox.schema.yaml", settings["gearbox"]
        )
        if found:
            problems += found
            continue
        study, errors, cautions = load_study(name, settings, gearbox)
        problems += errors
        if warnings is not None:
            warnings += cautions
        if study is not None:
            studies[name] = study
    if problems:
        raise ConfigError("\n".join(problems))
    return studies


def load_study(
    name: str,
    settings: dict[str, Any],
    gearbox: dict[str, Any],
    where: str | None = None,
) -> tuple[Study | None, list[str], list[str]]:
    """Build a study from its schema-valid settings and gearbox content, and check it.

    ``settings["record"]`` is adjusted in place by ``record.whole_revolutions``.  Problems
    are prefixed with ``where`` (default ``config: study_settings.NAME``) or name the gearbox
    file; warnings with the study's name.

    Returns
    -------
    study, errors, warnings
        ``study`` is None when there are errors.
    """
    where = where if where is not None else f"config: study_settings.{name}"
    pair = gear_pair(gearbox)
    physical = [f"{settings['gearbox']}: gear_pair: {p}" for p in pair.problems()]
    model = stiffness_models.model_name(settings["stiffness"])
    physical += [
        f"{settings['gearbox']}: {p}"
        for p in stiffness_models.gearbox_problems(pair, gearbox, model)
    ]
    if physical:
        return None, physical, []
    angle = math.radians(settings["crack"]["angle_deg"])
    try:
        levels = crack_grid(
            pair, settings["crack"], stiffness_models.q1_max(pair, gearbox, model, angle)
        )
    except ConfigError as err:
        return None, [f"{where}.{err}"], []
    study = Study(name, settings, gearbox, pair, levels)
    try:
        whole_revolutions(settings["record"], shaft_frequency(gearbox))
    except ValueError as err:
        return None, [f"{where}.record.whole_revolutions: {err}"], []
    errors, cautions = study_problems(study)
    return (
        None if errors else study,
        [f"{where}.{e}" for e in errors],
        [f"{name}: {c}" for c in cautions],
    )


@dataclasses.dataclass(frozen=True)
class Sweep:
    """A validated sweep: its axes and points, each point with its study.

    The points are :class:`gearcrack.sweep.SweepPoint` in grid order; a point's
    :class:`Study` is named ``sweeps/SWEEP/points/ID``.
    """

    name: str
    base: str
    outputs: str
    axes: list[Any]
    points: list[Any]
    base_values: dict[str, Any]  # the base study's value of each axis key

    @property
    def directory(self) -> str:
        """Where the sweep's results go, relative to the workflow root."""
        return f"results/sweeps/{self.name}"


def load_sweeps(
    workflow_config: dict[str, Any],
    root: str | Path,
    schema_dir: str | Path,
    warnings: list[str] | None = None,
) -> dict[str, Sweep]:
    """Expand and check every sweep listed in ``sweeps`` (``config.yaml`` already schema-valid).

    Every point is validated like a study: its settings and gearbox content against the
    schemas, then the physical checks.  A point's record must hold whole shaft revolutions:
    ``record.whole_revolutions: true`` in the base study (or the sweep's overrides) shortens
    each point's record to whole revolutions; otherwise a point that does not is an error
    (a study only gets a warning).

    Raises
    ------
    ConfigError
        With one line per problem, each naming the sweep, the point's values and the key.
    """
    from gearcrack import sweep as sw  # noqa: PLC0415

    root, schema_dir = Path(root), Path(root) / schema_dir
    problems: list[str] = []
    sweeps: dict[str, Sweep] = {}
    for name in workflow_config.get("sweeps", []):
        where = f"config: sweep_settings.{name}"
        defined = workflow_config.get("sweep_settings", {})
        if name not in defined:
            known = ", ".join(sorted(defined)) or "none"
            problems.append(
                f"config: sweeps: '{name}' is not defined in sweep_settings (defined: {known})"
            )
            continue
        settings = defined[name]
        base = settings["study"]
        if base not in workflow_config["study_settings"]:
            known = ", ".join(sorted(workflow_config["study_settings"]))
            problems.append(
                f"{where}.study: '{base}' is not defined in study_settings (defined: {known})"
            )
            continue
        base_settings = workflow_config["study_settings"][base]
        try:
            gearbox = load_yaml(root / base_settings["gearbox"])
            axes, points = sw.expand_sweep(name, settings, base_settings, gearbox)
        except (ConfigError, sw.SweepError) as err:
            problems.append(f"{where}: {err}" if isinstance(err, ConfigError) else str(err))
            continue
        study_schema = _resolved_definition(schema_dir / "config.schema.yaml", "study")
        gearbox_schema = load_yaml(schema_dir / "gearbox.schema.yaml")
        keys = [k for axis in axes for k in axis.keys] + list(settings.get("overrides", {}))
        key_errors = [sw.key_problem(k, study_schema, gearbox_schema) for k in keys]
        key_errors = [f"{where}: {e}" for e in key_errors if e]
        if key_errors:
            problems += key_errors
            continue
        points, found, cautions = _check_points(name, points, schema_dir)
        problems += found
        if warnings is not None:
            warnings += cautions
        if not found:
            base_values = {
                axis.name: sw.get_key(base_settings, gearbox, axis.keys[0]) for axis in axes
            }
            sweeps[name] = Sweep(name, base, settings["outputs"], axes, points, base_values)
    if problems:
        raise ConfigError("\n".join(problems))
    return sweeps


def _check_points(
    name: str, points: list[Any], schema_dir: Path
) -> tuple[list[Any], list[str], list[str]]:
    """Validate each point of sweep ``name`` like a study.

    Returns the points with their :class:`Study` attached, the errors, and the warnings (each
    once, with the number of points it concerns).
    """
    from gearcrack import sweep as sw  # noqa: PLC0415

    problems: list[str] = []
    cautions: dict[str, int] = {}
    ids: dict[str, Any] = {}
    checked = []
    for point in points:
        where = f"config: sweep_settings.{name}: point {point.id} ({sw.describe_point(point)})"
        if point.id in ids:
            problems.append(f"{where}: the same study as point {sw.describe_point(ids[point.id])}")
            continue
        ids[point.id] = point
        found = schema_errors(
            point.settings, schema_dir / "config.schema.yaml", "settings", definition="study"
        )
        found += schema_errors(point.gearbox, schema_dir / "gearbox.schema.yaml", "gearbox")
        if found:
            problems += [f"{where}: {f}" for f in found]
            continue
        study, errors, warned = load_study(
            f"sweeps/{name}/points/{point.id}", point.settings, point.gearbox, "settings"
        )
        if not errors:
            errors = _revolution_problems(study)
        problems += [f"{where}: {e}" for e in errors]
        for warning in warned:
            text = warning.split(": ", 1)[1]
            if "not a whole number" not in text:
                cautions[text] = cautions.get(text, 0) + 1
        if not errors:
            checked.append(dataclasses.replace(point, study=study))
    total = len(points)
    warned = [f"sweep {name} ({n} of {total} points): {t}" for t, n in cautions.items()]
    return checked, problems, warned


def _revolution_problems(study: Study) -> list[str]:
    """An error unless a sweep point's record holds whole shaft revolutions."""
    record = study.settings["record"]
    if record["whole_revolutions"]:
        return []  # adjusted by whole_revolutions (to half a sample where none is exact)
    revolutions = record["duration_s"] * shaft_frequency(study.gearbox)
    if math.isclose(revolutions, round(revolutions), rel_tol=0, abs_tol=1e-6):
        return []
    return [
        f"record.duration_s: {record['duration_s']:g} s holds {revolutions:.4g} shaft "
        "revolutions, not a whole number: set record.whole_revolutions: true in the base study "
        "or the sweep's overrides (it shortens each point's record to whole revolutions)"
    ]


def _resolved_definition(schema_path: Path, definition: str) -> dict[str, Any]:
    """A ``$defs`` entry of a schema, with ``$defs`` kept so its ``$ref``s resolve."""
    schema = load_yaml(schema_path)
    return {**schema["$defs"][definition], "$defs": schema["$defs"]}


def study_problems(study: Study) -> tuple[list[str], list[str]]:
    """Physical errors and warnings of a study that its schema cannot express.

    Errors are ``key.path: reason`` relative to the study's settings, or start with the
    gearbox file's name; warnings name the consequence.
    """
    settings, pair, gearbox = study.settings, study.pair, study.gearbox
    errors: list[str] = []
    warnings: list[str] = []
    box = settings["gearbox"]
    angle = math.radians(settings["crack"]["angle_deg"])
    model = stiffness_models.model_name(settings["stiffness"])
    q1_max = stiffness_models.q1_max(pair, gearbox, model, angle)
    deepest = max(level.crack.q2 for level in study.levels)
    cracks = [("crack", deepest)] + [
        (f"crack.sample_cracks_m[{i}]", q2)
        for i, (_, q2) in enumerate(settings["crack"].get("sample_cracks_m", []))
    ]
    for key, q2 in cracks:
        if q2 >= q1_max:
            errors.append(
                f"{key}: q2 = {q2 * 1e3:.2f} mm reaches q1_max = {q1_max * 1e3:.2f} mm: the "
                "cracked section h_x - h_c2 (eq 3.43) vanishes everywhere and the tooth is "
                "severed, beyond what the crack model describes"
            )
    samples = {
        f"crack.sample_cracks_m[{i}]": crack_from_length(
            pair, q1 if q2 == 0 else q1_max + q2, angle, q1_max
        )
        for i, (q1, q2) in enumerate(settings["crack"].get("sample_cracks_m", []))
    }
    errors += stiffness_models.crack_problems(
        pair,
        gearbox,
        model,
        {"crack.q2_max_fraction": study.levels[-1].crack, **samples},
    )
    warnings += stiffness_models.cautions(pair, gearbox, model)
    if model == "thesis" and 0 < deepest < q1_max and pair.crack_leaves_tooth(deepest, angle):
        warnings.append(
            f"the straight crack path at q2 = {deepest * 1e3:.2f} mm would end outside the "
            "tooth flank; the model (like the thesis's) tracks only the crack's depth across "
            "the tooth, h_c2 = q2 sin(nu), not its height, so it still runs"
        )
    for i, (q1, q2) in enumerate(settings["crack"].get("sample_cracks_m", [])):
        if q2 == 0 and q1 > q1_max:
            errors.append(
                f"crack.sample_cracks_m[{i}]: q1 = {q1 * 1e3:.2f} mm exceeds q1_max = "
                f"{q1_max * 1e3:.2f} mm (give q2 > 0 for a longer crack)"
            )
    if settings["crack"].get("cracked_tooth", 0) >= pair.n_pinion:
        errors.append(
            f"crack.cracked_tooth: {settings['crack']['cracked_tooth']} is not a tooth of a "
            f"{pair.n_pinion}-tooth pinion (0 to {pair.n_pinion - 1})"
        )
    f1 = shaft_frequency(gearbox)
    fm = pair.n_pinion * f1
    record = settings["record"]
    fs = record["sample_rate_hz"]
    if record["duration_s"] < 1 / f1:
        errors.append(
            f"record.duration_s: {record['duration_s']} s is shorter than one shaft revolution "
            f"(1/f1 = {1 / f1:.4g} s): a once-per-revolution crack would be missed"
        )
    if fm >= fs / 2:
        errors.append(
            f"record.sample_rate_hz: {fs} Hz does not resolve the mesh frequency "
            f"f_m = {fm:.4g} Hz (Nyquist {fs / 2:.4g} Hz)"
        )
    errors += _residual_band_problems(settings.get("analysis", {}), fm, f1, fs)
    samples = record["duration_s"] * fs
    if not math.isclose(samples, round(samples), abs_tol=1e-6):
        errors.append(f"record: duration_s x sample_rate_hz = {samples:g} is not a whole number")
    revolutions = record["duration_s"] * f1
    if not math.isclose(revolutions, round(revolutions), rel_tol=0, abs_tol=1e-6):
        warnings.append(
            f"the record holds {revolutions:.3f} shaft revolutions, not a whole number: "
            "spectra leak between bins and shaft-order sidebands smear"
        )
    harmonics = settings["fourier"]
    samples_per_rev = pair.n_pinion * settings["stiffness"]["samples_per_mesh"]
    if 2 * harmonics["mesh_harmonics"] + 1 > settings["stiffness"]["samples_per_mesh"]:
        errors.append(
            f"fourier.mesh_harmonics: {harmonics['mesh_harmonics']} mesh harmonics need more "
            f"than {2 * harmonics['mesh_harmonics']} stiffness samples per mesh period "
            f"(stiffness.samples_per_mesh = {settings['stiffness']['samples_per_mesh']})"
        )
    if 2 * harmonics["shaft_harmonics"] + 1 > samples_per_rev:
        errors.append(
            f"fourier.shaft_harmonics: {harmonics['shaft_harmonics']} shaft harmonics need more "
            f"than {2 * harmonics['shaft_harmonics']} stiffness samples per revolution"
        )
    errors += _stability_problems(study)
    operation = gearbox["operation"]
    balanced = operation["motor_torque_n_m"] * pair.gear_ratio
    if not math.isclose(operation["load_torque_n_m"], balanced, rel_tol=0.01):
        consequence = (
            "the drive decelerates uniformly (dynamics.torque: as_printed adds its d'Alembert "
            "loads, changing the transmitted load)"
            if settings["dynamics"]["torque"] == "as_printed"
            else "dynamics.torque: balanced replaces it by M1 N2/N1"
        )
        warnings.append(
            f"{box}: operation: load torque {operation['load_torque_n_m']} N m does not balance "
            f"the motor torque through the ratio {pair.n_gear}/{pair.n_pinion} "
            f"({balanced:.4g} N m): {consequence}"
        )
    return errors, warnings


def _residual_band_problems(analysis: dict[str, Any], fm: float, f1: float, fs: float) -> list:
    """Errors if Method 1 would remove components above the Nyquist frequency (section 5.2.1).

    The difference signal also removes the first-order sidebands, so the highest removed
    component is ``n_mesh_harmonics f_m + f_1``.
    """
    nyquist = fs / 2 * (1 + 1e-9)
    mesh = analysis.get("n_mesh_harmonics", 8)
    shaft = analysis.get("n_shaft_harmonics", 10)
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


def _stability_problems(study: Study) -> list[str]:
    """An error if the model is unstable at the pair's mean healthy mesh stiffness."""
    from gearcrack.dynamics import linear_system  # noqa: PLC0415 (keeps the Snakefile light)

    system = linear_system(gearbox_model(study.gearbox, study.pair, study.settings["dynamics"]))
    model = stiffness_models.model_name(study.settings["stiffness"])
    rack = json.dumps(study.gearbox["gear_pair"], sort_keys=True)
    rate = system.growth_rate(_mean_healthy_stiffness(study.pair, model, rack))
    if rate < 0:
        return []
    return [
        f"dynamics.mesh_force_sign: with '{study.settings['dynamics']['mesh_force_sign']}' the "
        f"model of {study.settings['gearbox']} is unstable (a mode grows at {rate:.3g} 1/s at "
        "the mean mesh stiffness): the printed sign makes the mesh force non-conservative, "
        "which only strong damping (like the thesis's Table 4.1) keeps stable; use 'newton'"
    ]


@functools.cache
def _mean_healthy_stiffness(pair: GearPair, model: str, gear_pair_json: str) -> float:
    """Mean healthy mesh stiffness on a coarse grid (enough for the stability check) [N/m].

    By the study's stiffness model; ``gear_pair_json`` is the gearbox file's ``gear_pair``
    (its rack and body keys), as JSON so that the result is cached per gear pair.
    """
    gearbox = {"gear_pair": json.loads(gear_pair_json)}
    crack = [Crack(0.0, 0.0, math.pi / 4)]
    _, k = stiffness_models.mesh_stiffness_of(pair, gearbox, model, crack, samples_per_mesh=20)
    return float(k.mean())


def gearbox_model(gearbox: dict[str, Any], pair: GearPair, dynamics: dict[str, Any]):
    """The :class:`gearcrack.dynamics.GearboxModel` of a gearbox file and dynamics settings."""
    from gearcrack.dynamics import GearboxModel  # noqa: PLC0415 (keeps the Snakefile light)

    masses, supports = resolve_masses(gearbox, pair), gearbox["supports"]
    operation = gearbox["operation"]
    return GearboxModel(
        pinion_mass=masses["pinion_mass_kg"],
        gear_mass=masses["gear_mass_kg"],
        pinion_inertia=masses["pinion_inertia_kg_m2"],
        gear_inertia=masses["gear_inertia_kg_m2"],
        motor_inertia=masses["motor_inertia_kg_m2"],
        load_inertia=masses["load_inertia_kg_m2"],
        base_radius_pinion=pair.base_radius_pinion,
        base_radius_gear=pair.base_radius_gear,
        input_bearing_stiffness=supports["input_bearing_stiffness_n_per_m"],
        output_bearing_stiffness=supports["output_bearing_stiffness_n_per_m"],
        input_bearing_damping=supports["input_bearing_damping_n_s_per_m"],
        output_bearing_damping=supports["output_bearing_damping_n_s_per_m"],
        input_coupling_stiffness=supports["input_coupling_stiffness_n_m_per_rad"],
        output_coupling_stiffness=supports["output_coupling_stiffness_n_m_per_rad"],
        input_coupling_damping=supports["input_coupling_damping_n_m_s_per_rad"],
        output_coupling_damping=supports["output_coupling_damping_n_m_s_per_rad"],
        mesh_damping_factor=gearbox["mesh"]["damping_factor_s"],
        motor_torque=operation["motor_torque_n_m"],
        load_torque=operation["load_torque_n_m"],
        mesh_force_sign=dynamics["mesh_force_sign"],
        torque=dynamics["torque"],
    )


def resolve_masses(gearbox: dict[str, Any], pair: GearPair) -> dict[str, float]:
    """The six masses and inertias, given or derived from ``density_kg_per_m3``.

    Derived: pinion and gear are solid steel discs of their pitch radius r and the face width
    b: m = rho pi r^2 b, I = m r^2 / 2.  Motor and load inertias are always given.
    """
    masses = dict(gearbox["masses"])
    if "density_kg_per_m3" in masses:
        rho = masses.pop("density_kg_per_m3")
        for name, radius in (
            ("pinion", pair.pitch_radius_pinion),
            ("gear", pair.pitch_radius_gear),
        ):
            mass = rho * math.pi * radius**2 * pair.face_width
            masses[f"{name}_mass_kg"] = mass
            masses[f"{name}_inertia_kg_m2"] = mass * radius**2 / 2
    return masses


def whole_revolutions(record: dict[str, Any], shaft_frequency_hz: float) -> None:
    """With ``record.whole_revolutions``, shorten ``duration_s`` to whole shaft revolutions.

    The longest record within the given duration that holds an integer number of revolutions
    and an integer number of samples (:func:`gearcrack.tsa.whole_revolution_record`), so that
    every shaft order falls on an FFT bin and synchronous averaging is exact (the thesis's
    remark at the end of ch. 5); where the sample rate allows no such record, whole
    revolutions to within half a sample.
    """
    if not record.get("whole_revolutions", False):
        return
    from gearcrack.tsa import whole_revolution_record  # noqa: PLC0415

    args = (record["duration_s"], shaft_frequency_hz, record["sample_rate_hz"])
    try:
        samples, _ = whole_revolution_record(*args)
    except ValueError:
        # fs / f1 admits no exact record this short: whole revolutions to half a sample.
        samples, _ = whole_revolution_record(*args, exact=False)
    record["duration_s"] = samples / record["sample_rate_hz"]


def shaft_frequency(gearbox: dict[str, Any]) -> float:
    """Input shaft frequency f_1 [Hz]."""
    return float(gearbox["operation"]["input_speed_hz"])
