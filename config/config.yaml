# Default workflow configuration: small runs that finish on one small machine.
runs_dir: config/runs
threads: 1
