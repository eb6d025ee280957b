"""Spans, diagnostics and the collector that travels through the pipeline."""
from __future__ import annotations

import functools
from dataclasses import dataclass, field
from enum import Enum
from typing import Iterator

from rapt.diagnostics.codes import Code


_FIELD = 32                      # bits per field of a packed Span
_MASK = (1 << _FIELD) - 1
COLUMN_SHIFT = 2 * _FIELD        # where a packed Span's column starts


class Span(int):
    """A region of the source: 1-based line and column, end exclusive.

    Packed in one int, the fields of `_FIELD` bits each, most significant first (line,
    column, end_line, end_column), so spans order, compare and hash as those tuples do.
    An int rather than a tuple because a model keeps one per feature and statement: a
    packed span is 48 bytes, where a 4-tuple is 80 and its line number another 32.
    See `on_line` for making many spans of one line cheaply."""

    __slots__ = ()

    def __new__(cls, line: int, column: int, end_line: int, end_column: int) -> "Span":
        every = line | column | end_line | end_column   # negative if one is, >= 2**_FIELD if one is
        if every < 0 or every >> _FIELD:
            raise ValueError(f"span field out of range: {(line, column, end_line, end_column)}")
        return int.__new__(cls, (((line << _FIELD | column) << _FIELD | end_line) << _FIELD) | end_column)

    @staticmethod
    def on_line(line: int) -> int:
        """The line bits of a span within one line: ``packed_span(Span.on_line(n) |
        column << COLUMN_SHIFT | end_column)`` is ``Span(n, column, n, end_column)``, without
        the checks, for code that makes many spans of a line at once (the parser's fast path)."""
        return (line << (3 * _FIELD)) | (line << _FIELD)

    @property
    def line(self) -> int:
        return int(self) >> (3 * _FIELD)

    @property
    def column(self) -> int:
        return (int(self) >> (2 * _FIELD)) & _MASK

    @property
    def end_line(self) -> int:
        return (int(self) >> _FIELD) & _MASK

    @property
    def end_column(self) -> int:
        return int(self) & _MASK

    def __bool__(self) -> bool:
        return True

    def __repr__(self) -> str:
        return f"Span({self.line}, {self.column}, {self.end_line}, {self.end_column})"

    __str__ = __repr__

    def __format__(self, spec: str) -> str:
        return format(repr(self), spec)

    def __getnewargs__(self) -> tuple[int, int, int, int]:  # type: ignore[override]
        return (self.line, self.column, self.end_line, self.end_column)

    @staticmethod
    def at(line: int, column: int, length: int = 1) -> "Span":
        return Span(line, column, line, column + max(length, 1))


# The Span of a packed value, without Span()'s range checks: for code that makes many spans
# from fields it knows are good (`Span.on_line` bits | column bits). A partial of the C
# constructor, so no Python-level call.
packed_span = functools.partial(int.__new__, Span)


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
            key=lambda d: (d.span.line, d.span.column) if d.span is not None else (10**9, 0),
        )

    def __iter__(self) -> Iterator[Diagnostic]:
        return iter(self.items)

    def __len__(self) -> int:
        return len(self.items)
