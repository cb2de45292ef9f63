"""The paper's strength of incoherence S of `afsim analyze` against an independent numpy
computation from the stored A(x, t) (read with h5py), on the Fig. 9 sweep's parameters
(examples/fig9_sweep.ini, beta = 2, alpha = 0.1, Pe = 14) shortened to T = 200, window
[100, 200]: R = 0.25, a periodic standing-wave lattice whose local time mean varies along x by
far more than delta = 0.05 (S ~ 0.7), and R = 1, the same kind of lattice with a modulation
below delta (S = 0). docs/analysis.md, "S at R = 0.25", has the full-length numbers."""
import json
import os
import subprocess

import h5py
import numpy as np
import pytest

DELTA = 0.05


def densest_band_S(mu, delta):
    """S = 1 - (sites within delta of the centre of the band [lo, lo + 2 delta] holding the
    most local means) / N, by brute force over every local mean as the band's lower edge
    (ties: the lowest band), centre = (min + max of the band's members) / 2."""
    best_n, best_lo = -1, None
    for lo in np.sort(mu):
        n = np.count_nonzero((mu >= lo) & (mu <= lo + 2 * delta))
        if n > best_n:
            best_n, best_lo = n, lo
    members = mu[(mu >= best_lo) & (mu <= best_lo + 2 * delta)]
    centre = 0.5 * (members.min() + members.max())
    return 1 - np.count_nonzero(np.abs(mu - centre) <= delta) / mu.size, centre


@pytest.fixture(scope="module", params=[0.25, 1.0], ids=["R0.25", "R1"])
def case(request, tmp_path_factory):
    from conftest import BIN, SRC
    R = request.param
    path = tmp_path_factory.mktemp("incoherence") / "r.h5"
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    subprocess.run([BIN, "run", os.path.join(SRC, "examples/fig9_sweep.ini"), "--set", f"model.R={R}",
                    "--set", "model.Pe=14", "--set", "time.T=200", "-o", str(path), "--quiet"],
                   check=True, capture_output=True, env=env)
    p = subprocess.run([BIN, "analyze", str(path), "--incoherence", "--json"], check=True, capture_output=True,
                       text=True, env=env)
    with h5py.File(path, "r") as f:
        t, A = f["t"][:], f["A"][:]
    return R, t, A, json.loads(p.stdout)


def test_S_is_the_independent_computation(case):
    R, t, A, js = case
    w = t >= t[0] + (t[-1] - t[0]) / 2  # afsim's default window: the second half
    assert js["window"]["samples"] == np.count_nonzero(w)
    mu = A[w].mean(axis=0)
    S, centre = densest_band_S(mu, DELTA)
    inc = js["incoherence"]
    assert inc["delta"] == DELTA
    assert inc["S_paper"] == S
    assert inc["A_c"] == pytest.approx(centre, abs=1e-12)
    assert inc["coherent_sites"] == round((1 - S) * mu.size)


def test_why_S_is_not_zero_at_R025(case):
    """The cause: a standing wave's local time mean carries its second harmonic (mode 2n for a
    lattice of mode n), of size growing with the pattern's nonlinearity: at R = 0.25 it spans
    several delta (S > 0 although the pattern is exactly periodic), at R = 1 less than delta
    (whose mu over this short window still carries a slow n = 2 part of the transient)."""
    R, t, A, js = case
    K = A[t >= t[0] + (t[-1] - t[0]) / 2]
    mu = K.mean(axis=0)
    n_fluct = np.argmax((np.abs(np.fft.rfft(K - mu, axis=1)) ** 2).mean(axis=0)[1:]) + 1
    n_mu = np.argmax(np.abs(np.fft.rfft(mu - mu.mean()))[1:]) + 1
    half_range = (mu.max() - mu.min()) / 2
    S = js["incoherence"]["S_paper"]
    if R == 0.25:
        assert n_fluct == 17 and n_mu == 34 and half_range > 4 * DELTA and 0.6 < S < 0.8
        # a delta above the modulation gives S = 0: nothing in S but this modulation
        assert densest_band_S(mu, half_range * 1.001)[0] == 0
    else:
        assert n_fluct == 25 and half_range < DELTA and S == 0
