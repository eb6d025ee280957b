"""The one place that knows the order of the stages.

    source -> syntax -> model -> network -> reduction -> placement/numeric -> result
"""
from __future__ import annotations

import gc
import time
from contextlib import contextmanager
from dataclasses import replace
from typing import Iterator

from rapt.algebra.tolerance import DEFAULT_TOL, Tolerance
from rapt.diagnostics import Diagnostics
from rapt.diagnostics import codes as msg
from rapt.model import Model
from rapt.model.check import check_model, stream_model
from rapt.network.build import build_network
from rapt.reduce.conflicts import emit, minimal_sources
from rapt.reduce.engine import reduce_network
from rapt.solve.actions import action_amounts
from rapt.solve.options import SolveOptions
from rapt.solve.coupled import (NumericAmount, report_amount_conflict, report_numeric_amount, solve_amounts,
                                substituted, uses_unknown_amounts, with_amounts)
from rapt.solve.batch_check import batched_violations
from rapt.solve.blas import single_threaded
from rapt.solve.task_tolerance import TaskTolerance, accepting_hint, best_fit, report_misfit, task_tolerance
from rapt.solve.solver import model_scale, report_residue, solve_symbolic, describe_numeric_freedom
from rapt.results import Checked, Solved
from rapt.solve.result import Method, Solution
from rapt.syntax import parse
from rapt.syntax.parser import StatementReader

__all__ = ["SolveOptions", "Checked", "Solved", "check_source", "solve_source", "solve_model", "no_cyclic_gc"]


@contextmanager
def no_cyclic_gc() -> Iterator[None]:
    """The stages build many small objects and few cycles: without this the cyclic
    collector's full passes, each over the whole growing heap, make large programs
    superlinear. The previous state is restored afterwards."""
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            gc.enable()


def check_source(source: str, filename: str = "<input>", keep_tree: bool = True) -> Checked:
    """Parse and check a program; never raises on bad input.

    With `keep_tree` False the model is built while the parser reads, each statement's
    nodes dropped once taken (`program` is then None): the same model and diagnostics
    for much less memory on a large program."""
    with no_cyclic_gc():
        return _check_source(source, filename, keep_tree)


def _check_source(source: str, filename: str, keep_tree: bool) -> Checked:
    """Parse, then build and check every statement that parsed (even after syntax errors:
    what depends on a statement that did not parse is skipped); no model while any error
    stands, so solving stops at the first stage with errors."""
    t0 = time.perf_counter()
    diags = Diagnostics(source=source, filename=filename)
    if not keep_tree:
        model, spent = stream_model(StatementReader(diags.source, diags, compact=True), diags)
        total = time.perf_counter() - t0
        return Checked(diags, None, model, {"parse_s": total - spent, "check_s": spent})
    program = parse(source, diags)
    t1 = time.perf_counter()
    model = check_model(program, diags)
    t2 = time.perf_counter()
    return Checked(diags, program, model, {"parse_s": t1 - t0, "check_s": t2 - t1})


def solve_model(model: Model, diags: Diagnostics, options: SolveOptions | None = None) -> Solution | None:
    """From a checked model to every body's pose in every situation, and every robot's joints
    (BLAS single-threaded throughout: `rapt.solve.blas`)."""
    with single_threaded():
        return _solve_model(model, diags, options or SolveOptions())


def _solve_model(model: Model, diags: Diagnostics, options: SolveOptions) -> Solution | None:
    if not model.robots:
        return _solve_bodies(model, diags, options)
    from rapt.robot.stage import explain_option, robot_stage

    inner = replace(options, explain=explain_option(model, options.explain))
    mark = len(diags.items)
    solution = _solve_bodies(model, diags, inner)
    if solution is None:
        return None

    def resolve(pinned: Model) -> tuple[Solution | None, Diagnostics]:
        scratch = Diagnostics(source=diags.source, filename=diags.filename)
        return _solve_bodies(pinned, scratch, inner), scratch

    return robot_stage(model, solution, diags, resolve, mark, options.explain)


def _solve_bodies(model: Model, diags: Diagnostics, options: SolveOptions) -> Solution | None:
    """Every body's pose in every situation, the amounts of the actions, and the unknown
    amounts (rapt.solve.coupled: each found by a search over the symbolic rules and the
    numeric back end, then the positions at their values; rapt.solve.amount_freedom: the
    amounts' dof and the motion they give, from the Jacobian with each amount a column)."""
    if not uses_unknown_amounts(model):
        return _solve_positions(model, diags, options)
    # imported here: the amounts' stage reads the numeric back end (numpy's linear
    # algebra, scipy), which a program without unknown amounts need not load
    from rapt.solve.amount_freedom import amount_freedom, with_amount_freedom, with_free_motions
    from rapt.solve.amount_probe import reduction_probe

    scale, within, tol = _tolerances(model, options)
    probe = reduction_probe(options.max_cycle, tol, scale, options, within)
    try:
        amounts, left, demands, left_lines = solve_amounts(model, probe, scale, 0.0)
    except NumericAmount as e:
        report_numeric_amount(model, e.lines, diags)
        return None
    if 0.0 < left < float("inf") and demands and not probe.proved(left_lines):
        # the numeric back end's search found no value: that proves no conflict
        report_numeric_amount(model, left_lines, diags, left)
        return None
    if left > 0.0 and (demands or left == float("inf")):
        report_amount_conflict(model, amounts, left, demands, diags)
        return None
    values = {name: a.value for name, a in amounts.items()}
    # at the value the statements fix, one of them is implied by the others and W: not
    # redundant, it is what fixed W
    fixing = {line for a in amounts.values() for line in a.fixed_by}
    inner = Diagnostics(source=diags.source, filename=diags.filename)
    solution = _solve_positions(substituted(model, values), inner, options)
    diags.items.extend(d for d in inner.items
                       if not (d.code is msg.REDUNDANT.code and d.span is not None and d.span.line in fixing))
    if solution is None:
        return None
    solution = with_amounts(solution, model, amounts)
    found = amount_freedom(model, values, solution, scale) if solution.complete else None
    if found is not None and any(found.correction.values()) and _numeric(solution):
        # found from a fit accepted within a tolerance: one step nearer the root, kept if
        # the statements hold better there
        near = {n: v + found.correction.get(n, 0.0) for n, v in values.items()}
        again = _solve_positions(substituted(model, near), Diagnostics(), options)
        better = amount_freedom(model, near, again, scale) if again is not None and again.complete else None
        if again is not None and better is not None and better.misfit < found.misfit:
            amounts = {n: replace(a, value=near[n]) for n, a in amounts.items()}
            solution, found = with_amounts(again, model, amounts), better
    if found is not None:
        return with_amount_freedom(solution, amounts, found, scale)
    step = max(1.0, scale) / 10.0
    for a in amounts.values():
        if a.dof:
            moved = _solve_positions(substituted(model, {**values, a.name: a.value + step}), Diagnostics(), options)
            if moved is not None:
                solution = with_free_motions(solution, moved, a, step, scale)
    return solution


def _numeric(solution: Solution) -> bool:
    """Whether the numeric back end placed some body instance of `solution`."""
    return any(p.method is Method.NUMERIC for s in solution.situations for p in s.bodies.values())


def _tolerances(model: Model, options: SolveOptions) -> tuple[float, TaskTolerance | None, Tolerance]:
    """The task's size (mm), its tolerance (TOLER/, --tolerance; None: rounding error only)
    and the algebra's tolerance from them."""
    scale = model_scale(model)
    within = task_tolerance(model, options.tolerance, scale)
    return scale, within, DEFAULT_TOL.scaled(scale) if within is None else within.algebra(scale)


def _solve_positions(model: Model, diags: Diagnostics, options: SolveOptions) -> Solution | None:
    """Every body's pose in every situation, and the amounts of the actions (no unknown amounts)."""
    scale, within, tol = _tolerances(model, options)
    network = build_network(model)
    reduction = reduce_network(network, diags, max_cycle=options.max_cycle, tol=tol, report=False)
    if reduction.conflicts:
        def conflicts_in(sub: Model) -> bool:
            return bool(reduce_network(build_network(sub), Diagnostics(), max_cycle=options.max_cycle,
                                       tol=tol, report=False).conflicts)

        conflict = reduction.conflicts[0]
        def accepts(within: TaskTolerance) -> bool:
            return not reduce_network(build_network(model), Diagnostics(), max_cycle=options.max_cycle,
                                      tol=within.algebra(scale), report=False).conflicts

        emit(conflict, diags, minimal_sources(model, conflict, conflicts_in),
             accepting_hint(conflict.linear, conflict.angular, scale, accepts))
        return None
    solution, residue = solve_symbolic(model, network, reduction, diags, tol, scale, explain=options.explain)
    if (residue.nodes or residue.statements) and options.numeric:
        from rapt.solve.numeric import solve_residue

        solution = solve_residue(model, network, reduction, solution, residue, diags, options, within)
        solution = describe_numeric_freedom(solution)
    if diags.has_errors:
        return None
    if within is not None and solution.complete:
        solution = _fit_within(model, solution, within, scale, diags)
    report_residue(solution, residue, model, diags)
    if not options.numeric and not solution.complete:
        # the caller turned the numeric back end off: what it would have finished is not
        # solved, and saying so is an error (the solution is still returned, marked)
        diags.error(msg.NOT_SOLVED_WITHOUT_NUMERIC, None, count=len(solution.residue))
    solution.actions = action_amounts(model, solution)
    return solution


def _fit_within(model: Model, solution: Solution, within: TaskTolerance, scale: float, diags: Diagnostics) -> Solution:
    """Within the task's tolerance: the relations left violated refitted as a least-squares
    best fit (task_tolerance.best_fit), and said once (`misfit`)."""
    poses = {(b, s.index): p.pose for s in solution.situations for b, p in s.bodies.items()}
    lines = [v.line for v in batched_violations(model, poses, scale)]
    if not lines:
        return solution
    fitted = best_fit(model, poses, lines, within, scale)
    if fitted is not None:
        poses.update(fitted)
        solution = replace(solution, situations=[
            replace(s, bodies={b: (replace(p, pose=fitted[(b, s.index)], method=Method.NUMERIC)
                                   if (b, s.index) in fitted else p)
                               for b, p in s.bodies.items()}) for s in solution.situations])
        lines = [v.line for v in batched_violations(model, poses, scale)]
    report_misfit(model, poses, lines, scale, diags)
    # a relation that holds only within the tolerance is not implied by the others: the
    # misfit names it, a redundant warning would say the opposite
    off = set(lines)
    diags.items[:] = [d for d in diags.items
                      if not (d.code is msg.REDUNDANT.code and d.span is not None and d.span.line in off)]
    return solution


def solve_source(source: str, filename: str = "<input>", options: SolveOptions | None = None) -> Solved:
    with no_cyclic_gc():
        return _solve_source(source, filename, options)


def _solve_source(source: str, filename: str, options: SolveOptions | None) -> Solved:
    t0 = time.perf_counter()
    checked = _check_source(source, filename, keep_tree=False)
    solution = None
    t1 = time.perf_counter()
    if checked.model is not None:
        solution = solve_model(checked.model, checked.diagnostics, options)
    t2 = time.perf_counter()
    timing = dict(checked.timing)
    timing["solve_s"] = t2 - t1
    timing["total_s"] = t2 - t0
    return Solved(checked.diagnostics, checked.model, solution, timing)
