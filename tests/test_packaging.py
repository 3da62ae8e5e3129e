"""Dependencies: what the package needs, what the lock pins, what the conda environment holds.

``gearcrack`` (the science) needs only the core dependencies of pyproject.toml; the workflow
tools are the ``[workflow]`` extra.  requirements.lock pins every declared dependency within its
range, and workflow/envs/gearcrack.yaml pins the same versions for ``--use-conda`` jobs.
"""

import subprocess
import sys
import tomllib

import yaml
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

from .conftest import ROOT

WORKFLOW_TOOLS = ("snakemake", "papermill", "nbconvert", "nbformat", "ipykernel", "IPython")

IMPORT_EVERYTHING = """\
import importlib, pkgutil, sys
import gearcrack
for module in pkgutil.walk_packages(gearcrack.__path__, "gearcrack."):
    importlib.import_module(module.name)
print(" ".join(sorted({name.split(".")[0] for name in sys.modules})))
"""


def _project() -> dict:
    with open(ROOT / "pyproject.toml", "rb") as handle:
        return tomllib.load(handle)["project"]


def _lock() -> dict[str, str]:
    pins = {}
    for line in (ROOT / "requirements.lock").read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            name, version = line.split("==")
            pins[canonicalize_name(name)] = version.strip()
    return pins


def _declared() -> list[Requirement]:
    project = _project()
    extras = project["optional-dependencies"]
    names = project["dependencies"] + extras["workflow"] + extras["dev"]
    return [r for r in map(Requirement, names) if canonicalize_name(r.name) != "gearcrack"]


def test_science_modules_import_no_workflow_tool():
    result = subprocess.run(
        [sys.executable, "-c", IMPORT_EVERYTHING], capture_output=True, text=True, check=True
    )
    imported = set(result.stdout.split())
    assert "gearcrack" in imported
    assert imported.isdisjoint(WORKFLOW_TOOLS), imported & set(WORKFLOW_TOOLS)


def test_core_dependencies_are_the_science_stack():
    core = {canonicalize_name(Requirement(r).name) for r in _project()["dependencies"]}
    assert core == {
        "numpy",
        "scipy",
        "xarray",
        "netcdf4",
        "matplotlib",
        "pyyaml",
        "jsonschema",
        "threadpoolctl",
    }
    workflow = _project()["optional-dependencies"]["workflow"]
    assert {canonicalize_name(Requirement(r).name) for r in workflow} == {
        "snakemake",
        "papermill",
        "nbconvert",
        "ipykernel",
    }


def test_lock_pins_every_declared_dependency_within_its_range():
    pins = _lock()
    for requirement in _declared():
        name = canonicalize_name(requirement.name)
        assert name in pins, f"{requirement.name} is not pinned in requirements.lock"
        assert requirement.specifier.contains(pins[name]), f"{name}=={pins[name]}: {requirement}"


def test_conda_environment_pins_the_locked_versions():
    env = yaml.safe_load((ROOT / "workflow" / "envs" / "gearcrack.yaml").read_text())
    pip = next(entry["pip"] for entry in env["dependencies"] if isinstance(entry, dict))
    assert not any(spec.startswith("-") or "/" in spec for spec in pip), pip
    pinned = {}
    for spec in pip:
        requirement = Requirement(spec)
        (only,) = requirement.specifier
        assert only.operator == "==", spec
        pinned[canonicalize_name(requirement.name)] = only.version
    pins = _lock()
    assert all(pins[name] == version for name, version in pinned.items()), pinned
    needed = {canonicalize_name(Requirement(r).name) for r in _project()["dependencies"]}
    needed |= {"papermill", "nbconvert", "nbformat", "ipykernel"}  # the report rule's script
    assert needed <= set(pinned), needed - set(pinned)
