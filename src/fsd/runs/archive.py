"""The run archive: the reduced tables of finished runs, kept in the repository.

A trajectory of the long configurations (t = 400 at N = 128) is about 10 MB,
too large to keep hundreds of in git; what every figure and claim reads of a
run is its per-run tables (``results/tables/runs/<scene>/<point>/*.csv``,
rules ``reduce_run``, ``reduce_curves`` and ``reduce_d0``), a few hundred kB.
The archive keeps those, gzip-compressed, beside the exact run configuration
and a provenance record of the trajectory they came from::

    archive/<scene>/<point>/config.yaml       the run configuration (its text)
    archive/<scene>/<point>/<table>.csv.gz    scalars, samples, frames, curves, d0 ...
    archive/<scene>/<point>/provenance.json   trajectory sha256, status, fsd revision,
                                              wall and CPU time, date archived

The workflow takes a table from the archive instead of reducing a trajectory
when the archived configuration is the text the workflow would write for that
run (so a changed parameter, seed or default runs again), and that table is in
the archive; the figures that read trajectories (``fig_snaps``) still run their
runs.  ``use_archive: false`` in a workflow configuration turns it off.

``python -m fsd archive RESULTS [--to archive] [--scene S]`` adds the finished,
reduced runs of a workflow directory's ``results/``.
"""

from __future__ import annotations

import datetime as _dt
import gzip
import hashlib
import json
import shutil
from pathlib import Path

from ..analysis.steady import STEADY_RULE
from ..workflow_config import CURVES

#: the per-run tables the archive keeps (rules reduce_run, reduce_curves, reduce_d0)
RUN_TABLES = ("scalars", "samples", "frames", *CURVES, "d0", "d0_curves")
#: the tables that carry a run's steady-state verdict: an entry archived under
#: another :data:`fsd.analysis.steady.STEADY_RULE` does not offer them (the
#: run is reduced again from its trajectory, or runs again)
STEADY_TABLES = ("scalars",)


class ArchiveError(ValueError):
    """A run that cannot be archived (not finished, not reduced, no configuration)."""


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _gzip_copy(src: Path, dst: Path) -> None:
    """gzip ``src`` to ``dst`` with no name or time in the header (the same bytes each time)."""
    tmp = dst.with_name(dst.name + ".tmp")
    with open(src, "rb") as fin, open(tmp, "wb") as raw:
        with gzip.GzipFile(filename="", mode="wb", fileobj=raw, mtime=0, compresslevel=9) as fout:
            shutil.copyfileobj(fin, fout)
    tmp.replace(dst)


def _job_seconds(results: Path, name: str, column: str) -> float | None:
    """A column of the simulate job's Snakemake benchmark file (``s``: wall seconds,
    ``cpu_time``: CPU seconds), if recorded."""
    tsv = results / "benchmarks" / "simulate" / f"{name}.tsv"
    try:
        head, row = tsv.read_text().splitlines()[:2]
        return float(dict(zip(head.split("\t"), row.split("\t")))[column])
    except (OSError, ValueError, KeyError):
        return None


def _trajectory_record(path: Path) -> dict:
    import netCDF4

    with netCDF4.Dataset(path) as ds:
        attrs = {k: ds.getncattr(k) for k in ds.ncattrs()}
        frames = len(ds.dimensions["frame"])
        samples = len(ds.dimensions["sample"])
        t_last = float(ds["sample_time"][-1]) if samples else 0.0
    return {
        "sha256": _sha256(path),
        "bytes": path.stat().st_size,
        "status": str(attrs.get("status", "")),
        "status_reason": str(attrs.get("status_reason", "")),
        "fsd_version": str(attrs.get("fsd_version", "")),
        "git_revision": str(attrs.get("git_revision", "")),
        "frames": frames,
        "samples": samples,
        "t_last_sample": t_last,
    }


def archive_run(results, name: str, dest, *, replace: bool = False) -> Path:
    """Archive run ``name`` (``<scene>/<point>``) of a workflow's ``results`` directory.

    The run must be finished (its trajectory complete or failed, no ``.parts``
    directory left) and reduced (``scalars.csv`` or ``d0.csv``); every table of
    :data:`RUN_TABLES` it has is kept.  An earlier archive of the same
    configuration is updated; one of another configuration under the same name
    is kept (ArchiveError) unless ``replace``.  Returns the run's archive directory.
    """
    results, dest = Path(results), Path(dest)
    traj = results / "runs" / f"{name}.nc"
    config = results / "configs" / f"{name}.yaml"
    tables = results / "tables" / "runs" / name
    if traj.with_name(traj.name + ".parts").exists():
        raise ArchiveError(f"{name}: still running or interrupted ({traj}.parts exists)")
    if not traj.exists():
        raise ArchiveError(f"{name}: no trajectory {traj}")
    if not config.exists():
        raise ArchiveError(f"{name}: no run configuration {config}")
    present = [t for t in RUN_TABLES if (tables / f"{t}.csv").exists()]
    if not {"scalars", "d0"} & set(present):
        raise ArchiveError(f"{name}: not reduced (no scalars.csv or d0.csv in {tables})")
    record = _trajectory_record(traj)
    if record["status"] not in ("complete", "failed"):
        raise ArchiveError(f"{name}: trajectory status {record['status']!r}")
    if traj.stat().st_mtime > min((tables / f"{t}.csv").stat().st_mtime for t in present):
        raise ArchiveError(f"{name}: the tables are older than the trajectory; reduce it again")
    out = dest / name
    old = out / "config.yaml"
    if old.exists() and old.read_text() != config.read_text() and not replace:
        raise ArchiveError(
            f"{name}: the archive holds this run with another configuration ({old}); "
            "pass --replace to overwrite it"
        )
    out.mkdir(parents=True, exist_ok=True)
    for old in out.glob("*.csv.gz"):
        old.unlink()
    shutil.copyfile(config, out / "config.yaml")
    for t in present:
        _gzip_copy(tables / f"{t}.csv", out / f"{t}.csv.gz")
    prov = {
        "run": name,
        "archived": _dt.date.today().isoformat(),
        "trajectory": record,
        "wall_seconds": _job_seconds(results, name, "s"),
        "cpu_seconds": _job_seconds(results, name, "cpu_time"),
        "tables": present,
        "steady_rule": STEADY_RULE,
    }
    (out / "provenance.json").write_text(json.dumps(prov, indent=1, sort_keys=True) + "\n")
    return out


def finished_runs(results, scene: str | None = None) -> list[str]:
    """Names of the runs of ``results`` that :func:`archive_run` accepts the layout of:
    a trajectory without a ``.parts`` directory, and a reduced table."""
    results = Path(results)
    names = []
    for traj in sorted((results / "runs").glob("*/*.nc")):
        name = f"{traj.parent.name}/{traj.stem}"
        if scene is not None and traj.parent.name != scene:
            continue
        tables = results / "tables" / "runs" / name
        if traj.with_name(traj.name + ".parts").exists():
            continue
        if (tables / "scalars.csv").exists() or (tables / "d0.csv").exists():
            names.append(name)
    return names


def archived_tables(archive, name: str, config_text: str) -> list[str]:
    """The tables the archive holds for run ``name`` when its configuration is
    ``config_text``; empty when the run is not archived or was run with another
    configuration (then it must run again).  Without :data:`STEADY_TABLES` when
    the entry was archived under another steady-state rule (entries without
    the record are of rule 1)."""
    d = Path(archive) / name
    try:
        if (d / "config.yaml").read_text() != config_text:
            return []
    except OSError:
        return []
    tables = [t for t in RUN_TABLES if (d / f"{t}.csv.gz").exists()]
    try:
        rule = json.loads((d / "provenance.json").read_text()).get("steady_rule", 1)
    except (OSError, ValueError):
        rule = 1
    if rule != STEADY_RULE:
        tables = [t for t in tables if t not in STEADY_TABLES]
    return tables


def archived_runs(runs: dict, archive) -> dict[str, list[str]]:
    """``{name: tables}`` of the runs of ``runs`` (``expand_runs``: name -> (Run, run
    configuration)) that the archive holds as configured now (:func:`archived_tables`)."""
    from ..workflow_config import run_config_text

    archive = Path(archive)
    if not archive.is_dir():
        return {}
    out = {}
    for name, (_, rc) in runs.items():
        if (archive / name).is_dir() and (
            tables := archived_tables(archive, name, run_config_text(rc))
        ):
            out[name] = tables
    return out


def archived_cpu_seconds(archive, names) -> dict[str, float]:
    """The simulate jobs' CPU seconds of archived runs (their provenance), where recorded."""
    out = {}
    for name in names:
        try:
            cpu = json.loads((Path(archive) / name / "provenance.json").read_text())["cpu_seconds"]
        except (OSError, KeyError, ValueError):
            continue
        if cpu is not None:
            out[name] = float(cpu)
    return out


def restore_table(archived, out) -> Path:
    """Write an archived table (``.csv.gz``) as the workflow's ``.csv``."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.name + ".tmp")
    with gzip.open(archived, "rb") as fin, open(tmp, "wb") as fout:
        shutil.copyfileobj(fin, fout)
    tmp.replace(out)
    return out


def restore_tables(archived, outputs) -> list[Path]:
    """Restore archived tables to the outputs of the same table name
    (``<dir>/scalars.csv.gz`` -> ``.../scalars.csv``); every output must have one."""
    by_name = {Path(p).name.removesuffix(".csv.gz"): p for p in archived}
    done = []
    for out in outputs:
        stem = Path(out).name.removesuffix(".csv")
        if stem not in by_name:
            raise ArchiveError(f"the archive has no table {stem!r} for {out}")
        done.append(restore_table(by_name[stem], out))
    return done


def archive_summary(archive) -> list[dict]:
    """One row per archived run: name, status, wall seconds, tables (for ``fsd archive --list``)."""
    rows = []
    for prov in sorted(Path(archive).glob("*/*/provenance.json")):
        p = json.loads(prov.read_text())
        rows.append(
            {
                "run": p["run"],
                "status": p["trajectory"]["status"],
                "wall_seconds": p["wall_seconds"],
                "cpu_seconds": p.get("cpu_seconds"),
                "git_revision": p["trajectory"]["git_revision"],
                "tables": ",".join(p["tables"]),
            }
        )
    return rows
