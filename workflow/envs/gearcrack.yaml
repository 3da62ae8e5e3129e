# Conda environment of every rule, for `snakemake --use-conda` (the quick start's `make study`
# uses the .venv built from requirements.lock instead).  It pins exactly the versions of
# requirements.lock for gearcrack's dependencies and the report's (papermill, nbconvert,
# ipykernel); tests/test_packaging.py keeps the two in step.  All from PyPI, so the jobs get the
# same builds as the .venv.
#
# gearcrack itself is not installed here: the Snakefile imports it, so Snakemake runs in a Python
# that has it, and Snakemake appends that Python's module search path to each script job's; the
# jobs import the same gearcrack as the workflow.
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - numpy==2.4.6
      - scipy==1.17.1
      - xarray==2026.9.0
      - netCDF4==1.7.5.1.post1
      - matplotlib==3.11.2
      - PyYAML==6.0.4
      - jsonschema==4.26.0
      - threadpoolctl==3.8.0
      - papermill==2.7.0
      - nbconvert==7.18.0
      - nbformat==5.11.1
      - ipykernel==7.4.0
