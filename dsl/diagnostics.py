"""Diagnostics: what the parser and verifier say about a plan.

A :class:`Diagnostic` carries a stable code (see :mod:`.codes`), its severity,
a message, a JSON Pointer (RFC 6901) into the document as it was written, the
0-based step index (``None`` for the whole document), an optional hint, and the
1-based line and column of the offending JSON value.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from .codes import Severity, severity_of


@dataclass(frozen=True)
class Diagnostic:
    """One finding about a plan."""

    code: str
    severity: Severity
    message: str
    pointer: str = ""
    step: int | None = None
    hint: str | None = None
    line: int | None = None
    column: int | None = None

    @property
    def is_error(self) -> bool:
        """True for an error (the plan is refused)."""
        return self.severity is Severity.ERROR

    def at(self, line: int | None, column: int | None) -> Diagnostic:
        """A copy placed at ``line``, ``column`` (1-based)."""
        return replace(self, line=line, column=column)

    def as_dict(self) -> dict[str, object]:
        """Plain-JSON form (the linter's ``json`` format)."""
        return {
            "code": self.code,
            "severity": self.severity.value,
            "message": self.message,
            "pointer": self.pointer,
            "step": self.step,
            "line": self.line,
            "column": self.column,
            "hint": self.hint,
        }


def diag(code: str, message: str, *, pointer: str = "", step: int | None = None, hint: str | None = None) -> Diagnostic:
    """A diagnostic with the severity the code table fixes for ``code``."""
    return Diagnostic(code=code, severity=severity_of(code), message=message, pointer=pointer, step=step, hint=hint)


def has_errors(diagnostics: list[Diagnostic]) -> bool:
    """True when any diagnostic is an error."""
    return any(d.is_error for d in diagnostics)


def sort_key(d: Diagnostic) -> tuple[int, int, int, str]:
    """Document order: by line and column when known, else by step, then code."""
    return (d.line if d.line is not None else 10**9, d.column or 0, d.step if d.step is not None else -1, d.code)
