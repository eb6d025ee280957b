"""Pinning the robot's choice: the task again, with the tool body fixed where the robot
took it, so that every body tied to it follows by the solver's own rules.

Where the tool body B keeps freedom in situation k and the robot stage chooses a pose
within it, that choice is one more statement: a hidden body fixed to the world in
situation k with a feature at the chosen flange frame, and ``FIX / F OF B`` to that
feature there. Solving the task with these statements moves, by the same reduction and
placement as any other statement, everything that depends on B's pose: a part B holds, a
body that stays put across situations where B touched it, B itself in the situations its
pose is shared with (an approach before a straight move). The hidden bodies are then left
out of every output (:func:`without_pins`).

The statements point at the TOOL statement (their span and text), so a derivation or a
conflict that involves them says where they came from.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from rapt.model.model import Body, Feature, FeatureRef, Model, Relation, ToolDecl
from rapt.records import record
from rapt.solve.result import SituationResult, Solution
from rapt.vocabulary import FeatureKind, RelationKind

_FLANGE = "FLANGE"


@record(frozen=True)
class Pin:
    """The tool of ``tool.robot`` held in situation ``situation`` at flange2world (4, 4)."""

    tool: ToolDecl
    situation: int
    flange2world: np.ndarray


def pin_body_name(pin: Pin) -> str:
    """A name no program can write (it has blanks), read in derivations as "... in S1"."""
    return f"the chosen flange of {pin.tool.robot} (situation {pin.situation})"


def pinned_model(model: Model, pins: list[Pin]) -> Model:
    """The model with each pin's hidden body and its two statements added."""
    bodies = dict(model.bodies)
    relations = list(model.relations)
    for pin in pins:
        name = pin_body_name(pin)
        frame = np.array(pin.flange2world, dtype=np.float64)
        frame.flags.writeable = False
        feature = Feature(_FLANGE, FeatureKind.VERTEX, name, frame, None, pin.tool.span)
        bodies[name] = Body(name, {_FLANGE: feature}, pin.tool.span)
        tool = pin.tool.feature
        tool_feature = model.feature(tool)
        where = f"{pin.tool.text}: {pin.tool.robot}'s flange where it takes it in situation {pin.situation}"
        at = f"{pin.tool.text}: {tool.feature} OF {tool.body} at that flange"
        relations.append(Relation(RelationKind.FIX_BODY, pin.situation, None, None, name, pin.tool.span, where))
        relations.append(Relation(RelationKind.FIX, pin.situation, FeatureRef(tool.body, tool.feature, tool_feature),
                                  FeatureRef(name, _FLANGE, feature), None, pin.tool.span, at))
    return replace(model, bodies=bodies, relations=relations)


def without_pins(solution: Solution, pins: list[Pin]) -> Solution:
    """The solution with the pins' hidden bodies left out of every situation and derivation."""
    hidden = {pin_body_name(p) for p in pins}
    situations = [SituationResult(s.index, s.name, {b: p for b, p in s.bodies.items() if b not in hidden})
                  for s in solution.situations]
    explanations = {key: lines for key, lines in solution.explanations.items() if key[0] not in hidden}
    return replace(solution, situations=situations, explanations=explanations)
