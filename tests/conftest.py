"""Shared fixtures: the thesis gearbox, its gear pair (Table 3.1) and fillet model, the study.

The tests run without the slow and workflow-marked tests by default (``pytest``, the fast
loop: ``addopts`` in pyproject.toml); ``make test`` runs them all (``pytest -m ""``).
"""

import copy
import math
from pathlib import Path

import matplotlib
import pytest
import yaml

from gearcrack.mechanics import fillet_stiffness
from gearcrack.mechanics.crack_rules import THESIS_RULES
from gearcrack.mechanics.geometry import GearPair
from gearcrack.study import config
from gearcrack.study.gearbox import gear_pair

matplotlib.use("Agg")  # figures are files; no display, as in the workflow's figure job

ROOT = Path(__file__).resolve().parents[1]
CRACK_ANGLE = math.radians(45)


@pytest.fixture(scope="session")
def thesis_gearbox() -> dict:
    return config.load_gearbox(ROOT / "config" / "gearboxes" / "thesis.yaml")


@pytest.fixture(scope="session")
def thesis_pair(thesis_gearbox) -> GearPair:
    return gear_pair(thesis_gearbox)


@pytest.fixture(scope="session")
def workflow_config() -> dict:
    return config.load_yaml(ROOT / "config" / "config.yaml")


@pytest.fixture(scope="session")
def thesis_fillet_model(thesis_pair, thesis_gearbox) -> fillet_stiffness.FilletModel:
    """The thesis pair's ``fillet_foundation`` model with the thesis's crack rules (Tian's)."""
    return fillet_stiffness.model_from_gearbox(thesis_pair, thesis_gearbox, THESIS_RULES)


@pytest.fixture(scope="session")
def thesis_study() -> config.Study:
    """The shipped thesis study, validated as the workflow validates it."""
    return config.load_study(ROOT / "config" / "config.yaml", "thesis", root=ROOT)


def gearbox_edit(study: str, source: str, path: str, value):
    """A config edit ``(cfg, root)``: ``study`` gets gearbox ``source`` with ``path = value``.

    The edited copy is ``root``'s config/gearboxes/bad.yaml; ``path`` is a dotted key.
    """

    def edit(cfg, root):
        box = config.load_yaml(root / source)
        *parents, last = path.split(".")
        node = box
        for key in parents:
            node = node[key]
        node[last] = value
        (root / "config/gearboxes/bad.yaml").write_text(yaml.safe_dump(box, sort_keys=False))
        cfg["study_settings"][study]["gearbox"] = "config/gearboxes/bad.yaml"

    return edit


def coarse_thesis_config(workflow_config: dict, study: str, *, levels_per_job: int) -> dict:
    """The workflow configuration with one study: the thesis's on a 1 mm crack grid (8 levels).

    One sample crack, the healthy and 0.5 % levels as baseline, no validation against the
    thesis (its grid is not the thesis's); the other settings the thesis study's.
    """
    cfg = copy.deepcopy(workflow_config)
    settings = copy.deepcopy(cfg["study_settings"]["thesis"])
    settings["crack"] |= {"q1_step_m": 1.0e-3, "q2_step_m": 1.0e-3, "extra_levels_percent": [0.5]}
    settings["crack"]["sample_cracks_m"] = [[1.4e-3, 0]]
    settings["analysis"]["baseline_levels_percent"] = [0, 0.5]
    settings["validation"] = {"against_thesis": False}
    settings["dynamics"]["levels_per_job"] = levels_per_job
    cfg["study_settings"] = {study: settings}
    cfg["studies"] = [study]
    return cfg
