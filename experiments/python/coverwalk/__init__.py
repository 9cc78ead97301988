"""coverwalk: inspection paths with 100% sonar coverage of 3D structures.

The pipeline of the ``coverwalk`` command line, from Python, with numpy
arrays where data is bulk::

    import coverwalk
    config = coverwalk.Config.from_mesh("propeller.stl", **{"planner.k": 20})
    problem = coverwalk.InspectionProblem(config)
    graph = coverwalk.build_graph(problem, seed=1)
    approx = coverwalk.solve(graph, mode="approx")
    exact = coverwalk.solve(graph, mode="exact", time_limit=60)
    report = coverwalk.verify(problem, graph, exact)
    result = coverwalk.plan("configs/sphere.yaml", out="runs/sphere")

Bad input raises ``coverwalk.InputError`` (a ValueError) with the command
line's message. Long calls (build_graph, solve, plan) release the GIL and
stop on Ctrl-C at their next safe point, as the command line does; they
then raise ``coverwalk.Interrupted`` (a KeyboardInterrupt) whose ``result``
holds what was found so far (a walk with its bound and gap when there is
one).
"""

import math as _math
import os as _os

from . import _coverwalk
from ._coverwalk import (CoverageGraph, InputError, InspectionProblem,
                         PlanResult, Solution, VerifyReport)

__all__ = [
    "Config", "InspectionProblem", "CoverageGraph", "Solution",
    "VerifyReport", "PlanResult", "InputError", "Interrupted", "build_graph",
    "solve", "verify", "plan",
]

__version__ = getattr(_coverwalk, "__version__", "unknown")


class Interrupted(KeyboardInterrupt):
    """Ctrl-C stopped a long call; ``result`` is what it had found."""

    def __init__(self, result):
        super().__init__("interrupted: the result is what was found so far")
        self.result = result


def _format_value(key, value):
    """A Python value as the text of ``--set key=value``."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not _math.isfinite(value):
            raise InputError(f"{key}: {value!r} is not a finite number")
        return repr(value)
    if isinstance(value, str):
        return value
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_format_value(key, v) for v in value) + "]"
    if hasattr(value, "tolist"):  # numpy scalars and arrays
        return _format_value(key, value.tolist())
    raise InputError(f"{key}: a {type(value).__name__} is not a config value "
                     "(accepted: bool, int, float, str, list)")


def _override_texts(overrides):
    """``{"planner.k": 20, "sonar__max_range": 8}`` as --set texts (``__``
    stands for ``.`` so that keyword arguments can name nested keys)."""
    texts = []
    for key, value in overrides.items():
        key = key.replace("__", ".")
        texts.append(f"{key}={_format_value(key, value)}")
    return texts


class Config:
    """An experiment config: a config (.yaml) or mesh file with overrides,
    loaded and checked as ``coverwalk plan FILE --set key=value`` loads it."""

    def __init__(self, _native):
        self._native = _native

    @classmethod
    def load(cls, path, **overrides):
        """A config file (.yaml/.yml), with optional overrides."""
        return cls(_coverwalk._Config._load(_os.fspath(path),
                                            _override_texts(overrides)))

    @classmethod
    def from_mesh(cls, path, **overrides):
        """A bare mesh file as one inspected part, every default, then the
        overrides: ``Config.from_mesh("x.stl", **{"sonar.max_range": 8})``
        or ``Config.from_mesh("x.stl", sonar__max_range=8)``."""
        return cls(_coverwalk._Config._from_mesh(_os.fspath(path),
                                                 _override_texts(overrides)))

    def set(self, key, value):
        """Sets a key path (``planner.k``, ``structure.parts[0].scale``) as
        ``--set`` does; an invalid key or value raises InputError and
        leaves the config unchanged. Returns the config."""
        self._native._set(f"{key}={_format_value(key, value)}")
        return self

    @property
    def input(self):
        """The config or mesh file."""
        return self._native.input

    @property
    def overrides(self):
        """The --set texts applied, in order."""
        return list(self._native.overrides)

    @property
    def seed(self):
        return self._native.seed

    @property
    def yaml(self):
        """Every value resolved, as plan writes DIR/config.yaml."""
        return self._native.yaml

    def __repr__(self):
        return f"coverwalk.Config({self.input!r}, overrides={self.overrides!r})"


def _checked(result_and_flag):
    result, interrupted = result_and_flag
    if interrupted:
        raise Interrupted(result)
    return result


def build_graph(problem, seed=None, threads=0, progress=None, quiet=True):
    """The roadmap of ``problem`` grown to full coverage, as ``coverwalk
    build-graph`` builds it (seed: the config's when None). ``progress``,
    if given, is called after every batch with a dict (seconds, samples,
    nodes, edges, coverage). ``quiet=False`` prints the builder's progress
    lines on stderr. Returns a CoverageGraph whose ``roadmap`` is the
    build's report."""
    return _checked(_coverwalk._build_graph(problem, seed, threads, progress,
                                            quiet))


def _graph_of(graph):
    if isinstance(graph, CoverageGraph):
        return graph
    if isinstance(graph, (str, _os.PathLike)):
        return CoverageGraph.load(_os.fspath(graph))
    raise InputError("graph: expected a CoverageGraph or the path of a .cwg "
                     f"graph or coverage instance, got {type(graph).__name__}")


def solve(graph, mode="exact", lp="clp", time_limit=60.0, gap=1e-6,
          threads=0, incumbent=None, log=False, **options):
    """The postman walk of ``graph`` (a CoverageGraph, or a .cwg / coverage
    instance path) as ``coverwalk solve --mode MODE`` finds it: mode
    "approx" (IP (1) and Algorithm 5) or "exact" (connected covering walk
    with a proven bound). ``options`` are solver keys
    (``parity_cuts=False``, ``**{"solver.node_limit": 100}``);
    ``incumbent`` an approximate Solution of the same graph for the exact
    mode to start from (as ``--mode both`` does)."""
    graph = _graph_of(graph)
    texts = []
    for text in _override_texts(options):
        texts.append(text if text.startswith("solver.") else "solver." + text)
    return _checked(_coverwalk._solve(graph, mode, lp, float(time_limit),
                                      float(gap), threads, texts, incumbent,
                                      log))


def verify(problem, graph, walk, threads=0):
    """Re-simulates ``walk`` (a Solution, or arc ids) on ``problem``'s
    models: structure, motion, coverage and cost checks, as ``coverwalk
    verify`` does. Returns a VerifyReport."""
    cost = None
    if isinstance(walk, Solution):
        cost = walk.cost
        walk = walk.walk
    return _coverwalk._verify(problem, _graph_of(graph), walk, cost, threads)


def plan(config_or_mesh, out=None, seed=None, mode="both", threads=0,
         figures=False, view=None, quiet=True, progress=None, **overrides):
    """The whole experiment of ``coverwalk plan``: scene, roadmap, the
    approximate and/or exact walk (mode "both", "approx", "exact"), each
    verified. ``config_or_mesh`` is a Config or a config / mesh path;
    ``overrides`` are further --set keys. With ``out`` the plan folder is
    written as the command line writes it (figures only with
    ``figures=True``; the 3D viewer DIR/viewer.html with ``view=True``, or
    by default when ``figures``). Returns a PlanResult."""
    if isinstance(config_or_mesh, Config):
        path = config_or_mesh.input
        texts = config_or_mesh.overrides
    else:
        path = _os.fspath(config_or_mesh)
        texts = []
    texts = texts + _override_texts(overrides)
    out = "" if out is None else _os.fspath(out)
    return _checked(_coverwalk._plan(path, texts, out, seed, mode, threads,
                                     figures, view, quiet, progress))
