"""`TOLER/ length [, angle]`: the program's tolerance, checked.

One per program (`duplicate-toler`; a TOLER/ that did not parse counts as the first),
before the first relation (`toler-late`), each number > 0 (`bad-tolerance`). Solving
applies it (rapt.solve.task_tolerance).

>>> from rapt.diagnostics import Diagnostics
>>> from rapt.syntax import ast as A
>>> s = Span(1, 1, 1, 2)
>>> toler_decl(A.TolerStmt(A.Number(0.001, s), None, s, "TOLER/ 0.001"), None, None, Diagnostics())
ToleranceDecl(length=0.001, angle=None, span=Span(1, 1, 1, 2))
"""
from __future__ import annotations

from typing import Iterable

from rapt.diagnostics import Diagnostics, Severity, Span
from rapt.diagnostics import codes as msg
from rapt.model.model import ToleranceDecl
from rapt.syntax import ast as A

__all__ = ["first_relation", "toler_decl"]


def first_relation(statements: Iterable[object]) -> Span | None:
    """The span of the first relation among `statements` (the builder's waiting ones), if any."""
    return next((s.span for s in statements if isinstance(s, (A.RelationStmt, A.RelationLine))), None)


def toler_decl(s: A.TolerStmt, first: Span | None, late: Span | None, diags: Diagnostics) -> ToleranceDecl | None:
    """The tolerance `s` declares, or None when reported. `first` is the span of an earlier
    TOLER/ statement, `late` that of the first relation before `s` (None: none)."""
    if first is not None:
        diags.report(Severity.ERROR, msg.DUPLICATE_TOLER, s.span, notes=((msg.FIRST_TOLER.format(), first),),
                     line=first.line)
        return None
    ok = late is None
    if late is not None:
        diags.report(Severity.ERROR, msg.TOLER_LATE, s.span, notes=((msg.FIRST_RELATION.format(), late),),
                     line=late.line)
    for n in (s.length, s.angle):
        if n is not None and not n.value > 0:
            diags.error(msg.BAD_TOLERANCE, n.span, value=A.format_number(n.value))
            ok = False
    return ToleranceDecl(s.length.value, None if s.angle is None else s.angle.value, s.span) if ok else None
