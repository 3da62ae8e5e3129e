# Configuration of the fault kinds' targets (config/faults.yaml, rules in faults.smk): validated
# before any job runs, like config/config.yaml.  The identification's sweep joins SWEEPS (so
# that the sweep rules build its points) without joining the default target.
from gearcrack.study import checks
from gearcrack.study.settings import section as settings_section

FAULTS_FILE = Path(workflow.basedir) / "config" / "faults.yaml"
try:
    FAULTS = gc.load_yaml(FAULTS_FILE)
    problems = gc.schema_errors(FAULTS, "faults", "config/faults.yaml")
    for name, gear in FAULTS["fault_verification"]["gears"].items():
        try:
            settings_section("fault", gear["fault"])
        except gc.ConfigError as error:
            where = f"config/faults.yaml: fault_verification.gears.{name}.fault"
            problems += [f"{where}: {line}" for line in str(error).splitlines()]
    IDENTIFICATION = FAULTS["identification"]
    FAULT_SWEEP = IDENTIFICATION["sweep"]
    if problems:
        raise gc.ConfigError("\n".join(problems))
    # Without its sweep and the sweep's base study in config.yaml (a configuration of one's
    # own) there is no identification target; the verification target needs no study.
    defined = config.get("sweep_settings", {})
    if (
        FAULT_SWEEP in defined
        and defined[FAULT_SWEEP]["study"] in config["study_settings"]
        and FAULT_SWEEP not in SWEEPS
    ):
        SWEEPS |= gc.load_sweeps({**config, "sweeps": [FAULT_SWEEP]}, ".", CONFIG_WARNINGS)
        guards.raise_problems(
            checks.workflow_problems(config, STUDIES, {FAULT_SWEEP: SWEEPS[FAULT_SWEEP]})
        )
    if FAULT_SWEEP in SWEEPS:
        guards.raise_problems(
            checks.tooth_profile_problems(IDENTIFICATION, SWEEPS[FAULT_SWEEP].points[0].study)
        )
except gc.ConfigError as error:
    sys.exit(f"Configuration error:\n{error}")
FAULT_GEARS = FAULTS["fault_verification"]["gears"]
FAULT_KINDS_FE = ("spall", "pitting", "chipping", "breakage")
IDENTIFICATION_DIR = "results/fault_identification"


wildcard_constraints:
    fault_gear="|".join(FAULT_GEARS),
    fault_kind="|".join(FAULT_KINDS_FE),


def fault_points():
    """The identification sweep's points: (fault kind, point id), in grid order."""
    if FAULT_SWEEP not in SWEEPS:
        sys.exit(
            f"Configuration error:\nconfig/faults.yaml: identification.sweep: '{FAULT_SWEEP}' "
            "and its base study must be defined in config/config.yaml (sweep_settings, "
            "study_settings)"
        )
    return [(p.values["fault.kind"], p.id) for p in SWEEPS[FAULT_SWEEP].points]


def fault_point_files(name):
    """An input function: file ``name`` of every point of the identification sweep."""

    def files(wildcards):
        return [f"results/sweeps/{FAULT_SWEEP}/points/{p}/{name}" for _, p in fault_points()]

    return files


def identification_settings(wildcards):
    """The classifier's settings, the kinds of the points and their analysis and noise."""
    fault_points()  # the sweep is defined
    study = SWEEPS[FAULT_SWEEP].points[0].study
    return canonical(
        {
            "identification": IDENTIFICATION,
            "kinds": [kind for kind, _ in fault_points()],
            "sections": study.sections_json(["analysis", "noise"]),
        }
    )


def fault_kinds_of_points(wildcards):
    """The fault kind of each point of the identification sweep, in grid order."""
    return [kind for kind, _ in fault_points()]


def fault_gear_settings(wildcards):
    """The FE verification's settings and one gear's gearbox file, validated."""
    gear = FAULT_GEARS[wildcards.fault_gear]
    return canonical(
        {
            "gearbox": verification_gearbox(gear["gearbox"]),
            "fault": gear["fault"],
            "settings": {k: v for k, v in FAULTS["fault_verification"].items() if k != "gears"},
        }
    )


FAULT_CONVERGENCE_GEAR = FAULTS["fault_verification"].get(
    "convergence_gear", next(iter(FAULT_GEARS))
)


def fault_convergence_settings(wildcards):
    """The FE settings of the mesh-convergence gear."""
    return fault_gear_settings(SimpleNamespace(fault_gear=FAULT_CONVERGENCE_GEAR))
