"""Unknown amounts (`W = AMOUNT/`): the coupled parameters, solved by a search over the values.

A program that uses an unknown amount W (`MOVE ..., PARLEL, ..., k*W + c`, `TWIST ...,
k*W + c`, `..., OFFSET, k*W + c`) is, for each value w of W, an ordinary program: the
model with every use evaluated at w (`substituted`). Its consistency is read by a probe
(rapt.solve.amount_probe): `violation(w)` is the size of the conflict the rules find (mm,
an angle weighed at the task's size), or, where they leave positions to the numeric back
end, the largest residual of its best fit; 0 where there is none. The statements are
linear in W, and a conflict of coset relations is the distance between two cosets (the
least-squares residual of a regular system moved off its solution), so along W the
violation is |a (w - w*)| near a consistent w*: two samples give the candidates for w*
(the root of the line through them, or the point between them), each checked by solving
again; where the violation is not affine (an angle off as a turn goes on) the same step
from the best point so far is a secant search; where another conflict stands at the root
of the first, its root is found in turn, on its own statements. The result:

- W is fixed (some w* makes the program consistent, and a second sample away from it does
  not): its value, dof 0, and the statements the conflict named away from w* (what fixed
  it: `--explain W`);
- W is free (every sample is consistent): dof 1; the program is solved at W = 0;
- no value works: the error `amount-conflict` naming what each conflict demands ("W is 15
  by lines 45, 47 and 20 by lines 45, 50"); where only a numeric search that found nothing
  stands behind it, `amount-unsupported` instead (`report_numeric_amount`): no proof;
- the probe cannot judge a value (the numeric back end turned off where it would place
  some bodies): the error `amount-unsupported` (`NumericAmount`), never a guess.

Fixed or free is then read again, to first order, from the Jacobian at the solution with
W one more column (rapt.solve.amount_freedom), which also gives the bodies that move with
a free W their shared motion: a search can call W fixed where it is free within a range.

Several unknown amounts are solved one after another, each with the others at their
current values, for at most three rounds (affine couplings between amounts that fix
each other separately converge in one).
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace

from rapt.diagnostics import Diagnostics, Severity, Span
from rapt.diagnostics import codes as msg
from rapt.diagnostics.figures import length_text
from rapt.model import Model
from rapt.model.amounts import AmountUse
from rapt.records import record
from rapt.solve.result import Solution, SolvedAmount

__all__ = ["Demand", "NumericAmount", "Probe", "SolvedAmount", "report_amount_conflict", "report_numeric_amount",
           "solve_amounts", "substituted", "uses_unknown_amounts", "with_amounts"]

# a probe of one value assignment: (violation, lines of the statements the conflict names)
Probe = Callable[[Model], tuple[float, tuple[int, ...]]]


def uses_unknown_amounts(model: Model) -> bool:
    if not model.amounts:
        return False      # nothing to use (a scan of every statement saved)
    return any(r.offset_use is not None for r in model.relations) or any(a.use is not None for a in model.actions)


def _first_use(model: Model) -> AmountUse:
    """The use of an unknown amount first in the source (where its errors are reported)."""
    return min((u for u, _, _ in _uses(model)), key=lambda u: u.span)


def _uses(model: Model) -> list[tuple[AmountUse, int, str]]:
    """Every use of an unknown amount: the use, its statement's line, the unit it reads."""
    out = [(r.offset_use, r.span.line, "mm") for r in model.relations if r.offset_use is not None]
    out += [(a.use, a.span.line, "deg" if a.kind.value == "TWIST" else "mm") for a in model.actions
            if a.use is not None]
    return out


_OUT_OF_RANGE = (0,)   # the "lines" of a value at which an offset or move is no number
_LARGEST = 1e12        # mm or degrees: an evaluated offset, distance or angle beyond is out of range


def _in_range(model: Model) -> bool:
    """Whether every offset and action amount of `model` is a finite number of sensible size."""
    return all(r.offset is None or (math.isfinite(r.offset) and abs(r.offset) <= _LARGEST) for r in model.relations) \
        and all(a.amount is None or (math.isfinite(a.amount) and abs(a.amount) <= _LARGEST) for a in model.actions)


def substituted(model: Model, values: dict[str, float]) -> Model:
    """The model with every use of the amounts in `values` evaluated (the others kept)."""
    amounts = {name: (replace(a, value=values[name]) if name in values else a) for name, a in model.amounts.items()}

    def value(use: AmountUse) -> float | None:
        return use.value(amounts)

    relations = [replace(r, offset=value(r.offset_use), offset_use=None)
                 if r.offset_use is not None and value(r.offset_use) is not None else r for r in model.relations]
    actions = [replace(a, amount=value(a.use), use=None)
               if a.use is not None and value(a.use) is not None else a for a in model.actions]
    return replace(model, relations=relations, actions=actions, amounts=amounts)


def solve_amounts(model: Model, probe: Probe, scale: float, tol: float
                  ) -> tuple[dict[str, SolvedAmount], float, list[Demand], tuple[int, ...]]:
    """Every unknown amount used by a statement, solved (see the module). Returns the
    amounts, the violation left at their values (0 when the program is consistent),
    when one is left what each conflict demands of the amount that could not be met, and
    the lines of the statements the violation left names.
    Raises NumericAmount where a value cannot be judged by the rules (the numeric back end
    would place some bodies)."""
    uses = _uses(model)
    names = [n for n, a in model.amounts.items() if a.value is None and any(u.amount == n for u, _, _ in uses)]
    values = {n: 0.0 for n in names}
    found: dict[str, SolvedAmount] = {}
    left = 0.0
    left_lines: tuple[int, ...] = ()
    demands: list[Demand] = []
    step = max(1.0, scale) / 10.0
    for _ in range(3):
        demands = []
        for name in names:
            def at(w: float, keep: tuple[int, ...] | None = None, name: str = name) -> tuple[float, tuple[int, ...]]:
                m = model if keep is None else replace(
                    model, relations=[r for r in model.relations if r.span.line in keep])
                trial = substituted(m, {**values, name: w})
                if not _in_range(trial):
                    return math.inf, _OUT_OF_RANGE     # no geometry at such a value
                v, lines = probe(trial)
                if math.isnan(v):
                    raise NumericAmount(lines)
                return v, lines

            w, why, free, wanted = _solve_one(at, values[name], step, tol)
            period = _turn_period(name, uses)
            if not free and period is not None and abs(w) > period / 2:
                # only turns use it: the same positions a whole number of turns nearer 0
                near = w - period * round(w / period)
                if at(near, None)[0] <= tol:
                    w = near
            values[name] = w
            demands += [Demand(name, value, lines) for value, lines in wanted]
            mine = tuple(sorted({line for u, line, _ in uses if u.amount == name}))
            unit = next(unit for u, _, unit in uses if u.amount == name)
            found[name] = SolvedAmount(name, w, 1 if free else 0, () if free else why, mine, unit)
        final = substituted(model, values)
        left, left_lines = probe(final) if _in_range(final) else (math.inf, _OUT_OF_RANGE)
        if left <= tol:
            break
    return found, left, demands, left_lines


def _turn_period(name: str, uses: list[tuple[AmountUse, int, str]]) -> float | None:
    """The change of `name` that turns every use a whole number of turns (360 / |k| where
    every use is a TWIST by k*W + c, the same |k|); None where some use is no turn."""
    mine = [(u, unit) for u, _, unit in uses if u.amount == name]
    ks = {abs(u.scale) for u, _ in mine}
    if not mine or any(unit != "deg" for _, unit in mine) or len(ks) != 1 or 0.0 in ks:
        return None
    return 360.0 / ks.pop()


class NumericAmount(Exception):
    """An amount whose statements the numeric back end solves (`lines`): the search over
    the symbolic rules cannot judge its values."""

    def __init__(self, lines: tuple[int, ...]) -> None:
        super().__init__(lines)
        self.lines = lines


@record(frozen=True)
class Demand:
    """A value of `amount` that makes the conflict of the statements on `lines` vanish."""

    amount: str
    value: float
    lines: tuple[int, ...]


At = Callable[[float, "tuple[int, ...] | None"], tuple[float, tuple[int, ...]]]


def _root(at: At, w: float, v: float, why: tuple[int, ...], step: float) -> list[float]:
    """The roots of the conflict `why`: on its own relations, else on the whole program."""
    return _root_on(at, w, v, why, step, why) or _root_on(at, w, v, why, step, None)


def _root_on(at: At, w: float, v: float, why: tuple[int, ...], step: float,
             keep: tuple[int, ...] | None) -> list[float]:
    """Where the conflict of `why` (violation v at w) vanishes, taken on the relations of
    that conflict alone (another conflict must not mask it). Its violation is |a (w - w*)|
    near a root: from two samples the line through them (beyond, or between them) gives
    the root at once when it is affine (lengths); where it is not (an angle off as a turn
    goes on), the same step from the best point so far, with a shrinking trial step, is a
    secant search that ends at a root (at most 40 rounds). [] when none is found."""
    cur_w, cur_v, h = w, v, step
    for _ in range(40):
        best = (cur_v, cur_w)
        consistent = 0
        for w2 in (cur_w + h, cur_w - h):
            v2, why2 = at(w2, keep)
            if v2 == 0.0 and keep is None:
                return [w2]
            consistent += v2 == 0.0
            if why2 != why:
                continue                        # another conflict (or, on a part, none): no sample
            best = min(best, (v2, w2))
            cands = [cur_w + (w2 - cur_w) * cur_v / (cur_v + v2)]
            if v2 != cur_v:
                cands.append(cur_w - cur_v * (w2 - cur_w) / (v2 - cur_v))
            for c in cands:
                vc, whyc = at(c, keep)
                if vc == 0.0:
                    if keep is None or at(c, None)[0] == 0.0:
                        return [c]
                    continue
                if keep is None and whyc and whyc != why:
                    return [c]      # this conflict's root, where another conflict stands
                if whyc == why:
                    best = min(best, (vc, c))
        if keep is not None and consistent == 2 and cur_w == w:
            break           # the conflict's own statements hold on either side: it needs the others
        if best[1] != cur_w:
            h = max(abs(best[1] - cur_w), 1e-12 * max(1.0, abs(best[1])))
            cur_v, cur_w = best
        else:
            h /= 4.0
        if h < 1e-13 * max(1.0, abs(cur_w), step):
            break
    return []


def _solve_one(at: At, w0: float, step: float, tol: float
               ) -> tuple[float, tuple[int, ...], bool, list[tuple[float, tuple[int, ...]]]]:
    """(value, the lines that fix it, free, what each conflict met demanded) for one amount.
    Each conflict's root is found from two samples; where another conflict stands there,
    its root is found in turn (at most four), so a conflict between two uses is named by
    the values they demand."""
    v0, why0 = at(w0, None)
    v1, why1 = at(w0 + step, None)
    if v0 <= tol and v1 <= tol:
        return w0, (), True, []               # consistent wherever it is: free
    if v0 <= tol:
        return w0, why1, False, []
    if v1 <= tol:
        return w0 + step, why0, False, []
    if why0 == why1 and abs(v0 - v1) <= 1e-12 * max(v0, v1):
        return w0, (), False, []              # a conflict W does not touch: not the amount's
    wanted: list[tuple[float, tuple[int, ...]]] = []
    w, v, why = w0, v0, why0
    fixed_by: set[int] = set()
    best = (v0, w0)
    for _ in range(4):
        moved = None
        for c in _root(at, w, v, why, step):
            vc, whyc = at(c, None)
            if vc <= tol:
                return c, tuple(sorted(fixed_by | set(why))), False, []
            best = min(best, (vc, c))
            if whyc != why and moved is None:
                moved = (c, vc, whyc)
        if moved is None:
            break
        wanted.append((moved[0], why))     # where this conflict vanishes; another stands there
        fixed_by |= set(why)
        if any(moved[2] == lines for _, lines in wanted):
            break                          # back to a conflict already met: they disagree
        w, v, why = moved
    return best[1], tuple(sorted(fixed_by | set(why))), False, wanted


def report_amount_conflict(model: Model, amounts: dict[str, SolvedAmount], left: float, demands: list[Demand],
                           diags: Diagnostics) -> None:
    """The error `amount-conflict` at the first use of an amount: what each conflict
    demands of it ("W is 15 by lines ... and 20 by lines ..."), its statements as notes."""
    first = _first_use(model)
    demands = [d for d in demands if math.isfinite(d.value) and abs(d.value) <= _LARGEST]
    wants = " and ".join(
        (msg.AMOUNT_DEMAND if i == 0 or demands[i - 1].amount != d.amount else msg.AMOUNT_DEMAND_MORE).format(
            name=d.amount, value=f"{d.value:.6g}", lines=", ".join(str(x) for x in d.lines))
        for i, d in enumerate(demands))
    statements = {r.span.line: (r.text, r.span.column) for r in model.relations}
    statements.update((a.span.line, (a.text, a.span.column)) for a in model.actions)
    named = sorted({line for d in demands for line in d.lines if line in statements} - {first.span.line})
    notes = tuple((msg.INVOLVED.format(statement=statements[line][0]), Span.at(line, statements[line][1]))
                  for line in named)
    diags.report(Severity.ERROR, msg.AMOUNT_CONFLICT, first.span, notes=notes, names=", ".join(amounts),
                 size=length_text(left) if math.isfinite(left) else msg.AMOUNT_OUT_OF_RANGE.format(),
                 wants=wants or msg.AMOUNT_NO_DEMAND.format())


def with_amounts(solution: Solution, model: Model, amounts: dict[str, SolvedAmount]) -> Solution:
    """The solution with its solved amounts, the actions that use one marked as solved."""
    by_amount = {a.span.line for a in model.actions if a.use is not None}
    actions = [replace(x, given=False) if x.line in by_amount else x for x in solution.actions]
    return replace(solution, amounts=amounts, actions=actions)


def report_numeric_amount(model: Model, lines: tuple[int, ...], diags: Diagnostics,
                          left: float | None = None) -> None:
    """The error `amount-unsupported` at the first use: the amounts' statements need the
    numeric back end, turned off; or (`left`, the least violation it found) its search
    found no value that solves them, which proves no conflict."""
    first = _first_use(model)
    names = ", ".join(sorted({u.amount for u, _, _ in _uses(model) if u.amount is not None}))
    where = ", ".join(str(x) for x in lines) or "?"
    if left is None:
        diags.error(msg.AMOUNT_NUMERIC, first.span, names=names, lines=where)
    else:
        diags.error(msg.AMOUNT_NOT_FOUND, first.span, names=names, lines=where, size=length_text(left))
