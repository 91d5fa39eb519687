"""Specs, graphs and the functions over them.

Every function calls one step of the Rust library's analysis layer through
``persys_plan._native`` and wraps the JSON document the command line would
print; nothing here re-implements a step.
"""

from __future__ import annotations

import functools
import json
import numbers
import os
import sys
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

from . import _native
from .errors import InputError, InternalError
from .results import (
    BudgetResult,
    Identification,
    KappaResult,
    Pareto,
    Plan,
    Delays,
    Report,
    Risk,
    Verification,
    _IDENT_STATUS,
)

__all__ = [
    "Spec",
    "Graph",
    "Identifier",
    "kappa",
    "plan",
    "pareto",
    "budget",
    "simulate",
    "report",
    "verify",
    "risk",
    "delays",
]

PathLike = Union[str, "os.PathLike[str]"]
_FAULT_MODELS = ("execution", "module")
_U64_MAX = 2**64 - 1


def _count(value: Any, name: str) -> int:
    """A non-negative integer argument, checked before it reaches Rust:
    ``TypeError`` for anything that is not an integer (a float, a string,
    a bool), :class:`InputError` naming the argument for a negative one or
    one beyond 64 bits."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an integer, not {type(value).__name__} {value!r}")
    v = int(value)
    if v < 0 or v > _U64_MAX:
        what = "negative" if v < 0 else "beyond 2**64 - 1"
        raise InputError(
            f"{name}: {v} is {what}",
            origin=name,
            detail=f"{v} is {what}; {name} takes a non-negative integer",
            hint=f"give {name} as a count: 0, 1, 2, ...",
            kind="invalid",
        )
    return v


def _opt_count(value: Any, name: str) -> Optional[int]:
    return None if value is None else _count(value, name)


def _number(value: Any, name: str) -> float:
    """A real-number argument: ``TypeError`` for a string, a bool or
    anything else that is not a real number (the range is checked by the
    library, which names the argument)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a number, not {type(value).__name__} {value!r}")
    return float(value)


def _opt_number(value: Any, name: str) -> Optional[float]:
    return None if value is None else _number(value, name)


def _flag(value: Any, name: str) -> bool:
    if not isinstance(value, bool):
        raise TypeError(f"{name} must be True or False, not {type(value).__name__} {value!r}")
    return value


def _guarded(f: Any) -> Any:
    """Calls ``f``, turning a panic of the native library (pyo3's
    ``PanicException``, a ``BaseException`` that ``except Exception``
    misses) into :class:`InternalError`."""

    @functools.wraps(f)
    def call(*args: Any, **kwargs: Any) -> Any:
        try:
            return f(*args, **kwargs)
        except (KeyboardInterrupt, SystemExit, GeneratorExit):
            raise
        except Exception:
            raise
        except BaseException as e:
            if type(e).__name__ == "PanicException":
                raise InternalError(
                    f"BUG: persys-plan panicked: {e}; please report it with the input"
                ) from e
            raise

    return call


def _read(text_or_path: Union[PathLike, bytes], what: str) -> Tuple[bytes, str]:
    """Bytes and origin of a path or of literal text.

    A ``pathlib.Path`` (any ``os.PathLike``) is always a path. A ``str`` is
    a path when it is one line naming an existing file or ending in the
    format's extension; otherwise it is the text itself (origin
    ``<string>``).
    """
    if isinstance(text_or_path, bytes):
        return text_or_path, "<string>"
    if isinstance(text_or_path, os.PathLike):
        path = os.fspath(text_or_path)
    elif isinstance(text_or_path, str):
        s = text_or_path
        one_line = "\n" not in s and len(s) < 4096
        exts = (".yaml", ".yml") if what == "spec" else (".txt", ".edges", ".el")
        if one_line and (os.path.isfile(s) or s.strip().endswith(exts)):
            path = s
        else:
            return s.encode("utf-8"), "<string>"
    else:
        raise TypeError(f"expected YAML text, a path or bytes, not {type(text_or_path).__name__}")
    if os.path.isdir(path):
        raise InputError(
            f"{path}: cannot read the {what}: it is a directory",
            origin=str(path),
            detail=f"cannot read the {what}: it is a directory",
            hint=f"give the {what} file inside it, or the YAML text itself",
            kind="io",
        )
    try:
        with open(path, "rb") as f:
            return f.read(), str(path)
    except OSError as e:
        raise InputError(
            f"{path}: cannot read the {what}: {e.strerror}",
            origin=str(path),
            detail=f"cannot read the {what}: {e.strerror}",
            hint="check the path, or pass the YAML text itself",
            kind="io",
        ) from None


def _check_fault_model(fault_model: Optional[str]) -> None:
    if fault_model is not None and fault_model not in _FAULT_MODELS:
        raise InputError(
            f"fault_model: unknown fault model `{fault_model}`",
            origin="fault_model",
            detail=f"unknown fault model `{fault_model}`",
            hint='use "execution" (each execution fails on its own) or "module" '
            "(all of a module's executions together)",
            kind="invalid",
        )


class Spec:
    """A validated perception-system spec (modules, rates, candidate tests).

    Build one with :meth:`from_yaml`; it is unrolled over its own window
    once (:attr:`graph`), and :meth:`unroll` gives other windows or fault
    granularities.
    """

    def __init__(self, data: bytes, origin: str, *, max_nodes: Optional[int] = None,
                 max_edges: Optional[int] = None) -> None:
        self._data = data
        self._origin = origin
        max_nodes = _opt_count(max_nodes, "max_nodes")
        max_edges = _opt_count(max_edges, "max_edges")
        self._max_nodes, self._max_edges = max_nodes, max_edges
        native = _native.load_spec(data, origin, max_nodes=max_nodes, max_edges=max_edges)
        self._graph = Graph(native, self, None, None)

    @classmethod
    def from_yaml(cls, text_or_path: Union[PathLike, bytes], *, max_nodes: Optional[int] = None,
                  max_edges: Optional[int] = None) -> "Spec":
        """Reads a spec from YAML text, bytes or a file path.

        Raises :class:`~persys_plan.InputError` with ``origin``, ``line``,
        ``column`` and ``hint`` when the spec is malformed or invalid, and
        :class:`~persys_plan.LimitError` when its window unrolls beyond
        ``max_nodes`` / ``max_edges`` (defaults as the command line's).
        """
        data, origin = _read(text_or_path, "spec")
        return cls(data, origin, max_nodes=max_nodes, max_edges=max_edges)

    @property
    def name(self) -> str:
        return self._graph._input.name()

    @property
    def origin(self) -> str:
        """The file the spec was read from (``<string>`` for text)."""
        return self._origin

    @property
    def sha256(self) -> str:
        """SHA-256 of the spec's bytes (as in certificates and reports)."""
        return self._graph._input.sha256()

    @property
    def text(self) -> str:
        """The spec's YAML text."""
        return self._data.decode("utf-8", errors="replace")

    @property
    def tests(self) -> List[str]:
        """Candidate test names, in spec order."""
        return self._graph._input.test_names()

    @property
    def fault_model(self) -> str:
        """``execution``, ``module`` or ``mixed`` (from each module's ``fault``)."""
        return self._graph.fault_model

    @property
    def warnings(self) -> List[str]:
        """Valid but suspicious things about the spec, with file:line."""
        return self._graph._input.warnings()

    @property
    def graph(self) -> "Graph":
        """The temporal diagnostic graph over the spec's own window."""
        return self._graph

    def unroll(self, steps: Optional[int] = None, window_s: Optional[float] = None,
               fault_model: Optional[str] = None) -> "Graph":
        """The temporal diagnostic graph over ``steps`` periods of the
        slowest module or ``window_s`` seconds (default: the spec's own
        window); ``fault_model="module"`` makes every module persistent,
        ``"execution"`` every module intermittent."""
        if steps is None and window_s is None and fault_model is None:
            return self._graph
        _check_fault_model(fault_model)
        steps = _opt_count(steps, "steps")
        window_s = _opt_number(window_s, "window_s")
        native = _native.load_spec(self._data, self._origin, steps, window_s, fault_model,
                                   self._max_nodes, self._max_edges)
        return Graph(native, self, (steps, window_s), fault_model)

    def check(self) -> Dict[str, Any]:
        """The ``check --json`` summary: modules, tests, instances, warnings."""
        return json.loads(self._graph._input.check_json())

    def __repr__(self) -> str:
        g = self._graph
        return (f"Spec(name={self.name!r}, origin={self.origin!r}, tests={len(self.tests)}, "
                f"nodes={g.node_count}, edges={g.edge_count})")


class Graph:
    """A diagnostic graph: one node per module execution, one edge per test
    instance (``tester -> tested``), in the order syndromes are aligned with."""

    def __init__(self, native: "_native.Input", spec: Optional[Spec],
                 window: Optional[Tuple[Optional[int], Optional[float]]],
                 fault_model: Optional[str]) -> None:
        self._input = native
        self._spec = spec
        self._window = window
        self._fault_model_override = fault_model
        names = native.node_names()
        self._nodes: Tuple[str, ...] = tuple(names)
        self._edges: Tuple[Tuple[str, str], ...] = tuple(
            (names[a], names[b]) for a, b in native.edges()
        )

    @classmethod
    def from_edge_list(cls, text_or_path: Union[PathLike, bytes], *,
                       max_nodes: Optional[int] = None,
                       max_edges: Optional[int] = None) -> "Graph":
        """Reads a plain edge list: one ``TESTER TESTED`` pair per line,
        ``#`` comments, a single name declaring an isolated node."""
        data, origin = _read(text_or_path, "edge list")
        return cls(_native.load_edge_list(data, origin, max_nodes, max_edges), None, None, None)

    @property
    def spec(self) -> Optional[Spec]:
        """The spec this graph was unrolled from (None for an edge list)."""
        return self._spec

    @property
    def nodes(self) -> Tuple[str, ...]:
        """Node names (``module@k`` for a spec's executions)."""
        return self._nodes

    @property
    def edges(self) -> Tuple[Tuple[str, str], ...]:
        """``(tester, tested)`` pairs, aligned with outcome arrays."""
        return self._edges

    @property
    def edge_tests(self) -> Tuple[Tuple[str, ...], ...]:
        """For each edge, the candidate tests it instantiates."""
        return tuple(tuple(t) for t in self._input.edge_tests())

    @property
    def node_count(self) -> int:
        return len(self._nodes)

    @property
    def edge_count(self) -> int:
        return len(self._edges)

    @property
    def fault_model(self) -> str:
        return self._input.fault_model()

    def to_dict(self) -> Dict[str, Any]:
        """The ``unroll --json`` document (specs only)."""
        return json.loads(self._input.unroll_json())

    def to_dot(self, modules: bool = False) -> str:
        """Graphviz DOT: every execution (modules as clusters, edges
        labelled with tests), or with ``modules=True`` the module view (one
        node per module, one arc per candidate test, readable at any window)."""
        return self._input.dot(modules)

    def to_networkx(self) -> Any:
        """A ``networkx.DiGraph`` with a ``tests`` attribute on each edge
        (needs networkx: ``pip install networkx``)."""
        try:
            import networkx as nx
        except ImportError:
            raise ImportError("to_networkx needs networkx: pip install networkx") from None
        g = nx.DiGraph()
        g.add_nodes_from(self._nodes)
        for (a, b), tests in zip(self._edges, self.edge_tests):
            g.add_edge(a, b, tests=list(tests))
        return g

    def _with_fault_model(self, fault_model: Optional[str]) -> "Graph":
        """The same window at another granularity."""
        if fault_model is None:
            return self
        _check_fault_model(fault_model)
        if self._spec is None:
            if fault_model == "execution":
                return self
            raise InputError(
                "fault_model: the module fault model applies to specs, not to edge lists",
                origin="fault_model",
                detail="the module fault model applies to specs, not to edge lists",
                hint="an edge list has no modules to group executions by",
                kind="invalid",
            )
        steps, window_s = self._window or (None, None)
        return self._spec.unroll(steps, window_s, fault_model)

    def __len__(self) -> int:
        return len(self._nodes)

    def __repr__(self) -> str:
        origin = self._input.origin()
        return (f"Graph(origin={origin!r}, nodes={self.node_count}, edges={self.edge_count}, "
                f"fault_model={self.fault_model!r})")


GraphOrSpec = Union[Graph, Spec]


def _graph(x: GraphOrSpec, fault_model: Optional[str] = None) -> Graph:
    if isinstance(x, Spec):
        g = x.graph
    elif isinstance(x, Graph):
        g = x
    else:
        raise TypeError(f"expected a Spec or a Graph, not {type(x).__name__}")
    return g._with_fault_model(fault_model)


def _spec_graph(x: GraphOrSpec, fault_model: Optional[str]) -> Graph:
    g = _graph(x, fault_model)
    if g.spec is None:
        raise InputError(
            f"{g._input.origin()}: planning needs a spec, not an edge list",
            origin=g._input.origin(),
            detail="planning needs a spec, not an edge list",
            hint="an edge list has no candidate tests to choose from",
            kind="invalid",
        )
    return g


def kappa(graph_or_spec: GraphOrSpec, *, fault_model: Optional[str] = None,
          local: bool = False, critical: bool = False, certificate: bool = False,
          show_syndrome: bool = False, method: str = "flow", alignment: Optional[str] = None,
          max_windows: Optional[int] = None) -> KappaResult:
    """Exact diagnosability kappa with its witness pair (why not higher).

    ``local=True`` adds every execution's and module's own kappa (the weak
    spots); ``critical=True`` the tests whose loss lowers kappa and kappa
    with any one test lost or outcome missing; ``certificate=True`` the
    two-sided certificate file (both halves, checked) as a dict; with
    ``local=True`` as well and ``alignment="start"``, it also certifies
    every execution's own kappa (over every window the file certifies kappa
    in each window, and the local figures are computed, not certified).
    ``fault_model`` is ``"execution"`` or ``"module"`` (default: the spec's).
    ``alignment`` says which windows the answer covers (``windows``):
    ``"every"`` every window a running monitor evaluates (kappa is the
    least over them, the witness the worst window's; the certificate is
    ``persys-plan-certificate/2``, every window's), ``"monitor"`` the
    windows of the spec's ``monitor:`` schedule, ``"start"`` the start-up
    window alone (every window's kappa beside it when cheap). ``None``
    (default): ``"monitor"`` when the spec has a ``monitor:`` block,
    ``"every"`` otherwise.
    """
    g = _graph(graph_or_spec, fault_model)
    show_syndrome, local = _flag(show_syndrome, "show_syndrome"), _flag(local, "local")
    critical, certificate = _flag(critical, "critical"), _flag(certificate, "certificate")
    max_windows = _opt_count(max_windows, "max_windows")
    doc, cert = _native.kappa_json(g._input, show_syndrome, local, critical, method,
                                   alignment, max_windows, certificate)
    return KappaResult.from_json(json.loads(doc), None if cert is None else json.loads(cert))


def _plan_options(exclude: Sequence[str], require: Sequence[str], solver: str,
                  time_limit: Optional[float], robust: bool, validate: bool,
                  trials: Optional[int], seed: Optional[int]) -> Dict[str, Any]:
    if isinstance(exclude, str) or isinstance(require, str):
        raise TypeError("exclude and require take lists of test names, not one string")
    opts: Dict[str, Any] = {
        "exclude": list(exclude),
        "require": list(require),
        "solver": solver,
        "time_limit": _opt_number(time_limit, "time_limit"),
        "robust": _flag(robust, "robust"),
        "validate": _flag(validate, "validate"),
    }
    # Unset, the library's defaults apply (1000 syndromes per fault count,
    # seed 1): they are defined once, there.
    if trials is not None:
        opts["trials"] = _count(trials, "trials")
    if seed is not None:
        opts["seed"] = _count(seed, "seed")
    return opts


def _tie_options(opts: Dict[str, Any], tie_limit: Optional[int],
                 tie_nodes: Optional[int]) -> None:
    """How far ties are counted: designs of the optimal cost up to
    ``tie_limit`` (the design included), each query within ``tie_nodes``
    branch-and-bound nodes (0: no query goes to the MILP, so the design is
    the first in test order of those found); unset, the library's defaults
    (3 and 1000)."""
    opts["tie_limit"] = _opt_count(tie_limit, "tie_limit")
    opts["tie_nodes"] = _opt_count(tie_nodes, "tie_nodes")


def plan(spec: GraphOrSpec, target_kappa: Optional[int] = None, *, exclude: Sequence[str] = (),
         require: Sequence[str] = (), robust: bool = False, fault_model: Optional[str] = None,
         solver: str = "highs", time_limit: Optional[float] = None, validate: bool = True,
         trials: Optional[int] = None, seed: Optional[int] = None, certificate: bool = False,
         export_design: bool = False, critical: bool = False,
         alignment: Optional[str] = None, max_windows: Optional[int] = None,
         target_rate: Optional[float] = None, max_delay: bool = False,
         tie_limit: Optional[int] = None, tie_nodes: Optional[int] = None) -> Plan:
    """The cheapest set of candidate tests whose monitor identifies any
    ``target_kappa`` simultaneous faults, proven optimal (the main job).

    ``robust=True`` asks for a design that stays ``target_kappa``-diagnosable
    after losing any one of its tests. The design is validated on
    ``trials`` synthetic syndromes per fault count (``seed``) unless
    ``validate=False``. ``certificate=True`` adds the design's certificate,
    ``export_design=True`` the design as a spec (YAML text), ``critical=True``
    what losing one of the design's tests or outcomes does to its kappa
    (``plan.design_critical``). The design holds in every window a running
    monitor evaluates (``alignment`` as in :func:`kappa`; validated across
    those windows, ``trials`` spread evenly); ``alignment="start"`` plans
    for the start-up window alone and gives the design's kappa in every
    window beside it (``plan.windows``).
    """
    g = _spec_graph(spec, fault_model)
    opts = _plan_options(exclude, require, solver, time_limit, robust, validate, trials, seed)
    opts["alignment"] = alignment
    opts["max_windows"] = _opt_count(max_windows, "max_windows")
    _tie_options(opts, tie_limit, tie_nodes)
    if (target_kappa is None) == (target_rate is None):
        raise TypeError("give exactly one of target_kappa and target_rate")
    if target_rate is not None:
        opts["target_rate"] = _number(target_rate, "target_rate")
    opts["max_delay"] = _flag(max_delay, "max_delay")
    target = 0 if target_kappa is None else _count(target_kappa, "target_kappa")
    doc, cert, yaml = _native.plan_json(g._input, target, opts, _flag(certificate, "certificate"),
                                        _flag(export_design, "export_design"),
                                        _flag(critical, "critical"))
    return Plan.from_json(json.loads(doc), json.loads(cert) if cert else None, yaml)


def pareto(spec: GraphOrSpec, *, exclude: Sequence[str] = (), require: Sequence[str] = (),
           robust: bool = False, fault_model: Optional[str] = None, solver: str = "highs",
           time_limit: Optional[float] = None, alignment: Optional[str] = None,
           max_windows: Optional[int] = None, tie_limit: Optional[int] = None,
           tie_nodes: Optional[int] = None) -> Pareto:
    """The minimum cost for every kappa from 0 to the largest reachable
    (``alignment`` as in :func:`plan`)."""
    g = _spec_graph(spec, fault_model)
    opts = _plan_options(exclude, require, solver, time_limit, robust, False, None, None)
    opts["alignment"] = alignment
    opts["max_windows"] = _opt_count(max_windows, "max_windows")
    _tie_options(opts, tie_limit, tie_nodes)
    return Pareto.from_json(json.loads(_native.pareto_json(g._input, opts)))


def budget(spec: GraphOrSpec, cost: float, *, exclude: Sequence[str] = (),
           require: Sequence[str] = (), robust: bool = False,
           fault_model: Optional[str] = None, solver: str = "highs",
           time_limit: Optional[float] = None, validate: bool = True,
           trials: Optional[int] = None, seed: Optional[int] = None,
           alignment: Optional[str] = None,
           max_windows: Optional[int] = None, tie_limit: Optional[int] = None,
           tie_nodes: Optional[int] = None) -> BudgetResult:
    """The largest kappa reachable with tests costing at most ``cost`` in
    all, with its cheapest design (``alignment`` as in :func:`plan`)."""
    g = _spec_graph(spec, fault_model)
    opts = _plan_options(exclude, require, solver, time_limit, robust, validate, trials, seed)
    opts["alignment"] = alignment
    opts["max_windows"] = _opt_count(max_windows, "max_windows")
    _tie_options(opts, tie_limit, tie_nodes)
    cost = _number(cost, "cost")
    return BudgetResult.from_json(json.loads(_native.budget_json(g._input, cost, opts)))


Outcomes = Union[Mapping[Tuple[str, str], Optional[int]], Sequence[Optional[int]], bytes, Any]


class Identifier:
    """The runtime identifier of one graph: syndrome in, faulty executions out.

    kappa and the edge index are computed once; each :meth:`identify` call
    only reads the outcomes and runs the identifier (sound under the bound:
    ``identified`` only when exactly one explanation of at most ``bound``
    faults exists). ``bound`` defaults to kappa. A syndrome belongs to one
    window: ``offset`` (seconds, in ``[0, hyperperiod)``) picks the window
    ``[offset, offset + W)`` of a spec; ``None`` is the start-up window.
    Executions are named ``module@k`` with ``k`` counted from time 0, so a
    name means the same execution in every window that holds it.
    """

    def __init__(self, graph: GraphOrSpec, bound: Optional[int] = None, *,
                 algorithm: str = "search", max_search_nodes: Optional[int] = None,
                 offset: Optional[float] = None) -> None:
        self._graph = _graph(graph)
        self._native = _native.Identifier(self._graph._input, _IDENT_STATUS,
                                          Identifier._native_outcomes,
                                          _opt_count(bound, "bound"),
                                          algorithm,
                                          _opt_count(max_search_nodes, "max_search_nodes"),
                                          None if offset is None else _number(offset, "offset"))
        # A monitor loop calls `identify` once per syndrome: the instance's
        # `identify` is the native method itself, so a call runs no Python
        # frame. The method below documents it and behaves the same.
        self.__dict__["identify"] = self._native.identify

    @property
    def graph(self) -> Graph:
        return self._graph

    @property
    def kappa(self) -> int:
        return self._native.kappa

    @property
    def bound(self) -> int:
        return self._native.bound

    def identify(self, outcomes: Outcomes) -> Identification:
        """Identifies from test outcomes: ``0`` passed, ``1`` failed,
        ``None`` (or ``-1``) did not run. Give a dict
        ``{(tester, tested): outcome}`` covering every edge, or a sequence
        or NumPy array aligned with ``graph.edges`` (of integers or
        booleans, or floats with ``NaN`` for a missing outcome). The result's
        ``document`` (the ``identify --json`` document) is built only when
        read."""
        # The native side reads a list, tuple, dict or bytes into its own
        # array (so the document built later is of these outcomes), and
        # hands any other form to `_native_outcomes` first.
        return self._native.identify(outcomes)

    @staticmethod
    def _native_outcomes(outcomes: Outcomes) -> Any:
        """The outcomes of any other form as the native identifier reads
        them: a dict, bytes or a tuple."""
        # NumPy first: a monitor passing arrays calls this per syndrome, and
        # an `isinstance` against the `Mapping` ABC costs more than the
        # rest of this path.
        np = sys.modules.get("numpy")
        if np is not None and isinstance(outcomes, np.ndarray):
            dtype = outcomes.dtype
            if dtype.itemsize == 1 and dtype.kind in "biu":
                # One byte per outcome as it is (an int8 -1 is the byte 255,
                # the missing outcome): the native side checks each byte.
                return outcomes.tobytes()
            a = outcomes.ravel()
            if a.dtype.kind == "f":
                # NaN is a missing outcome; 0.0, 1.0 and -1.0 are read as
                # integers, and any other value is named below.
                a = np.where(np.isnan(a), -1.0, a)
                ok = (a == 0) | (a == 1) | (a == -1)
                if not np.all(ok):
                    i = int(np.flatnonzero(~ok)[0])
                    raise TypeError(f"outcome {i} must be 0, 1, NaN or -1, not {a[i]}")
                return a.astype(np.int8).tobytes()
            elif a.dtype.kind in "iu" and (a.size == 0 or (a.min() >= -1 and a.max() <= 1)):
                return a.astype(np.int8).tobytes()
            return tuple(a.tolist())
        if isinstance(outcomes, Mapping):
            return dict(outcomes)
        if isinstance(outcomes, (bytes, bytearray, memoryview)):
            return bytes(outcomes)
        return tuple(outcomes)

    def __repr__(self) -> str:
        return f"Identifier(graph={self._graph!r}, kappa={self.kappa}, bound={self.bound})"


def simulate(graph_or_spec: GraphOrSpec, *, faults: Union[int, Tuple[int, int], None] = None,
             trials: Optional[int] = None, seed: Optional[int] = None, adversary: str = "random",
             bound: Optional[int] = None, missing: float = 0.0, all_fault_sets: bool = False,
             max_fault_sets: Optional[int] = None, max_search_nodes: Optional[int] = None,
             fault_model: Optional[str] = None, as_frame: Optional[bool] = None,
             offset: Optional[float] = None) -> Any:
    """Identification on synthetic syndromes, one row per fault count.

    Returns a pandas DataFrame when pandas is installed (``as_frame=None``)
    or asked for (``as_frame=True``), else a list of dicts; the run's
    context (kappa, bound, seed, adversary, timing, the whole ``simulate
    --json`` document) is in ``df.attrs`` or the list's ``.attrs``.
    ``faults`` is a count or an inclusive ``(lo, hi)`` range (default
    ``0..kappa+2``); ``adversary`` is how faulty testers report:
    ``random``, ``pass``, ``fail`` or ``worst`` (an exact worst case).
    ``offset`` simulates on the window ``[offset, offset + W)`` of a spec
    (default: the start-up window).
    """
    g = _graph(graph_or_spec, fault_model)
    if faults is not None and not isinstance(faults, tuple):
        faults = (_count(faults, "faults"),) * 2
    if faults is not None and len(faults) != 2:
        raise TypeError("faults is a count or a (lo, hi) pair of counts")
    opts: Dict[str, Any] = {
        "faults": None if faults is None else (_count(faults[0], "faults"),
                                               _count(faults[1], "faults")),
        "adversary": adversary,
        "bound": _opt_count(bound, "bound"),
        "missing": _number(missing, "missing"),
        "all_fault_sets": _flag(all_fault_sets, "all_fault_sets"),
    }
    if offset is not None:
        opts["offset"] = _number(offset, "offset")
    if trials is not None:
        opts["trials"] = _count(trials, "trials")
    if seed is not None:
        opts["seed"] = _count(seed, "seed")
    if max_fault_sets is not None:
        opts["max_fault_sets"] = _count(max_fault_sets, "max_fault_sets")
    if max_search_nodes is not None:
        opts["max_search_nodes"] = _count(max_search_nodes, "max_search_nodes")
    doc = json.loads(_native.simulate_json(g._input, opts))
    attrs = {k: v for k, v in doc.items() if k != "rows"}
    attrs["document"] = doc
    if as_frame is None:
        as_frame = "pandas" in sys.modules or _has_pandas()
    if as_frame:
        import pandas as pd

        df = pd.DataFrame(doc["rows"])
        df.attrs.update(attrs)
        return df
    return SimulationRows(doc["rows"], attrs)


def _has_pandas() -> bool:
    try:
        import pandas  # noqa: F401
    except ImportError:
        return False
    return True


class SimulationRows(list):  # type: ignore[type-arg]
    """The rows of a simulation as plain dicts, with the run's context in
    ``.attrs`` (as a DataFrame would have it)."""

    def __init__(self, rows: List[Dict[str, Any]], attrs: Dict[str, Any]) -> None:
        super().__init__(rows)
        self.attrs = attrs


def report(spec: GraphOrSpec, target_kappa: int, out_dir: PathLike, *,
           exclude: Sequence[str] = (), require: Sequence[str] = (),
           fault_model: Optional[str] = None, solver: str = "highs",
           time_limit: Optional[float] = None, trials: Optional[int] = None, seed: Optional[int] = None,
           force: bool = False, alignment: Optional[str] = None,
           max_windows: Optional[int] = None, tie_limit: Optional[int] = None,
           tie_nodes: Optional[int] = None) -> Report:
    """Writes the evidence report (HTML, Markdown, JSON, plots, DOT and both
    certificate files) for ``target_kappa`` into ``out_dir``: a new or empty
    folder, or one an earlier report was written into (its files are
    replaced); any other non-empty folder raises ``InputError`` unless
    ``force``. Its figures cover the windows of ``alignment`` (as in
    :func:`kappa`)."""
    g = _spec_graph(spec, fault_model)
    opts = _plan_options(exclude, require, solver, time_limit, False, True, trials, seed)
    opts["force"] = _flag(force, "force")
    opts["alignment"] = alignment
    opts["max_windows"] = _opt_count(max_windows, "max_windows")
    _tie_options(opts, tie_limit, tie_nodes)
    target = _count(target_kappa, "target_kappa")
    command_line = [
        "python:persys_plan.report",
        os.fspath(g._input.origin()),
        f"--target-kappa={target}",
    ]
    # The report runs the independent certificate checker with this
    # interpreter, so its verdicts are in the report as on the command line.
    doc, files = _native.write_report(g._input, target, os.fspath(out_dir), opts,
                                      command_line, sys.executable or "python3")
    return Report(Path(out_dir), tuple(Path(f) for f in files), Plan.from_json(json.loads(doc)))


def delays(spec: GraphOrSpec, *, bound: Optional[int] = None, alignment: Optional[str] = None,
           max_windows: Optional[int] = None, fault_model: Optional[str] = None) -> Delays:
    """Every module's worst detection and identification delays under the
    bound (default kappa) over the windows the monitor evaluates, with the
    margin to its ``ftti_s`` (docs/theory.md §15)."""
    g = _spec_graph(spec, fault_model)
    doc = _native.delays_json(g._input, _opt_count(bound, "bound"), alignment,
                              _opt_count(max_windows, "max_windows"))
    return Delays.from_json(json.loads(doc))


def risk(spec: GraphOrSpec, *, bound: Optional[int] = None,
         target_rate: Optional[float] = None, trials: int = 10000, seed: int = 1,
         alignment: Optional[str] = None, max_windows: Optional[int] = None,
         fault_model: Optional[str] = None) -> Risk:
    """How often more than kappa faults occur per hour, from the modules'
    ``fault_probability`` (docs/theory.md §14): per bound 0..kappa+2 the worst
    window's probability and the rate per hour ``R(K)`` (a union bound over
    the evaluated windows), the smallest kappa meeting ``target_rate``, and
    beyond the bound (``bound``, default kappa) the probability of a
    confidently wrong diagnosis under the exact worst-case adversary, from
    ``trials`` draws (``seed``), with its Wilson interval."""
    g = _spec_graph(spec, fault_model)
    doc = _native.risk_json(g._input, _opt_count(bound, "bound"),
                            None if target_rate is None else _number(target_rate, "target_rate"),
                            _count(trials, "trials"), _count(seed, "seed"), alignment,
                            _opt_count(max_windows, "max_windows"))
    return Risk.from_json(json.loads(doc))


def verify(certificate: Union[PathLike, bytes, Mapping[str, Any]],
           against: Optional[GraphOrSpec] = None) -> Verification:
    """Checks a certificate file (a path, its bytes, or the dict
    :func:`kappa` and :func:`plan` return), optionally that it certifies
    ``against``'s graph."""
    if isinstance(certificate, Mapping):
        data, origin = json.dumps(certificate).encode("utf-8"), "<certificate>"
    elif isinstance(certificate, bytes):
        data, origin = certificate, "<certificate>"
    else:
        path = os.fspath(certificate)
        if os.path.isdir(path):
            raise InputError(f"{path}: cannot read the certificate: it is a directory",
                             origin=path, detail="cannot read the certificate: it is a directory",
                             hint="give the certificate file inside it", kind="io")
        try:
            with open(path, "rb") as f:
                data, origin = f.read(), path
        except OSError as e:
            raise InputError(f"{path}: cannot read the certificate: {e.strerror}", origin=path,
                             detail=f"cannot read the certificate: {e.strerror}",
                             kind="io") from None
    target = None if against is None else _graph(against)._input
    doc = json.loads(_native.verify_json(data, origin, target))
    return Verification(doc["valid"], doc.get("kappa"), doc.get("nodes"), doc.get("edges"),
                        doc.get("violation"), doc)


def _guard_all() -> None:
    """Every public function and method goes through :func:`_guarded`, so
    no native panic reaches the caller as a ``BaseException``."""
    module = sys.modules[__name__]
    for name in __all__:
        obj = getattr(module, name)
        if isinstance(obj, type):
            for attr, value in list(vars(obj).items()):
                if attr.startswith("__") and attr not in ("__init__", "__repr__", "__len__"):
                    continue
                if isinstance(value, (staticmethod, classmethod)):
                    setattr(obj, attr, type(value)(_guarded(value.__func__)))
                elif isinstance(value, property):
                    setattr(obj, attr, property(
                        _guarded(value.fget) if value.fget else None, value.fset, value.fdel,
                        value.__doc__))
                elif callable(value):
                    setattr(obj, attr, _guarded(value))
        elif callable(obj):
            setattr(module, name, _guarded(obj))


_guard_all()
