"""Result types: frozen dataclasses over the command line's JSON documents
(and :class:`Identification`, a native frozen class for the per-call path).

Each result keeps the document it was built from (``result.document``, the
same dict ``persys-plan ... --json`` prints, timing included) and reads its
fields from it, so a Python result and the CLI's output for the same inputs
agree field by field. The field docs say what each number means; the
statuses are enums whose values are the JSON spellings.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Optional, Tuple

from . import _native

__all__ = [
    "PlanStatus",
    "IdentStatus",
    "BudgetAnswer",
    "Witness",
    "LocalFigure",
    "LocalDiagnosability",
    "CriticalTest",
    "KappaResult",
    "SelectedTest",
    "ValidationRow",
    "Validation",
    "Plan",
    "ParetoPoint",
    "Pareto",
    "BudgetResult",
    "Identification",
    "Verification",
    "Report",
]


class PlanStatus(str, enum.Enum):
    """How a planning run ended."""

    #: The design is the cheapest reaching the target, proven optimal.
    OPTIMAL = "optimal"
    #: No set of allowed tests reaches the target; ``max_kappa`` says
    #: how far they go.
    UNREACHABLE = "unreachable"
    #: The time limit stopped the MILP: the design (if any) reaches the
    #: target but is not proven cheapest.
    TIME_LIMIT = "time_limit"
    #: A solver failed; see ``solver_error``.
    SOLVER_ERROR = "solver_error"


class IdentStatus(str, enum.Enum):
    """What an identification under the bound T concluded."""

    #: Exactly one consistent fault set of at most T executions exists.
    IDENTIFIED = "identified"
    #: Several do; ``certainly_faulty`` and ``undetermined`` say what is known.
    AMBIGUOUS = "ambiguous"
    #: No consistent set of at most T executions: more than T are faulty.
    EXCEEDS_BOUND = "exceeds_bound"
    #: The search cap was reached: nothing is concluded.
    SEARCH_LIMIT = "search_limit"


class BudgetAnswer(str, enum.Enum):
    """How exact a budget answer is."""

    #: The design's kappa is the largest reachable within the budget.
    LARGEST = "largest"
    #: At least the design's kappa; from ``unknown_from`` on, unknown (time limit).
    AT_LEAST = "at_least"
    #: The required tests alone cost more than the budget.
    OVER_BUDGET = "over_budget"


@dataclass(frozen=True)
class Witness:
    """Two fault sets of at most kappa + 1 executions that no fault-free
    tester tells apart: why kappa is not higher."""

    f1: Tuple[str, ...]
    f2: Tuple[str, ...]

    @classmethod
    def from_json(cls, d: Optional[Dict[str, Any]]) -> Optional["Witness"]:
        if d is None:
            return None
        return cls(tuple(d["f1"]), tuple(d["f2"]))


@dataclass(frozen=True)
class LocalFigure:
    """kappa of one execution or module, with the set that limits it."""

    name: str
    kappa: int
    witness: Tuple[str, ...]


@dataclass(frozen=True)
class LocalDiagnosability:
    """Local diagnosability: every execution's and module's own kappa."""

    nodes: Tuple[LocalFigure, ...]
    modules: Tuple[LocalFigure, ...]

    @classmethod
    def from_json(cls, d: Optional[Dict[str, Any]]) -> Optional["LocalDiagnosability"]:
        if d is None:
            return None

        def figs(rows: List[Dict[str, Any]]) -> Tuple[LocalFigure, ...]:
            return tuple(
                LocalFigure(r["name"], r["kappa"], tuple(r.get("witness", []))) for r in rows
            )

        return cls(figs(d["nodes"]), figs(d["modules"]))

    def weakest_modules(self) -> List[LocalFigure]:
        """The modules with the smallest local kappa (the weak spots)."""
        if not self.modules:
            return []
        low = min(m.kappa for m in self.modules)
        return [m for m in self.modules if m.kappa == low]


@dataclass(frozen=True)
class CriticalTest:
    """A candidate test whose loss lowers kappa."""

    name: str
    kappa_without: int


@dataclass(frozen=True, repr=False)
class KappaResult:
    """Exact diagnosability of a graph, with its certificate."""

    #: kappa: every set of at most this many faulty executions is
    #: identified uniquely from any syndrome (PMC model).
    kappa: Optional[int]
    nodes: int
    edges: int
    method: str
    fault_model: str
    upper_bound: Optional[int]
    lower_bound: Optional[int]
    witness: Optional[Witness]
    limiting_nodes: Tuple[str, ...]
    local: Optional[LocalDiagnosability]
    critical_tests: Optional[Tuple[CriticalTest, ...]]
    kappa_one_test_lost: Optional[int]
    kappa_one_outcome_missing: Optional[int]
    #: The two-sided certificate file (``kappa(..., certificate=True)``),
    #: checkable by ``persys-plan verify`` and ``tools/check_certificate.py``.
    certificate: Optional[Dict[str, Any]] = field(default=None, repr=False)
    document: Dict[str, Any] = field(default_factory=dict, repr=False, compare=False)

    @classmethod
    def from_json(
        cls, d: Dict[str, Any], certificate: Optional[Dict[str, Any]] = None
    ) -> "KappaResult":
        crit = d.get("critical_tests")
        return cls(
            kappa=d.get("kappa"),
            nodes=d["nodes"],
            edges=d["edges"],
            method=d["method"],
            fault_model=d["fault_model"],
            upper_bound=d.get("upper_bound"),
            lower_bound=d.get("lower_bound"),
            witness=Witness.from_json(d.get("witness")),
            limiting_nodes=tuple(d.get("limiting_nodes") or ()),
            local=LocalDiagnosability.from_json(d.get("local")),
            critical_tests=None
            if crit is None
            else tuple(CriticalTest(c["name"], c["kappa_without"]) for c in crit),
            kappa_one_test_lost=d.get("kappa_one_test_lost"),
            kappa_one_outcome_missing=d.get("kappa_one_outcome_missing"),
            certificate=certificate,
            document=d,
        )

    @property
    def syndrome(self) -> Optional[List[Dict[str, Any]]]:
        """The witness pair's common syndrome (``show_syndrome=True``)."""
        return self.document.get("syndrome")

    @property
    def windows(self) -> Optional[Dict[str, Any]]:
        """kappa in every window a running monitor evaluates (``alignment``,
        ``hyperperiod_s``, ``count``, ``worst``, ``start_kappa``,
        ``per_window``); ``None`` for an edge list, or when not computed."""
        return self.document.get("windows")

    @property
    def witness_offset_s(self) -> Optional[float]:
        """The offset of the window the witness pair and its syndrome are
        named in (the worst window), for ``Identifier(..., offset=...)``;
        ``None`` when it is the start-up window or the input has no
        schedule."""
        w = self.windows
        if not w or w.get("alignment") == "start" or w.get("hyperperiod_s") is None:
            return None
        off = w["worst"]["offset_s"]
        return None if off == 0 else float(off)

    def to_dict(self) -> Dict[str, Any]:
        """The ``kappa --json`` document."""
        return self.document

    def __repr__(self) -> str:
        parts = [f"kappa={self.kappa}", f"nodes={self.nodes}", f"edges={self.edges}",
                 f"fault_model={self.fault_model!r}", f"witness={self.witness!r}"]
        if self.local is not None:
            weak = ", ".join(f"{m.name}={m.kappa}" for m in self.local.weakest_modules())
            parts.append(f"local=<{len(self.local.nodes)} nodes, weakest {weak}>")
        if self.critical_tests is not None:
            parts.append(f"critical_tests={[c.name for c in self.critical_tests]}")
            parts.append(f"kappa_one_test_lost={self.kappa_one_test_lost}")
        if self.certificate is not None:
            parts.append("certificate=<two-sided>")
        return f"KappaResult({', '.join(parts)})"


@dataclass(frozen=True)
class SelectedTest:
    """A test of a design."""

    name: str
    cost: float
    kind: Optional[str]
    required: bool


def _selected(rows: List[Dict[str, Any]]) -> Tuple[SelectedTest, ...]:
    return tuple(
        SelectedTest(r["name"], r["cost"], r.get("kind"), r.get("required", False)) for r in rows
    )


@dataclass(frozen=True)
class ValidationRow:
    """Synthetic syndromes with one fault count."""

    faults: int
    trials: int
    detected: int
    exact: int
    ambiguous: int
    wrong: int
    exceeds_bound: int
    search_limit: int
    partner_found: int

    @classmethod
    def from_json(cls, r: Dict[str, Any]) -> "ValidationRow":
        return cls(*(r[k] for k in cls.__dataclass_fields__))


@dataclass(frozen=True)
class Validation:
    """A design's validation on synthetic syndromes: within kappa every
    syndrome must be identified exactly; beyond it, what happens (flagged
    or confidently wrong when the monitor assumes at most kappa faults;
    identifiable or not when it knows the fault count)."""

    seed: int
    trials: int
    design_kappa: int
    passed: bool
    within: Tuple[ValidationRow, ...]
    beyond: Tuple[ValidationRow, ...]
    beyond_at_fault_count: Tuple[ValidationRow, ...]

    @classmethod
    def from_json(cls, d: Optional[Dict[str, Any]]) -> Optional["Validation"]:
        if d is None:
            return None
        rows = lambda k: tuple(ValidationRow.from_json(r) for r in d.get(k, []))  # noqa: E731
        return cls(
            d["seed"],
            d["trials"],
            d["design_kappa"],
            d["passed"],
            rows("within"),
            rows("beyond"),
            rows("beyond_at_fault_count"),
        )


@dataclass(frozen=True)
class MilpReport:
    """What HiGHS reported about a plan's last MILP, in its own words (not
    recomputed): ``best_bound`` is a lower bound on every design reaching
    the target, within HiGHS's tolerances."""

    #: ``optimal``, or the limit that stopped HiGHS (``time_limit``, ...).
    status: str
    #: Cost of HiGHS's incumbent (None without one).
    objective: Optional[float]
    #: HiGHS's best (dual) bound, rounded down to 6 decimals.
    best_bound: Optional[float]
    #: Relative gap ``|objective - best_bound| / |objective|`` (None when undefined).
    gap: Optional[float]
    #: Branch-and-bound nodes.
    nodes: int

    @classmethod
    def from_json(cls, d: Optional[Dict[str, Any]]) -> Optional["MilpReport"]:
        if d is None:
            return None
        return cls(d["status"], d.get("objective"), d.get("best_bound"), d.get("gap"), d["nodes"])


@dataclass(frozen=True)
class Ties:
    """The designs sharing an optimal design's cost (docs/guide.md, Ties)."""

    #: Designs of this cost found, this one included.
    designs: int
    #: The count stopped at its limit (or the time limit): there may be more.
    at_least: bool
    #: The design is proven the first of its cost in test order: of two
    #: designs of equal cost, the one that leaves out the last-listed test
    #: where they differ.
    first_in_test_order: bool

    @classmethod
    def from_json(cls, d: Optional[Dict[str, Any]]) -> Optional["Ties"]:
        if d is None:
            return None
        return cls(d["designs"], d["at_least"], d["first_in_test_order"])


@dataclass(frozen=True, repr=False)
class Plan:
    """The cheapest test set reaching a target kappa."""

    status: PlanStatus
    target_kappa: int
    #: Total cost of the design (None when unreachable).
    cost: Optional[float]
    #: The LP relaxation's bound: no design reaching the target costs less.
    lp_bound: Optional[float]
    #: The design's exact kappa (at least the target).
    kappa: Optional[int]
    selected_tests: Tuple[SelectedTest, ...]
    robust: bool
    fault_model: str
    #: The largest kappa the allowed tests reach together (when unreachable,
    #: or at the time limit without a design).
    max_kappa: Optional[int]
    #: Robust and unreachable although the allowed tests together reach the
    #: target: the largest kappa they keep after losing any one of them.
    max_robust_kappa: Optional[int]
    #: Robust and unreachable although the allowed tests together reach the
    #: target: ``{"name", "kappa"}`` of the test whose loss breaks it
    #: (``witness`` is then the pair no other allowed test separates).
    lost_test: Optional[Dict[str, Any]]
    witness: Optional[Witness]
    solver: str
    solver_error: Optional[str]
    validation: Optional[Validation]
    #: HiGHS's report on the last MILP (None when no MILP ran, e.g. target 0).
    milp: Optional[MilpReport]
    #: For an optimal design: the other designs of its cost (None otherwise).
    ties: Optional[Ties]
    #: The largest proven lower bound on any design's cost: ``lp_bound`` and
    #: the best bound of each MILP round (at most ``cost``). Under a time
    #: limit, how far above the optimum the design can be.
    lower_bound: Optional[float] = None
    #: The design's two-sided certificate file (``certificate=True``).
    certificate: Optional[Dict[str, Any]] = field(default=None, repr=False)
    #: The design as a spec (``export_design=True``); every function accepts it.
    design_yaml: Optional[str] = field(default=None, repr=False)
    document: Dict[str, Any] = field(default_factory=dict, repr=False, compare=False)

    @classmethod
    def from_json(
        cls,
        d: Dict[str, Any],
        certificate: Optional[Dict[str, Any]] = None,
        design_yaml: Optional[str] = None,
    ) -> "Plan":
        return cls(
            status=PlanStatus(d["status"]),
            target_kappa=d["target_kappa"],
            cost=d.get("cost"),
            lp_bound=d.get("lp_bound"),
            lower_bound=d.get("cost_lower_bound"),
            kappa=d.get("kappa"),
            selected_tests=_selected(d.get("selected_tests") or []),
            robust=d.get("robust", False),
            fault_model=d.get("fault_model", "execution"),
            max_kappa=d.get("max_kappa"),
            max_robust_kappa=d.get("max_robust_kappa"),
            lost_test=d.get("lost_test"),
            witness=Witness.from_json(d.get("witness")),
            solver=d.get("solver", "highs"),
            solver_error=d.get("solver_error"),
            validation=Validation.from_json(d.get("validation")),
            milp=MilpReport.from_json(d.get("milp")),
            ties=Ties.from_json(d.get("ties")),
            certificate=certificate,
            design_yaml=design_yaml,
            document=d,
        )

    @property
    def optimal(self) -> bool:
        """The design is proven cheapest."""
        return self.status is PlanStatus.OPTIMAL

    @property
    def test_names(self) -> List[str]:
        """Names of the selected tests."""
        return [t.name for t in self.selected_tests]

    @property
    def windows(self) -> Optional[Dict[str, Any]]:
        """The design's kappa in every window a running monitor evaluates
        (``alignment``, ``hyperperiod_s``, ``count``, ``worst``,
        ``start_kappa``, ``per_window``); see docs/json.md."""
        return self.document.get("windows")

    @property
    def design_critical(self) -> Optional[Dict[str, Any]]:
        """With ``plan(..., critical=True)``: the design's tests whose loss
        lowers its kappa (``critical_tests``), and its kappa with any one
        test lost or outcome missing."""
        return self.document.get("design_critical")

    def to_dict(self) -> Dict[str, Any]:
        """The ``--target-kappa K --json`` document."""
        return self.document

    def __repr__(self) -> str:
        v = "not run" if self.validation is None else (
            "passed" if self.validation.passed else "FAILED")
        extra = f", max_kappa={self.max_kappa}" if self.max_kappa is not None else ""
        return (f"Plan(status={self.status.value}, target_kappa={self.target_kappa}, "
                f"cost={self.cost}, lp_bound={self.lp_bound}, kappa={self.kappa}, "
                f"tests={len(self.selected_tests)}, robust={self.robust}{extra}, "
                f"validation={v})")


@dataclass(frozen=True, repr=False)
class ParetoPoint:
    """The cheapest design for one target kappa."""

    target_kappa: int
    status: PlanStatus
    cost: Optional[float]
    lp_bound: Optional[float]
    kappa: Optional[int]
    selected_tests: Tuple[SelectedTest, ...]
    #: For an optimal row: the other designs of its cost (the design is the
    #: one ``plan`` returns for this target).
    ties: Optional[Ties] = None
    #: The largest proven lower bound on this target's cost (at most
    #: ``cost``; the same number as ``Plan.lower_bound``).
    lower_bound: Optional[float] = None

    def __repr__(self) -> str:
        return (f"ParetoPoint(target_kappa={self.target_kappa}, status={self.status.value}, "
                f"cost={self.cost}, kappa={self.kappa}, tests={len(self.selected_tests)})")


@dataclass(frozen=True, repr=False)
class Pareto:
    """Minimum cost for every kappa from 0 to the largest reachable."""

    name: str
    max_kappa: int
    robust: bool
    fault_model: str
    points: Tuple[ParetoPoint, ...]
    document: Dict[str, Any] = field(default_factory=dict, repr=False, compare=False)

    @classmethod
    def from_json(cls, d: Dict[str, Any]) -> "Pareto":
        pts = []
        for r in d["pareto"]:
            pts.append(
                ParetoPoint(
                    r["target_kappa"],
                    PlanStatus(r["status"]),
                    r.get("cost"),
                    r.get("lp_bound"),
                    r.get("kappa"),
                    _selected(r.get("selected_tests") or []),
                    Ties.from_json(r.get("ties")),
                    r.get("cost_lower_bound"),
                )
            )
        return cls(d["name"], d["max_kappa"], d.get("robust", False), d["fault_model"], tuple(pts), d)

    def __iter__(self):  # type: ignore[no-untyped-def]
        return iter(self.points)

    def __len__(self) -> int:
        return len(self.points)

    def __getitem__(self, i: int) -> ParetoPoint:
        return self.points[i]

    def to_dict(self) -> Dict[str, Any]:
        """The ``--pareto --json`` document."""
        return self.document

    def __repr__(self) -> str:
        pts = ", ".join(f"{p.target_kappa}: {p.cost}" for p in self.points)
        return f"Pareto(name={self.name!r}, robust={self.robust}, cost_by_kappa={{{pts}}})"


@dataclass(frozen=True)
class BudgetResult:
    """The largest kappa reachable within a cost, with its cheapest design."""

    budget: float
    answer: BudgetAnswer
    #: The design (None when the required tests alone are over budget).
    plan: Optional[Plan]
    #: From this kappa on the answer is unknown (time limit), if set.
    unknown_from: Optional[int]
    #: Cost of the required tests (when over budget).
    required_cost: Optional[float]
    document: Dict[str, Any] = field(default_factory=dict, repr=False, compare=False)

    @classmethod
    def from_json(cls, d: Dict[str, Any]) -> "BudgetResult":
        if d.get("status") == "over_budget":
            return cls(d["budget"], BudgetAnswer.OVER_BUDGET, None, None, d["required_cost"], d)
        b = d["budget"]
        return cls(
            b["budget"], BudgetAnswer(b["answer"]), Plan.from_json(d), b.get("unknown_from"), None, d
        )

    @property
    def kappa(self) -> Optional[int]:
        """The design's kappa."""
        return None if self.plan is None else self.plan.kappa

    def to_dict(self) -> Dict[str, Any]:
        """The ``--budget C --json`` document."""
        return self.document


#: Which executions are faulty, under the bound T (at most T faulty): the
#: result of :meth:`persys_plan.Identifier.identify`. A native class, so
#: that a monitor loop's call builds one object: its fields (``status``,
#: ``detected``, ``conclusion``, ``faulty``, ``certainly_faulty``,
#: ``undetermined``, ``candidates``, ``candidates_truncated``, ``bound``,
#: ``kappa``, ``algorithm``, ``missing_outcomes``, ``search_nodes``,
#: ``identify_s``) become Python objects when read, and ``document`` (the
#: ``identify --json`` document) is built on first use. It is frozen,
#: compares and hashes by its fields but ``identify_s``, pickles as its
#: document, and :meth:`Identification.from_json` reads it back from one.
Identification = _native.Identification


def _identification_fields(d: Dict[str, Any]) -> Tuple[Any, ...]:
    """The fields of an :class:`Identification` read from its
    ``identify --json`` document, in the native class's order."""
    return (
        IdentStatus(d["status"]),
        d["detected"],
        d["conclusion"],
        tuple(d["faulty"]),
        tuple(d["certainly_faulty"]),
        tuple(d["undetermined"]),
        tuple(tuple(c) for c in d["candidates"]),
        d["candidates_truncated"],
        d["bound"],
        d["kappa"],
        d["algorithm"],
        d["missing_outcomes"],
        d["search_nodes"],
        d["timing"]["identify_s"],
    )


@dataclass(frozen=True)
class Verification:
    """A certificate file checked by the library's checker."""

    valid: bool
    kappa: Optional[int]
    nodes: Optional[int]
    edges: Optional[int]
    #: The first violation, in words (when invalid).
    violation: Optional[str]
    document: Dict[str, Any] = field(default_factory=dict, repr=False, compare=False)

    def __bool__(self) -> bool:
        return self.valid


@dataclass(frozen=True)
class Delays:
    """When each fault is decided (docs/theory.md §15): per module the
    worst detection and identification delays over the evaluated windows,
    against its FTTI."""

    #: The bound K.
    bound: int
    #: One dict per module: ``name``, ``period_s``, ``detection_s``,
    #: ``identification_s`` (``None``: never, see ``never_reason``),
    #: ``worst_execution``, ``worst_window_offset_s``, ``ftti_s``,
    #: ``margin_s``, ``margin_percent``, ``passes``.
    modules: List[Dict[str, Any]]
    #: Every module with an FTTI meets it.
    passes: bool
    document: Dict[str, Any] = field(default_factory=dict, repr=False, compare=False)

    def module(self, name: str) -> Dict[str, Any]:
        """The row of module ``name``."""
        for m in self.modules:
            if m["name"] == name:
                return m
        raise KeyError(name)

    @classmethod
    def from_json(cls, doc: Dict[str, Any]) -> "Delays":
        return cls(bound=doc["bound"], modules=list(doc["modules"]), passes=doc["passes"],
                   document=doc)


@dataclass(frozen=True)
class Risk:
    """kappa as a rate per hour (docs/theory.md §14), under the
    independence assumption every figure states in ``assumptions``."""

    #: kappa over the windows the monitor evaluates.
    kappa: int
    #: Evaluations per hour counted in every rate.
    evaluations_per_hour: float
    #: One dict per bound 0..kappa+2: ``bound``, ``worst_window_p``,
    #: ``worst_window_offset_s``, ``rate_per_hour``.
    bounds: List[Dict[str, Any]]
    #: With a target rate: the smallest kappa meeting it (``None`` when no
    #: bound does, or without a target).
    kappa_needed: Optional[int]
    #: Beyond the bound: ``bound``, ``trials``, ``confidently_wrong``,
    #: ``p_wrong``, ``wilson95``, ``wrong_rate_per_hour``, ...; ``None``
    #: when not computed.
    beyond: Optional[Dict[str, Any]]
    #: The assumptions, in words.
    assumptions: List[str]
    document: Dict[str, Any] = field(default_factory=dict, repr=False, compare=False)

    def rate(self, bound: int) -> float:
        """R(bound): evaluations per hour whose window holds more than
        ``bound`` faulty nodes (union bound)."""
        for b in self.bounds:
            if b["bound"] == bound:
                return float(b["rate_per_hour"])
        raise KeyError(bound)

    @classmethod
    def from_json(cls, doc: Dict[str, Any]) -> "Risk":
        return cls(
            kappa=doc["kappa"],
            evaluations_per_hour=doc["evaluations_per_hour"],
            bounds=list(doc["bounds"]),
            kappa_needed=doc.get("kappa_needed"),
            beyond=doc.get("beyond"),
            assumptions=list(doc["assumptions"]),
            document=doc,
        )


@dataclass(frozen=True)
class Report:
    """An evidence report written to a directory."""

    out_dir: Path
    files: Tuple[Path, ...]
    #: The plan the report is about.
    plan: Plan

    @property
    def html(self) -> Path:
        return self.out_dir / "report.html"

    @property
    def markdown(self) -> Path:
        return self.out_dir / "report.md"

    @property
    def json(self) -> Path:
        return self.out_dir / "report.json"


#: Identification statuses by their spelling, for the per-call path.
_IDENT_STATUS: Dict[str, IdentStatus] = {s.value: s for s in IdentStatus}
