"""Closed vocabularies of the model and the spec tables that give them behaviour."""
from __future__ import annotations

from dataclasses import dataclass
from enum import Enum


class _FastHash:
    """A member hashes by identity, in C: every stage keys dicts by kind, and Enum's own
    __hash__ (hash of the name, a Python-level call) cost more than the lookup. Members
    are singletons compared by identity, so the two agree."""

    __hash__ = object.__hash__


class FeatureKind(_FastHash, Enum):
    FACE = "FACE"
    SHAFT = "SHAFT"
    HOLE = "HOLE"
    EDGE = "EDGE"
    VERTEX = "VERTEX"


class RelationKind(_FastHash, Enum):
    AGAINST = "AGAINST"
    FITS = "FITS"
    COPLANAR = "COPLANAR"
    COAXIAL = "COAXIAL"
    PARLEL = "PARLEL"
    FIX = "FIX"            # FIX / F1 OF B1, F2 OF B2
    FIX_BODY = "FIX_BODY"  # FIX / B


class ActionKind(_FastHash, Enum):
    MOVE = "MOVE"                  # MOVE / B
    MOVE_PARLEL = "MOVE_PARLEL"    # MOVE / B, PARLEL, F OF B [, d]
    TWIST = "TWIST"                # TWIST / B, F OF B [, a]
    GRASP = "GRASP"                # GRASP / H, P
    RELEASE = "RELEASE"            # RELEASE / H, P


F = FeatureKind
_AXIAL = frozenset({F.SHAFT, F.HOLE, F.EDGE})
_ORIENTED = frozenset({F.FACE, F.SHAFT, F.HOLE, F.EDGE})
_ANY = frozenset(F)


@dataclass(frozen=True)
class RelationSpec:
    """Which feature-kind pairs a relation accepts (unordered) and what it leaves."""

    kind: RelationKind
    pairs: frozenset[frozenset[FeatureKind]]
    dof: dict[frozenset[FeatureKind], int]
    hint: str

    def __post_init__(self) -> None:
        # the accepted pairs in both orders, looked up without making a set per question
        ordered = frozenset((a, b) for p in self.pairs for a in p for b in p if len(p) == 1 or a is not b)
        object.__setattr__(self, "_ordered", ordered)

    def accepts(self, k1: FeatureKind, k2: FeatureKind) -> bool:
        return (k1, k2) in self._ordered  # type: ignore[attr-defined]

    def dof_of(self, k1: FeatureKind, k2: FeatureKind) -> int:
        return self.dof[frozenset({k1, k2})]


def _pairs(kinds1: frozenset[FeatureKind], kinds2: frozenset[FeatureKind]) -> frozenset[frozenset[FeatureKind]]:
    return frozenset(frozenset({a, b}) for a in kinds1 for b in kinds2)


def _spec(kind: RelationKind, table: dict[frozenset[FeatureKind], int], hint: str) -> RelationSpec:
    return RelationSpec(kind, frozenset(table), table, hint)


RELATION_SPECS: dict[RelationKind, RelationSpec] = {
    RelationKind.AGAINST: _spec(
        RelationKind.AGAINST,
        {
            frozenset({F.FACE}): 3,
            frozenset({F.FACE, F.SHAFT}): 4,
            frozenset({F.FACE, F.EDGE}): 4,
            frozenset({F.FACE, F.VERTEX}): 5,
        },
        "AGAINST takes a FACE and a FACE, SHAFT, EDGE or VERTEX",
    ),
    RelationKind.FITS: _spec(
        RelationKind.FITS, {frozenset({F.SHAFT, F.HOLE}): 2}, "FITS takes a SHAFT and a HOLE"
    ),
    RelationKind.COPLANAR: _spec(
        RelationKind.COPLANAR, {frozenset({F.FACE}): 3}, "COPLANAR takes two FACEs"
    ),
    RelationKind.COAXIAL: _spec(
        RelationKind.COAXIAL,
        {p: 2 for p in _pairs(_AXIAL, _AXIAL)},
        "COAXIAL takes two of SHAFT, HOLE, EDGE",
    ),
    RelationKind.PARLEL: _spec(
        RelationKind.PARLEL,
        {p: 4 for p in _pairs(_ORIENTED, _ORIENTED)},
        "PARLEL takes two of FACE, SHAFT, HOLE, EDGE",
    ),
    RelationKind.FIX: _spec(
        RelationKind.FIX, {p: 0 for p in _pairs(_ANY, _ANY)}, "FIX takes any two features"
    ),
}
