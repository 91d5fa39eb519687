"""Exceptions raised by persys_plan.

Every error of the input (a spec, an edge list, a certificate, an argument)
is an :class:`InputError`, which is also a :class:`ValueError`, and carries
where the problem is (``origin``, ``line``, ``column``), what was expected
(``detail``) and how to fix it (``hint``). ``str(error)`` is the same
message the command line prints.
"""

from __future__ import annotations

from typing import Optional

__all__ = ["PersysError", "InputError", "LimitError", "SolverError", "InternalError"]


class PersysError(Exception):
    """Base class of every persys_plan error."""


class InputError(PersysError, ValueError):
    """Bad input: a file, a name, an argument or a limit.

    Attributes:
        origin: the input's name (a file path, ``"<string>"`` for YAML text,
            or the argument's name such as ``"exclude"``).
        line: 1-based line of the problem, when known.
        column: 1-based column, when known.
        detail: what is wrong and what was expected (without location).
        hint: how to fix it, when there is something useful to say.
        kind: ``"io"``, ``"syntax"``, ``"invalid"`` or ``"limit"``.
    """

    def __init__(
        self,
        message: str,
        *,
        origin: Optional[str] = None,
        line: Optional[int] = None,
        column: Optional[int] = None,
        detail: Optional[str] = None,
        hint: Optional[str] = None,
        kind: Optional[str] = None,
    ) -> None:
        super().__init__(message)
        self.origin = origin
        self.line = line
        self.column = column
        self.detail = detail if detail is not None else message
        self.hint = hint
        self.kind = kind

    @property
    def file(self) -> Optional[str]:
        """The input's name (alias of ``origin``)."""
        return self.origin


class LimitError(InputError):
    """The input would exceed an explicit size limit (see docs/limits.md);
    the hint names the argument that raises it."""


class SolverError(PersysError, RuntimeError):
    """The MILP or LP solver failed and left no answer."""


class InternalError(PersysError, RuntimeError):
    """A result failed its own check: a bug in persys-plan. Please report
    it with the input."""
