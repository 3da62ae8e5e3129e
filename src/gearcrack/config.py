"""From validated configuration dictionaries to model objects.

The workflow validates ``config/config.yaml`` and each gearbox file against the JSON schemas in
``workflow/schemas/`` first; these functions then build the objects the science modules use
and run the physical checks that a schema cannot express.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from gearcrack.geometry import GearPair, module_from_diametral_pitch
from gearcrack.stiffness import Crack


class _Loader(yaml.SafeLoader):
    """YAML loader that reads 2.068e11 as a number (YAML 1.2), not as a string (YAML 1.1)."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(
        r"""^(?:[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?(?:[eE][-+]?[0-9]+)?
        |[-+]?\.[0-9_]+(?:[eE][-+]?[0-9]+)?
        |[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$""",
        re.X,
    ),
    list("-+0123456789."),
)


class ConfigError(ValueError):
    """A user's configuration that cannot be run; the message names the field and the reason."""


def load_yaml(path: str | Path) -> dict[str, Any]:
    """Read a YAML mapping, with a :class:`ConfigError` naming the file if it is not one."""
    path = Path(path)
    try:
        data = yaml.load(path.read_text(), Loader=_Loader)  # noqa: S506 (safe loader)
    except FileNotFoundError as err:
        raise ConfigError(f"{path}: file not found") from err
    except yaml.YAMLError as err:
        raise ConfigError(f"{path}: not valid YAML ({err})") from err
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping of keys to values at the top level")
    return data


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


@dataclass(frozen=True)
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


def crack_from_length(pair: GearPair, total: float, angle: float) -> Crack:
    """Split a total crack length into q1 (to the centre line) and q2 (beyond it)."""
    q1_max = pair.q1_max(angle)
    if total <= q1_max:
        return Crack(q1=total, q2=0.0, angle=angle)
    return Crack(q1=q1_max, q2=total - q1_max, angle=angle)


def crack_grid(pair: GearPair, crack_settings: dict[str, Any]) -> list[CrackLevel]:
    """The study's crack levels, healthy first, sorted by crack length (section 3.2).

    q1 grows in ``q1_step_m`` steps up to q1_max (eq 3.26), then the crack turns and q2 grows
    in ``q2_step_m`` steps up to ``q2_max_fraction`` q1_max; ``extra_levels_percent`` adds
    levels given as percent of the full crack length 2 q1_max (NOTES item 9).
    """
    angle = math.radians(crack_settings["angle_deg"])
    q1_max = pair.q1_max(angle)
    full = pair.full_crack_length(angle)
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
            crack_id(total), 100 * total / full, crack_from_length(pair, total, angle)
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


@dataclass(frozen=True)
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


def schema_errors(data: dict[str, Any], schema_path: str | Path, source: str) -> list[str]:
    """Messages ``source: key.path: reason`` for every violation of a JSON schema (YAML file)."""
    import jsonschema  # noqa: PLC0415 (only needed when loading a workflow configuration)

    schema = load_yaml(schema_path)
    validator = jsonschema.Draft202012Validator(schema)
    messages = []
    for error in sorted(validator.iter_errors(data), key=lambda e: list(map(str, e.path))):
        where = ".".join(str(p) for p in error.absolute_path) or "(top level)"
        messages.append(f"{source}: {where}: {error.message}")
    return messages


def load_studies(
    workflow_config: dict[str, Any], root: str | Path, schema_dir: str | Path
) -> dict[str, Study]:
    """Load, validate and check every study listed in ``studies``.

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
        gearbox_path = root / settings["gearbox"]
        try:
            gearbox = load_yaml(gearbox_path)
        except ConfigError as err:
            problems.append(f"config: study_settings.{name}.gearbox: {err}")
            continue
        found = schema_errors(
            gearbox, Path(root) / schema_dir / "gearbox.schema.yaml", settings["gearbox"]
        )
        if found:
            problems += found
            continue
        pair = gear_pair(gearbox)
        physical = [f"{settings['gearbox']}: gear_pair: {p}" for p in pair.problems()]
        if physical:
            problems += physical
            continue
        try:
            levels = crack_grid(pair, settings["crack"])
        except ConfigError as err:
            problems.append(f"config: study_settings.{name}.{err}")
            continue
        studies[name] = Study(name, settings, gearbox, pair, levels)
    if problems:
        raise ConfigError("\n".join(problems))
    return studies


def gearbox_model(gearbox: dict[str, Any], pair: GearPair, dynamics: dict[str, Any]):
    """The :class:`gearcrack.dynamics.GearboxModel` of a gearbox file and dynamics settings."""
    from gearcrack.dynamics import GearboxModel  # noqa: PLC0415 (keeps the Snakefile light)

    masses, supports = gearbox["masses"], gearbox["supports"]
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


def shaft_frequency(gearbox: dict[str, Any]) -> float:
    """Input shaft frequency f_1 [Hz]."""
    return float(gearbox["operation"]["input_speed_hz"])
