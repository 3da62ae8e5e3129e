"""What a study's jobs need: its grid sizes, the measured memory models, and the limits.

A study's sizes (:class:`StudySize`: levels, samples, stiffness samples, noise realizations)
are what its jobs' memory and output grow with; the stage table
(:mod:`gearcrack.study.stages`) turns them into each job's peak memory and each file's size
with the models here, and the front office (:func:`gearcrack.study.checks.workflow_problems`)
compares them with the ``limits`` of the configuration before any job runs.
"""

from __future__ import annotations

import dataclasses
import os
import shutil
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

from gearcrack.dynamics.variables import signal_variables

if TYPE_CHECKING:  # built by gearcrack.study.config, which checks its resources here
    from gearcrack.study.config import Study

#: A job requests this times its estimated peak memory (the rules' ``mem_mb``).
MEMORY_MARGIN = 1.5


def simulate_peak_mb(steps_per_revolution: float, level_samples: float) -> float:
    """Peak of a simulation job [MB].

    111 MB + 3.5 kB per integration step over a revolution (one level's step propagators)
    + 0.29 kB per recorded level-sample (12 states); measured at 21 333-128 000 steps per
    revolution and 29 000-360 000 level-samples per job.
    """
    return 111 + 3.5e-3 * steps_per_revolution + 2.9e-4 * level_samples


#: What the ``fe_energy`` crack rule's FE table adds to a stiffness job [MB]: measured 338 MB
#: peak against the 141 MB of the line below at 27 cracks x 3800 angles (thesis pinion).
FE_TABLE_MB = 200.0


def stiffness_peak_mb(angle_samples: int, cracks: int, fe_table: bool = False) -> float:
    """Peak of a stiffness job [MB]: 110 MB + 0.3 kB per (crack, pinion angle) sample.

    Measured: 113 MB at 11 cracks x 3800 angles, 577 MB at 11 x 190 000, 1590 MB at
    26 x 190 000 (thesis gearbox, thesis model); plus :data:`FE_TABLE_MB` with an FE table.
    """
    return 110 + 3.0e-4 * cracks * angle_samples + (FE_TABLE_MB if fe_table else 0.0)


@dataclasses.dataclass(frozen=True)
class StudySize:
    """The grid sizes of a study that its memory and output size grow with."""

    levels: int
    levels_per_job: int
    record_samples: int
    samples_per_revolution: float  # record samples per shaft revolution
    steps_per_sample: int
    angle_samples: int  # stiffness samples per revolution: N1 x samples_per_mesh
    sample_cracks: int
    snrs: int
    realizations: int
    also_analyse: int
    signal_variables: int  # variables of signals.nc (more with friction)
    full: bool = True  # a whole study (noise campaign); False: a sweep point's data only
    fe_table: bool = False  # the stiffness job computes the fe_energy rule's FE table


def study_size(study: Study) -> StudySize:
    """The :class:`StudySize` of a built study (its typed settings and crack grid)."""
    settings = study.settings
    record, noise = settings.record, settings.noise
    fs = record.sample_rate_hz
    return StudySize(
        levels=len(study.levels),
        levels_per_job=min(len(study.levels), settings.dynamics.levels_per_job),
        record_samples=round(record.duration_s * fs),
        samples_per_revolution=fs / float(study.gearbox["operation"]["input_speed_hz"]),
        steps_per_sample=settings.dynamics.steps_per_sample,
        angle_samples=study.pair.n_pinion * settings.stiffness.samples_per_mesh,
        sample_cracks=len(settings.crack.sample_cracks_m),
        snrs=len(noise.snr_db),
        realizations=noise.realizations,
        also_analyse=len(settings.also_analyse),
        signal_variables=len(signal_variables(friction=settings.dynamics.friction.active)),
        fe_table=settings.computes_fe_table,
    )


def machine_memory_bytes(meminfo: str | Path = "/proc/meminfo") -> float:
    """Physical memory of this machine [bytes]: MemTotal, or os.sysconf where there is none."""
    try:
        for line in Path(meminfo).read_text().splitlines():
            if line.startswith("MemTotal:"):
                return float(line.split()[1]) * 1024
    except OSError:
        pass
    return float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))


def limits(settings: Mapping[str, Any], results: str | Path = ".") -> tuple[float, float]:
    """The job-memory and total-output limits [bytes] of the config's ``limits`` section.

    ``job_memory_gb`` (else ``job_memory_fraction`` of this machine's memory) and ``output_gb``
    (else ``output_disk_fraction`` of the free space where ``results`` lives); GB are 10^9
    bytes.  ``settings`` is schema-valid (its defaults filled).
    """
    memory = settings["job_memory_gb"]
    memory = (
        memory * 1e9
        if memory is not None
        else settings["job_memory_fraction"] * machine_memory_bytes()
    )
    output = settings["output_gb"]
    if output is not None:
        return memory, output * 1e9
    free = shutil.disk_usage(_existing_parent(Path(results))).free
    return memory, settings["output_disk_fraction"] * free


def _existing_parent(path: Path) -> Path:
    path = path.absolute()
    while not path.exists():
        path = path.parent
    return path
