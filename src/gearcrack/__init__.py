"""gearcrack: spur-gear mesh stiffness, gearbox dynamics and crack indicators.

A reproduction of S. Wu, *Gearbox Dynamic Simulation and Estimation of Fault Growth*
(M.Sc. thesis, University of Alberta, 2007), as an installable package used by a Snakemake
workflow.  Docstrings cite the thesis's equations, and "modelling note N" for a reading of the
thesis explained in the repository's ``docs/modelling-notes.md`` (anchor ``#N``).

From Python: ``gearcrack.Study.from_config("config/config.yaml", "thesis")`` and
``gearcrack.simulate("my_gearbox.yaml", crack_level=40.0)`` (:mod:`gearcrack.api`).
"""

__version__ = "0.1.0"

__all__ = ["Study", "__version__", "simulate"]


def __getattr__(name: str):
    """``gearcrack.Study`` and ``gearcrack.simulate`` (:mod:`gearcrack.api`), on first use.

    Imported lazily, so that ``import gearcrack`` stays light (the Snakefile imports it).
    """
    if name in ("Study", "simulate"):
        from gearcrack import api  # noqa: PLC0415

        return getattr(api, name)
    raise AttributeError(f"module 'gearcrack' has no attribute {name!r}")
