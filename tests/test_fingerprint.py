"""The fingerprint of the model revision (fsd.fingerprint): a few tiny deterministic runs
(shakers, ABPs, passive spheres; sheared and at rest) agree with the observables recorded
for the current MODEL_REVISION, so a change of the physics without a bump fails here."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from fsd import fingerprint as fp
from fsd.model.revision import MODEL_REVISION


@pytest.fixture(scope="module")
def now():
    return fp.fingerprint(threads=1)


def test_the_physics_is_the_one_of_the_recorded_model_revision(now):
    recorded = fp.load_fingerprint()
    assert recorded["model_revision"] == MODEL_REVISION
    assert set(recorded["cases"]) == set(fp.CASES)
    line = fp.verdict(now, recorded)
    assert line is None, line  # one line: what changed and the command that records anew


def test_the_fingerprint_moves_with_the_physics_and_not_with_the_threads(now):
    """The tolerance is between the two: two threads (re-ordered sums) stay within
    1e-11 relative, a squirming mode changed by 1 in 1e6 moves the observables past it."""
    case = "shakers_sheared"
    code = (
        "import json; from fsd.fingerprint import fingerprint; "
        f"print(json.dumps(fingerprint(threads=2, cases=[{case!r}])))"
    )
    env = {**os.environ, "NUMBA_NUM_THREADS": "2", "OMP_NUM_THREADS": "2"}
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert res.returncode == 0, res.stderr[-2000:]
    two = json.loads(res.stdout.strip().splitlines()[-1])
    assert max(fp.differences(two, now).values()) < 1e-3 * fp.RTOL
    cfg = fp.CASES[case]
    changed = {**cfg, "squirmer": {"B2": cfg["squirmer"]["B2"] * (1 + 1e-6)}}
    try:
        fp.CASES[case] = changed
        moved = {"model_revision": MODEL_REVISION, "cases": {case: fp.observe(case)}}
    finally:
        fp.CASES[case] = cfg
    diff = fp.differences(moved, now)
    assert max(diff.values()) > 100 * fp.RTOL, diff
    line = fp.verdict(moved, now)
    assert line.startswith("the physics changed: bump the model revision") and "\n" not in line
    assert fp.RECORD_COMMAND in line


def test_a_fingerprint_of_another_revision_says_to_record_one(now):
    old = {**now, "model_revision": MODEL_REVISION - 1}
    assert "record the new one with python -m fsd.fingerprint --record" in fp.verdict(now, old)
    shifted = json.loads(json.dumps(now))
    series = shifted["cases"]["passive_sheared"]["stress_hydro"]
    series[3] = float(np.nextafter(series[3], np.inf))  # one ulp: rounding, not physics
    assert fp.verdict(shifted, now) is None
