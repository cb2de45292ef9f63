"""afsim: pattern formation in active fluids regulated by chemical species.

A thin Python layer over the afsim C library (Das, Chaudhuri & Sinha, "From Order to
Chimeras"): the same configuration keys, validation, solvers and files as the ``afsim``
command, with results as numpy arrays. Quick start::

    import afsim
    cfg = afsim.Config("examples/fig1b_pulsatory.ini", T=50)   # or afsim.Config(Pe=18, R=1)
    run = afsim.run(cfg)                                        # in memory; output="run.h5" streams to HDF5
    run.t, run.x, run.A, run.I, run.attrs["status"]
    afsim.analyze(run)["class"]                                 # the names of `afsim analyze --json`
    afsim.lsa(cfg)["class"], afsim.phase(cfg, x="R:0:4:41", y="Pe:0:160:81")["class"]

Long calls release the GIL, call ``progress(t, T)`` about five times a second if given, and
stop on Ctrl-C with KeyboardInterrupt (a run file is then closed with status
"interrupted", as the command does). Errors: ConfigError (bad input, the CLI's exit code
2, with the CLI's message), RunError (the computation failed, exit code 1), FileError.
Every function is documented in docs/python.md.
"""
import os as _os
import tempfile as _tempfile

from . import _core
from ._core import ConfigError, Error, FileError, RunError

__all__ = ["Config", "Run", "Result", "run", "open", "lsa", "boundary", "phase", "analyze", "measures",
           "galerkin", "sweep", "keys", "Error", "ConfigError", "RunError", "FileError", "__version__"]
__version__ = _core.version()

_KEYS = _core.key_table()  # (section, key, type, default, help)
_SECTION_KEYS = {}
for _s, _k, _t, _d, _h in _KEYS:
    _SECTION_KEYS.setdefault(_s, set()).add(_k)


def keys():
    """Every configuration key: a list of (SECTION.KEY, type, default, help), as `afsim --help`."""
    return [(f"{s}.{k}", t, d, h) for s, k, t, d, h in _KEYS]


def _key_name(name):
    """'Pe', 'model.Pe' and 'model_Pe' name the same key; 'domain_N' is 'domain.N'."""
    if "." in name:
        return name
    for section, names in _SECTION_KEYS.items():
        prefix = section + "_"
        if name.startswith(prefix) and name[len(prefix):] in names:
            return section + "." + name[len(prefix):]
    return name


def _value_text(key, value):
    """The INI text of a Python value (floats by repr: the same double back)."""
    if isinstance(value, bool):
        raise ConfigError(f"{key} = {value!r}: no key takes a boolean")
    if isinstance(value, str):
        return value
    if isinstance(value, _os.PathLike):
        return _os.fspath(value)
    if hasattr(value, "dtype") and getattr(value, "shape", None) == ():  # numpy scalar
        value = value.item()
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value)
    raise ConfigError(f"{key} = {value!r}: a number or a string is needed")


class Config:
    """The parameters of a run: afsim.Config(ini=None, **overrides).

    The defaults, then the INI file `ini` (a path), then the overrides in order, then the
    same validation as the command (``afsim run CONFIG.ini --set KEY=VALUE ...``): a bad key
    or value raises ConfigError with the CLI's message. Keys are written as keyword
    arguments by their bare name where only one section has it (``Pe=35``, ``N=1024``), as
    SECTION_KEY (``domain_N=1024``, ``init_type="random"``) or, through a dict, as the
    dotted name (``**{"domain.N": 1024}``). Values are numbers or strings
    (``dealias="2/3"``, ``scheme="etdrk4"``).

    cfg["Pe"], cfg["domain.N"]: resolved values (derived defaults filled in: AS = 3 A0, dt by
    scheme, ...). cfg.replace(**overrides) gives a new Config; cfg.to_ini() the resolved
    INI text (what run files store); dict(cfg) or cfg.as_dict() every key.
    """

    def __init__(self, ini=None, **overrides):
        self._ini = _os.fspath(ini) if ini is not None else None
        self._text = None
        self._sets = [(_key_name(k), _value_text(k, v)) for k, v in overrides.items()]
        self._c = _core.Config(self._ini, None, self._sets)

    @classmethod
    def from_text(cls, text, **overrides):
        """A configuration from INI text (e.g. the "config" attribute of a run file)."""
        self = cls.__new__(cls)
        self._ini, self._text = None, text
        self._sets = [(_key_name(k), _value_text(k, v)) for k, v in overrides.items()]
        self._c = _core.Config(None, text, self._sets)
        return self

    def replace(self, **overrides):
        """A new Config: this one's file and overrides, then these."""
        new = Config.__new__(Config)
        new._ini, new._text = self._ini, self._text
        new._sets = self._sets + [(_key_name(k), _value_text(k, v)) for k, v in overrides.items()]
        new._c = _core.Config(new._ini, new._text, new._sets)
        return new

    @property
    def ini(self):
        """The INI file this configuration was read from (None if none)."""
        return self._ini

    @property
    def overrides(self):
        """The overrides as (SECTION.KEY or KEY, value text) pairs, in order (the CLI's --set)."""
        return list(self._sets)

    def __getitem__(self, key):
        return self._c.get(_key_name(key))

    def get(self, key, default=None):
        try:
            return self[key]
        except KeyError:
            return default

    def is_set(self, key):
        """True if the key was given (in the file or as an override), not a default."""
        return self._c.is_set(_key_name(key))

    def as_dict(self):
        """{SECTION.KEY: value} of every key."""
        return self._c.dict()

    def keys(self):
        return self.as_dict().keys()

    def items(self):
        return self.as_dict().items()

    def __iter__(self):
        return iter(self.as_dict())

    def __contains__(self, key):
        return self.get(key) is not None

    def to_ini(self):
        """The resolved configuration as INI text."""
        return self._c.to_ini()

    def __eq__(self, other):
        return isinstance(other, Config) and self.to_ini() == other.to_ini()

    def __repr__(self):
        parts = ([repr(self._ini)] if self._ini else []) + [f"{k}={v!r}" for k, v in self._sets]
        return "afsim.Config(" + ", ".join(parts) + ")"


def _config(cfg):
    if isinstance(cfg, Config):
        return cfg
    if cfg is None:
        return Config()
    if isinstance(cfg, dict):
        return Config(**cfg)
    return Config(cfg)  # a path


class Run:
    """One run: numpy arrays t [nt], x [N] (y [Ny] in 2D), A and I [nt, N] (2D: [nt, Ny, Nx]),
    attrs (every root attribute of the run file: each key by its dotted name, afsim_version,
    config, status, steps, rejected, rhs_evals, wall_s, ...), path (the file, or None for a
    run kept in memory), config (the Config stored with it) and status."""

    def __init__(self, d):
        self.t, self.x, self.A, self.I = d["t"], d["x"], d["A"], d["I"]
        self.y = d.get("y")
        self.attrs = d["attrs"]
        self.path = d["path"]
        self.stats = d.get("stats", {})

    @property
    def status(self):
        return self.attrs.get("status")

    @property
    def dim(self):
        return 2 if self.y is not None else 1

    @property
    def config(self):
        return Config.from_text(self.attrs["config"])

    def save(self, path):
        """Write this run as an afsim run file (for runs kept in memory; no resume checkpoint)."""
        _core.write_run(_os.fspath(path), self.config._c, self.t, self.A, self.I, self.attrs)
        return _os.fspath(path)

    def __repr__(self):
        shape = "x".join(str(n) for n in self.A.shape)
        return f"<afsim.Run {self.path or 'in memory'}: {shape}, t = {self.t[0] if len(self.t) else 0:g}..{self.t[-1] if len(self.t) else 0:g}, {self.status}>"


class Result(dict):
    """An afsim results file (phase diagram, sweep, analysis, ...): a dict of its datasets by
    path ("class", "runs/table", ...) as numpy arrays or lists of str, with .attrs (the root
    attributes), .dataset_attrs ({dataset path: {attribute: value}} for datasets that have
    attributes, e.g. units) and .path."""

    def __init__(self, attrs, data, path=None, dataset_attrs=None):
        super().__init__(data)
        self.attrs = attrs
        self.dataset_attrs = dataset_attrs or {}
        self.path = path

    def __repr__(self):
        return f"<afsim.Result {self.path}: {', '.join(sorted(self))}>"


def run(cfg=None, output=None, progress=None, *, lyapunov=False, lyapunov_transient=0.0, png=None, resume=None):
    """Run one simulation (``afsim run``): afsim.run(cfg, output=None, progress=None) -> Run.

    cfg: a Config (or an INI path or a dict of overrides). output: None keeps the samples in
    memory (no file); a path streams them to an HDF5 run file (written as PATH.part and
    renamed when closed) and the Run is read back from it. progress(t, T) is called about
    five times a second. lyapunov=True also estimates the largest Lyapunov exponent
    (attrs["lyapunov"]); png writes the kymograph figure (needs output). Raises RunError on
    a blow-up (its .run holds the samples before it; the file is kept with status
    "failed: ..."), KeyboardInterrupt on Ctrl-C (the file is closed as "interrupted" and can
    be continued with resume=). The arrays are those of the command to the bit.

    resume=PATH continues the run file PATH (complete, interrupted, or a killed run's
    PATH.part) to a new time.T, appending to it, as ``afsim run --resume PATH``: the stored
    configuration, then cfg's INI file and overrides on top (only time.T may change), e.g.
    afsim.run(afsim.Config(T=400), resume="run.h5").
    """
    if resume is not None:
        resume = _os.fspath(resume)
        base = cfg if isinstance(cfg, Config) else (Config() if cfg is None else _config(cfg))
        cfg = Config.__new__(Config)
        cfg._ini, cfg._text, cfg._sets = base._ini, _core.stored_config(resume), list(base._sets)
        cfg._c = _core.Config(cfg._ini, cfg._text, cfg._sets)
        output = None
    cfg = _config(cfg)
    try:
        d = _core.run(cfg._c, _os.fspath(output) if output is not None else None, progress,
                      bool(lyapunov), png, float(lyapunov_transient), resume)
    except RunError as e:
        partial = getattr(e, "partial", None)
        e.run = Run(partial) if partial is not None else None
        raise
    return Run(d)


def open(path):
    """Read an afsim file: a run file (also PATH.part of a run being written or killed, and a
    PATH that only exists as PATH.part) -> Run; any other afsim HDF5 file (phase diagram,
    sweep results, analysis, ...) -> Result."""
    path = _os.fspath(path)
    try:
        return Run(_core.open(path))
    except ConfigError as e:
        if "not an afsim run file" not in str(e):
            raise
    attrs, data, dataset_attrs = _core.h5read(path)
    return Result(attrs, data, path, dataset_attrs)


from ._tools import analyze, boundary, galerkin, lsa, measures, phase, sweep  # noqa: E402
