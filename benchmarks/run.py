"""Benchmarks, run on demand (``make bench``); nothing here is part of the test suite.

Measures, side by side in one run on this machine:
* the stiffness of every crack level of the thesis study;
* one crack level's simulation by gearcrack (periodic steady state, exponential midpoint)
  against scipy's ``solve_ivp(method="BDF")`` with the analytic Jacobian and without one
  (finite differences, the naive baseline), at tolerances that make the baseline agree with
  ours to 0.1 % of the vibration's RMS; the baseline integrates from the static equilibrium
  through a settling time.
Writes ``results/benchmarks.json`` and prints a table.
"""

from __future__ import annotations

import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

from gearcrack import config
from gearcrack.dynamics import PeriodicStiffness, linear_system, simulate, simulate_ivp
from gearcrack.stiffness import mesh_stiffness

ROOT = Path(__file__).resolve().parents[1]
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


def main() -> int:
    workflow_config = config.load_yaml(ROOT / "config" / "config.yaml")
    study = config.load_studies(workflow_config, ROOT, "workflow/schemas")["thesis"]
    settings = study.settings
    cracks = [level.crack for level in study.levels]
    stiffness_time, (theta, k) = timed(
        lambda: mesh_stiffness(
            study.pair,
            cracks,
            samples_per_mesh=settings["stiffness"]["samples_per_mesh"],
            cracked_tooth=settings["crack"]["cracked_tooth"],
        ),
        repeat=3,
    )
    model = config.gearbox_model(study.gearbox, study.pair, settings["dynamics"])
    system = linear_system(model)
    k_of_t = PeriodicStiffness(theta, k[-1], config.shaft_frequency(study.gearbox))
    record = settings["record"]
    fs, samples = record["sample_rate_hz"], round(record["duration_s"] * record["sample_rate_hz"])
    ours_time, ours = timed(
        lambda: simulate(system, k_of_t, sample_rate=fs, samples=samples), repeat=3
    )
    y_ours = system.displacements(ours.states)[:, 0]
    results = {
        "stiffness_all_levels_s": stiffness_time,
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
    results["conditions"] = {
        "cpu_count": os.cpu_count(),
        "load_average_1min": os.getloadavg()[0],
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
        print(f"{key:<{width}}  {value}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
