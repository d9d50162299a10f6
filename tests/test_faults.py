"""The fault matrix of a long study (README, "Reliability"): each fault, and what
happens to the data.

SIGTERM mid-run, the wall-clock budget, a truncated checkpoint, a truncated
segment and a file-size limit must each lose nothing that was checkpointed
and, after ``--resume``, give bitwise the trajectory of an uninterrupted run.
A physical failure (overlap) writes the trajectory up to it, marked
``status = "failed"``, and the tables carry that status.
"""

import logging
import os
import resource
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import yaml
from test_run import BASE, arrays, interrupt_at

import fsd.runs.driver as driver
from fsd.__main__ import main
from fsd.runs.driver import EXIT_STOPPED, CheckpointError, RunStopped, parse_duration, run

#: a run of a few seconds: 3000 steps, a checkpoint every 150
LONG = {
    **BASE,
    "t_end": 3.0,
    "output": {"frame_every": 100, "series_every": 5, "checkpoint_every": 150},
}
CLI = [sys.executable, "-m", "fsd", "run", "--no-progress"]


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The uninterrupted run of LONG and its configuration file."""
    d = tmp_path_factory.mktemp("reference")
    conf = d / "long.yaml"
    conf.write_text(yaml.safe_dump(LONG))
    return conf, arrays(run(LONG, d / "ref.nc"))[0]


def same(ref, path):
    got, attrs = arrays(path)
    assert attrs["status"] == "complete"
    for k in ref:
        assert np.array_equal(ref[k], got[k]), k


def wait_for_segments(parts, n, proc, timeout=120):
    deadline = time.time() + timeout
    while time.time() < deadline and len(list(parts.glob("segment_*.npz"))) < n:
        assert proc.poll() is None, "the run ended before it could be interrupted"
        time.sleep(0.01)


# -- requested stops -----------------------------------------------------------------


def test_sigterm_stops_with_a_checkpoint_and_resumes_bitwise(tmp_path, reference):
    conf, ref = reference
    out = tmp_path / "t.nc"
    proc = subprocess.Popen(CLI + [str(conf), "--out", str(out)], stderr=subprocess.PIPE, text=True)
    wait_for_segments(tmp_path / "t.nc.parts", 3, proc)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == EXIT_STOPPED, err
    assert "SIGTERM" in err and "--resume" in err
    assert not out.exists()
    # the stop wrote its own checkpoint at the end of the step it interrupted
    with np.load(tmp_path / "t.nc.parts" / "checkpoint.npz") as z:
        assert f"at step {int(z['step'])} " in err
    res = subprocess.run(CLI + [str(conf), "--out", str(out), "--resume"], timeout=300)
    assert res.returncode == 0
    same(ref, out)


def test_signal_in_process_adaptive_resume_is_bitwise(tmp_path, monkeypatch):
    # the adaptive controller stops off its output grid; the resume must still match
    cfg = {
        **BASE,
        "integrator": "adaptive",
        "adaptive": {"tolerance": 1e-3},
        "output": {"frame_every": 20, "series_every": 10, "checkpoint_every": 1000},
    }
    ref, _ = arrays(run(cfg, tmp_path / "ref.nc"))
    real = driver.Simulation.advance

    def signalled(self, state, ev):
        if state.step == 37:
            os.kill(os.getpid(), signal.SIGINT)  # arrives mid-step: the step is finished
        return real(self, state, ev)

    monkeypatch.setattr(driver.Simulation, "advance", signalled)
    before = signal.getsignal(signal.SIGINT)
    with pytest.raises(RunStopped, match="SIGINT") as exc:
        run(cfg, tmp_path / "s.nc")
    assert exc.value.step == 38  # the step in progress, then the checkpoint
    monkeypatch.setattr(driver.Simulation, "advance", real)
    assert signal.getsignal(signal.SIGINT) is before  # the handler is restored
    same(ref, run(cfg, tmp_path / "s.nc", resume=True))


def test_second_signal_stops_at_once_keeping_the_last_checkpoint(tmp_path, monkeypatch):
    ref, _ = arrays(run(BASE, tmp_path / "ref.nc"))
    real = driver.Simulation.advance

    def signalled_twice(self, state, ev):
        if state.step == 137:
            os.kill(os.getpid(), signal.SIGTERM)
            os.kill(os.getpid(), signal.SIGTERM)  # the second one interrupts this step
        return real(self, state, ev)

    monkeypatch.setattr(driver.Simulation, "advance", signalled_twice)
    with pytest.raises(KeyboardInterrupt):
        run(BASE, tmp_path / "s.nc")
    monkeypatch.setattr(driver.Simulation, "advance", real)
    with np.load(tmp_path / "s.nc.parts" / "checkpoint.npz") as z:
        assert int(z["step"]) == 120  # the last periodic checkpoint, not one at step 137
    same(ref, run(BASE, tmp_path / "s.nc", resume=True))


def test_max_wall_stops_before_the_budget_and_resumes_bitwise(tmp_path):
    # three times LONG (about 6 s on 2026-12-20, where LONG alone took 1.9 s)
    longer = {**LONG, "t_end": 3.0 * LONG["t_end"]}
    conf = tmp_path / "longer.yaml"
    conf.write_text(yaml.safe_dump(longer))
    t0 = time.monotonic()
    ref = arrays(run(longer, tmp_path / "ref.nc"))[0]
    # the budget from this machine's own time for the whole run (a fixed 2 s was
    # outlasted by a run of 1.9 s on one machine and undercut on another, once
    # the code was faster): well inside it, so the run must stop
    budget = round(max(0.5, 0.4 * (time.monotonic() - t0)), 2)
    out = tmp_path / "w.nc"
    t0 = time.monotonic()
    status = main(
        ["run", str(conf), "--out", str(out), "--no-progress", "--max-wall", f"{budget}s"]
    )
    elapsed = time.monotonic() - t0
    assert status == EXIT_STOPPED
    # stopped, with its checkpoint written, about inside the budget: this clock starts
    # before the run's own (configuration, imports), and a step on a loaded machine can
    # outlast the margin kept from the earlier ones (2.002 s seen at 2 s), hence 1 s slack
    assert elapsed < budget + 1.0
    assert not out.exists() and (tmp_path / "w.nc.parts" / "checkpoint.npz").exists()
    assert main(["run", str(conf), "--out", str(out), "--no-progress", "--resume"]) == 0
    same(ref, out)


def test_durations():
    assert parse_duration("90m") == 5400
    assert parse_duration("2h") == 7200
    assert parse_duration("1h30m") == 5400
    assert parse_duration("3600") == 3600 and parse_duration("45s") == 45
    assert parse_duration(12.5) == 12.5
    for bad in ("soon", "", "-5", "0"):
        with pytest.raises(driver.ConfigError, match="max_wall"):
            parse_duration(bad)


# -- damaged state ---------------------------------------------------------------------


def interrupted(monkeypatch, tmp_path, step=1000):
    out = tmp_path / "d.nc"
    interrupt_at(monkeypatch, LONG, out, step)
    return out, tmp_path / "d.nc.parts"


def truncate(path):
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])


def test_truncated_checkpoint_falls_back_to_the_previous_one(
    tmp_path, monkeypatch, reference, caplog
):
    out, parts = interrupted(monkeypatch, tmp_path)
    assert (parts / "checkpoint.prev.npz").exists()  # the one before the newest is kept
    truncate(parts / "checkpoint.npz")
    with caplog.at_level(logging.WARNING, logger="fsd.runs.driver"):
        run(LONG, out, resume=True)
    text = caplog.text
    assert f"cannot read checkpoint {parts / 'checkpoint.npz'}" in text
    assert f"resuming from {parts / 'checkpoint.prev.npz'}" in text
    same(reference[1], out)


def test_no_readable_checkpoint_says_what_to_delete(tmp_path, monkeypatch, capsys):
    out, parts = interrupted(monkeypatch, tmp_path)
    truncate(parts / "checkpoint.npz")
    truncate(parts / "checkpoint.prev.npz")
    with pytest.raises(CheckpointError) as exc:
        run(LONG, out, resume=True)
    msg = str(exc.value)
    assert "\n" not in msg
    assert str(parts / "checkpoint.npz") in msg and str(parts / "checkpoint.prev.npz") in msg
    assert f"delete {parts}" in msg
    # the command line: the same one line and exit status 4
    conf = tmp_path / "d.yaml"
    conf.write_text(yaml.safe_dump(LONG))
    assert main(["run", str(conf), "--out", str(out), "--resume"]) == 4
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("fsd: cannot read checkpoint") and f"delete {parts}" in err[-1]


def test_truncated_last_segment_falls_back_and_resumes_bitwise(
    tmp_path, monkeypatch, reference, caplog
):
    out, parts = interrupted(monkeypatch, tmp_path)
    last = sorted(parts.glob("segment_*.npz"))[-1]
    truncate(last)
    with caplog.at_level(logging.WARNING, logger="fsd.runs.driver"):
        run(LONG, out, resume=True)
    assert f"cannot read segment {last}" in caplog.text
    same(reference[1], out)


def test_truncated_early_segment_says_what_to_delete(tmp_path, monkeypatch):
    out, parts = interrupted(monkeypatch, tmp_path)
    first = parts / "segment_000000.npz"
    truncate(first)
    with pytest.raises(CheckpointError) as exc:
        run(LONG, out, resume=True)
    msg = str(exc.value)
    assert "\n" not in msg and f"cannot read segment {first}" in msg and f"delete {parts}" in msg


# -- a file-size limit (ulimit -f) -------------------------------------------------------


def _limit(nbytes):
    def set_limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (nbytes, nbytes))

    return set_limit


@pytest.mark.parametrize(
    "limit, fails_at",
    [
        (11_000, "segment_000000.npz"),  # above a checkpoint (9 kB), below a segment (14-18 kB)
        (100_000, "d.nc"),  # above every segment, below the trajectory (380 kB)
    ],
)
def test_file_size_limit_loses_nothing_checkpointed(tmp_path, reference, limit, fails_at):
    conf, ref = reference
    out = tmp_path / "d.nc"
    res = subprocess.run(
        CLI + [str(conf), "--out", str(out)],
        preexec_fn=_limit(limit),
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert res.returncode == 4, res.stderr[-2000:]
    last = res.stderr.strip().splitlines()[-1]
    assert last.startswith("fsd: cannot write") and fails_at in last and "--resume" in last
    assert not out.exists()
    parts = tmp_path / "d.nc.parts"
    assert not list(parts.glob(".*.tmp")) and not (tmp_path / "d.nc.tmp").exists()
    # without the limit the run continues from what was kept and matches the reference
    res = subprocess.run(CLI + [str(conf), "--out", str(out), "--resume"], timeout=300)
    assert res.returncode == 0
    same(ref, out)
