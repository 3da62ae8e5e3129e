"""The workflow's stages as functions of typed settings, without Snakemake.

Each function computes what one workflow job writes (before the provenance attributes): the
rules' scripts and the sweep jobs, which run a whole study's data stages in one process, call
the same code.  The settings are the sections of a study (:mod:`gearcrack.study.settings`:
``crack``, ``stiffness``, ``fourier``, ``dynamics``, ``record``, ``analysis``) and the gearbox
file's content.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict
from typing import Any

import xarray as xr

from gearcrack.dynamics.friction_run import friction_inputs
from gearcrack.dynamics.simulation import simulate_levels
from gearcrack.level_dim import CRACK_LEVEL, level_dim, level_id
from gearcrack.mechanics import crack_energy, fault_stiffness, faults, stiffness_models
from gearcrack.mechanics.stiffness import stiffness_dataset
from gearcrack.signals import analysis, detection_table
from gearcrack.study.gearbox import (
    crack_from_length,
    crack_grid,
    gear_pair,
    gearbox_model,
    shaft_frequency,
)
from gearcrack.study.settings import (
    AnalysisSettings,
    CrackSettings,
    DynamicsSettings,
    FaultSettings,
    FourierSettings,
    RecordSettings,
    StiffnessSettings,
    active_fault,
)

log = logging.getLogger(__name__)

SIGNALS_TITLE = "simulated gearbox responses (thesis ch. 4)"
FITS_TITLE = "Fourier fits of the mesh stiffness (eqs 4.8-4.9)"

#: Variables of a simulation chunk that belong to fourier.nc, not signals.nc.
FIT_VARIABLES = [
    "mesh_coefficients_eq48",
    "mesh_coefficients_eq49",
    "shaft_coefficients_eq49",
    "fit_error_eq48",
    "fit_error_eq49",
    "fit_sweeps_eq49",
]


def stiffness_stage(
    gearbox: Mapping[str, Any],
    crack: CrackSettings,
    stiffness: StiffnessSettings,
    fault: FaultSettings | None,
    energy_source: Callable[[], Any] | None = None,
) -> xr.Dataset:
    """Stage 1, ``stiffness.nc``: k_t of every crack level and of the sample cracks (ch. 3).

    ``stiffness.model`` chooses the thesis's model or ``fillet_foundation``
    (:mod:`gearcrack.mechanics.stiffness_models`); crack levels are percent of that model's full
    crack.  A ``fault`` of another kind than a crack (None: a crack) gives the fault's levels
    instead (:func:`fault_stiffness_stage`).  ``energy_source`` makes the FE table source of
    the ``fe_energy`` crack rule (:func:`gearcrack.mechanics.cracked_tooth.energy_source`;
    passed in by the callers that may run it, so that this module imports no FE).
    """
    if active_fault(fault):
        return fault_stiffness_stage(gearbox, crack, stiffness, fault)
    pair = gear_pair(gearbox)
    model = stiffness.model
    angle = math.radians(crack.angle_deg)
    q1_max = stiffness_models.q1_max(pair, gearbox, model, angle)
    levels = crack_grid(pair, crack, q1_max)
    samples = [
        crack_from_length(pair, q1 if q2 == 0 else q1_max + q2, angle, q1_max)
        for q1, q2 in crack.sample_cracks_m
    ]
    log.info(
        "stiffness model %s; gear pair %d/%d teeth, contact ratio %.4f, q1_max %.4f mm; "
        "%d crack levels %.2f-%.2f %%, %d sample cracks, crack on tooth %d",
        model,
        pair.n_pinion,
        pair.n_gear,
        pair.contact_ratio,
        q1_max * 1e3,
        len(levels),
        levels[0].percent,
        levels[-1].percent,
        len(samples),
        crack.cracked_tooth,
    )
    built = stiffness_models.with_energy(
        stiffness_models.stiffness_model(
            model, pair, gearbox, stiffness_models.crack_rules(stiffness)
        ),
        energy_source() if energy_source else None,
    )
    dataset = stiffness_dataset(
        pair,
        [level.id for level in levels],
        [level.percent for level in levels],
        [level.crack for level in levels],
        samples,
        samples_per_mesh=stiffness.samples_per_mesh,
        cracked_tooth=crack.cracked_tooth,
        nodes=stiffness.quadrature_nodes,
        min_section_fraction=stiffness.min_section_fraction,
        model=built,
    )
    if getattr(built, "energy", None) is not None:  # keep the FE table for the later stages
        variables, coords, attrs = crack_energy.stored_variables(built.energy)
        dataset = dataset.assign(variables).assign_coords(coords)
        dataset.attrs.update(attrs)
    k_t = dataset["mesh_stiffness"]
    for where in (0, -1):
        log.info(
            "k_t at %.2f %% (case %d): %.4g to %.4g N/m, mean %.4g N/m",
            float(k_t[level_dim(k_t)][where]),
            int(dataset["crack_case"][where]),
            float(k_t[where].min()),
            float(k_t[where].max()),
            float(k_t[where].mean()),
        )
    return dataset


def fault_stiffness_stage(
    gearbox: Mapping[str, Any],
    crack: CrackSettings,
    stiffness: StiffnessSettings,
    fault: FaultSettings,
) -> xr.Dataset:
    """``stiffness.nc`` of a fault study: k_t of every level of ``fault.kind`` (issue 22).

    The levels of :func:`gearcrack.mechanics.faults.fault_levels` on the tooth
    ``crack.cracked_tooth``, by the model ``stiffness.model``
    (:mod:`gearcrack.mechanics.fault_stiffness`).
    """
    pair = gear_pair(gearbox)
    kind, settings = fault.kind, fault.kind_settings()
    levels = faults.fault_levels(kind, settings, pair)
    fillet = None
    if stiffness.model != "thesis":
        rules = stiffness_models.crack_rules(stiffness)  # no crack: its reading point and shear
        fillet = stiffness_models.fillet_model(pair, gearbox, rules)
    log.info(
        "stiffness model %s; %s on tooth %d; %d levels %.2f-%.2f %%",
        stiffness.model,
        kind,
        crack.cracked_tooth,
        len(levels),
        levels[0].percent,
        levels[-1].percent,
    )
    fixed = {k: v for k, v in asdict(settings).items() if k != "levels_percent"}
    dataset = fault_stiffness.fault_stiffness_dataset(
        fault_stiffness.ToothPair(pair, fillet),
        kind,
        levels,
        samples_per_mesh=stiffness.samples_per_mesh,
        cracked_tooth=crack.cracked_tooth,
        nodes=stiffness.quadrature_nodes,
        kind_attrs=fixed,
    )
    k_t = dataset["mesh_stiffness"]
    log.info(
        "k_t healthy mean %.4g N/m; at %.2f %% mean %.4g N/m, minimum %.4g N/m",
        float(k_t[0].mean()),
        float(k_t["fault_level"][-1]),
        float(k_t[-1].mean()),
        float(k_t[-1].min()),
    )
    return dataset


def simulate_stage(
    gearbox: Mapping[str, Any],
    dynamics: DynamicsSettings,
    fourier: FourierSettings,
    record: RecordSettings,
    stiffness: xr.Dataset,
    crack_ids: Sequence[str],
) -> xr.Dataset:
    """Stages 2-3 for some crack levels: Fourier fits and the 6-DOF response (ch. 4).

    Returns one dataset with dimension ``crack_level`` holding the signals and the fits
    (a ``signals/{chunk}.nc`` file; :func:`signals_part` and :func:`fits_part` split it).
    """
    pair = gear_pair(gearbox)
    model = gearbox_model(gearbox, pair, dynamics)
    dim, id_name = level_dim(stiffness), level_id(stiffness)
    by_id = stiffness.swap_dims({dim: id_name})
    rows = [by_id.sel({id_name: crack}) for crack in crack_ids]
    percent = [row[dim].item() for row in rows]
    log.info(
        "%d crack levels %.2f-%.2f %%; method %s, stiffness model %s, mesh-force sign %s, "
        "torque %s",
        len(rows),
        percent[0],
        percent[-1],
        dynamics.method,
        dynamics.stiffness_model,
        dynamics.mesh_force_sign,
        dynamics.torque,
    )
    k_rows = [row["mesh_stiffness"].to_numpy() for row in rows]
    friction = None
    if dynamics.friction.active:  # the 8-DOF model with each tooth pair's friction
        coefficient = dynamics.friction.coefficient
        friction = friction_inputs(gearbox, pair, coefficient, stiffness, k_rows)
        log.info("sliding friction: mu = %g, 8-DOF model (x1, x2)", coefficient)
    levels = simulate_levels(
        model,
        stiffness["theta"].to_numpy(),
        k_rows,
        healthy=[bool(row[dim] == 0) for row in rows],
        n_pinion=pair.n_pinion,
        shaft_frequency=shaft_frequency(gearbox),
        dynamics=dynamics,
        fourier_settings=fourier,
        record=record,
        friction=friction,
    )
    levels = [
        signals.assign_coords({dim: level, id_name: crack})
        for signals, level, crack in zip(levels, percent, crack_ids, strict=True)
    ]
    for signals in levels:
        log.info(
            "%s (%.2f %%): y1 mean %.4g um, std %.4g nm; mean mesh force %.4g N; "
            "fit error eq 4.8 %.3g, eq 4.9 %.3g",
            signals[id_name].item(),
            signals[dim].item(),
            float(signals["y1"].mean()) * 1e6,
            float(signals["y1"].std()) * 1e9,
            float(signals["mesh_force"].mean()),
            float(signals["fit_error_eq48"]),
            float(signals["fit_error_eq49"]),
        )
    # The level and its id are per level; every other variable has a level in its data.
    chunk = xr.concat(levels, dim=dim, data_vars="all", coords=[id_name], combine_attrs="override")
    chunk.attrs.pop("form_used")  # eq 4.8 or 4.9 is per level (healthy or cracked), see README
    for name in (dim, id_name):
        chunk[name].attrs = stiffness[name].attrs
    chunk.attrs["mesh_stiffness_model"] = stiffness.attrs.get("stiffness_model", "thesis")
    return chunk


def _with_crack_coords(data: xr.Dataset, stiffness: xr.Dataset) -> xr.Dataset:
    """The stiffness stage's level coordinates: the level's attributes, q1 and q2.

    For a fault of another kind than a crack, its physical sizes instead of q1 and q2.
    """
    dim, id_name = level_dim(stiffness), level_id(stiffness)
    data[dim].attrs = stiffness[dim].attrs
    levels = stiffness.sel({dim: data[dim]})
    sizes = [
        name
        for name, coord in stiffness.coords.items()
        if coord.dims == (dim,) and name not in (dim, id_name)
    ]
    names = ["q1", "q2"] if dim == CRACK_LEVEL else sizes
    return data.assign_coords({name: levels[name] for name in names})


def signals_part(
    chunk: xr.Dataset, stiffness: xr.Dataset, attrs: Mapping[str, Any] | None = None
) -> xr.Dataset:
    """The signals of a simulation chunk, with the crack coordinates (part of signals.nc).

    Its global attributes are ``attrs`` (default the chunk's) and signals.nc's title.
    """
    signals = chunk.drop_vars(FIT_VARIABLES + ["mesh_term", "shaft_term"])
    signals.attrs = {**(chunk.attrs if attrs is None else attrs), "title": SIGNALS_TITLE}
    return _with_crack_coords(signals, stiffness)


def fits_part(chunk: xr.Dataset, stiffness: xr.Dataset) -> xr.Dataset:
    """The Fourier fits of a simulation chunk, with the crack coordinates (part of fourier.nc)."""
    fits = chunk[FIT_VARIABLES]
    fits.attrs = {"title": FITS_TITLE}
    return _with_crack_coords(fits, stiffness)


def indicator_stage(
    signals: xr.Dataset, settings: AnalysisSettings
) -> tuple[xr.Dataset, xr.Dataset, list[dict[str, Any]]]:
    """Stage 4 (ch. 5): residual signals, indicators and the earliest-detection table rows."""
    residuals = analysis.residual_signals(signals, settings)
    indicators = analysis.indicator_dataset(signals, residuals, settings)
    return residuals, indicators, detection_table.detection_table(indicators, settings)


def modes_stage(
    gearbox: Mapping[str, Any], dynamics: DynamicsSettings, stiffness: xr.Dataset
) -> xr.Dataset:
    """Underdamped modes of the 6-DOF model at the healthy gear's mean mesh stiffness.

    ``natural_frequency`` [Hz] and ``damping_ratio`` [1] per mode (ascending frequency), the
    index of the mesh-dominated mode (:meth:`gearcrack.dynamics.model.LinearSystem.modes`), and the
    mesh frequency N1 f1 [Hz].
    """
    from gearcrack.dynamics.model import linear_system  # noqa: PLC0415

    pair = gear_pair(gearbox)
    healthy = stiffness["mesh_stiffness"].isel({level_dim(stiffness): 0})
    mean_stiffness = float(healthy.mean())
    system = linear_system(gearbox_model(gearbox, pair, dynamics))
    frequencies, damping, mesh_mode = system.modes(mean_stiffness)
    return xr.Dataset(
        {
            "natural_frequency": (
                "mode",
                frequencies,
                {"units": "Hz", "long_name": "natural frequency |lambda|/(2 pi)"},
            ),
            "damping_ratio": (
                "mode",
                damping,
                {"units": "1", "long_name": "damping ratio -Re(lambda)/|lambda|"},
            ),
        },
        coords={"mode": ("mode", range(frequencies.size), {"units": "1", "long_name": "mode"})},
        attrs={
            "title": "underdamped modes of the 6-DOF model at the mean healthy mesh stiffness",
            "mean_mesh_stiffness": mean_stiffness,
            "mesh_mode": -1 if mesh_mode is None else mesh_mode,
            "mesh_frequency": pair.n_pinion * shaft_frequency(gearbox),
        },
    )
