# Configuration of the crack rules (crack.smk, issue 24): the crack verification's cases from
# config/verification.yaml (validated with the stiffness verification, verification_config.smk).
CRACK = {name: VERIFICATION[name] for name in ("sif", "crack_path")}
# The package code the crack verification's jobs run: editing it reruns them.
CRACK_VERIFICATION_CODE = code_of(
    SCRIPTS / "crack_verification.py",
    "gearcrack.plotting.fig_sif",
    "gearcrack.plotting.fig_crack_path",
)
PATH_CASES = {
    **{
        f"mb_{ratio}": (VERIFICATION["crack_path"]["gearbox"], float(ratio), expected)
        for ratio, expected in CRACK["crack_path"]["backup_ratios"].items()
    },
    **{
        f"solid_{name}": (gearbox, None, "tooth")
        for name, gearbox in CRACK["crack_path"].get("solid", {}).items()
    },
}


wildcard_constraints:
    path_case="|".join(PATH_CASES),


def path_case_params(wildcards):
    """The gearbox (validated, defaults filled), backup ratio and expected outcome of a case."""
    gearbox, ratio, expected = PATH_CASES[wildcards.path_case]
    return {
        "gearbox": verification_gearbox(gearbox),
        "backup_ratio": ratio,
        "expected": expected,
    }


def growth_targets():
    """growth.nc and its figure of every listed study."""
    return [
        f"results/{study}/{name}"
        for study in config["studies"]
        for name in ("growth.nc", "figures/fig_growth.png")
    ]
