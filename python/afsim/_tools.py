"""The commands other than run: linear stability (lsa, boundary, phase), analysis of runs,
reduced Galerkin models and sweeps. Each returns what the command's --json prints, under
the same names, with numpy arrays where the command writes arrays to its files."""
import os
import shutil
import tempfile

from . import _core


def _cfg(cfg):
    from . import _config
    return _config(cfg)


def _modes(nmax, kmax, continuous, rule):
    return dict(nmax=int(nmax or 0), kmax=float(kmax or 0.0), nk=int(continuous or 0), rule=rule)


def lsa(cfg=None, *, nmax=None, kmax=None, continuous=None, rule=None):
    """Linear stability of the homogeneous state (``afsim lsa --json``): a dict with
    "modes" (numpy arrays n, m, k, re [n, 2], im [n, 2]: both eigenvalues of every allowed
    mode), "leading" (n, m, k, re, im), "class", "rule", "class_leading",
    "class_any_oscillatory", "growing", "growing_real", "growing_complex",
    "real_growing_while_leading_complex" and "analytic" (kappa, s, pe_c_trace, pe_c_det,
    pe_c, pe_eq13, pe_onset_modes, ...). nmax / kmax / continuous / rule as --nmax, --kmax,
    --continuous, --class-rule."""
    return _core.lsa(_cfg(cfg)._c, **_modes(nmax, kmax, continuous, rule))


def boundary(cfg=None, vary="Pe", *, range=None, along=None, scan=200, tol=1e-8, nmax=None, kmax=None,
             continuous=None, rule=None):
    """Phase boundaries by root-finding (``afsim boundary --json``): vary a key over
    range = (from, to) (default (0, 200) for Pe), optionally along "KEY:start:stop:count".
    Without along: stable_to_unstable, first_unstable_class, oscillatory_to_stationary (and
    for Pe the closed forms pe_onset_modes, pe_c_continuous, pe_eq13); with along: "records"
    (numpy arrays of the along values and both boundaries, the class names) and "fits"."""
    if range is None:
        range = (None, None)
    lo, hi = range
    return _core.boundary(_cfg(cfg)._c, vary, lo, hi, along, int(scan), float(tol),
                          **_modes(nmax, kmax, continuous, rule))


def phase(cfg=None, x="R:0:4:161", y="Pe:0:160:321", *, threads=0, tol=1e-8, nmax=None, kmax=None,
          continuous=None, rule=None, output=None, png=None):
    """Phase diagram of the linear stability analysis (``afsim phase``): x and y are axes
    "KEY:start:stop:count". Returns the --json summary (x, y keys, nx, ny, modes, rule,
    counts, real_growing_while_leading_complex, wall_s) and the arrays the command writes:
    "x_values", "y_values", "class" [ny, nx] int8 (0 stable, 1 oscillatory, 2 stationary),
    "growth", "frequency", "mixed", and "boundary" (col_stable_unstable, ... as in the file).
    output (.h5) and png write the command's file and figure."""
    return _core.phase(_cfg(cfg)._c, x, y, int(threads), float(tol), output, png,
                       **_modes(nmax, kmax, continuous, rule))


def measures():
    """The table of analysis measures (include/afsim/measures.h) in the order ``afsim analyze``
    reports them: a list of (name, help). ``analyze(run, [name, ...])`` takes these names."""
    return [(name, help) for name, _, help in _core.measures()[0]]


def _measure_mask(names):
    """The bits of the measures named (None: those of ``afsim analyze --all``)."""
    table, all_bits = _core.measures()
    bits = {name: bit for name, bit, _ in table}
    if names is None:
        return all_bits
    if isinstance(names, str):
        names = [names]
    mask = 0
    for m in names:
        if m == "all":
            mask |= all_bits
        elif m in bits:
            mask |= bits[m]
        else:
            raise _core.ConfigError(f"unknown measure '{m}' (known: {', '.join(bits)}, all)")
    return mask


def analyze(run, measures=None, *, tmin=None, tmax=None, site=None, delta=0.05, bin=16, gopal_delta=-0.05,
            segment=0, prominence=0.1, max_jump=1.0, merge_radius=2.0, modes=3, lyapunov=None, output=None,
            png_prefix=None):
    """Pattern diagnostics (``afsim analyze --json``) of a Run or a run file: a dict with the
    same names as the command's JSON, reported by the library's measure table ("file",
    "window", "site_x", "psd", "svd", "incoherence", "peaks", "class", "classification",
    "lyapunov", "resolution", ...), and "arrays" (t, x, series_A, series_I, and per measure
    freq, psd, k, spatial_power, svd_raw_sigma, svd_centered_sigma, mu, coherent,
    peak_counts). measures: a list of names of the table (afsim.measures(): "psd", "svd",
    "incoherence", "peaks", "classify", "lyapunov", "moments", or "all"; default those of
    --all). The options are the command's (--tmin, --tmax, --site, --delta, --bin,
    --gopal-delta, --segment, --prominence, --max-jump, --merge-radius, --modes, --lyapunov,
    -o, --png-prefix). A run kept in memory is written to a temporary file first."""
    mask = _measure_mask(measures)
    nan = float("nan")
    opts = dict(measures=mask, tmin=nan if tmin is None else float(tmin), tmax=nan if tmax is None else float(tmax),
                site=nan if site is None else float(site), delta=float(delta), bin=int(bin),
                gopal_delta=float(gopal_delta), segment=int(segment), prominence=float(prominence),
                max_jump=float(max_jump), merge_radius=float(merge_radius), modes=int(modes),
                lyapunov=nan if lyapunov is None else float(lyapunov),
                output=None if output is None else os.fspath(output),
                png_prefix=None if png_prefix is None else os.fspath(png_prefix))
    path = getattr(run, "path", run)
    if path is not None:
        return _core.analyze(os.fspath(path), **opts)
    tmp = tempfile.mkdtemp(prefix="afsim-analyze-")
    try:
        src = run.save(os.path.join(tmp, "run.h5"))
        out = _core.analyze(src, **opts)
        out["file"] = None
        # the temporary file has no resolution record (t, N): an in-memory run keeps only the
        # summary, in run.attrs (N_used_max, refinements, solver_tail_max, ...); report none
        # rather than the record of a file that never had one
        out.pop("resolution", None)
        return out
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def galerkin(cfg=None, modes=2, *, variant="projected", mean=False, init=None, transient=None, compare_pde=False,
             pde_stress="model", output=None, png_prefix=None):
    """Reduced M-mode Galerkin model (``afsim galerkin --json``): the same names ("status",
    "modes", "variant", "linear_eigenvalues", "final", "regime", "A_min", "A_max", "steps",
    ..., "pde" with compare_pde=True) plus "t" and "u" (the samples: [nt, 2M (+1)] rows of
    A_1..A_M, I_1..I_M [, a_0]) when output is None. init: "a1=0.01,i2=-0.003" as --init;
    pde_stress: "model", "linear" or "saturating" (--pde-stress)."""
    nan = float("nan")
    return _core.galerkin(_cfg(cfg)._c, int(modes), variant, bool(mean), init,
                          nan if transient is None else float(transient), bool(compare_pde), pde_stress,
                          None if output is None else os.fspath(output),
                          None if png_prefix is None else os.fspath(png_prefix))


def sweep(cfg=None, vary=(), *, seeds=None, analyze=None, output=None, jobs=0, fresh=False, csv=None,
          points_csv=None, png_prefix=None, keep_runs=None, transient=None, progress=None):
    """A parameter sweep (``afsim sweep``): vary is a list of "KEY:start:stop:count" or
    "KEY=v1,v2,..." specifications, seeds the runs per point (init.seed = 1..K), analyze a
    list as --analyze ("incoherence,classify,psd,lyapunov,svd"). Runs on `jobs` threads
    (0: all cores), resumable through output + ".journal" like the command. Returns the
    results file as an afsim.Result ("runs/table", "runs/columns", "points/table", ...,
    .attrs) with "summary" (runs, failed, wall_s, ...). progress(done, total) is called as
    runs finish. With output None the files are temporary."""
    from . import Result
    cfg = _cfg(cfg)
    if isinstance(vary, str):
        vary = [vary]
    if analyze is not None and not isinstance(analyze, str):
        analyze = ",".join(analyze)
    tmp = None
    if output is None:
        tmp = tempfile.mkdtemp(prefix="afsim-sweep-")
        output = os.path.join(tmp, "sweep.h5")
    try:
        summary = _core.sweep(cfg._c, [f"{k}={v}" for k, v in cfg._sets], list(vary), int(seeds or 0), analyze,
                              os.fspath(output), int(jobs), bool(fresh), csv, points_csv, png_prefix, keep_runs,
                              float("nan") if transient is None else float(transient), progress)
        attrs, data, dataset_attrs = _core.h5read(os.fspath(output))
        res = Result(attrs, data, None if tmp else os.fspath(output), dataset_attrs)
        res["summary"] = summary
        return res
    finally:
        if tmp:
            shutil.rmtree(tmp, ignore_errors=True)
