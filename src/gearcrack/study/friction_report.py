"""The friction study's report and the friction sweep's summary (beyond the thesis, issue 23).

Per study with ``dynamics.friction`` on (``results/{study}/friction.md`` and ``friction.csv``):
each level's power balance and mean friction loss against mu H_VL P, the quasi-static jump of
the friction force at the pitch point against 2 mu F_n, and the earliest-detection table of the
study's signals (y1 and the also-analysed x1, ...) beside its frictionless companion's y1
(``validation.companion``).  Per sweep over ``dynamics.friction.coefficient``
(``results/sweeps/{sweep}/friction_summary.*``): the same loss and vibration numbers per point.
Every number is read from the stage files or computed here from the model; none is typed in.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from gearcrack import io
from gearcrack.dynamics import friction as fr
from gearcrack.dynamics.friction_run import friction_inputs
from gearcrack.dynamics.model import PeriodicStiffness
from gearcrack.study.gearbox import gear_pair, gearbox_model, shaft_frequency
from gearcrack.study.settings import DynamicsSettings

#: Columns of friction.csv, one row per crack level.
LEVEL_FIELDS = (
    "crack_level_percent",
    "crack_id",
    "friction_loss_mean_w",
    "mesh_power_w",
    "loss_factor_h_vl",
    "loss_over_mu_h_vl_p",
    "balance_residual",
    "y1_vibration_rms_m",
    "x1_rms_m",
    "friction_force_rms_n",
)


def level_rows(signals: xr.Dataset, coefficient: float) -> list[dict[str, Any]]:
    """One row of :data:`LEVEL_FIELDS` per crack level of a friction study's ``signals.nc``."""
    rows = []
    for i in range(signals.sizes["crack_level"]):
        level = signals.isel(crack_level=i)
        loss = float(level["friction_loss_mean"])
        expected = coefficient * float(level["loss_factor"]) * float(level["mesh_power"])
        rows.append(
            {
                "crack_level_percent": float(level["crack_level"]),
                "crack_id": str(level["crack_id"].item()),
                "friction_loss_mean_w": loss,
                "mesh_power_w": float(level["mesh_power"]),
                "loss_factor_h_vl": float(level["loss_factor"]),
                "loss_over_mu_h_vl_p": loss / expected,
                "balance_residual": float(level["energy_balance_residual"]),
                "y1_vibration_rms_m": float(level["y1"].std()),
                "x1_rms_m": float(np.sqrt(np.mean(level["x1"].to_numpy() ** 2))),
                "friction_force_rms_n": float(np.sqrt(np.mean(level["friction_force"] ** 2))),
            }
        )
    return rows


def pitch_jump(
    gearbox: Mapping[str, Any], dynamics: DynamicsSettings, stiffness: xr.Dataset
) -> dict[str, float]:
    """The quasi-static friction force on either side of a pitch-point crossing, healthy gear.

    The mesh frozen (k_t, the shares and signs) just before and just after the first pitch
    crossing in the single-pair zone
    (:meth:`gearcrack.dynamics.friction.FrictionSystem.static_state`): the friction forces on
    the pinion [N], their jump, the normal forces, and the normal force F_n there without
    friction, with which the jump is 2 mu F_n / (1 - (mu rho_C / r_b1)^2): the moments of
    friction carry -+ mu rho_C F of the pinion's torque, so F = F_n / (1 -+ mu rho_C / r_b1).
    """
    pair = gear_pair(gearbox)
    healthy = stiffness["mesh_stiffness"].isel(crack_level=0).to_numpy()
    inputs = friction_inputs(gearbox, pair, dynamics.friction.coefficient, stiffness, [healthy])
    model = gearbox_model(gearbox, pair, dynamics)
    fsys = fr.friction_system(model, inputs.parameters, inputs.path)
    f1 = shaft_frequency(gearbox)
    teeth = fr.TeethTable(inputs.theta, inputs.per_tooth[0], inputs.path, f1)
    k_of_t = PeriodicStiffness(inputs.theta, healthy, f1)
    mu = fsys.coefficient
    t_pitch = float(teeth.pitch_times()[0])
    k = float(k_of_t(np.array([t_pitch]))[0])
    sides = {}
    for name, t in (("before", t_pitch - 1e-9), ("after", t_pitch + 1e-9)):
        sigma0, sigma1 = (float(value[0]) for value in teeth.sigma(np.array([t])))
        z, _ = fsys.static_state(k, sigma0, sigma1)
        normal = k * float(fsys.v @ z)
        sides[name] = (-mu * sigma0 * normal, normal)
    z, _ = fsys.static_state(k, 0.0, 0.0)
    frictionless = k * float(fsys.v @ z)
    arm = mu * inputs.path.pitch / pair.base_radius_pinion
    return {
        "coefficient": mu,
        "pitch_time_s": t_pitch,
        "friction_before_n": sides["before"][0],
        "friction_after_n": sides["after"][0],
        "jump_n": sides["before"][0] - sides["after"][0],
        "normal_before_n": sides["before"][1],
        "normal_after_n": sides["after"][1],
        "frictionless_normal_n": frictionless,
        "closed_form_jump_n": 2 * mu * frictionless / (1 - arm**2),
        "first_order_jump_n": 2 * mu * frictionless,
    }


def read_detection(path: str | Path) -> list[dict[str, str]]:
    """The rows of a ``detection.csv`` (:mod:`gearcrack.signals.detection_table`)."""
    return io.read_rows_csv(path)


def detection_comparison(columns: Mapping[str, Sequence[Mapping[str, str]]]) -> list[str]:
    """A Markdown table: earliest detection level of each (signal, indicator), one column each.

    ``columns`` maps a column title to the rows of a ``detection.csv``; the first column's rows
    give the order.
    """
    titles = list(columns)
    by_column = {
        title: {(r["signal"], r["indicator"]): r for r in rows} for title, rows in columns.items()
    }
    lines = [
        "| signal | indicator | " + " | ".join(titles) + " |",
        "|---|---|" + "---:|" * len(titles),
    ]
    for row in columns[titles[0]]:
        key = (row["signal"], row["indicator"])
        cells = []
        for title in titles:
            found = by_column[title].get(key)
            if found is None:
                cells.append("")
            elif found["detected"] == "True":
                cells.append(f"{float(found['first_level_percent']):.2f}")
            else:
                cells.append("not detected")
        lines.append(f"| {key[0]} | {key[1]} | " + " | ".join(cells) + " |")
    return lines


def report_markdown(
    study: str, rows: Sequence[Mapping[str, Any]], jump: Mapping[str, float], detection: list[str]
) -> str:
    """``friction.md``: the checks of the friction model and the detection table."""
    mu = jump["coefficient"]
    worst = max(abs(r["balance_residual"]) for r in rows)
    ratios = [r["loss_over_mu_h_vl_p"] for r in rows]
    healthy = rows[0]
    lines = [
        f"# Sliding friction, study {study} (mu = {mu:g})",
        "",
        "The 8-DOF model of gearcrack.dynamics.friction (modelling note 33): each tooth pair's "
        "normal force from its own stiffness, friction mu lambda_i F_i with the sign switched "
        "where the pair crosses the pitch point, x1 and x2 perpendicular to the line of action.",
        "",
        "## Power balance and friction loss per revolution",
        "",
        f"Largest |residual| of the balance over the input work, all {len(rows)} levels: "
        f"{worst:.2e}.  Mean friction loss over mu H_VL P (H_VL of each level's quasi-static "
        f"load sharing, P the mesh power): {min(ratios):.4f} to {max(ratios):.4f}.  Healthy gear: "
        f"loss {healthy['friction_loss_mean_w']:.4g} W of {healthy['mesh_power_w']:.5g} W, "
        f"H_VL = {healthy['loss_factor_h_vl']:.4f}.  Every level: friction.csv.",
        "",
        "## The friction force at the pitch point (quasi-static, healthy gear)",
        "",
        f"Just before the pitch point the friction force on the pinion is "
        f"{jump['friction_before_n']:+.2f} N, just after {jump['friction_after_n']:+.2f} N: "
        f"a jump of {jump['jump_n']:.2f} N.  Without friction the normal force there is "
        f"F_n = {jump['frictionless_normal_n']:.1f} N, and 2 mu F_n = "
        f"{jump['first_order_jump_n']:.2f} N; the moments of friction also move the normal "
        f"force ({jump['normal_before_n']:.1f} N before, {jump['normal_after_n']:.1f} N "
        "after), which makes the jump exactly 2 mu F_n / (1 - (mu rho_C / r_b1)^2) = "
        f"{jump['closed_form_jump_n']:.2f} N.",
        "",
        "## Earliest detection with and without friction",
        "",
        "Crack level [%] from which each indicator stays beyond its threshold (modelling note 25).",
        "",
        *detection,
    ]
    return "\n".join(lines) + "\n"


# --- the sweep ---------------------------------------------------------------------------------
SWEEP_FIELDS = (
    "point_id",
    "coefficient",
    "friction_loss_mean_w",
    "mu_h_vl_p_w",
    "mu_h_v_p_w",
    "balance_residual_max",
    "y1_vibration_rms_m",
    "x1_rms_m",
)


def sweep_rows(
    points: Sequence[tuple[str, float, xr.Dataset]], ohlendorf: float
) -> list[dict[str, Any]]:
    """Per point (id, mu, signals.nc): the healthy gear's loss and vibration, the worst balance.

    ``ohlendorf`` is the pair's H_V (:func:`gearcrack.dynamics.friction.ohlendorf_loss_factor`);
    a point without friction (mu = 0) has no loss, no x1 and no balance of its own.
    """
    rows = []
    for point, mu, signals in points:
        healthy = signals.isel(crack_level=0)
        row = {
            "point_id": point,
            "coefficient": mu,
            "friction_loss_mean_w": 0.0,
            "mu_h_vl_p_w": 0.0,
            "mu_h_v_p_w": 0.0,
            "balance_residual_max": None,
            "y1_vibration_rms_m": float(healthy["y1"].std()),
            "x1_rms_m": 0.0,
        }
        if "friction_loss_mean" in signals:
            mesh = float(healthy["mesh_power"])
            row |= {
                "friction_loss_mean_w": float(healthy["friction_loss_mean"]),
                "mu_h_vl_p_w": mu * float(healthy["loss_factor"]) * mesh,
                "mu_h_v_p_w": mu * ohlendorf * mesh,
                "balance_residual_max": float(np.max(np.abs(signals["energy_balance_residual"]))),
                "x1_rms_m": float(np.sqrt(np.mean(healthy["x1"].to_numpy() ** 2))),
            }
        rows.append(row)
    return sorted(rows, key=lambda row: row["coefficient"])


def summary_dataset(rows: Sequence[Mapping[str, Any]], attrs: Mapping[str, Any]) -> xr.Dataset:
    """``friction_summary.nc``: the rows of :func:`sweep_rows` along ``point``."""
    units = {
        "coefficient": ("1", "friction coefficient mu"),
        "friction_loss_mean_w": ("W", "mean friction loss of the healthy gear"),
        "mu_h_vl_p_w": ("W", "mu H_VL P: the loss of the quasi-static load sharing"),
        "mu_h_v_p_w": ("W", "mu H_V P: Ohlendorf's loss (equal sharing)"),
        "y1_vibration_rms_m": ("m", "standard deviation of y1, healthy gear"),
        "x1_rms_m": ("m", "RMS of x1, healthy gear"),
    }
    data = {
        name: ("point", [row[name] for row in rows], {"units": u, "long_name": long})
        for name, (u, long) in units.items()
    }
    coords = {"point": ("point", [row["point_id"] for row in rows], {"long_name": "point id"})}
    return xr.Dataset(data, coords=coords, attrs=dict(attrs))


def sweep_markdown(name: str, rows: Sequence[Mapping[str, Any]], figure: str) -> str:
    """``friction_summary.md``: loss and vibration of the healthy gear against mu."""
    lines = [
        f"# Sweep {name}: sliding friction",
        "",
        "Healthy gear, per point: the mean friction loss of the 8-DOF model, mu H_VL P (the "
        "model's quasi-static load sharing), mu H_V P (Ohlendorf, equal sharing), the largest "
        "power-balance residual over the input work (all levels), the vibration of y1 and the "
        "RMS of x1.",
        "",
        "| mu | loss [W] | mu H_VL P [W] | mu H_V P [W] | balance residual | y1 std [nm] | "
        "x1 RMS [nm] |",
        "|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for row in rows:
        residual = row["balance_residual_max"]
        lines.append(
            f"| {row['coefficient']:g} | {row['friction_loss_mean_w']:.4g} | "
            f"{row['mu_h_vl_p_w']:.4g} | {row['mu_h_v_p_w']:.4g} | "
            f"{'' if residual is None else f'{residual:.1e}'} | "
            f"{row['y1_vibration_rms_m'] * 1e9:.3g} | {row['x1_rms_m'] * 1e9:.3g} |"
        )
    lines += ["", f"![friction sweep]({figure})"]
    return "\n".join(lines) + "\n"
