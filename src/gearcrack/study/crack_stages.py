"""The crack-growth stages of a study (beyond the thesis): ``sif.nc`` and ``growth.nc``.

``sif_stage``: the finite-element SIF table of the study's pinion tooth
(:func:`gearcrack.mechanics.cracked_tooth.sif_table`): the configured straight crack from the
fillet's 30-degree point, at ``growth.sif_crack_lengths`` lengths from the initial crack to the
study's largest level, loaded at ``growth.sif_contact_positions`` positions over the path of
contact.  ``growth_stage``: Paris' law over that table with the simulated force on the cracked
tooth of every level (:mod:`gearcrack.mechanics.growth`), and the life left when each
indicator of ``detection.csv`` first sees the crack.

A crack level is a percentage of the study's own model's full crack; the finite elements model the
``fillet_foundation`` crack, so a level is the crack of that percentage of the fillet model's full
crack (the same for ``fillet_foundation`` studies, the convention of the stiffness verification
for the thesis's model).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import xarray as xr

from gearcrack.mechanics import crack_energy, cracked_tooth, growth, stiffness_models
from gearcrack.mechanics import fillet_stiffness as ff
from gearcrack.mechanics.verification import contact_alpha1, crack_at
from gearcrack.study.gearbox import crack_grid, gear_pair, shaft_frequency
from gearcrack.study.settings import CrackSettings, GrowthSettings, StiffnessSettings

SIF_TITLE = "stress intensity factors of the cracked pinion tooth (finite elements)"
GROWTH_TITLE = "fatigue crack growth by Paris' law over the SIF table"


def _fillet_model(gearbox: Mapping[str, Any], stiffness: StiffnessSettings) -> ff.FilletModel:
    pair = gear_pair(gearbox)
    return stiffness_models.fillet_model(pair, gearbox, stiffness_models.crack_rules(stiffness))


def growth_levels(
    gearbox: Mapping[str, Any], crack: CrackSettings, stiffness: StiffnessSettings
) -> tuple[np.ndarray, np.ndarray]:
    """The study's crack levels [percent] and their lengths as FE cracks [m] (module docstring)."""
    pair = gear_pair(gearbox)
    angle = math.radians(crack.angle_deg)
    q1_max = stiffness_models.q1_max(pair, gearbox, stiffness.model, angle)
    levels = np.array([level.percent for level in crack_grid(pair, crack, q1_max)])
    full = _fillet_model(gearbox, stiffness).full_crack_length(angle)
    return levels, levels / 100 * full


def sif_stage(
    gearbox: Mapping[str, Any],
    crack: CrackSettings,
    stiffness: StiffnessSettings,
    settings: GrowthSettings,
) -> xr.Dataset:
    """``sif.nc``: K_I, K_II and K_eq per newton on the tooth (crack length, contact position)."""
    model = _fillet_model(gearbox, stiffness)
    pair = model.pair
    angle = math.radians(crack.angle_deg)
    _, lengths = growth_levels(gearbox, crack, stiffness)
    lo = max(settings.initial_crack_length_m, float(lengths[lengths > 0].min()))
    table = np.linspace(lo, float(lengths.max()), settings.sif_crack_lengths)
    positions = np.linspace(0, 1, settings.sif_contact_positions)
    alpha1 = contact_alpha1(pair, positions)
    backup = gearbox["gear_pair"]["backup_ratio"]
    spacing = settings.element_size_modules * pair.module
    k_i, k_ii = cracked_tooth.sif_table(
        model, table, alpha1, angle, spacing=spacing, plane="stress", backup_ratio=backup
    )
    full = model.full_crack_length(angle)
    dims, unit = ("crack_length", "contact_position"), "Pa m0.5 N-1"
    variables = {
        "k_i": (k_i, "mode I SIF per newton"),
        "k_ii": (k_ii, "mode II SIF per newton"),
        "k_eq": (
            growth.mts_equivalent(k_i, k_ii),
            "equivalent mode I SIF per newton (maximum tangential stress)",
        ),
    }
    coords = {
        "crack_length": ("crack_length", table, "m", "crack length q1 + q2"),
        "crack_level": (
            "crack_length",
            table / full * 100,
            "percent",
            "crack level, of the fillet model's full crack",
        ),
        "contact_position": (
            "contact_position",
            positions,
            "1",
            "position along the path of contact, 0 to 1",
        ),
        "alpha1": ("contact_position", alpha1, "rad", "pinion contact parameter alpha_1"),
    }
    return xr.Dataset(
        {name: (dims, value, _attrs(unit, long)) for name, (value, long) in variables.items()},
        coords={name: (d, v, _attrs(u, long)) for name, (d, v, u, long) in coords.items()},
        attrs={
            "title": SIF_TITLE,
            "element_size": spacing,
            "plane": "stress",
            "backup_ratio": "solid" if backup is None else float(backup),
            "crack_angle": angle,
            "full_crack_length": full,
            "load": "unit force on the tooth along the line of action, per newton",
        },
    )


def _attrs(units: str, long_name: str) -> dict[str, str]:
    return {"units": units, "long_name": long_name}


def tooth_forces(
    gearbox: Mapping[str, Any],
    stiffness: StiffnessSettings,
    stiffness_ds: xr.Dataset,
    signals: xr.Dataset,
    level: int,
    crack,
    model,
):
    """(alpha_1, force on the cracked tooth [N]) at the samples where that tooth meshes.

    The simulated mesh force of the level times the cracked pair's share of k_t, the pair's
    stiffness by the study's ``model`` (:func:`stiffness_model`).
    """
    pair = gear_pair(gearbox)
    theta = 2 * math.pi * shaft_frequency(gearbox) * signals["time"].to_numpy()
    engaged, alpha1 = growth.engagement_positions(
        theta,
        float(stiffness_ds.attrs["cracked_tooth_mesh_start"]),
        pair.alpha1_start,
        pair.contact_angle,
    )
    alpha1 = alpha1[engaged]
    quadrature = {
        "nodes": stiffness.quadrature_nodes,
        "min_section_fraction": stiffness.min_section_fraction,
    }
    k_pair = model.pair_stiffness(alpha1, [crack], **quadrature)[0]
    force = signals["mesh_force"].isel(crack_level=level).to_numpy()[engaged]
    k_t = signals["mesh_stiffness"].isel(crack_level=level).to_numpy()[engaged]
    return alpha1, force * k_pair / k_t


def stiffness_model(gearbox: Mapping[str, Any], stiffness: StiffnessSettings, stiffness_ds):
    """The study's stiffness model, with the FE table its stiffness.nc keeps (``fe_energy``)."""
    rules = stiffness_models.crack_rules(stiffness)
    model = stiffness_models.stiffness_model(stiffness.model, gear_pair(gearbox), gearbox, rules)
    if crack_energy.STORED[0] not in stiffness_ds:
        return model
    return stiffness_models.with_energy(model, crack_energy.stored_source(stiffness_ds))


def growth_stage(
    gearbox: Mapping[str, Any],
    crack: CrackSettings,
    stiffness: StiffnessSettings,
    settings: GrowthSettings,
    sif: xr.Dataset,
    stiffness_ds: xr.Dataset,
    signals: xr.Dataset,
    detection: Sequence[Mapping[str, Any]],
) -> xr.Dataset:
    """``growth.nc``: dK, cycles and hours from each crack level to the next, life at detection."""
    signals = signals[["mesh_force", "mesh_stiffness"]].load()  # read once, not per level
    levels = signals["crack_level"].to_numpy()
    table_levels = sif["crack_level"].to_numpy()
    full = float(sif.attrs["full_crack_length"])
    lengths = levels / 100 * full
    material = gearbox["material"]
    c, m = material["paris_coefficient_m_per_cycle_mpa_sqrt_m"], material["paris_exponent"]
    angle = math.radians(crack.angle_deg)
    q1_max = stiffness_models.q1_max(gear_pair(gearbox), gearbox, stiffness.model, angle)
    delta_k = np.full(len(levels), np.nan)
    peak_force = np.full(len(levels), np.nan)
    grows = lengths >= settings.initial_crack_length_m * (1 - 1e-9)
    k_eq = sif["k_eq"].to_numpy()
    model = stiffness_model(gearbox, stiffness, stiffness_ds)
    for i in np.flatnonzero(grows):
        level_crack = crack_at(q1_max, float(levels[i]), angle)
        alpha1, force = tooth_forces(
            gearbox, stiffness, stiffness_ds, signals, i, level_crack, model
        )
        force = force * settings.load_factor
        k_unit = np.array(
            [np.interp(levels[i], table_levels, k_eq[:, p]) for p in range(k_eq.shape[1])]
        )
        delta_k[i] = growth.peak_delta_k(k_unit, sif["alpha1"].to_numpy(), alpha1, force)
        peak_force[i] = float(force.max()) if len(force) else 0.0
    return _growth_dataset(levels, lengths, delta_k, peak_force, grows, c, m, gearbox, detection)


#: growth.nc's variables along crack_level: units and long name.
GROWTH_VARIABLES = {
    "crack_length": ("m", "crack length (finite-element crack)"),
    "delta_k": ("Pa m0.5", "stress intensity range per revolution"),
    "peak_tooth_force": ("N", "largest force on the cracked tooth"),
    "cycles": ("1", "load cycles from this crack level to the next"),
    "hours": ("h", "operating hours from this crack level to the next"),
    "cumulative_hours": ("h", "operating hours from the initial crack"),
    "remaining_hours": ("h", "operating hours left to the largest level"),
}


def _growth_dataset(levels, lengths, delta_k, peak_force, grows, c, m, gearbox, detection):
    """The growth.nc dataset of the levels' dK (cycles by :func:`growth.interval_cycles`)."""
    f1 = shaft_frequency(gearbox)
    cycles = np.full(len(levels), np.nan)
    index = np.flatnonzero(grows)
    if len(index) >= 2:
        cycles[index[:-1]] = growth.interval_cycles(lengths[index], delta_k[index], c, m)
    hours = cycles / f1 / 3600
    cumulative = np.full(len(levels), np.nan)
    cumulative[index] = np.concatenate([[0.0], np.cumsum(hours[index[:-1]])])
    remaining = cumulative[index[-1]] - cumulative if len(index) else cumulative
    labels, first, left = _detection_life(detection, levels, remaining, grows)
    values = {
        "crack_length": lengths,
        "delta_k": delta_k,
        "peak_tooth_force": peak_force,
        "cycles": cycles,
        "hours": hours,
        "cumulative_hours": cumulative,
        "remaining_hours": remaining,
    }
    data = {
        name: (("crack_level",), values[name], _attrs(*GROWTH_VARIABLES[name])) for name in values
    }
    data["detection_level"] = (
        ("detector",),
        first,
        _attrs("percent", "first crack level detected"),
    )
    data["remaining_hours_at_detection"] = (
        ("detector",),
        left,
        _attrs("h", "operating hours left when first detected"),
    )
    coords = {
        "crack_level": (
            "crack_level",
            levels,
            _attrs("percent", "crack level, (q1 + q2) / (2 q1_max)"),
        ),
        "detector": ("detector", labels, {"long_name": "signal and indicator of detection.csv"}),
    }
    attrs = {
        "title": GROWTH_TITLE,
        "paris_coefficient_m_per_cycle_mpa_sqrt_m": c,
        "paris_exponent": m,
        "load_cycles_per_revolution": 1,
        "shaft_frequency": f1,
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


def _detection_life(detection, levels, remaining, grows):
    """Labels, detection levels and remaining hours of every detected indicator."""
    rows = [r for r in detection if str(r["detected"]) == "True"]
    labels = [f"{r['signal']} {r['indicator']}" for r in rows]
    first = np.array([float(r["first_level_percent"]) for r in rows])
    known = grows & np.isfinite(remaining)
    left = (
        np.interp(first, levels[known], remaining[known])
        if known.any()
        else np.full(len(first), np.nan)
    )
    return np.array(labels, dtype=str), first, left
