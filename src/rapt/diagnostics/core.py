"""Spans, diagnostics and the collector that travels through the pipeline."""
from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from typing import Iterator, NamedTuple

from rapt.diagnostics.codes import Code


class Span(NamedTuple):
    """A region of the source: 1-based line and column, end exclusive.

    A NamedTuple, not a dataclass: every AST node has one, and this is twice as cheap
    to make; it is immutable, ordered and hashable all the same."""

    line: int
    column: int
    end_line: int
    end_column: int

    @staticmethod
    def at(line: int, column: int, length: int = 1) -> "Span":
        return Span(line, column, line, column + max(length, 1))


class Severity(Enum):
    ERROR = "error"
    WARNING = "warning"
    NOTE = "note"


@dataclass(frozen=True, slots=True)
class Diagnostic:
    severity: Severity
    code: Code
    message: str
    span: Span | None
    notes: tuple[tuple[str, Span | None], ...] = ()

    def to_json(self) -> dict[str, object]:
        out: dict[str, object] = {
            "severity": self.severity.value,
            "code": self.code.value,
            "line": self.span.line if self.span else None,
            "column": self.span.column if self.span else None,
            "message": self.message,
        }
        if self.notes:
            out["notes"] = [
                {"message": m, "line": s.line if s else None, "column": s.column if s else None}
                for m, s in self.notes
            ]
        return out


@dataclass
class Diagnostics:
    """Collects diagnostics for one source text, in the order reported."""

    source: str = ""
    filename: str = "<input>"
    items: list[Diagnostic] = field(default_factory=list)

    def report(
        self,
        severity: Severity,
        code: Code,
        span: Span | None,
        *,
        notes: tuple[tuple[str, Span | None], ...] = (),
        **args: object,
    ) -> Diagnostic:
        return self._add(Diagnostic(severity, code, code.format(**args), span, notes))

    def error(self, code: Code, span: Span | None, **args: object) -> Diagnostic:
        return self._add(Diagnostic(Severity.ERROR, code, code.format(**args), span))

    def warning(self, code: Code, span: Span | None, **args: object) -> Diagnostic:
        return self._add(Diagnostic(Severity.WARNING, code, code.format(**args), span))

    def _add(self, diag: Diagnostic) -> Diagnostic:
        self.items.append(diag)
        return diag

    @property
    def has_errors(self) -> bool:
        return any(d.severity is Severity.ERROR for d in self.items)

    @property
    def errors(self) -> list[Diagnostic]:
        return [d for d in self.items if d.severity is Severity.ERROR]

    @property
    def warnings(self) -> list[Diagnostic]:
        return [d for d in self.items if d.severity is Severity.WARNING]

    def sorted(self) -> list[Diagnostic]:
        return sorted(
            self.items,
            key=lambda d: (d.span.line, d.span.column) if d.span else (10**9, 0),
        )

    def __iter__(self) -> Iterator[Diagnostic]:
        return iter(self.items)

    def __len__(self) -> int:
        return len(self.items)
