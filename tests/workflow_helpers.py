"""Helpers of the workflow tests: a copy of the workflow, a Snakemake subprocess, its job table."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def copy_workflow(tmp_path: Path) -> Path:
    """The Snakefile, workflow/, config/, profiles/ and bench/ copied under tmp_path/wf."""
    dst = tmp_path / "wf"
    dst.mkdir()
    shutil.copy(REPO / "Snakefile", dst / "Snakefile")
    for d in ("workflow", "config", "profiles", "bench"):
        shutil.copytree(REPO / d, dst / d, ignore=shutil.ignore_patterns("__pycache__"))
    return dst


def run_snakemake(cwd: Path, *args, timeout=300) -> subprocess.CompletedProcess:
    """``python -m snakemake ARGS`` in cwd, one numba thread, output captured."""
    env = dict(os.environ, NUMBA_NUM_THREADS="1", OMP_NUM_THREADS="1")
    return subprocess.run(
        [sys.executable, "-m", "snakemake", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=timeout,
        env=env,
    )


def job_stats(text: str) -> dict[str, int]:
    """The 'Job stats' table of a Snakemake dry run as {rule: count}."""
    i = text.index("Job stats:")
    counts = {}
    for line in text[i:].splitlines()[3:]:
        m = re.match(r"^(\S+)\s+(\d+)$", line.strip())
        if not m:
            break
        counts[m.group(1)] = int(m.group(2))
    return counts
