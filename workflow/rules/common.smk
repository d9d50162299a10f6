from pathlib import Path

RUNS = sorted(p.stem for p in Path(config["runs_dir"]).glob("*.yaml"))


wildcard_constraints:
    run="[A-Za-z0-9_.-]+",
