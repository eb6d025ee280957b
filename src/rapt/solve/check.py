"""Every statement of the program as a residual term on instance poses.

`statement_terms` is the one enumeration of what a program asks (relations,
actions, bodies that stay put, bodies carried by a grasp); the final check of a
placement and the numeric back end both use it, so they test the statements as
written, whatever the reduction derived.
"""
from __future__ import annotations

from typing import Callable

import numpy as np

from rapt.model import Model, RelationKind
from rapt.model.grasps import grasp_periods, moved_together
from rapt.records import record
from rapt.relations import ACTIONS
from rapt.solve import residuals as R

Key = tuple[str, int]
Poses = dict[Key, np.ndarray]


@record(frozen=True, eq=False)
class Term:
    line: int
    column: int
    text: str
    keys: tuple[Key, ...]                         # the body instances it involves
    fn: Callable[..., np.ndarray]                 # fn(*poses of keys) -> residual vector
    relation: int | None = None                   # index into Model.relations, if a relation
    action: int | None = None                     # index into Model.actions, if the action's own
    what: str = "relation"                        # relation, action, stays (put), carried

    def residual(self, poses: Poses) -> np.ndarray:
        return self.fn(*(poses[k] for k in self.keys))


@record(frozen=True)
class Violation:
    line: int
    text: str
    size: float
    bodies: tuple[str, ...]
    keys: tuple[Key, ...] = ()      # the body instances of the statement


def statement_terms(model: Model, *, relations: bool = True, still: bool = True) -> list[Term]:
    """Every statement as a term; `relations`/`still` False leave out the relations
    or the bodies that stay put (for callers that check those in bulk)."""
    terms: list[Term] = []
    for i, r in enumerate(model.relations if relations else ()):
        line, col = r.span.line, r.span.column
        if r.kind is RelationKind.FIX_BODY:
            assert r.body is not None
            terms.append(Term(line, col, r.text, ((r.body, r.situation),),
                              lambda P, r=r: R.relation_residual(model, r, P), i))
        else:
            assert r.a is not None and r.b is not None
            terms.append(Term(line, col, r.text, ((r.a.body, r.situation), (r.b.body, r.situation)),
                              lambda Pa, Pb, r=r: R.relation_residual(model, r, Pa, Pb), i))
    periods = grasp_periods(model)
    for j, act in enumerate(model.actions):
        k, line, col = act.situation, act.span.line, act.span.column
        moving: set[str] = set()
        spec = ACTIONS[act.kind]
        if spec.moves:
            moving = moved_together(act.body, k, periods)
            if spec.residual is not None:
                terms.append(Term(line, col, act.text, ((act.body, k), (act.body, k + 1)),
                                  lambda P0, P1, a=act: R.action_residual(model, a, P0, P1), None, j, "action"))
            for c in sorted(moving - {act.body}):
                terms.append(Term(line, col, f"{c} carried by {act.body} during: {act.text}",
                                  ((act.body, k), (c, k), (act.body, k + 1), (c, k + 1)), R.grip_residual,
                                  None, j, "carried"))
        for b in model.bodies if still else ():
            if b not in moving:
                terms.append(Term(line, col, f"{b} stays put during: {act.text}", ((b, k), (b, k + 1)),
                                  R.identity_residual, None, j, "stays"))
    return terms


def violations(model: Model, poses: Poses, scale: float, tol: float = 1e-7,
               terms: list[Term] | None = None) -> list[Violation]:
    """Statements whose residual exceeds `tol` (times `scale` for lengths)."""
    lim = tol * max(1.0, scale)
    out: list[Violation] = []
    for t in terms if terms is not None else statement_terms(model):
        res = t.residual(poses)
        if res.size:
            size = float(np.max(np.abs(res)))
            if size > lim:
                out.append(Violation(t.line, t.text, size, tuple(sorted({k[0] for k in t.keys})), t.keys))
    return out
