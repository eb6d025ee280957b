"""The checked model: bodies with feature frames, relations, actions, situations.

Built from the AST by `rapt.model.build`; consumed by the network builder.
Poses are 4x4 numpy arrays (column-vector convention, `feature2body`).

The classes are values, never changed once built; they are not `frozen=True` because
that makes construction several times dearer (see rapt.syntax.ast). Features with
equal geometry share one read-only `feature2body` array.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from rapt.diagnostics import Span
from rapt.model.kinds import ActionKind, FeatureKind, RelationKind


@dataclass(eq=False, slots=True)
class Feature:
    name: str
    kind: FeatureKind
    body: str
    feature2body: np.ndarray      # 4x4: origin at the given point, z along normal/axis
    radius: float | None          # SHAFT and HOLE only
    span: Span


@dataclass(eq=False, slots=True)
class Body:
    name: str
    features: dict[str, Feature]  # in declaration order
    span: Span


@dataclass(slots=True, unsafe_hash=True)
class FeatureRef:
    body: str
    feature: str


@dataclass(slots=True, unsafe_hash=True)
class Relation:
    """A relation stated in one situation. For FIX_BODY, `a` and `b` are None."""

    kind: RelationKind
    situation: int
    a: FeatureRef | None
    b: FeatureRef | None
    body: str | None              # FIX_BODY only
    span: Span
    text: str                     # the source statement, for messages

    @property
    def bodies(self) -> tuple[str, ...]:
        if self.body is not None:
            return (self.body,)
        assert self.a is not None and self.b is not None
        return (self.a.body, self.b.body)


@dataclass(slots=True, unsafe_hash=True)
class Action:
    """The action that ends situation `situation` and starts `situation + 1`.

    `amount` is in mm (MOVE_PARLEL) or degrees (TWIST) as written, or None when
    unknown. For GRASP/RELEASE, `body` is the holder and `other` the part.
    """

    kind: ActionKind
    situation: int
    body: str
    feature: FeatureRef | None
    amount: float | None
    other: str | None
    span: Span
    text: str


@dataclass(slots=True, unsafe_hash=True)
class Situation:
    index: int
    name: str
    span: Span | None             # of its SITU statement, if any


@dataclass
class Model:
    bodies: dict[str, Body] = field(default_factory=dict)
    situations: list[Situation] = field(default_factory=list)
    relations: list[Relation] = field(default_factory=list)
    actions: list[Action] = field(default_factory=list)  # actions[i].situation == i

    def feature(self, ref: FeatureRef) -> Feature:
        return self.bodies[ref.body].features[ref.feature]
