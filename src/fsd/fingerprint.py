"""The fingerprint of the model revision: a few tiny deterministic runs and their observables.

Each case of :data:`CASES` is a run of a few tens of steps at small N with the
full model (far field, lubrication, repulsion, squirming, the adaptive
integrator; shakers, ABPs with their rotational noise, passive spheres; sheared
and at rest).  Its observables (the stress series, the dissipations, the last
positions and orientations) are compared with the ones recorded for the
current :data:`fsd.model.revision.MODEL_REVISION` in
``src/fsd/data/fingerprint/fingerprint.json``.  Two codes that compute the same
physics agree to the rounding of re-ordered sums (about 1e-12 relative after
tens of steps); any change of a force, a mobility, a squirming mode or the
integrator moves them by much more than :data:`RTOL`.  ``tests/test_fingerprint.py``
runs the comparison.

    python -m fsd.fingerprint            # compare with the recorded fingerprint
    python -m fsd.fingerprint --record   # record it (after bumping MODEL_REVISION)
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

from .model.revision import MODEL_REVISION

#: the recorded fingerprint of :data:`MODEL_REVISION`
FINGERPRINT = Path(__file__).parent / "data" / "fingerprint" / "fingerprint.json"
#: agreement asked of each observable: max |new - recorded| <= RTOL x max |recorded|
RTOL = 1e-8
RECORD_COMMAND = "python -m fsd.fingerprint --record"

_COMMON = dict(
    N=16,
    phi=0.3,
    model="fsd",
    integrator="adaptive",
    dt=0.02,
    t_end=0.5,
    output={"frame_every": 20, "series_every": 2, "checkpoint_every": 20},
    initial={"orientations": "balanced"},
    seed=3,
)

#: the tiny runs: name -> run configuration (fsd.runs.config keys)
CASES: dict[str, dict] = {
    "shakers_sheared": {**_COMMON, "squirmer": {"B2": 0.2}, "shear_rate": 1.0},
    "pushers_rest": {**_COMMON, "squirmer": {"B2": -0.2}, "shear_rate": 0.0},
    "abps_sheared": {
        **_COMMON,
        "phi": 0.2,
        "squirmer": {"B1": 0.1, "tau_r": 1.0},
        "shear_rate": 0.3,
    },
    "abps_rest": {**_COMMON, "phi": 0.2, "squirmer": {"B1": 0.1, "tau_r": 1.0}},
    "passive_sheared": {**_COMMON, "phi": 0.4, "squirmer": {}, "shear_rate": 1.0},
    # the authors' contact law (docs/contact_law.md): roughness and collision spring
    "pullers_contact_law": {
        **_COMMON,
        "phi": 0.4,
        "squirmer": {"B2": 0.2},
        "shear_rate": 3.0,
        "repulsion": {"roughness": 0.0031622776601683794, "k_n": 1.0e4},
    },
}

#: the observables kept of each run (trajectory variables, fsd.runs.trajectory)
OBSERVABLES = ("stress_hydro", "stress_inter", "Phi_int", "Phi_ext", "sample_time")
FINAL = ("unwrapped_position", "orientation")


def observe(case: str, *, threads: int = 1, workdir=None) -> dict[str, list]:
    """Run one case and return its observables (lists of float64 values)."""
    from .runs.driver import run
    from .runs.trajectory import open_trajectory

    with tempfile.TemporaryDirectory(dir=workdir) as tmp:
        path = run(CASES[case], Path(tmp) / f"{case}.nc", threads=threads, progress=False)
        with open_trajectory(path) as ds:
            out = {k: np.asarray(ds[k].values, dtype=np.float64) for k in OBSERVABLES}
            out.update({k: np.asarray(ds[k].values[-1], dtype=np.float64) for k in FINAL})
    return {k: v.ravel().tolist() for k, v in out.items()}


def fingerprint(*, threads: int = 1, cases=None) -> dict:
    """The fingerprint of the code as it is: every case's observables."""
    cases = list(CASES) if cases is None else list(cases)
    return {
        "model_revision": MODEL_REVISION,
        "rtol": RTOL,
        "cases": {c: observe(c, threads=threads) for c in cases},
    }


def load_fingerprint(path=FINGERPRINT) -> dict:
    return json.loads(Path(path).read_text())


def differences(new: dict, recorded: dict) -> dict[str, float]:
    """``case/observable`` -> max |new - recorded| / max |recorded| of every observable."""
    out = {}
    for case, obs in recorded["cases"].items():
        if case not in new["cases"]:
            continue
        for key, ref in obs.items():
            ref = np.asarray(ref)
            got = np.asarray(new["cases"][case].get(key, []))
            if got.shape != ref.shape:
                out[f"{case}/{key}"] = np.inf
                continue
            scale = float(np.max(np.abs(ref))) if ref.size else 0.0
            diff = float(np.max(np.abs(got - ref))) if ref.size else 0.0
            out[f"{case}/{key}"] = diff / scale if scale > 0 else diff
    return out


def verdict(new: dict, recorded: dict, rtol: float = RTOL) -> str | None:
    """None when ``new`` matches ``recorded``; else the one line that says what to do."""
    if recorded["model_revision"] != new["model_revision"]:
        return (
            f"the fingerprint is of model revision {recorded['model_revision']}, the code "
            f"says {new['model_revision']}: record the new one with {RECORD_COMMAND}"
        )
    diff = differences(new, recorded)
    bad = {k: v for k, v in diff.items() if not v <= rtol}
    if not bad:
        return None
    worst = max(bad, key=bad.get)
    return (
        f"the physics changed: bump the model revision (fsd.model.revision.MODEL_REVISION) "
        f"and record a new fingerprint with {RECORD_COMMAND} ({len(bad)} observables "
        f"differ by more than {rtol:g} relative; the most {worst}: {bad[worst]:.2e})"
    )


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m fsd.fingerprint", description=__doc__.split("\n")[0]
    )
    ap.add_argument("--record", action="store_true", help="write the fingerprint of this code")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--out", default=str(FINGERPRINT), help="the fingerprint file")
    args = ap.parse_args(argv)
    new = fingerprint(threads=args.threads)
    if args.record:
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        Path(args.out).write_text(json.dumps(new, indent=1) + "\n")
        print(f"recorded the fingerprint of model revision {MODEL_REVISION}: {args.out}")
        return 0
    recorded = load_fingerprint(args.out)
    for key, d in differences(new, recorded).items():
        print(f"{key:<40} {d:.2e}")
    line = verdict(new, recorded)
    print(line or f"model revision {MODEL_REVISION}: the fingerprint matches (rtol {RTOL:g})")
    return 1 if line else 0


if __name__ == "__main__":
    sys.exit(main())
