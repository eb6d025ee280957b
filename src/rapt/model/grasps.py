"""Who moves with whom: the periods of each grasp, and the bodies an action carries.

`GRASP / H, P1, P2` grasps each part: one period per (holder, part), from the one GRASP.

Model semantics (the language's GRASP and RELEASE), read by the network build, the final
check and the numeric back end alike.

>>> from rapt.diagnostics import Diagnostics
>>> from rapt.model.build import build_model
>>> from rapt.syntax import parse
>>> src = "H = BODY/\\nTERBOD\\nP = BODY/\\nTERBOD\\nGRASP / H, P\\nMOVE / H\\nRELEASE / H, P\\n"
>>> d = Diagnostics(); m = build_model(parse(src, d), d)
>>> [(g.holder, g.part, g.first, g.last) for g in grasp_periods(m)]
[('H', 'P', 1, 2)]
>>> sorted(moved_together("H", 1, grasp_periods(m)))
['H', 'P']
"""
from __future__ import annotations

from typing import NamedTuple

from rapt.model.model import Action, Model
from rapt.vocabulary import ActionKind

__all__ = ["GraspPeriod", "grasp_periods", "moved_together"]


class GraspPeriod(NamedTuple):
    """`holder` holds `part` in situations first..last (inclusive), from the GRASP `action`."""

    holder: str
    part: str
    first: int
    last: int
    action: Action


def grasp_periods(model: Model) -> list[GraspPeriod]:
    """Every grasp of the program, one per (holder, part): closed ones in the order of their
    RELEASE (a RELEASE's parts in its order), then open ones."""
    last = len(model.situations) - 1
    open_: dict[tuple[str, str], Action] = {}
    periods: list[GraspPeriod] = []
    for act in model.actions:
        if act.kind is ActionKind.GRASP:
            for part in _parts(act):
                open_[(act.body, part)] = act
        elif act.kind is ActionKind.RELEASE:
            for part in _parts(act):
                g = open_.pop((act.body, part), None)
                if g is not None:
                    periods.append(GraspPeriod(act.body, part, g.situation + 1, act.situation, g))
    for (h, p), g in open_.items():
        periods.append(GraspPeriod(h, p, g.situation + 1, last, g))
    return periods


def _parts(act: Action) -> tuple[str, ...]:
    """The parts a GRASP or RELEASE names (an Action made by hand may give `other` only)."""
    if act.parts:
        return act.parts
    assert act.other is not None
    return (act.other,)


def moved_together(actor: str, situation: int, periods: list[GraspPeriod]) -> set[str]:
    """The actor and everything grasp-linked to it in `situation` (grasps chain)."""
    edges: dict[str, set[str]] = {}
    for h, p, first, last, _ in periods:
        if first <= situation <= last:
            edges.setdefault(h, set()).add(p)
            edges.setdefault(p, set()).add(h)
    moved, todo = {actor}, [actor]
    while todo:
        for nxt in edges.get(todo.pop(), ()):
            if nxt not in moved:
                moved.add(nxt)
                todo.append(nxt)
    return moved
