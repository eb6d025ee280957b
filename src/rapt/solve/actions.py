"""The amount of every action, read from the solved poses: the distance of each MOVE ...,
PARLEL and the angle of each TWIST, solved where the program left them unknown.

The motion an action made is ``Y = F^-1 P0^-1 P1 F`` in its feature's frame (P0, P1 the
mover's poses before and after): a slide's distance is Y's z translation, a twist's angle
the turn of Y's x axis about z, in degrees as the language writes angles.
"""
from __future__ import annotations

import math

from rapt.algebra import transforms as tf
from rapt.model import ActionKind, Model
from rapt.records import record
from rapt.relations import ACTIONS
from rapt.solve.result import Solution

__all__ = ["ActionAmount", "action_amounts"]


@record(frozen=True, slots=True)
class ActionAmount:
    """One action: its statement's line, kind keyword, the body it moves, and the amount it
    moved by (None for a free MOVE, GRASP and RELEASE) in `unit` ("mm", "deg" or None);
    `given` says whether the program wrote the amount (else it was solved)."""

    line: int
    kind: str
    body: str
    amount: float | None
    unit: str | None
    given: bool
    text: str


def action_amounts(model: Model, solution: Solution) -> list[ActionAmount]:
    out: list[ActionAmount] = []
    for act in model.actions:
        spec = ACTIONS[act.kind]
        amount: float | None = None
        if spec.residual is not None and act.feature is not None:
            F = model.feature(act.feature).feature2body
            P0 = solution.pose(act.body, act.situation)
            P1 = solution.pose(act.body, act.situation + 1)
            Y = tf.inverse(F) @ tf.inverse(P0) @ P1 @ F
            if act.kind is ActionKind.MOVE_PARLEL:
                amount = float(Y[2, 3])
            else:
                amount = math.degrees(math.atan2(Y[1, 0], Y[0, 0]))
                if act.amount is not None:  # as written, whole turns included
                    amount += 360.0 * round((act.amount - amount) / 360.0)
                elif amount <= -180.0 + 1e-9:  # a solved angle in (-180, 180]
                    amount += 360.0
        out.append(ActionAmount(act.span.line, spec.keyword, act.body, amount, spec.unit, act.amount is not None,
                                act.text))
    return out
