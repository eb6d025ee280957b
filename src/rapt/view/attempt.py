"""The best attempt at an inconsistent program: positions without the statements to blame.

When solving reports errors, the statements they name (the error's line and its notes'
lines) cannot all hold. The attempt solves the model again without the relations on those
lines, through `rapt.pipeline.solve_model` with a fresh `Diagnostics`; should that still
fail, the relations the new errors name are left out as well, until it solves or no named
relation is left to take out. The page says which lines were left out, and draws the
features of every statement the errors named in red.

>>> from rapt.pipeline import check_source
>>> src = open("examples/peg_in_hole.rapt").read().replace("FINI", "AGAINST / CAP OF PEG, TOP OF TABLE")
>>> checked = check_source(src, "conflict.rapt")
>>> from rapt.pipeline import solve_model
>>> solve_model(checked.model, checked.diagnostics) is None
True
>>> a = best_attempt(checked.model, checked.diagnostics.errors)
>>> a.solution is not None, a.left_out
(True, (36, 40))
"""
from __future__ import annotations

from dataclasses import replace
from typing import Iterable, Sequence

from rapt.diagnostics import Diagnostic, Diagnostics
from rapt.model import Model
from rapt.records import record
from rapt.vocabulary import ActionKind
from rapt.pipeline import SolveOptions, solve_model
from rapt.solve.result import Solution


@record(frozen=True, eq=False)
class Attempt:
    """`solution`: positions of the model without the relations on the `left_out` lines
    (None when even that has none); `named`: every line the errors name; `marked[k]`: the
    (body, feature) pairs of those statements in situation k (feature None: the body)."""

    solution: Solution | None
    left_out: tuple[int, ...]
    named: tuple[int, ...]
    marked: dict[int, frozenset[tuple[str, str | None]]]

    @property
    def notice(self) -> str:
        """One line for the page, saying what the positions are."""
        if self.solution is None:
            return ("no positions: even without the statements the errors name (lines "
                    f"{_lines(self.named)}) nothing solves; bodies drawn at their own frames")
        return f"best attempt: positions without line{'s' if len(self.left_out) > 1 else ''} {_lines(self.left_out)}"


def _lines(lines: Iterable[int]) -> str:
    return ", ".join(str(n) for n in lines)


def named_lines(errors: Iterable[Diagnostic]) -> set[int]:
    """The lines the errors point at: each error's own line and those of its notes."""
    out: set[int] = set()
    for d in errors:
        if d.span is not None:
            out.add(d.span.line)
        out.update(s.line for _, s in d.notes if s is not None)
    return out


def marked_features(model: Model, lines: set[int]) -> dict[int, frozenset[tuple[str, str | None]]]:
    """The features of the statements on `lines`, per situation. A relation marks its two
    features (FIX / B its body) in its situation; an action marks its feature (or its body,
    for MOVE / B, GRASP and RELEASE: its bodies) in the situations before and after it."""
    out: dict[int, set[tuple[str, str | None]]] = {}
    for r in model.relations:
        if r.span.line in lines:
            got = out.setdefault(r.situation, set())
            if r.a is not None and r.b is not None:
                got.update({(r.a.body, r.a.feature), (r.b.body, r.b.feature)})
            elif r.body is not None:
                got.add((r.body, None))
    for a in model.actions:
        if a.span.line in lines:
            if a.feature is not None:
                marks: set[tuple[str, str | None]] = {(a.feature.body, a.feature.feature)}
            else:
                parts = (a.parts or (a.other,)) if a.other and a.kind in (ActionKind.GRASP, ActionKind.RELEASE) else ()
                marks = {(a.body, None)} | {(p, None) for p in parts}
            for k in (a.situation, a.situation + 1):
                out.setdefault(k, set()).update(marks)
    return {k: frozenset(v) for k, v in out.items()}


def best_attempt(model: Model, errors: Sequence[Diagnostic], options: SolveOptions | None = None) -> Attempt:
    """Solve `model` without the relations the `errors` name (see the module's text)."""
    opts = options or SolveOptions()
    named = named_lines(errors)
    relation_lines = {r.span.line for r in model.relations}
    left_out: set[int] = set()
    blame = named
    solution = None
    while True:
        more = (blame & relation_lines) - left_out
        if not more:
            break
        left_out |= more
        sub = replace(model, relations=[r for r in model.relations if r.span.line not in left_out])
        diags = Diagnostics()
        solution = solve_model(sub, diags, opts)
        if solution is not None:
            break
        blame = named_lines(diags.errors)
    return Attempt(solution, tuple(sorted(left_out)), tuple(sorted(named)), marked_features(model, named))
