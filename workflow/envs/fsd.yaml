# Software of every rule, for `snakemake --sdm conda`.  The package itself
# (`fsd`) is not on a channel: install it into this environment with
# `pip install -e .` from the repository, or use the plain pip set-up of the
# README (`pip install -r requirements.txt`), which is what CI runs.
channels:
  - conda-forge
dependencies:
  - python>=3.10
  - numpy>=1.24
  - scipy>=1.10
  - numba>=0.58
  - pyfftw>=0.13
  - xarray>=2023.1
  - netcdf4>=1.6
  - matplotlib>=3.7
  - pandas>=2.0
  - pydantic>=2.4
  - pyyaml>=6.0
  - tqdm>=4.65
  - pip
