"""Benchmarks, run on demand (``make bench``); nothing here is part of the test suite.

Measures, side by side in one run on this machine:
* the stiffness of every crack level of the thesis study, by the thesis's model and by
  ``fillet_foundation`` at the same 72 levels (percent of each model's full crack), with the
  default rules and with the ``fe_energy`` crack rule (its FE table cold, then kept);
* one crack level's simulation by gearcrack (periodic steady state, exponential midpoint)
  against scipy's ``solve_ivp(method="BDF")`` with the analytic Jacobian and without one
  (finite differences, the naive baseline), at tolerances that make the baseline agree with
  ours to 0.1 % of the vibration's RMS; the baseline integrates from the static equilibrium
  through a settling time.
* the thesis_ode15s solve of one level by scipy's BDF against the batched solver of
  :mod:`gearcrack.dynamics.bdf` (per level of a 36-level batch);
* the whole default study cold, a no-op rerun and the rerun after editing one figure's code,
  beside the same for an earlier commit (``benchmarks/workflow.py``, its own table);
* the scaling table of ``benchmarks/scaling.py`` (10, 100, 1000 levels; 0.1 s and 1 s).
Writes ``results/benchmarks.json`` and prints a table.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

from gearcrack.dynamics.fourier import TrigSeries
from gearcrack.dynamics.model import PeriodicStiffness, linear_system
from gearcrack.dynamics.simulation import fit_stiffness
from gearcrack.dynamics.solvers import (
    simulate,
    simulate_absolute_bdf,
    simulate_absolute_ivp,
    simulate_ivp,
)
from gearcrack.mechanics import cracked_tooth
from gearcrack.mechanics.stiffness import mesh_stiffness
from gearcrack.mechanics.stiffness_models import crack_rules, fillet_model
from gearcrack.study import config
from gearcrack.study.gearbox import crack_from_length, gearbox_model, shaft_frequency

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from regression import run_snakemake  # noqa: E402 (shared with the tests)

RTOL, ATOL = 1e-7, 1e-13
SETTLING = 0.05  # s: the slowest decaying mode of interest has a 2.7 ms time constant


def timed(function, repeat=1):
    """Best wall time of ``repeat`` calls [s] and the last result."""
    best, result = math.inf, None
    for _ in range(repeat):
        start = time.perf_counter()
        result = function()
        best = min(best, time.perf_counter() - start)
    return best, result


def _snakemake(workdir: Path, *args: str) -> float:
    """Wall time of one snakemake run in ``workdir`` [s]."""
    start = time.perf_counter()
    run_snakemake(workdir, *args).check_returncode()
    return time.perf_counter() - start


def ode15s_emulation(study: config.Study) -> dict[str, float]:
    """The thesis_ode15s solve of one level by scipy's BDF vs per level of a 36-level batch."""
    settings = study.settings
    dynamics = settings.dynamics
    f1 = shaft_frequency(study.gearbox)
    record = settings.record
    fs, samples = record.sample_rate_hz, round(record.duration_s * record.sample_rate_hz)
    model = gearbox_model(study.gearbox, study.pair, dynamics)
    cracks = [level.crack for level in study.levels[-36:]]
    theta, k = mesh_stiffness(
        study.pair,
        cracks,
        samples_per_mesh=settings.stiffness.samples_per_mesh,
        cracked_tooth=settings.crack.cracked_tooth,
        nodes=48,
        min_section_fraction=0.0,
    )
    series = [
        TrigSeries.from_series(
            fit_stiffness(
                theta,
                row,
                healthy=False,
                mesh_frequency=study.pair.n_pinion * f1,
                shaft_frequency=f1,
                settings=settings.fourier,
            )[0],
            f1,
        )
        for row in k
    ]
    common = dict(
        sample_rate=fs,
        samples=samples,
        shaft_frequency=f1,
        rtol=dynamics.rtol,
        atol=dynamics.atol,
        settling_time=dynamics.settling_time_s,
    )
    scipy_s, _ = timed(lambda: simulate_absolute_ivp(model, series[-1], **common))
    batch_s, _ = timed(lambda: simulate_absolute_bdf(model, series, **common))
    return {
        "ode15s_scipy_one_level_s": scipy_s,
        "ode15s_batched_per_level_s": batch_s / len(series),
        "ode15s_batched_levels": len(series),
        "ode15s_ratio": scipy_s / (batch_s / len(series)),
    }


def fillet_stiffness_timing(study: config.Study, thesis_s: float) -> dict[str, float]:
    """All crack levels of the thesis grid by fillet_foundation, beside the thesis's model.

    With the default rules and with the ``fe_energy`` section rule: its FE table once (cold),
    then the levels from the kept table.
    """
    settings = study.settings
    rules = crack_rules(settings.stiffness)
    model = fillet_model(study.pair, study.gearbox, rules)
    angle = math.radians(settings.crack.angle_deg)
    full = model.full_crack_length(angle)
    cracks = [
        crack_from_length(study.pair, level.percent / 100 * full, angle, model.q1_max(angle))
        for level in study.levels
    ]

    def levels(chosen):
        return chosen.mesh_stiffness(
            cracks,
            samples_per_mesh=settings.stiffness.samples_per_mesh,
            cracked_tooth=settings.crack.cracked_tooth,
            nodes=48,
            min_section_fraction=0.0,
        )

    seconds, _ = timed(lambda: levels(model), repeat=3)
    fe_model = dataclasses.replace(
        model,
        rules=dataclasses.replace(rules, section_rule="fe_energy"),
        energy=cracked_tooth.energy_source(),
    )
    cold, _ = timed(lambda: levels(fe_model))
    warm, _ = timed(lambda: levels(fe_model), repeat=3)
    return {
        "stiffness_fillet_foundation_all_levels_s": seconds,
        "fillet_over_thesis": seconds / thesis_s,
        "stiffness_fe_energy_cold_s": cold,
        "stiffness_fe_energy_kept_table_s": warm,
        "fe_energy_kept_over_compliance": warm / seconds,
    }


def main() -> int:
    load_at_start = os.getloadavg()[0]
    study = config.load_study(ROOT / "config" / "config.yaml", "thesis", root=ROOT)
    settings = study.settings
    cracks = [level.crack for level in study.levels]
    stiffness_time, (theta, k) = timed(
        lambda: mesh_stiffness(
            study.pair,
            cracks,
            samples_per_mesh=settings.stiffness.samples_per_mesh,
            cracked_tooth=settings.crack.cracked_tooth,
            nodes=48,
            min_section_fraction=0.0,
        ),
        repeat=3,
    )
    model = gearbox_model(study.gearbox, study.pair, settings.dynamics)
    system = linear_system(model)
    k_of_t = PeriodicStiffness(theta, k[-1], shaft_frequency(study.gearbox))
    record = settings.record
    fs, samples = record.sample_rate_hz, round(record.duration_s * record.sample_rate_hz)
    ours_time, ours = timed(
        lambda: simulate(
            system,
            k_of_t,
            sample_rate=fs,
            samples=samples,
            steps_per_sample=64,
            method="periodic",
            settling_time=0.0,
        ),
        repeat=3,
    )
    y_ours = system.displacements(ours.states)[:, 0]
    results = {
        "stiffness_all_levels_s": stiffness_time,
        **fillet_stiffness_timing(study, stiffness_time),
        "crack_levels": len(cracks),
        "simulate_one_level_s": ours_time,
    }
    for name, jacobian in (("bdf_analytic_jacobian", True), ("bdf_naive", False)):
        seconds, baseline = timed(
            lambda jacobian=jacobian: simulate_ivp(
                system,
                k_of_t,
                sample_rate=fs,
                samples=samples,
                settling_time=SETTLING,
                rtol=RTOL,
                atol=ATOL,
                jacobian=jacobian,
            )
        )
        y = system.displacements(baseline.states)[:, 0]
        results[f"{name}_s"] = seconds
        results[f"{name}_ratio"] = seconds / ours_time
        results[f"{name}_max_difference_of_rms"] = float(np.max(np.abs(y - y_ours)) / y_ours.std())
    ode15s = config.load_study(ROOT / "config" / "config.yaml", "thesis_ode15s", root=ROOT)
    results |= ode15s_emulation(ode15s)
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import scaling  # noqa: PLC0415 (a sibling script, not a package)

    import workflow  # noqa: PLC0415

    workflow.main([])  # the default study beside the reference commit's (its own table)

    results["scaling"] = scaling.main()
    results["conditions"] = {
        "cpu_count": os.cpu_count(),
        "load_average_1min_at_start": load_at_start,
        "load_average_1min_at_end": os.getloadavg()[0],
        "bdf_rtol": RTOL,
        "bdf_atol": ATOL,
        "bdf_settling_time_s": SETTLING,
        "level": f"{study.levels[-1].percent:.2f} %",
    }
    out = ROOT / "results" / "benchmarks.json"
    out.parent.mkdir(exist_ok=True)
    out.write_text(json.dumps(results, indent=2) + "\n")
    width = max(map(len, results))
    for key, value in results.items():
        if key != "scaling":
            print(f"{key:<{width}}  {value}")
    print("\nscaling: levels  record [s]  wall [s]  peak RSS [MiB]  gathered [MiB]")
    for case in results["scaling"]:
        print(
            f"         {case['levels']:>6}  {case['duration_s']:>10}  {case['wall_s']:>8.1f}"
            f"  {case['peak_rss_mib']:>14.0f}  {case['gathered_mib']:>14.1f}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
