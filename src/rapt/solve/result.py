"""The result of solving: a placement per body instance, with freedom and provenance."""
from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

import numpy as np


class Method(Enum):
    SYMBOLIC = "symbolic"      # placed by the reduction's cosets
    NUMERIC = "numeric"        # placed by the numeric back end
    UNRESOLVED = "unresolved"  # neither could place it (residue); pose is only a guess


@dataclass(frozen=True, eq=False, slots=True)
class Placement:
    body: str
    situation: int
    pose: np.ndarray           # body2world, 4x4
    dof: int                   # freedom left relative to the world
    freedom: str               # plain description of that freedom
    method: Method
    twists: np.ndarray | None = None  # (dof x 6) world twists (v, w) of the motions left, if known


# the slots' own setters: they bypass the frozen __setattr__, as the generated __init__ does
_SET = tuple(Placement.__dict__[f].__set__ for f in ("body", "situation", "pose", "dof", "freedom", "method",
                                                      "twists"))


def make_placement(body: str, situation: int, pose: np.ndarray, dof: int, freedom: str, method: Method,
                   twists: np.ndarray | None = None) -> Placement:
    """Placement(...), for the per-body loop: the frozen dataclass's generated __init__ costs
    more than setting its slots directly (the fields are the same)."""
    p = object.__new__(Placement)
    s0, s1, s2, s3, s4, s5, s6 = _SET
    s0(p, body)
    s1(p, situation)
    s2(p, pose)
    s3(p, dof)
    s4(p, freedom)
    s5(p, method)
    s6(p, twists)
    return p


@dataclass(frozen=True)
class SituationResult:
    index: int
    name: str
    bodies: dict[str, Placement]


@dataclass
class Solution:
    situations: list[SituationResult]
    residue: list[str] = field(default_factory=list)     # what could not be finished, in words
    explanations: dict[tuple[str, int], list[str]] = field(default_factory=dict)
    branches: int = 1                                     # discrete solutions found
    branch: int = 0                                       # the one reported

    def placement(self, body: str, situation: int) -> Placement:
        return self.situations[situation].bodies[body]

    def pose(self, body: str, situation: int) -> np.ndarray:
        return self.placement(body, situation).pose

    def dof(self, body: str, situation: int) -> int:
        return self.placement(body, situation).dof

    @property
    def complete(self) -> bool:
        return not self.residue and all(
            p.method is not Method.UNRESOLVED for s in self.situations for p in s.bodies.values()
        )
