"""Cost estimates (fsd.cost) against the measured table and against a measured tiny config."""

import os
import resource
import subprocess
import sys
import time

import numpy as np
import pytest
import yaml
from workflow_helpers import REPO

from fsd.cost import config_cost, cost_per_time, load_cost_table, run_cost
from fsd.workflow_config import expand_runs, load_workflow_config, run_config_text


def test_estimate_reproduces_the_table_and_interpolates_in_log_n():
    table = load_cost_table()
    grid = table[(table["kind"] == "shaker") & np.isclose(table["shear_rate"], 0.1)]
    for _, r in grid.iterrows():
        assert cost_per_time(int(r["N"]), r["phi"], table=table) == pytest.approx(
            r["cpu_s_per_time"], rel=1e-9
        )
    a = grid[(grid["N"] == 128) & (grid["phi"] == 0.1)]["cpu_s_per_time"].iloc[0]
    b = grid[(grid["N"] == 256) & (grid["phi"] == 0.1)]["cpu_s_per_time"].iloc[0]
    # geometric mean half-way in log N
    assert cost_per_time(181, 0.1, table=table) == pytest.approx(np.sqrt(a * b), rel=0.01)
    # twice the particles beyond the table: the power law of the last two N
    ns = sorted(grid["N"].unique())
    last = grid[grid["phi"] == 0.1].set_index("N")["cpu_s_per_time"]
    slope = np.log(last[ns[-1]] / last[ns[-2]]) / np.log(ns[-1] / ns[-2])
    assert cost_per_time(2 * ns[-1], 0.1, table=table) == pytest.approx(
        last[ns[-1]] * 2**slope, rel=1e-6
    )


def test_cost_of_a_tiny_config_matches_its_measured_time(tmp_path):
    """Two N = 16 jobs run as the simulate rule runs them (a fresh `python -m fsd run`
    each, one thread).  The estimate is compared with their CPU time, which is their
    wall time on an idle machine; on a loaded one the wall time is longer by the load
    and is only printed."""
    cfg = yaml.safe_load((REPO / "config" / "ci.yaml").read_text())
    sh = cfg["scenes"]["shakers"]
    sh.update(phi=[0.1], cases=[{"B2": 0.2}], shear_rate=[0, 1], rest_seeds=[1], t_end=4.0)
    cfg["scenes"] = {"shakers": sh}
    cfg["figures"] = ["fig_pxpy"]
    wcfg = load_workflow_config(cfg)
    runs = expand_runs(wcfg)
    assert len(runs) == 2
    est = sum(run_cost(r, rc).cpu_s for r, rc in runs.values())
    assert config_cost(wcfg)["cpu_h"].sum() * 3600 == pytest.approx(est)
    env = os.environ | {"NUMBA_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    for k, (_r, rc) in enumerate(runs.values()):
        path = tmp_path / f"run{k}.yaml"
        path.write_text(run_config_text(rc))
        cmd = [sys.executable, "-m", "fsd", "run", str(path), "--out", str(tmp_path / f"{k}.nc")]
        subprocess.run(
            cmd + ["--threads", "1", "--no-progress"], check=True, env=env, capture_output=True
        )
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = r1.ru_utime + r1.ru_stime - r0.ru_utime - r0.ru_stime
    print(f"estimate {est:.1f} s, measured CPU {cpu:.1f} s, wall {wall:.1f} s")
    assert 1 / 1.5 <= est / cpu <= 1.5, (est, cpu, wall)
