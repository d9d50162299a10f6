"""GSD export (fsd.runs.export): read back with gsd.hoomd, g(r) cross-checked by freud."""

import json
import math
import subprocess
import sys
import tracemalloc

import gsd.hoomd
import numpy as np
import pytest

from fsd import Box
from fsd.__main__ import main
from fsd.analysis.structure import StructureAccumulator
from fsd.runs.driver import run
from fsd.runs.export import ExportError, export_gsd, read_run_parameters
from fsd.runs.trajectory import FRAME_VARS, SERIES_VARS, open_trajectory, write_trajectory

ETA = 1.0 / (6.0 * math.pi)

# a sheared free-draining run: strain 0.05 per frame, so the wrapped tilt
# runs 0, 0.05, ..., 0.45, then ±1/2 at strain 1/2 and on through -0.45 ... 0.2
SHEARED = dict(
    N=64,
    phi=0.3,
    squirmer={"B2": 0.2},
    shear_rate=2.0,
    model="none",
    dt=1e-3,
    t_end=0.6,
    output={"frame_every": 25, "series_every": 5, "checkpoint_every": 600},
    seed=11,
)


@pytest.fixture(scope="module")
def sheared(tmp_path_factory):
    d = tmp_path_factory.mktemp("export")
    nc = run(SHEARED, d / "sheared.nc", progress=False)
    out = export_gsd(nc, d / "sheared.gsd", progress=False)
    with open_trajectory(nc) as ds:
        data = {k: ds[k].values.copy() for k in (*FRAME_VARS, *SERIES_VARS)}
        attrs = dict(ds.attrs)
    return nc, out, data, attrs


def rotate_ez(q):
    """e_z rotated by unit quaternions q = (w, x, y, z): v + 2w u×v + 2u×(u×v)."""
    w, u = q[:, 0], q[:, 1:]
    ez = np.broadcast_to([0.0, 0.0, 1.0], u.shape)
    uv = np.cross(u, ez)
    return ez + 2.0 * w[:, None] * uv + 2.0 * np.cross(u, uv)


def hoomd_matrix(box):
    """HOOMD's box vectors a1 = (Lx,0,0), a2 = (xy Ly, Ly, 0), a3 = (xz Lz, yz Lz, Lz) as columns."""
    Lx, Ly, Lz, xy, xz, yz = (float(v) for v in box)
    return np.array([[Lx, xy * Ly, xz * Lz], [0.0, Ly, yz * Lz], [0.0, 0.0, Lz]])


def test_export_reads_back_frame_by_frame(sheared):
    nc, out, data, attrs = sheared
    tilt = data["tilt"]
    # the run crosses the wrap of the tilt at +-1/2
    assert np.any(np.diff(tilt) < -0.5) and np.max(np.abs(tilt)) > 0.45
    L = np.asarray(attrs["box_L"], dtype=np.float64)
    B2, gd = float(attrs["B2"]), float(attrs["shear_rate"])
    with gsd.hoomd.open(out, "r") as traj:
        assert len(traj) == len(data["time"])
        for f, fr in enumerate(traj):
            assert fr.configuration.step == data["step"][f]
            box = np.asarray(fr.configuration.box, dtype=np.float64)
            assert np.allclose(box[:3], L, rtol=1e-7, atol=0)
            assert box[3] == pytest.approx(tilt[f], abs=1e-7) and box[4] == box[5] == 0.0
            assert fr.log["fsd/tilt"][0] == tilt[f]
            assert fr.log["fsd/time"][0] == data["time"][f]
            assert fr.log["fsd/strain"][0] == data["strain"][f]
            # positions: inside HOOMD's centred cell, and x - L/2 up to a lattice vector
            x = np.asarray(fr.particles.position, dtype=np.float64)
            assert x.dtype == np.float64 and x.shape == (SHEARED["N"], 3)
            H = hoomd_matrix(box)
            s = np.linalg.solve(H, x.T).T
            assert np.all((s >= -0.5) & (s < 0.5)), f
            n = np.linalg.solve(H, (x + box[:3] / 2 - data["position"][f]).T)
            assert np.allclose(n, np.round(n), atol=1e-6), f
            # minimum-image pair distances in the GSD box equal those of fsd's box
            d = x[:, None, :] - x[None, :, :]
            sd = np.einsum("ij,pqj->pqi", np.linalg.inv(H), d)
            sd -= np.round(sd)
            r_gsd = np.linalg.norm(np.einsum("ij,pqj->pqi", H, sd), axis=-1)
            xn = data["position"][f]
            r_fsd = np.linalg.norm(Box(L, tilt[f]).minimum_image(xn[:, None] - xn[None]), axis=-1)
            near = r_fsd < 0.45 * L[0]  # where the simple rounding above is the minimum image
            assert np.allclose(r_gsd[near], r_fsd[near], atol=1e-6), f
            # orientations rotate e_z onto p
            q = np.asarray(fr.particles.orientation, dtype=np.float64)
            assert np.allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-14)
            assert np.allclose(rotate_ez(q), data["orientation"][f], atol=1e-13), f
            # per-particle log quantities
            for name in ("stresslet_hydro", "stresslet_inter", "unwrapped_position"):
                assert np.array_equal(fr.log[f"particles/{name}"], data[name][f]), (f, name)
            p = data["orientation"][f]
            sp = data["stresslet_hydro"][f] + data["stresslet_inter"][f]  # xx xy xz yy yz zz
            es = 0.6 * B2 * (p[:, :, None] * p[:, None, :] - np.eye(3) / 3)
            by_hand = (
                sp[:, 0] * es[:, 0, 0] + sp[:, 3] * es[:, 1, 1] + sp[:, 5] * es[:, 2, 2]
                + 2 * (sp[:, 1] * (es[:, 0, 1] + gd / 2) + sp[:, 2] * es[:, 0, 2])
                + 2 * sp[:, 4] * es[:, 1, 2]
            )  # fmt: skip
            diss = fr.log["particles/dissipation"]
            assert diss.shape == (SHEARED["N"],)
            assert np.allclose(diss, by_hand, rtol=1e-12, atol=1e-14), f
            # summed over the box: the run's own Phi_int + Phi_ext - eta gd^2 at that step
            k = int(np.flatnonzero(data["sample_step"] == data["step"][f])[0])
            total = data["Phi_int"][k] + data["Phi_ext"][k] - ETA * gd * gd
            assert np.sum(diss) / np.prod(L) == pytest.approx(total, rel=1e-10), f
    params = read_run_parameters(out)
    assert params["config"] == attrs["config"] and params["N"] == 64 and params["phi"] == 0.3
    assert params["conventions"] == attrs["conventions"]


def test_cli_export_and_clear_errors(sheared, tmp_path, capsys):
    nc = sheared[0]
    out = tmp_path / "cli.gsd"
    assert main(["export", str(nc), str(out), "--no-progress", "--single"]) == 0
    assert capsys.readouterr().out.strip() == str(out)
    with gsd.hoomd.open(out) as traj:
        assert traj[3].particles.position.dtype == np.float32
        assert len(traj) == len(sheared[2]["time"])
    # an existing output is kept unless --force
    assert main(["export", str(nc), str(out), "--no-progress"]) == 2
    assert "--force" in capsys.readouterr().err
    assert main(["export", str(nc), str(out), "--no-progress", "--force"]) == 0
    capsys.readouterr()
    missing = tmp_path / "nope.nc"
    assert main(["export", str(missing), str(tmp_path / "a.gsd")]) == 2
    assert f"no such trajectory file: {missing}" in capsys.readouterr().err
    junk = tmp_path / "junk.nc"
    junk.write_text("not netCDF")
    assert main(["export", str(junk), str(tmp_path / "b.gsd")]) == 2
    assert "not a readable netCDF file" in capsys.readouterr().err
    with pytest.raises(ExportError, match="must end in .gsd"):
        export_gsd(nc, tmp_path / "c.xyz")
    assert not list(tmp_path.glob("[abc].*"))


def test_export_refuses_a_netcdf_that_is_not_a_trajectory(tmp_path):
    import netCDF4

    path = tmp_path / "other.nc"
    with netCDF4.Dataset(path, "w") as ds:
        ds.createDimension("frame", None)
        ds.createVariable("time", "f8", ("frame",))[:] = [0.0]
    with pytest.raises(
        ExportError, match="not an fsd trajectory: missing 'step'.*'attribute box_L'"
    ):
        export_gsd(path, tmp_path / "o.gsd")
    assert not (tmp_path / "o.gsd").exists() and not (tmp_path / "o.gsd.tmp").exists()


def test_export_streams_frame_by_frame(tmp_path):
    """Peak memory of an export is a few frames (about 1 MB here), not the trajectory (7 MB)."""
    n, n_frames = 1000, 40
    L = 20.0
    rng = np.random.default_rng(0)

    def chunks():
        for _ in range(n_frames // 20):
            k = 20
            p = rng.normal(size=(k, n, 3))
            chunk = {v: np.zeros((0, 6) if "stress" in v else 0) for v in SERIES_VARS}
            chunk.update(
                time=np.arange(k, dtype=float),
                step=np.arange(k),
                strain=np.zeros(k),
                tilt=rng.uniform(-0.5, 0.5, k),
                position=rng.uniform(0, L, (k, n, 3)),
                unwrapped_position=rng.uniform(0, L, (k, n, 3)),
                orientation=p / np.linalg.norm(p, axis=2, keepdims=True),
                stresslet_hydro=rng.normal(size=(k, n, 6)),
                stresslet_inter=rng.normal(size=(k, n, 6)),
            )
            yield chunk

    attrs = {"box_L": [L, L, L], "B2": 0.1, "shear_rate": 1.0, "N": n}
    nc = write_trajectory(tmp_path / "long.nc", n, attrs, chunks())
    size = n * n_frames * 21 * 8
    export_gsd(nc, tmp_path / "warm.gsd", progress=False)  # imports and first-use costs
    tracemalloc.start()
    export_gsd(nc, tmp_path / "long.gsd", progress=False)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert peak < size / 4, (peak, size)
    with gsd.hoomd.open(tmp_path / "long.gsd") as traj:
        assert len(traj) == n_frames


FREUD_RDF = """
import json, sys
import freud, gsd.hoomd, numpy as np
path, frames, r_max, nbins = sys.argv[1], json.loads(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4])
rdf = freud.density.RDF(bins=nbins, r_max=r_max, normalization_mode="finite_size")
with gsd.hoomd.open(path) as traj:
    for f in frames:
        fr = traj[f]
        rdf.compute(system=(fr.configuration.box, fr.particles.position), reset=False)
print(json.dumps({"r": rdf.bin_centers.tolist(), "g": rdf.rdf.tolist()}))
"""


def test_freud_rdf_agrees_with_fsd_g_of_r(sheared):
    """freud (run in a subprocess: importing it changes pyFFTW's thread setting) on the
    exported frames of the sheared run against fsd.analysis' g(r) on the netCDF frames."""
    nc, out, data, attrs = sheared
    frames = [int(f) for f in np.flatnonzero(np.abs(data["tilt"]) >= 0.15)]
    assert len(frames) >= 12
    L = np.asarray(attrs["box_L"], dtype=np.float64)
    r_max, dr = 4.0, 0.1
    nbins = int(round(r_max / dr))
    acc = StructureAccumulator(SHEARED["N"], float(np.prod(L)), r_max=r_max, dr=dr)
    for f in frames:
        acc.add(data["position"][f], Box(L, data["tilt"][f]))
    ours = acc.rdf()
    res = subprocess.run(
        [sys.executable, "-c", FREUD_RDF, str(out), json.dumps(frames), str(r_max), str(nbins)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert res.returncode == 0, res.stderr
    theirs = json.loads(res.stdout)
    assert np.allclose(theirs["r"], ours["r"], atol=1e-6)
    g_f, g, err = np.asarray(theirs["g"]), ours["g"], ours["g_stderr"]
    assert np.sum(acc.h_r) > 1.5e4  # enough pairs for the comparison to mean something
    counted = err > 0
    # within the sampling error in every bin (freud works in single precision, so a
    # pair may land in the next bin) ...
    assert np.all(np.abs(g_f - g)[counted] <= 2.0 * err[counted])
    assert np.all(g_f[~counted] == 0.0)
    # ... and the same pair counts overall to far better than that
    h_f = g_f * acc._norm() * 4 * math.pi / 3 * np.diff(acc.edges**3)
    assert np.sum(np.abs(h_f - acc.h_r)) <= 1e-3 * np.sum(acc.h_r)
