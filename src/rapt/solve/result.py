"""The result of solving: a placement per body instance, with freedom and provenance."""
from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

import numpy as np


class Method(Enum):
    SYMBOLIC = "symbolic"      # placed by the reduction's cosets
    NUMERIC = "numeric"        # placed by the numeric back end
    UNRESOLVED = "unresolved"  # neither could place it (residue); pose is only a guess


@dataclass(frozen=True, eq=False)
class Placement:
    body: str
    situation: int
    pose: np.ndarray           # body2world, 4x4
    dof: int                   # freedom left relative to the world
    freedom: str               # plain description of that freedom
    method: Method
    twists: np.ndarray | None = None  # (dof x 6) world twists (v, w) of the motions left, if known


def make_placement(body: str, situation: int, pose: np.ndarray, dof: int, freedom: str, method: Method,
                   twists: np.ndarray | None = None) -> Placement:
    """Placement(...), for the per-body loop: a frozen dataclass's generated __init__ costs
    more than filling its __dict__ directly (the fields are the same)."""
    p = object.__new__(Placement)
    p.__dict__.update(body=body, situation=situation, pose=pose, dof=dof, freedom=freedom, method=method,
                      twists=twists)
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
