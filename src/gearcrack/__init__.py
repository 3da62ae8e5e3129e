"""gearcrack: spur-gear mesh stiffness, gearbox dynamics and crack indicators.

A reproduction of S. Wu, *Gearbox Dynamic Simulation and Estimation of Fault Growth*
(M.Sc. thesis, University of Alberta), as an installable package used by a Snakemake workflow.
"""

__version__ = "0.1.0"
