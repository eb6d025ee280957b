"""The task's tolerance (`TOLER/`, `--tolerance MM`) and the misfit it accepts.

Without either, relations hold to rounding error (the algebra's `DEFAULT_TOL`, scaled by
the task's size). With one, the length `length` (mm) and the angle `angle` (rad; from
TOLER/'s degrees, by default the length over the task's size) widen every decision of the
algebra (`Tolerance`), so an over-determined set whose misfit is within them is consistent
to the reduction; the statements it then leaves violated go to the numeric back end, whose
least-squares fit is accepted up to the same tolerance (`accept`): a best fit. What is still
violated at the end is said once, as a `misfit` warning naming the statements and the
largest misfit with its unit (`report_misfit`).

>>> TaskTolerance(0.001, 1e-5).algebra(1000.0).linear
0.001
"""
from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from rapt.algebra.tolerance import DEFAULT_TOL, Tolerance
from rapt.diagnostics import Diagnostics, Severity, Span
from rapt.diagnostics import codes as msg
from rapt.diagnostics.figures import violation_text
from rapt.model import Model
from rapt.records import record
from rapt.solve.batch_check import relation_misfit
from rapt.solve.check import Key

__all__ = ["TaskTolerance", "task_tolerance", "report_misfit", "accepting_hint"]

_SHOWN = 1e-9     # a misfit below this (mm, rad; relative to the task's size) is rounding


@record(frozen=True)
class TaskTolerance:
    """`length` in mm and `angle` in rad within which relations are accepted."""

    length: float
    angle: float

    def algebra(self, scale: float) -> Tolerance:
        """The algebra's tolerance: this one, or rounding error where that is larger."""
        tight = DEFAULT_TOL.scaled(scale)
        return Tolerance(max(tight.linear, self.length), max(tight.angular, self.angle))

    def accept(self, L: float) -> float:
        """The numeric back end's acceptance in its scaled units (rad, or mm / L)."""
        return min(self.length / L, self.angle)


def task_tolerance(model: Model, override_mm: float | None, scale: float) -> TaskTolerance | None:
    """The tolerance of the task: `--tolerance` (override_mm) over TOLER/'s length; its
    angle from TOLER/ (degrees) or the length over the task's size. None: tight."""
    decl = model.tolerance
    length = override_mm if override_mm is not None else decl.length if decl is not None else None
    if length is None:
        return None
    angle = math.radians(decl.angle) if decl is not None and decl.angle is not None else length / max(1.0, scale)
    # beyond the task's size (or half a radian) a tolerance accepts anything: held there,
    # so that the algebra's comparisons stay finite numbers
    return TaskTolerance(min(length, max(1.0, scale)), min(angle, 0.5))


def report_misfit(model: Model, poses: dict[Key, np.ndarray], lines: list[int], scale: float,
                  diags: Diagnostics) -> None:
    """The `misfit` warning: the relations on `lines` (those the final check found violated
    by more than rounding), with the largest misfit in mm or degrees."""
    by_line = {r.span.line: i for i, r in enumerate(model.relations)}
    worst: tuple[float, float, float, int] | None = None    # (size, mm, rad, line)
    named = []
    for line in sorted(set(lines)):
        i = by_line.get(line)
        if i is None:
            continue
        lin, ang = relation_misfit(model, i, poses)
        lin, ang = (lin if lin > _SHOWN * scale else 0.0), (ang if ang > _SHOWN else 0.0)
        if not (lin or ang):
            continue
        named.append(model.relations[i])
        size = max(lin, ang * scale)   # an angle weighed as the length it turns at the task's size
        if worst is None or size > worst[0]:
            worst = (size, lin, ang, line)
    if worst is None:
        return
    _, lin, ang, line = worst
    first = named[0]
    notes = tuple((msg.INVOLVED.format(statement=r.text), Span.at(r.span.line, r.span.column)) for r in named[1:])
    diags.report(Severity.WARNING, msg.MISFIT, Span.at(first.span.line, first.span.column), notes=notes,
                 count=len(named), size=violation_text(lin, ang), line=line,
                 lines=", ".join(str(r.span.line) for r in named))


def accepting_hint(linear_mm: float, angular_rad: float, scale: float,
                   accepts: Callable[[TaskTolerance], bool]) -> str:
    """For a conflict small enough to be rounding in the drawing (at most 1% of the task's
    size), the TOLER/ that accepts it: the violation rounded up, doubled until `accepts`
    (the reduction run again within it) finds no conflict, at most four tries; otherwise
    nothing (no tolerance is suggested that was not tried)."""
    if linear_mm > 0.01 * scale or angular_rad > 0.01:
        return ""
    length = _round_up(max(linear_mm, angular_rad * scale * 0.5, 1e-6))
    angle = _round_up(math.degrees(angular_rad)) if angular_rad > length / max(1.0, scale) else None
    for _ in range(4):
        if length > 0.01 * scale:
            return ""
        tried = TaskTolerance(length, math.radians(angle) if angle is not None else length / max(1.0, scale))
        if accepts(tried):
            if angle is not None:
                return msg.TOLERANCE_WOULD_ACCEPT_ANGLE.format(length=_fmt(length), angle=_fmt(angle))
            return msg.TOLERANCE_WOULD_ACCEPT.format(length=_fmt(length))
        length = _round_up(2.0 * length)
        angle = None if angle is None else _round_up(2.0 * angle)
    return ""


def _round_up(x: float) -> float:
    """x rounded up to two significant digits."""
    e = math.floor(math.log10(x)) - 1
    return math.ceil(x / 10.0 ** e * (1 - 1e-12)) * 10.0 ** e


def _fmt(x: float) -> str:
    return f"{x:.2g}" if x < 1e-4 else f"{x:.6f}".rstrip("0").rstrip(".")


MAX_FITTED = 400     # body instances refitted at most; beyond, the placement within the tolerance stands


def best_fit(model: Model, poses: dict[Key, np.ndarray], lines: list[int], tolerance: TaskTolerance,
             scale: float) -> dict[Key, np.ndarray] | None:
    """The least-squares best fit of the bodies of the relations on `lines` (those left
    violated within the tolerance): their instances are the unknowns (instances of a body
    at one pose share one), every other body stays where it is, and every statement that
    reads an unknown is a residual. The poses that change, or None when the fit is no
    better (or the set is larger than MAX_FITTED)."""
    # the numeric back end (and scipy beneath it) only for a program that needs the fit
    from rapt.solve.check import statement_terms
    from rapt.solve.jacobians import linearize
    from rapt.solve.numeric.levenberg import levenberg_marquardt
    from rapt.solve.numeric.system import Follow, System
    from rapt.solve.numeric.tolerances import accepting
    from rapt.vocabulary import RelationKind

    by_line = {r.span.line: r for r in model.relations}
    fixed_bodies = {r.body for r in model.relations if r.kind is RelationKind.FIX_BODY}
    bodies = {b for line in lines if line in by_line for b in by_line[line].bodies} - fixed_bodies
    keys = [k for k in poses if k[0] in bodies]
    if not keys or len(keys) > MAX_FITTED:
        return None
    # instances of one body at one pose move as one (a body that stays put between situations)
    cols: dict[tuple[str, bytes], int] = {}
    inst: dict[Key, Follow] = {}
    seeds: list[np.ndarray] = []
    for k in keys:
        tag = (k[0], np.round(poses[k], 9).tobytes())
        c = cols.get(tag)
        if c is None:
            c = cols[tag] = len(seeds)
            seeds.append(poses[k])
        inst[k] = (c, None)
    terms = [t for t in statement_terms(model) if any(k in inst for k in t.keys)]
    need = {k: poses[k] for t in terms for k in t.keys if k not in inst}
    L = max(1.0, scale)
    system = System(linearize(model, terms, poses), inst, need, len(seeds), L)
    with accepting(tolerance.accept(L)):
        start = levenberg_marquardt(system, seeds, max_iter=0)
        fit = levenberg_marquardt(system, seeds, max_iter=100)
        if not fit.ok or fit.error >= start.error:
            return None
    return {k: fit.roots[c] for k, (c, _) in inst.items()}
