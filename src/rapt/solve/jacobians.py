"""Linearisations of the statement terms (`rapt.solve.check`), for the numeric back end.

Every `Term` of `statement_terms` is compiled once into a `Linear` term: given the world
poses of its body instances it returns the residual (the same numbers as `Term.residual`,
in the same order) and, per instance, the m x 6 derivative with respect to a spatial (left)
perturbation of that pose, ``P -> exp(xi^) @ P``, xi = (v, w) a world twist, v in mm, w in
rad, at xi = 0. The derivatives are the relations' and actions' own (`rapt.relations`):
this module only routes a term to its definition. `length_rows` marks the residual entries
that are lengths (mm); the others are dimensionless (direction differences, ~rad), so the
caller can scale rows.
"""
from __future__ import annotations

from typing import Callable, Mapping

import numpy as np

from rapt.model import Model, RelationKind
from rapt.model.model import Action
from rapt.relations import ACTIONS
from rapt.relations.rigid import ROWS as FRAME_ROWS
from rapt.relations.rigid import carried_jacobian, frames_jacobian
from rapt.solve import residuals as R
from rapt.solve.check import Key, Term

__all__ = ["Batchable", "Linear", "Evaluator", "linearize"]

Evaluator = Callable[[list[np.ndarray]], tuple[np.ndarray, list[np.ndarray]]]
_EYE = np.eye(4)
_NO_PARAMS = np.zeros((1, 0))


class Batchable:
    """How a term evaluates in a batch of its kind (`rapt.solve.numeric.batched`): the
    batched jacobian of its variant, the two feature2body frames, its parameters (k,), and
    which of the term's keys is the variant's a and b side (-1: the world's identity)."""

    __slots__ = ("jacobian", "Fa", "Fb", "params", "a", "b")

    def __init__(self, jacobian: Callable[..., tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]],
                 Fa: np.ndarray, Fb: np.ndarray, params: np.ndarray, a: int, b: int) -> None:
        self.jacobian = jacobian
        self.Fa = Fa
        self.Fb = Fb
        self.params = params
        self.a = a
        self.b = b


class Linear:
    """One statement term, compiled: `evaluate(poses)` -> (residual, [m x 6 per key]);
    `batch` says how to evaluate it with the others of its kind at once (None: alone)."""

    __slots__ = ("term", "keys", "length_rows", "evaluate", "analytic", "batch")

    def __init__(self, term: Term, length_rows: np.ndarray, evaluate: Evaluator, analytic: bool = True,
                 batch: Batchable | None = None) -> None:
        self.term = term
        self.keys = term.keys
        self.length_rows = length_rows
        self.evaluate = evaluate
        self.analytic = analytic
        self.batch = batch


def _relation(model: Model, term: Term) -> Linear:
    assert term.relation is not None
    r = model.relations[term.relation]
    g = R.relation_geometry(model, r)
    jac, Fa, Fb, params = g.variant.jacobian, g.Fa, g.Fb, g.params
    rows = np.array(g.variant.length_rows)
    if r.kind is RelationKind.FIX_BODY:
        def fix_body(P: list[np.ndarray]) -> tuple[np.ndarray, list[np.ndarray]]:
            res, _, Jb, _ = jac(_EYE[None], P[0][None], params)
            return res[0], [Jb[0]]
        return Linear(term, rows, fix_body, batch=Batchable(jac, _EYE, _EYE, params[0], -1, 0))
    a, b = (1, 0) if g.swapped else (0, 1)

    def relation(P: list[np.ndarray]) -> tuple[np.ndarray, list[np.ndarray]]:
        res, Ja, Jb, _ = jac((P[a] @ Fa)[None], (P[b] @ Fb)[None], params)
        return res[0], ([Jb[0], Ja[0]] if a else [Ja[0], Jb[0]])
    return Linear(term, rows, relation, batch=Batchable(jac, Fa, Fb, params[0], a, b))


def _action(model: Model, term: Term, act: Action) -> Linear:
    spec = ACTIONS[act.kind]
    assert act.feature is not None and spec.jacobian is not None and spec.length_rows is not None
    F = model.feature(act.feature).feature2body
    amount = spec.amount(act.amount)
    jac = spec.jacobian

    def action(P: list[np.ndarray]) -> tuple[np.ndarray, list[np.ndarray]]:
        res, J0, J1, _ = jac(P[0], P[1], F, amount)
        return res, [J0, J1]
    return Linear(term, np.array(spec.length_rows(amount is not None)), action)


def _identity(term: Term) -> Linear:
    def stays(P: list[np.ndarray]) -> tuple[np.ndarray, list[np.ndarray]]:
        res, J0, J1, _ = frames_jacobian(P[0][None], P[1][None], _NO_PARAMS)
        return res[0], [J0[0], J1[0]]
    return Linear(term, np.array(FRAME_ROWS), stays, batch=Batchable(frames_jacobian, _EYE, _EYE, _NO_PARAMS[0], 0, 1))


def _carried(term: Term) -> Linear:
    def carried(P: list[np.ndarray]) -> tuple[np.ndarray, list[np.ndarray]]:
        return carried_jacobian(P[0], P[1], P[2], P[3])
    return Linear(term, np.array(FRAME_ROWS), carried)


def linearize(model: Model, terms: list[Term], poses: Mapping[Key, np.ndarray] | None = None) -> list[Linear]:
    """Compile every term (`poses` is accepted for callers that pass it; no term needs it)."""
    out: list[Linear] = []
    for t in terms:
        if t.what == "relation":
            out.append(_relation(model, t))
        elif t.what == "stays":
            out.append(_identity(t))
        elif t.what == "carried":
            out.append(_carried(t))
        else:
            assert t.what == "action" and t.action is not None, t
            out.append(_action(model, t, model.actions[t.action]))
    return out
