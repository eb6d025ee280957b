"""Who holds what, in source order: the checks of GRASP and RELEASE.

`GRASP / H, P1, P2, ...` and `RELEASE / H, P1, ...` name one holder and one or more parts;
each part is checked on its own, in order: a body does not grasp itself (`grasp-self`),
what it already holds (`grasp-twice`) or a body that carries it (`grasp-cycle`), nor is
a part named twice in one statement (`duplicate-part`); it releases only what it holds
(`release-not-held`). After a GRASP or RELEASE that did not parse who holds what is
unknown, and the checks that depend on it are not reported (rapt.model.broken).

The span of a part's problem is the statement's when it names one part, the part's when
it names several (the caret shows which).
"""
from __future__ import annotations

from typing import Callable

from rapt.diagnostics import Diagnostics, Severity, Span
from rapt.diagnostics import codes as msg
from rapt.model.broken import Unknowns
from rapt.model.model import Action, Body
from rapt.syntax import ast as A
from rapt.vocabulary import ActionKind

__all__ = ["Holding"]


class Holding:
    """The grasps in force at the current statement: (holder, part) -> the GRASP's span."""

    __slots__ = ("diags", "unknown", "body_ref", "held")

    def __init__(self, diags: Diagnostics, unknown: Unknowns, body_ref: Callable[[A.Name], Body | None]) -> None:
        self.diags = diags
        self.unknown = unknown
        self.body_ref = body_ref   # looks a body up, reporting it unknown (with a hint)
        self.held: dict[tuple[str, str], Span] = {}

    def action(self, s: A.ActionStmt, situation: int, holder: Body | None) -> Action | None:
        """The GRASP or RELEASE `s` (its holder looked up: None where reported), or None when
        anything about it was reported. The parts that pass their checks are held (or let
        go) all the same, so the statements after it are checked against them."""
        if holder is None:
            return None
        if not s.more_parts:   # one part, as every version 1 statement: the same checks, no list
            assert s.other is not None
            one = self.body_ref(s.other)
            if one is None:
                return None
            if s.kind is ActionKind.GRASP:
                ok = self.grasp(s, holder.name, one.name, s.other.span, s.span)
            else:
                ok = self.release(holder.name, one.name, s.span)
            return Action(s.kind, situation, holder.name, None, None, one.name, s.span, s.text,
                          (one.name,)) if ok else None
        ok = True   # several parts: each checked in turn, its problems reported at it
        named: list[str] = []
        for node in s.parts:
            if node.text in named:
                self.diags.error(msg.DUPLICATE_PART, node.span, action=s.kind.value, part=node.text)
                ok = False
                continue
            named.append(node.text)
            part = self.body_ref(node)
            if part is None:
                ok = False
                continue
            if s.kind is ActionKind.GRASP:
                ok = self.grasp(s, holder.name, part.name, node.span, node.span) and ok
            else:
                ok = self.release(holder.name, part.name, node.span) and ok
        if not ok:
            return None
        return Action(s.kind, situation, holder.name, None, None, named[0], s.span, s.text, tuple(named))

    def grasp(self, s: A.ActionStmt, holder: str, part: str, part_span: Span, at: Span) -> bool:
        held = self.held
        pair = (holder, part)
        if holder == part:
            self.diags.error(msg.GRASP_SELF, part_span, body=holder)
            return False
        if pair in held and self.unknown.grasps_known:
            self.diags.report(Severity.ERROR, msg.GRASP_TWICE, at,
                              notes=((msg.GRASPED_HERE.format(), held[pair]),),
                              holder=holder, part=part, line=held[pair].line)
            return False
        if self.unknown.grasps_known and _carries(held, part, holder):
            self.diags.error(msg.GRASP_CYCLE, at, holder=holder, part=part)
            return False
        held[pair] = s.span
        return True

    def release(self, holder: str, part: str, at: Span) -> bool:
        pair = (holder, part)
        if pair not in self.held:
            if self.unknown.grasps_known:
                self.diags.error(msg.RELEASE_NOT_HELD, at, holder=holder, part=part)
            return False
        del self.held[pair]
        return True


def _carries(held: dict[tuple[str, str], Span], carrier: str, target: str) -> bool:
    """True if `carrier` holds `target`, directly or through a chain of grasps."""
    stack, seen = [carrier], {carrier}
    while stack:
        b = stack.pop()
        for holder, part in held:
            if holder == b and part not in seen:
                if part == target:
                    return True
                seen.add(part)
                stack.append(part)
    return False
