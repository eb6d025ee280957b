"""How far a program is from consistent at a trial value of its unknown amounts: the probe
the search of rapt.solve.coupled samples.

The model with every use evaluated is reduced; a conflict of the rules is its size (mm,
and an angle weighed at the task's size). Otherwise the symbolic placement is checked,
and where it leaves positions to the numeric back end, the back end's best fit is
measured instead (`residue_violation`: the largest residual of the groups it could not
solve, 0 when it solves them all). Near a consistent value both are |a (w - w*)| to first
order: the distance between two cosets, or the least-squares residual of a regular system
moved by w off its solution.

A conflict the reduction finds is proved; so is one a complete enumeration of a small
group finds. A numeric search that finds nothing proves nothing: the probe records that
(`ModelProbe.unproven`), so the caller does not call such a program an amount conflict.
"""
from __future__ import annotations

import math

from rapt.algebra.tolerance import Tolerance
from rapt.diagnostics import Diagnostics
from rapt.model import Model
from rapt.network.build import build_network
from rapt.reduce.engine import reduce_network
from rapt.solve.options import SolveOptions
from rapt.solve.solver import solve_symbolic
from rapt.solve.task_tolerance import TaskTolerance

__all__ = ["ModelProbe", "reduction_probe"]


class ModelProbe:
    """The violation of a model (every amount evaluated) and the lines of the statements
    the conflict names: `probe(model)` -> (violation, lines), 0 and () when consistent.
    `numeric` says whether some trial needed the numeric back end, `unproven` the lines
    of the last violation it measured that no proof stands behind (() when proved)."""

    def __init__(self, max_cycle: int, tol: Tolerance, scale: float, options: SolveOptions | None = None,
                 within: TaskTolerance | None = None) -> None:
        self.max_cycle = max_cycle
        self.tol = tol
        self.scale = scale
        self.options = options or SolveOptions()
        self.within = within
        self.numeric = False
        self.unproven: dict[tuple[int, ...], bool] = {}
        self._seen: dict[object, tuple[float, tuple[int, ...]]] = {}

    def __call__(self, m: Model) -> tuple[float, tuple[int, ...]]:
        # the trials differ only in the relations kept and the evaluated amounts
        key = (tuple((r.span.line, r.offset) for r in m.relations), tuple(a.amount for a in m.actions))
        if key not in self._seen:
            self._seen[key] = self._probe(m)
        return self._seen[key]

    def _probe(self, m: Model) -> tuple[float, tuple[int, ...]]:
        scratch = Diagnostics()
        net = build_network(m)
        red = reduce_network(net, scratch, max_cycle=self.max_cycle, tol=self.tol, report=False)
        if red.conflicts:
            c = red.conflicts[0]
            return c.linear + c.angular * max(1.0, self.scale), tuple(sorted({s.line for s in c.sources if s.line}))
        solution, residue = solve_symbolic(m, net, red, scratch, self.tol, self.scale)
        if residue.nodes and not self.options.numeric:
            # positions the numeric back end would solve, turned off: no value can be judged
            return math.nan, tuple(sorted({v.line for v in residue.statements}))
        if residue.nodes:
            from rapt.solve.numeric.residue import residue_violation

            self.numeric = True
            size, lines, proven = residue_violation(m, net, red, solution, residue, self.options, self.within)
            if size > 0.0:
                self.unproven[lines] = not proven
            return size, lines
        non_coset = {m.relations[i].span.line for i in residue.non_coset}
        bad = [v for v in residue.statements if v.line not in non_coset]
        if not bad:
            return 0.0, ()
        return max(v.size for v in bad), tuple(sorted({v.line for v in bad}))

    def proved(self, lines: tuple[int, ...]) -> bool:
        """Whether the violation last measured on `lines` is proved (a rule's conflict, a
        complete enumeration), not a numeric search that found nothing."""
        return not self.unproven.get(lines, False)


def reduction_probe(max_cycle: int, tol: Tolerance, scale: float, options: SolveOptions | None = None,
                    within: TaskTolerance | None = None) -> ModelProbe:
    """The probe of the symbolic stage, and of the numeric back end where it leaves positions."""
    return ModelProbe(max_cycle, tol, scale, options, within)
