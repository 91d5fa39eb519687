"""persys_plan: design-time diagnosability planning for perception systems.

Describe perception modules, their rates and candidate consistency tests in
a YAML spec; persys_plan unrolls it into a temporal diagnostic graph (PMC
model: a fault-free tester tells the truth, a faulty one may say anything),
computes the diagnosability kappa exactly with a certificate, plans the
cheapest test set reaching a target kappa (proven optimal), and identifies
faulty executions from syndromes at run time. The engines are the Rust
library's; this package is a thin layer over them, and every result equals
the command line's ``--json`` document for the same inputs.

>>> import persys_plan as pp
>>> spec = pp.Spec.from_yaml("specs/av-stack.yaml")          # doctest: +SKIP
>>> pp.kappa(spec).kappa                                      # doctest: +SKIP
3
>>> design = pp.plan(spec, target_kappa=2)                    # doctest: +SKIP
>>> design.status, design.cost                                # doctest: +SKIP
(<PlanStatus.OPTIMAL: 'optimal'>, 26.0)
"""

from . import _native
from .api import (
    Graph,
    Identifier,
    SimulationRows,
    Spec,
    budget,
    kappa,
    pareto,
    plan,
    report,
    delays,
    risk,
    simulate,
    verify,
)
from .errors import InputError, InternalError, LimitError, PersysError, SolverError
from .results import (
    BudgetAnswer,
    BudgetResult,
    CriticalTest,
    Identification,
    IdentStatus,
    KappaResult,
    LocalDiagnosability,
    LocalFigure,
    MilpReport,
    Ties,
    Pareto,
    ParetoPoint,
    Plan,
    PlanStatus,
    Delays,
    Report,
    Risk,
    SelectedTest,
    Validation,
    ValidationRow,
    Verification,
    Witness,
)

__version__ = _native.version()

__all__ = [
    "Spec",
    "Graph",
    "Identifier",
    "SimulationRows",
    "kappa",
    "plan",
    "pareto",
    "budget",
    "simulate",
    "report",
    "verify",
    "risk",
    "Risk",
    "delays",
    "Delays",
    "PersysError",
    "InputError",
    "LimitError",
    "SolverError",
    "InternalError",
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
    "MilpReport",
    "Ties",
    "Plan",
    "ParetoPoint",
    "Pareto",
    "BudgetResult",
    "Identification",
    "Verification",
    "Report",
    "__version__",
]
