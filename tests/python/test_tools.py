"""afsim.lsa, boundary, phase, analyze, galerkin and sweep against the afsim command's
--json output and files: the same names and the same numbers to the bit."""
import json
import math
import os

import numpy as np
import pytest

import afsim

FIG1A, FIG1B, FIG11 = "examples/fig1a.ini", "examples/fig1b_pulsatory.ini", "examples/fig14.ini"  # Fig. 14: two-mode Galerkin
SKIP = {"wall_s", "runs_per_s", "run_wall_s_mean", "run_cpu_s_mean", "run_cpu_s_total", "file", "output", "journal"}


def same(py, js, where="", skip=SKIP):
    """Every name of the JSON value js is in py with the same value (null: NaN, inf or None)."""
    if isinstance(js, dict):
        assert isinstance(py, dict), where
        for k, v in js.items():
            if k in skip:
                continue
            assert k in py, f"{where}.{k} missing"
            same(py[k], v, f"{where}.{k}", skip)
    elif isinstance(js, list):
        a = py.tolist() if isinstance(py, np.ndarray) else list(py)
        assert len(a) == len(js), where
        for i, (u, v) in enumerate(zip(a, js)):
            same(u, v, f"{where}[{i}]", skip)
    elif js is None:
        assert py is None or (isinstance(py, float) and not math.isfinite(py)), f"{where}: {py!r}"
    elif isinstance(js, float):
        assert float(py) == js, f"{where}: {py!r} != {js!r}"
    else:
        assert py == js, f"{where}: {py!r} != {js!r}"


def cli_json(cli, *args):
    return json.loads(cli(*args, "--json").stdout)


def test_lsa(cli, src):
    ini = os.path.join(src, FIG1B)
    js = cli_json(cli, "lsa", ini)
    py = afsim.lsa(afsim.Config(ini))
    assert py["class"] == "oscillatory"
    modes = js.pop("modes")
    same(py, js)
    assert np.array_equal(py["modes"]["k"], [m["k"] for m in modes])
    assert np.array_equal(py["modes"]["re"], [m["re"] for m in modes])
    assert np.array_equal(py["modes"]["im"], [m["im"] for m in modes])
    js = cli_json(cli, "lsa", ini, "--kmax", "6", "--class-rule", "any-oscillatory")
    js.pop("modes")
    same(afsim.lsa(afsim.Config(ini), kmax=6, rule="any-oscillatory"), js)
    with pytest.raises(afsim.ConfigError, match="class"):
        afsim.lsa(afsim.Config(ini), rule="nosuch")


def test_boundary(cli, src):
    ini = os.path.join(src, FIG1A)
    js = cli_json(cli, "boundary", ini, "--vary", "Pe", "--kmax", "6")
    same(afsim.boundary(afsim.Config(ini), "Pe", kmax=6), js)
    js = cli_json(cli, "boundary", ini, "--vary", "Pe", "--from", "0", "--to", "400", "--scan", "400", "--along",
                  "R:0:4:9", "--kmax", "6")
    py = afsim.boundary(afsim.Config(ini), "Pe", range=(0, 400), scan=400, along="R:0:4:9", kmax=6)
    same(py, js)
    assert len(py["records"]) == 9 and py["fits"]["stable_to_unstable"]["points"] == 9


def test_phase(cli, src, tmp_path):
    ini = os.path.join(src, FIG1A)
    args = ("--x", "R:0:4:21", "--y", "Pe:0:160:41", "--kmax", "6")
    js = cli_json(cli, "phase", ini, *args, "-o", tmp_path / "cli.h5")
    py = afsim.phase(afsim.Config(ini), x="R:0:4:21", y="Pe:0:160:41", kmax=6, output=tmp_path / "py.h5")
    same(py, js)
    ref = afsim.open(tmp_path / "cli.h5")
    for name in ("class", "growth", "frequency", "mixed"):
        assert py[name].tobytes() == ref[name].tobytes(), name
    assert py["boundary"]["col_stable_unstable"].tobytes() == ref["boundary/col_stable_unstable"].tobytes()
    assert py["class"].shape == (41, 21) and set(np.unique(py["class"])) <= {0, 1, 2}


def test_analyze(cli, src, tmp_path):
    cfg = afsim.Config(os.path.join(src, FIG1B), T=80, N=256, L=60)
    disk = afsim.run(cfg, output=tmp_path / "r.h5")
    js = cli_json(cli, "analyze", tmp_path / "r.h5", "--all")
    same(afsim.analyze(disk), js)
    same(afsim.analyze(str(tmp_path / "r.h5")), js)
    mem = afsim.run(cfg)                    # kept in memory: written to a temporary file first
    py = afsim.analyze(mem)
    # an in-memory run keeps its resolution summary in attrs, not the record (t, N) of a file,
    # so its temporary file has no /resolution: that part is compared for file runs only
    same(py, js, skip=SKIP | {"resolution"})
    assert "resolution" not in py and js["resolution"]["refine"] == "auto"
    assert py["class"] == js["class"] and py["arrays"]["psd"].shape == py["arrays"]["freq"].shape
    js = cli_json(cli, "analyze", tmp_path / "r.h5", "--psd", "--tmin", "50", "--site", "10", "--segment", "32")
    same(afsim.analyze(disk, ["psd"], tmin=50, site=10, segment=32), js)
    with pytest.raises(afsim.ConfigError):
        afsim.analyze(disk, ["nosuch"])
    with pytest.raises(afsim.ConfigError):
        afsim.analyze(disk, site=1e6)


def test_galerkin(cli, src):
    ini = os.path.join(src, FIG11)
    js = cli_json(cli, "galerkin", ini, "--modes", "2", "--set", "T=40")
    py = afsim.galerkin(afsim.Config(ini, T=40), 2)
    same(py, js)
    js = cli_json(cli, "galerkin", ini, "--modes", "2", "--variant", "paper", "--set", "T=30", "--set", "Pe=20")
    same(afsim.galerkin(afsim.Config(ini, T=30, Pe=20), 2, variant="paper"), js)
    with pytest.raises(afsim.ConfigError, match="modes"):
        afsim.galerkin(afsim.Config(ini), 0)


def test_sweep(cli, tmp_path):
    args = ["--vary", "Pe=10,20", "--set", "T=4", "--set", "N=64", "--set", "L=30"]
    cli("sweep", *args, "-o", tmp_path / "cli.h5", "--quiet")
    progress = []
    res = afsim.sweep(afsim.Config(T=4, N=64, L=30), ["Pe=10,20"], jobs=1,
                      progress=lambda done, total: progress.append((done, total)))
    ref = afsim.open(tmp_path / "cli.h5")
    cols = ref["runs/columns"]
    assert res["runs/columns"] == cols
    keep = [i for i, c in enumerate(cols) if c not in ("wall_s", "cpu_s")]
    assert res["runs/table"][:, keep].tobytes() == ref["runs/table"][:, keep].tobytes()
    assert res["summary"]["runs_total"] == 2 and res["summary"]["runs_failed"] == 0
    # the lowest I over the runs: the table's I_min column, as the command's --json gives it
    imin = res["runs/table"][:, cols.index("I_min")]
    assert res["summary"]["I_min"] == imin.min()
    assert res["summary"]["runs_negative_I"] == int((imin < -1e-6).sum())
    assert progress and progress[-1] == (2.0, 2.0)
    with pytest.raises(afsim.ConfigError):
        afsim.sweep(afsim.Config(), ["nosuchkey=1,2"])


def test_sweep_interrupted_then_continued(tmp_path):
    out = tmp_path / "sw.h5"
    cfg = afsim.Config(T=4, N=64, L=30)

    def stop(done, total):
        if done >= 1:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        afsim.sweep(cfg, ["Pe=10,12,14,16"], jobs=1, output=out, progress=stop)
    assert not out.exists() and (tmp_path / "sw.h5.journal").exists()
    res = afsim.sweep(cfg, ["Pe=10,12,14,16"], jobs=1, output=out)
    s = res["summary"]
    assert s["runs_in_journal"] >= 1 and s["runs_in_journal"] + s["runs_executed"] == 4
    assert res.path == str(out) and res["runs/table"].shape[0] == 4


def test_galerkin_ctrl_c(tmp_path, src):
    import signal
    import threading
    import time
    out = tmp_path / "g.h5"
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        afsim.galerkin(afsim.Config(os.path.join(src, FIG11), T=1e6, every=1, Pe=20), 2, output=out)
    timer.cancel()
    assert time.monotonic() - t0 < 10
    assert afsim.open(out).attrs["status"] == "interrupted"
    # Python's own handler is back: a later SIGINT is Python's KeyboardInterrupt again
    with pytest.raises(KeyboardInterrupt):
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(1)
