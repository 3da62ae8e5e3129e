"""gearcrack from Python, without Snakemake: a study's stages as the workflow computes them.

Two entry points, both exported by the package:

* :meth:`Study.from_config` -- a study of a workflow configuration (``config/config.yaml``),
  validated as the workflow validates it; :meth:`Study.stiffness`, :meth:`Study.simulate` and
  :meth:`Study.indicators` return the datasets the workflow writes to ``stiffness.nc``,
  ``signals.nc`` and ``indicators.nc`` (the same numbers, the same provenance attributes);
* :func:`simulate` -- one crack level of a gearbox file with the default study settings
  (:func:`default_settings`), for a quick look at a gearbox of one's own.

>>> import gearcrack
>>> study = gearcrack.Study.from_config("config/config.yaml", "thesis")
>>> len(study.levels), study.settings.stiffness.model
(72, 'thesis')
>>> stiffness = study.stiffness()
>>> round(float(stiffness["mesh_stiffness"].sel(crack_level=0).mean()) / 1e8, 2)  # [N/m]
8.87
>>> signals = study.simulate(crack_level=25.0)
>>> signals["y1"].dims, signals.sizes["time"], signals.attrs["study"]
(('crack_level', 'time'), 1000, 'thesis')
"""

from __future__ import annotations

import copy
import dataclasses
import functools
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import xarray as xr
from threadpoolctl import threadpool_limits

from gearcrack.level_dim import level_dim, level_id
from gearcrack.study import config, pipeline, stages
from gearcrack.study.gearbox import shaft_frequency
from gearcrack.study.settings import SECTIONS, ConfigError

__all__ = ["DEFAULT_SETTINGS", "Study", "default_settings", "simulate"]


def _one_blas_thread(method):
    """Run ``method`` with BLAS on one thread, as every workflow job (``threads: 1``) runs.

    A multi-threaded BLAS rounds the Fourier fits' least squares differently in the last bits,
    which the periodic steady state carries into the signals (about 1e-11 relative); with one
    thread the datasets equal the workflow's bit for bit.
    """

    @functools.wraps(method)
    def limited(*args, **kwargs):
        with threadpool_limits(limits=1, user_api="blas"):
            return method(*args, **kwargs)

    return limited


#: Settings of :func:`simulate` where the schema has no default (the rest come from it): the
#: crack grid of ``example_metric``, its Fourier fits, and the physical model (Newton's sign,
#: balanced torques) rather than the thesis's as printed.  The record is the gearbox's own.
DEFAULT_SETTINGS: dict[str, Any] = {
    "crack": {"angle_deg": 45, "q1_step_m": 5.0e-4, "q2_step_m": 5.0e-4, "q2_max_fraction": 0.6},
    "fourier": {"mesh_harmonics": 40, "shaft_harmonics": 80},
    "dynamics": {
        "stiffness_model": "fourier",
        "mesh_force_sign": "newton",
        "torque": "balanced",
        "method": "periodic",
    },
}


@dataclasses.dataclass(frozen=True)
class Study:
    """A validated study: its settings and gearbox, and its stages as functions.

    ``study`` is the :class:`gearcrack.study.config.Study` (settings, gearbox content, gear pair,
    crack levels); its attributes are reachable on this object too (``study.levels``).
    """

    study: config.Study
    # stiffness.nc by the extra levels it holds: simulate() of one level computes it once.
    _stiffness_cache: dict = dataclasses.field(default_factory=dict, repr=False, compare=False)

    def __getattr__(self, name: str) -> Any:
        """The wrapped :class:`~gearcrack.study.config.Study`'s attributes (name, levels...)."""
        if name.startswith("_") or name == "study":
            raise AttributeError(name)
        return getattr(self.study, name)

    @classmethod
    def from_config(
        cls, config_path: str | Path, name: str, *, root: str | Path | None = None
    ) -> Study:
        """Study ``name`` of a workflow configuration, validated as the workflow does.

        ``root`` is the directory the study's gearbox path is relative to; by default the
        directory that holds ``config/`` (the parent of the configuration's directory when it
        is named ``config``), else the current directory.

        Raises
        ------
        gearcrack.study.config.ConfigError
            Naming the file, the key and the reason of every problem.
        """
        path = Path(config_path)
        if root is None:
            root = path.resolve().parent.parent if path.resolve().parent.name == "config" else "."
        return cls(config.load_study(path, name, root=root))

    @classmethod
    def from_gearbox(cls, gearbox_path: str | Path, **sections: Mapping[str, Any]) -> Study:
        """A study of a gearbox file with :func:`default_settings`, updated by ``sections``.

        ``sections`` are settings sections by name, each a mapping of keys to values, e.g.
        ``record={"duration_s": 0.2}``; they update the defaults key by key.

        Raises
        ------
        gearcrack.study.config.ConfigError
            Naming the key and the reason of every problem of the gearbox or the settings.
        """
        path = Path(gearbox_path)
        gearbox = config.load_gearbox(path)
        settings = default_settings(gearbox)
        unknown = sorted(set(sections) - set(SECTIONS) - {"also_analyse"})
        if unknown:
            raise ConfigError(f"simulate: unknown settings sections {unknown} (known: {SECTIONS})")
        for name, values in sections.items():
            settings[name] = {**settings.get(name, {}), **values}
        settings["gearbox"] = str(path)
        where = f"settings of {path.name}"
        return cls(config.build_study(path.stem, config.study_settings(settings, where), gearbox))

    @_one_blas_thread
    def stiffness(self) -> xr.Dataset:
        """``stiffness.nc``: k_t of every crack level and of the sample cracks (ch. 3)."""
        return self._stiffness(())

    @_one_blas_thread
    def simulate(self, crack_level: float | Sequence[float] | None = None) -> xr.Dataset:
        """``signals.nc`` of some crack levels [percent] (default: every level of the study).

        A level of the study's grid gives the numbers ``signals.nc`` holds for it; another
        level (a percentage of the model's full crack) is simulated the same way.
        """
        levels = self._levels(crack_level)
        extra = tuple(p for p in levels if self._grid_id(p) is None)
        stiffness = self._stiffness(extra)
        ids = [self._grid_id(p, stiffness) for p in levels]
        settings = self.study.stage(stages.sections("gather_signals"))
        chunk = pipeline.simulate_stage(
            settings.gearbox, settings.dynamics, settings.fourier, settings.record, stiffness, ids
        )
        signals = pipeline.signals_part(chunk, stiffness)
        signals.attrs.update(settings.provenance())
        return signals

    @_one_blas_thread
    def indicators(self, signals: xr.Dataset) -> xr.Dataset:
        """``indicators.nc`` of a study's signals (every level, as :meth:`simulate` gives them)."""
        settings = self.study.stage(stages.sections("indicators"))
        _, indicators, _ = pipeline.indicator_stage(signals, settings.analysis)
        indicators.attrs.update(settings.provenance())
        return indicators

    # --- helpers -------------------------------------------------------------------------------
    def _levels(self, crack_level: float | Sequence[float] | None) -> list[float]:
        if crack_level is None:
            return [level.percent for level in self.study.levels]
        levels = [crack_level] if isinstance(crack_level, int | float) else list(crack_level)
        bad = [p for p in levels if not (math.isfinite(p) and 0 <= p < 100)]
        if bad:
            raise ValueError(f"crack_level: {bad}: a level is a percentage in [0, 100)")
        return [float(p) for p in levels]

    def _grid_id(self, percent: float, stiffness: xr.Dataset | None = None) -> str | None:
        """The crack id of the level ``percent`` (of the grid, or of ``stiffness``'s levels)."""
        if stiffness is None:
            pairs = ((level.percent, level.id) for level in self.study.levels)
        else:
            dim, id_name = level_dim(stiffness), level_id(stiffness)
            pairs = zip(stiffness[dim].to_numpy(), stiffness[id_name].to_numpy(), strict=True)
        return next((str(i) for p, i in pairs if math.isclose(p, percent, abs_tol=1e-9)), None)

    def _stiffness(self, extra: tuple[float, ...]) -> xr.Dataset:
        """stiffness.nc of the study's grid with the levels ``extra`` [percent] added."""
        if extra not in self._stiffness_cache:
            settings = self.study.stage(stages.sections("stiffness"))
            crack, fault = settings.crack, settings.fault
            if extra and fault is not None:  # another fault kind: its own levels
                kind = fault.kind_settings()
                percent = tuple(sorted({*kind.levels_percent, *(p for p in extra if p > 0)}))
                kind = dataclasses.replace(kind, levels_percent=percent)
                fault = dataclasses.replace(fault, **{fault.kind: kind})
            elif extra:
                percent = tuple(sorted({*crack.extra_levels_percent, *extra}))
                crack = dataclasses.replace(crack, extra_levels_percent=percent)
            from gearcrack.mechanics import cracked_tooth  # noqa: PLC0415 (fe_energy's FE)

            dataset = pipeline.stiffness_stage(
                settings.gearbox,
                crack,
                settings.stiffness,
                fault,
                energy_source=cracked_tooth.energy_source,
            )
            dataset.attrs.update(settings.provenance())
            self._stiffness_cache[extra] = dataset
        return self._stiffness_cache[extra].copy()


def default_settings(gearbox: Mapping[str, Any]) -> dict[str, Any]:
    """The study settings :func:`simulate` gives a gearbox.

    :data:`DEFAULT_SETTINGS`, a record of the gearbox's own, and the schema's defaults for
    everything else.  The record holds 3 shaft revolutions (whole revolutions) sampled at the
    lowest multiple of 1 kHz whose Nyquist frequency lies above the Method 1 band (8 mesh
    harmonics and their first sidebands, ``8 f_m + f_1``) with a 25 % margin.
    """
    shaft = shaft_frequency(gearbox)
    mesh = int(gearbox["gear_pair"]["pinion_teeth"]) * shaft
    rate = 1000.0 * math.ceil(2 * 1.25 * (8 * mesh + shaft) / 1000.0)
    settings = copy.deepcopy(DEFAULT_SETTINGS)
    settings["stiffness"] = {}
    settings["record"] = {
        "sample_rate_hz": rate,
        "duration_s": 3 / shaft,
        "whole_revolutions": True,
    }
    return settings


def simulate(
    gearbox_path: str | Path, crack_level: float = 0.0, **sections: Mapping[str, Any]
) -> xr.Dataset:
    """One crack level [percent] of a gearbox file with the default study settings.

    ``sections`` update :func:`default_settings` section by section, e.g.
    ``simulate("my_gearbox.yaml", 40.0, record={"duration_s": 0.5})``.

    >>> import gearcrack
    >>> signals = gearcrack.simulate("config/gearboxes/example_metric.yaml", crack_level=40.0)
    >>> float(signals["crack_level"][0]), signals.attrs["sample_rate"]
    (40.0, 13000.0)
    """
    return Study.from_gearbox(gearbox_path, **sections).simulate(crack_level)
