# Conda environment for `snakemake --use-conda` users; `make study` uses the pinned .venv
# (requirements.lock) instead.  The gearcrack package itself is installed from this checkout.
channels:
  - conda-forge
dependencies:
  - python=3.11
  - numpy=2.4
  - scipy=1.17
  - xarray
  - netcdf4
  - matplotlib-base=3.11
  - papermill=2.7
  - pyyaml
  - pip
  - pip:
      - -e ../..
