"""afsim.analyze's dict against the measure table (include/afsim/measures.h) and `afsim analyze
--json`: the same names in the same order at every level, not only a subset of them, for
--all and for every measure of the table alone, so the module and the command cannot drift
apart (both are the table's report through a report sink; "arrays" is the module's own)."""
import json
import os

import pytest

import afsim


def tree(v):
    """The names of a JSON value or dict, nested, in order (anything else is a leaf)."""
    return [(k, tree(x)) for k, x in v.items()] if isinstance(v, dict) else None


@pytest.fixture(scope="module")
def runfile(tmp_path_factory):
    path = tmp_path_factory.mktemp("measures") / "r.h5"
    afsim.run(afsim.Config(os.path.join(os.environ.get("AFSIM_SRC", "."), "examples/fig1b_pulsatory.ini"),
                           T=40, N=128, L=60, every=0.5), output=path)
    return path


def analyze_json(cli, path, *options):
    p = cli("analyze", path, *options, "--json", check=False)
    return json.loads(p.stdout) if p.returncode == 0 else None


def test_table_is_the_modules(runfile):
    table = afsim.measures()
    names = [name for name, _ in table]
    # the paper's measures in the order `afsim analyze` reports them, then those added later
    assert names[:6] == ["psd", "svd", "incoherence", "peaks", "classify", "lyapunov"]
    assert len(set(names)) == len(names) and all(help for _, help in table)
    with pytest.raises(afsim.ConfigError, match="known: " + ", ".join(names) + ", all"):
        afsim.analyze(runfile, ["nosuch"])


def test_all_is_the_commands(cli, runfile):
    js = analyze_json(cli, runfile, "--all")
    py = afsim.analyze(runfile)
    assert list(py)[-2:] == ["arrays", "resolution"]
    del py["arrays"]
    assert tree(py) == tree(js)
    assert tree(afsim.analyze(runfile, ["all"])) == tree(afsim.analyze(runfile))


@pytest.mark.parametrize("name", [name for name, _ in afsim.measures()])
def test_each_measure_is_the_commands(cli, runfile, name):
    py = afsim.analyze(runfile, [name])
    arrays = py.pop("arrays")
    assert {"t", "x", "series_A", "series_I"} <= set(arrays)
    base = {"file", "window", "site_x", "lyapunov", "resolution"}  # lyapunov: always (the run's or given)
    assert base <= set(py)
    if name != "lyapunov":
        assert set(py) - base, f"{name} reports nothing"
    js = analyze_json(cli, runfile, "--" + name)
    if js is None:  # a measure the command has no option --NAME for
        assert name not in ("psd", "svd", "incoherence", "peaks", "classify")
        return
    assert tree(py) == tree(js)
