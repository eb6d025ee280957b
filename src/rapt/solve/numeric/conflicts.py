"""Failures: the statements the numeric search could not satisfy together, said honestly.

Every body instance the failing statements reach (through statements) becomes an
unknown, and deletion filtering over the statements, by source line, in chunks, far
lines first, keeps the lines without which the rest can be satisfied (at most
`FILTER_LINES` lines are filtered; a larger set is named as the lines violated at the
compromise). The error names those lines and the largest violation at their
least-squares compromise, with its unit.

"Cannot satisfy" means that no fit from the warm start or the seeds reached zero: a
failed search, not a proof. So the error is `no-solution-found` ("the relations may
still be consistent"), and `inconsistent` only when the caller holds a proof
(`proven`: a complete enumeration that found no real solution, or statements among
settled bodies that the symbolic rules placed).
"""
from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from rapt.diagnostics import Diagnostics, Severity, Span
from rapt.diagnostics import codes as msg
from rapt.diagnostics.figures import violation_text
from rapt.model import Model
from rapt.solve.check import Key, Term
from rapt.solve.jacobians import Linear, linearize
from rapt.solve.numeric.levenberg import Fit, levenberg_marquardt
from rapt.solve.numeric.system import Follow, System
from rapt.solve.result import Solution


FILTER_LINES = 60     # the most lines deletion filtering works through


def report_conflict(model: Model, terms: list[Term], bad: list[Term], poses: dict[Key, np.ndarray],
                    solution: Solution, diags: Diagnostics, L: float, max_iter: int, proven: bool = False,
                    ) -> None:
    """Report a `no-solution-found` error (`inconsistent` when `proven`) naming a minimal
    set of lines among the statements connected to `bad` (see the module); `poses` is the
    warm start, `solution` gives the seeds, each fit runs at most `max_iter` iterations."""
    dist = _reach(terms, bad)
    keys = sorted(dist, key=lambda k: (k[1], k[0]))
    col = {k: i for i, k in enumerate(keys)}
    inst: dict[Key, Follow] = {k: (col[k], None) for k in keys}
    involved = [t for t in terms if any(k in dist for k in t.keys)]
    lins_all = linearize(model, involved, poses)
    # statements (by line), far from the bad ones first
    by_line: dict[int, list[int]] = {}
    for i, t in enumerate(involved):
        by_line.setdefault(t.line, []).append(i)
    far = {line: min(min(dist.get(k, 0) for k in involved[i].keys) for i in idx) for line, idx in by_line.items()}
    order = sorted(by_line, key=lambda line: (-far[line], line))
    warm = [poses[k] for k in keys]
    seeds = [solution.pose(*k) for k in keys]

    def lins_of(lines: Sequence[int]) -> list[Linear]:
        return [lins_all[i] for line in lines for i in by_line[line]]

    def fit_of(lines: Sequence[int]) -> Fit:
        system = System(lins_of(lines), inst, {}, len(keys), L)
        f = levenberg_marquardt(system, warm, max_iter=max_iter)
        if not f.ok:
            f2 = levenberg_marquardt(system, seeds, max_iter=max_iter)
            if f2.error < f.error:
                f = f2
        return f

    needed: list[int] = []
    work = list(order) if len(order) <= FILTER_LINES else []
    if not work:
        # too many to filter: the lines violated at the compromise of them all
        whole = fit_of(order)
        needed = sorted({lin.term.line for lin, r0 in zip(lins_of(order), _offsets(lins_of(order)))
                         if lin.length_rows.size and _off(whole, lin, r0, L)})
    size = max(1, len(work) // 2)
    while work:
        chunk, rest = work[:size], work[size:]
        if not fit_of(needed + rest).ok:
            work = rest                      # the chunk is not needed for the conflict
        elif size == 1:
            needed.append(chunk[0])
            work = rest
        else:
            size = max(1, size // 2)
    needed.sort()
    lines = needed or order
    final = fit_of(lines)
    lins = lins_of(lines)
    system = System(lins, inst, {}, len(keys), L)
    first_terms = {line: involved[by_line[line][0]] for line in lines}
    spans = [(first_terms[line].text, Span.at(line, first_terms[line].column)) for line in lines]
    notes = tuple((msg.INVOLVED.format(statement=text), span) for text, span in spans[1:])
    what = msg.INCONSISTENT_NUMERIC if proven else msg.NO_SOLUTION_FOUND
    diags.report(Severity.ERROR, what, spans[0][1] if spans else None, notes=notes,
                 size=_violation(final, system, lins), lines=", ".join(str(x) for x in lines))


def _offsets(lins: list[Linear]) -> list[int]:
    out, r0 = [], 0
    for lin in lins:
        out.append(r0)
        r0 += lin.length_rows.size
    return out


def _off(fit: Fit, lin: Linear, r0: int, L: float) -> bool:
    """Whether the statement `lin` (rows from r0) is violated at `fit` (scaled units)."""
    return float(np.max(np.abs(fit.residual[r0:r0 + lin.length_rows.size]))) > 1e-9


def _reach(terms: list[Term], bad: list[Term]) -> dict[Key, int]:
    """Every instance connected to the instances of `bad` through statements, with its
    distance (in statements) from them."""
    adj: dict[Key, set[int]] = {}
    for i, t in enumerate(terms):
        for k in t.keys:
            adj.setdefault(k, set()).add(i)
    dist: dict[Key, int] = {}
    frontier = [k for t in bad for k in t.keys]
    for k in frontier:
        dist[k] = 0
    while frontier:
        nxt = []
        for k in frontier:
            for i in adj.get(k, ()):
                for k2 in terms[i].keys:
                    if k2 not in dist:
                        dist[k2] = dist[k] + 1
                        nxt.append(k2)
        frontier = nxt
    return dist


def _violation(final: Fit, system: System, lins: list[Linear]) -> str:
    """The largest violation at the least-squares compromise, in raw units, and its line."""
    if not final.residual.size:
        return "?"
    raw = final.residual / np.where(system.length_rows, 1.0 / system.L, 1.0)
    j = int(np.argmax(np.abs(raw)))
    linear = bool(system.length_rows[j])
    row = 0
    where = None
    for lin in lins:
        m = lin.length_rows.size
        if row <= j < row + m:
            where = lin.term
            break
        row += m
    size = abs(float(raw[j]))
    # an angular row is the sine of the angle off (a dot or cross product of unit vectors),
    # which is the angle in rad while it is small
    text = violation_text(size, 0.0) if linear else violation_text(0.0, math.asin(size) if size <= 1.0 else size)
    if where is None:
        return text
    return msg.LEAST_VIOLATION_AT.format(size=text, line=where.line)
