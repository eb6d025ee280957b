"""Spans, diagnostics and the collector that travels through the pipeline."""
from __future__ import annotations

import functools
from dataclasses import field
from enum import Enum
from typing import Iterator

from rapt.diagnostics.codes import Code, Message, message_of
from rapt.records import record


_FIELD = 32                      # bits per field of a packed Span
_MASK = (1 << _FIELD) - 1
_COLUMN_SHIFT = 2 * _FIELD       # where a packed Span's column starts


class Span(int):
    """A region of the source: 1-based line and column, end exclusive.

    Packed in one int, the fields of `_FIELD` bits each, most significant first (line,
    column, end_line, end_column), so spans order, compare and hash as those tuples do.
    An int rather than a tuple because a model keeps one per feature and statement: a
    packed span is 48 bytes, where a 4-tuple is 80 and its line number another 32.

    This module alone knows the packing. Code that makes many spans of one line (the
    parser's fast path) builds them from parts, without Span()'s range checks:
    ``packed_span(line_bits(n) | column_bits(c, e))`` is ``Span(n, c, n, e)`` (1-based
    columns) and ``packed_span(line_bits(n) | slice_bits(s, e))`` is ``Span(n, s + 1, n,
    e + 1)`` (a 0-based slice of the line, as a regular expression's match gives it)."""

    __slots__ = ()

    def __new__(cls, line: int, column: int, end_line: int, end_column: int) -> "Span":
        every = line | column | end_line | end_column   # negative if one is, >= 2**_FIELD if one is
        if every < 0 or every >> _FIELD:
            raise ValueError(f"span field out of range: {(line, column, end_line, end_column)}")
        return int.__new__(cls, (((line << _FIELD | column) << _FIELD | end_line) << _FIELD) | end_column)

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

    @property
    def columns(self) -> int:
        """The column bits of this span (see `column_bits`): with another line's bits,
        the same columns on that line."""
        return int(self) & _COLUMNS

    def to(self, other: "Span") -> "Span":
        """From the start of this span to the end of `other`.

        >>> Span(1, 3, 1, 5).to(Span(2, 1, 2, 4))
        Span(1, 3, 2, 4)
        """
        return int.__new__(Span, (int(self) & _START) | (int(other) & _END))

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
        """`length` characters (at least one) from the 1-based `column` of `line`."""
        return Span(line, column, line, column + max(length, 1))


_START = ((1 << (2 * _FIELD)) - 1) << (2 * _FIELD)   # line and column
_END = (1 << (2 * _FIELD)) - 1                       # end_line and end_column
_COLUMNS = (_MASK << _COLUMN_SHIFT) | _MASK          # column and end_column


# The Span of a packed value, without Span()'s range checks: for code that makes many spans
# from parts it knows are good (`line_bits` | `column_bits` or `slice_bits`). A partial of
# the C constructor, so no Python-level call.
packed_span = functools.partial(int.__new__, Span)


def line_bits(line: int) -> int:
    """The line part of a span that starts and ends on the 1-based `line`."""
    return (line << (3 * _FIELD)) | (line << _FIELD)


def column_bits(column: int, end_column: int) -> int:
    """The column part of a span on one line, from the 1-based `column` to `end_column`
    (exclusive, 1-based too)."""
    return (column << _COLUMN_SHIFT) | end_column


def slice_bits(start: int, end: int) -> int:
    """The column part of the span of ``text[start:end]``, a 0-based, end-exclusive slice
    of a line (`re.Match.span()`): columns start + 1 to end + 1. The one place where a
    0-based position becomes a column.

    >>> packed_span(line_bits(3) | slice_bits(0, 4)) == Span(3, 1, 3, 5)
    True
    """
    return ((start + 1) << _COLUMN_SHIFT) | (end + 1)


class Severity(Enum):
    ERROR = "error"
    WARNING = "warning"
    NOTE = "note"


@record(frozen=True, slots=True)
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


@record
class Diagnostics:
    """Collects diagnostics for one source text, in the order reported."""

    source: str = ""
    filename: str = "<input>"
    items: list[Diagnostic] = field(default_factory=list)

    def report(
        self,
        severity: Severity,
        message: Message,
        span: Span | None,
        /,
        *,
        notes: tuple[tuple[str, Span | None], ...] = (),
        **args: object,
    ) -> Diagnostic:
        """Report `message` (a registered Message) filled with `args`; `notes` are
        (text, span) pairs, each text a registered `Text` formatted."""
        m = message_of(message)
        return self._add(Diagnostic(severity, m.code, m.format(**args), span, notes))

    def error(self, message: Message, span: Span | None, /, **args: object) -> Diagnostic:
        m = message_of(message)
        return self._add(Diagnostic(Severity.ERROR, m.code, m.format(**args), span))

    def warning(self, message: Message, span: Span | None, /, **args: object) -> Diagnostic:
        m = message_of(message)
        return self._add(Diagnostic(Severity.WARNING, m.code, m.format(**args), span))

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
