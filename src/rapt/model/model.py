"""The checked model: bodies with feature frames, relations, actions, situations.

Built from the AST by `rapt.model.build`; consumed by the network builder.
Poses are 4x4 numpy arrays (column-vector convention, `feature2body`).

The classes are values, never changed once built; they are not `frozen=True` because
that makes construction several times dearer (see rapt.syntax.ast). Features with
equal geometry share one read-only `feature2body` array.
"""
from __future__ import annotations

from dataclasses import field
from typing import Any, Iterator, Mapping

import numpy as np

from rapt.diagnostics import Span
from rapt.model.amounts import Amount, AmountUse
from rapt.records import record
from rapt.vocabulary import ActionKind, FeatureKind, RelationKind


@record(eq=False, slots=True)
class Feature:
    name: str
    kind: FeatureKind
    body: str
    feature2body: np.ndarray      # 4x4: origin at the given point, z along normal/axis
    radius: float | None          # SHAFT and HOLE only
    span: Span


class FeatureTable(Mapping[str, Feature]):
    """A body's features by name, in declaration order: a read-only mapping that keeps
    only a tuple of the features and an `index` (name -> position) shared by every body
    made from the same block (a dict per body would be several times bigger)."""

    __slots__ = ("_index", "_features")

    def __init__(self, index: dict[str, int], features: tuple[Feature, ...]) -> None:
        self._index = index
        self._features = features

    def __getitem__(self, name: str) -> Feature:
        return self._features[self._index[name]]

    def get(self, name: str, default: Any = None) -> Any:
        i = self._index.get(name)
        return default if i is None else self._features[i]

    def __contains__(self, name: object) -> bool:
        return name in self._index

    def __iter__(self) -> Iterator[str]:
        return iter(self._index)

    def __len__(self) -> int:
        return len(self._features)

    def values(self) -> tuple[Feature, ...]:  # type: ignore[override]
        return self._features

    def remade(self, features: tuple[Feature, ...]) -> FeatureTable:
        """A table of other features with the same names in the same order (a copy's)."""
        return FeatureTable(self._index, features)

    def __repr__(self) -> str:
        return f"FeatureTable({dict(self)!r})"


@record(eq=False, slots=True)
class Body:
    name: str
    features: Mapping[str, Feature]  # by name, in declaration order (a dict or a FeatureTable)
    span: Span
    # `NAME = COPY/ SOURCE`: the source body's name (the copy's features share its frames)
    copy_of: str | None = None


@record(slots=True, unsafe_hash=True)
class FeatureRef:
    body: str
    feature: str
    # the Feature named, as the builder found it: the stages that read every relation's
    # features (network, final check) skip two lookups, one a Python-level FeatureTable
    # call. Not part of the value; None in a reference made by hand (look it up then).
    resolved: Feature | None = field(default=None, compare=False, repr=False)


@record(slots=True, unsafe_hash=True)
class Relation:
    """A relation stated in one situation. For FIX_BODY, `a` and `b` are None.

    With `, OFFSET, d` (AGAINST and COPLANAR of two faces: a's face lies in b's plane moved
    d mm along b's normal), `offset` is d when it is known (a number or a known amount's
    use) and `offset_use` the use of an unknown amount otherwise; both None without one."""

    kind: RelationKind
    situation: int
    a: FeatureRef | None
    b: FeatureRef | None
    body: str | None              # FIX_BODY only
    span: Span
    text: str                     # the source statement, for messages
    offset: float | None = None
    offset_use: AmountUse | None = None

    @property
    def bodies(self) -> tuple[str, ...]:
        if self.body is not None:
            return (self.body,)
        assert self.a is not None and self.b is not None
        return (self.a.body, self.b.body)


@record(slots=True, unsafe_hash=True)
class Action:
    """The action that ends situation `situation` and starts `situation + 1`.

    `amount` is in mm (MOVE_PARLEL) or degrees (TWIST) as written (a number, or a known
    amount's use evaluated), or None when unknown; `use` is set when it is the use of an
    unknown amount (`amount` is then None). For GRASP/RELEASE, `body` is the holder,
    `parts` every part it names, in order, and `other` the first of them.
    """

    kind: ActionKind
    situation: int
    body: str
    feature: FeatureRef | None
    amount: float | None
    other: str | None
    span: Span
    text: str
    parts: tuple[str, ...] = ()
    use: AmountUse | None = None


@record(slots=True, unsafe_hash=True)
class Situation:
    index: int
    name: str
    span: Span | None             # of its SITU statement, if any


@record(slots=True, unsafe_hash=True)
class RobotDecl:
    """`NAME = ROBOT/ ...`: a body (`Model.bodies[name]`, one feature BASE) that is a robot.

    `model` is a built-in model's name (upper case) or None; `urdf` the URDF file as
    written (relative to the program's folder) or None; `tip` the flange link's name;
    `start_deg` the joints before situation 0 as written (degrees; mm for a prismatic
    joint). The spans are those of the statement and of its parts (None when absent)."""

    name: str
    model: str | None
    urdf: str | None
    tip: str | None
    start_deg: tuple[float, ...] | None
    span: Span
    urdf_span: Span | None = None
    tip_span: Span | None = None
    start_span: Span | None = None
    model_span: Span | None = None


@record(slots=True, unsafe_hash=True)
class ToolDecl:
    """`TOOL / R, F OF B`: in every situation F's frame is robot R's flange frame."""

    robot: str
    feature: FeatureRef
    span: Span
    text: str = ""
@record(frozen=True, slots=True)
class ToleranceDecl:
    """`TOLER/ length [, angle]`: mm, and degrees as written (None when not given)."""

    length: float
    angle: float | None
    span: Span


@record
class Model:
    bodies: dict[str, Body] = field(default_factory=dict)
    situations: list[Situation] = field(default_factory=list)
    relations: list[Relation] = field(default_factory=list)
    actions: list[Action] = field(default_factory=list)  # actions[i].situation == i
    robots: dict[str, RobotDecl] = field(default_factory=dict)  # by name, in declaration order
    tools: list[ToolDecl] = field(default_factory=list)         # at most one per robot
    tolerance: ToleranceDecl | None = None
    amounts: dict[str, Amount] = field(default_factory=dict)  # in declaration order

    def feature(self, ref: FeatureRef) -> Feature:
        return ref.resolved or self.bodies[ref.body].features[ref.feature]
