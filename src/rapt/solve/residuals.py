"""Residuals of the statements on world poses, one statement at a time: zero exactly when
a statement holds. The plain form of the final check (`batch_check` is the batched one,
tested equal) and the residual functions of the numeric back end's terms.

Every formula is the relation's or action's own definition in `rapt.relations`, evaluated
for one statement (a batch of one); this module only finds a statement's features, puts
the face first where the kind wants it, and reads its parameters.
"""
from __future__ import annotations


import numpy as np

from rapt.model import Model, Relation, RelationKind
from rapt.model.model import Action
from rapt.records import record
from rapt.relations import ACTIONS, FIX_BODY_VARIANT, RELATIONS, Variant
from rapt.relations.rigid import carried_residual, frames_residual

__all__ = ["RelationGeometry", "relation_geometry", "relation_residual", "action_residual",
           "identity_residual", "grip_residual"]

_EYE = np.eye(4)
_EYE.flags.writeable = False
_NO_PARAMS = np.zeros((1, 0))


@record(frozen=True, eq=False, slots=True)
class RelationGeometry:
    """A relation as its variant reads it: the variant, the two feature2body frames in the
    variant's order, whether that swapped the statement's a and b, and its parameters (1, k).
    For FIX / B, `Fa` and `Fb` are the identity and the world is a."""

    variant: Variant
    Fa: np.ndarray
    Fb: np.ndarray
    swapped: bool
    params: np.ndarray


def relation_geometry(model: Model, r: Relation) -> RelationGeometry:
    if r.kind is RelationKind.FIX_BODY:
        return RelationGeometry(FIX_BODY_VARIANT, _EYE, _EYE, False, _NO_PARAMS)
    assert r.a is not None and r.b is not None
    fa, fb = model.feature(r.a), model.feature(r.b)
    variant = RELATIONS[r.kind].variant(fa.kind, fb.kind)
    swapped = variant.swapped(fa.kind, fb.kind)
    if swapped:
        fa, fb = fb, fa
    params = np.array([variant.params(fa, fb, r.offset)], dtype=float).reshape(1, len(variant.param_names))
    return RelationGeometry(variant, fa.feature2body, fb.feature2body, swapped, params)


def relation_residual(model: Model, r: Relation, Pa: np.ndarray, Pb: np.ndarray | None = None) -> np.ndarray:
    """The residual of relation r at body poses Pa, Pb (the statement's order; FIX / B: Pa alone)."""
    g = relation_geometry(model, r)
    if r.kind is RelationKind.FIX_BODY:
        Pa, Pb = _EYE, Pa
    assert Pb is not None
    if g.swapped:
        Pa, Pb = Pb, Pa
    out: np.ndarray = g.variant.residual((Pa @ g.Fa)[None], (Pb @ g.Fb)[None], g.params)[0]
    return out


def action_residual(model: Model, act: Action, P0: np.ndarray, P1: np.ndarray) -> np.ndarray:
    """The mover's poses before (P0) and after (P1) the action."""
    spec = ACTIONS[act.kind]
    if spec.residual is None:
        return np.zeros(0)
    assert act.feature is not None
    return spec.residual(P0, P1, model.feature(act.feature).feature2body, spec.amount(act.amount))


def identity_residual(P0: np.ndarray, P1: np.ndarray) -> np.ndarray:
    """A body that stays put: its pose before and after are one."""
    out: np.ndarray = frames_residual(P0[None], P1[None], _NO_PARAMS)[0]
    return out


def grip_residual(H0: np.ndarray, C0: np.ndarray, H1: np.ndarray, C1: np.ndarray) -> np.ndarray:
    """A carried body keeps its pose relative to its holder across an action."""
    return carried_residual(H0, C0, H1, C1)
