"""The result of solving: a placement per body instance, with freedom and provenance."""
from __future__ import annotations

from dataclasses import field
from enum import Enum
from typing import TYPE_CHECKING

import numpy as np

from rapt.constructors import fast_constructor
from rapt.records import record
from rapt.solve.motions import Freedom

if TYPE_CHECKING:
    from rapt.solve.actions import ActionAmount

__all__ = ["Method", "Placement", "make_placement", "SituationResult", "Solution", "Freedom", "RobotStep",
           "RobotJoints"]


class Method(Enum):
    SYMBOLIC = "symbolic"      # placed by the reduction's cosets
    NUMERIC = "numeric"        # placed by the numeric back end
    UNRESOLVED = "unresolved"  # neither could place it (residue); pose is only a guess


@record(frozen=True, eq=False, slots=True)
class Placement:
    """One body in one situation: its pose (body2world, 4x4, read-only), the freedom it
    keeps relative to the world (a structured `Freedom`: `freedom.describe()` is the sentence
    the outputs print) and how it was placed."""

    body: str
    situation: int
    pose: np.ndarray
    freedom: Freedom
    method: Method

    def __post_init__(self) -> None:
        self.pose.flags.writeable = False

    @property
    def dof(self) -> int:
        """How many degrees of freedom it keeps relative to the world."""
        return self.freedom.dof

    @property
    def twists(self) -> np.ndarray:
        """(dof, 6) world twists (v, w), v in mm, spanning the motions left (read-only)."""
        return self.freedom.twists


# Placement(...) without the frozen __init__'s per-field object.__setattr__ (nor its
# __post_init__: make_placement makes the pose read-only), generated from the fields
_placement = fast_constructor(Placement)


def make_placement(body: str, situation: int, pose: np.ndarray, freedom: Freedom, method: Method) -> Placement:
    """A Placement whose pose is read-only from now on (it may be shared with another
    situation's placement: a body that stays put has one pose)."""
    pose.setflags(write=False)   # the same as flags.writeable = False, half the cost (no flags object)
    return _placement(body, situation, pose, freedom, method)


@record(frozen=True)
class SituationResult:
    index: int
    name: str
    bodies: dict[str, Placement]


@record(frozen=True, eq=False)
class RobotStep:
    """A robot in one situation (rapt.robot.stage): the chosen joints (rad; mm for a prismatic
    joint), near the previous situation's (whole turns kept), every solution offered there
    (k, n: each angle in (-pi, pi]) and whether that list is complete, the configuration's
    label, the least margin to a limit of a revolute joint with limits (rad), the flange
    pose flange2base (4x4, mm), and whether a straight flange move reaches it."""

    index: int
    joints: tuple[float, ...]
    solutions: tuple[tuple[float, ...], ...]
    complete: bool
    configuration: str
    limit_margin: float
    flange2base: np.ndarray
    straight: bool


@record(frozen=True, eq=False)
class RobotJoints:
    """A robot's joints through the task: its model's name, its joints' names (rapt's and
    the robot description's), which are prismatic, the joints before situation 0, and a
    step per situation (none when it has no TOOL)."""

    model: str
    joints: tuple[str, ...]
    ros_joints: tuple[str, ...]
    prismatic: tuple[bool, ...]
    start: tuple[float, ...]
    steps: tuple[RobotStep, ...]


@record(frozen=True)
class SolvedAmount:
    """An unknown amount as solved: `value` (mm or degrees, as its uses read it), `dof` (0
    fixed, 1 free), `fixed_by` the lines of the statements that fix it, `uses` the lines of
    its uses, `unit` of its first use."""

    name: str
    value: float
    dof: int
    fixed_by: tuple[int, ...]
    uses: tuple[int, ...]
    unit: str


@record
class Solution:
    situations: list[SituationResult]
    residue: list[str] = field(default_factory=list)     # what could not be finished, in words
    explanations: dict[tuple[str, int], list[str]] = field(default_factory=dict)
    branches: int = 1                                     # discrete solutions found
    branch: int = 0                                       # the one reported
    # True only when `branches` is the count of every solution, by a method that proves it
    # (the symbolic rules with no cycle left, today); False where a search found them
    branches_complete: bool = False
    # True where some of the branches are assembly modes: the configurations of a linkage
    # that still moves, at the input where it was found (rapt.solve.numeric.modes)
    assembly_modes: bool = False
    actions: list["ActionAmount"] = field(default_factory=list)   # the amount of every action, in order
    robots: dict[str, RobotJoints] = field(default_factory=dict)  # by robot name (the robot stage)
    amounts: dict[str, SolvedAmount] = field(default_factory=dict)  # the unknown amounts, solved

    def placement(self, body: str, situation: int | str) -> Placement:
        """The placement of `body` (a name, any case) in `situation` (an index, or a
        situation's name, any case), as the language names them; KeyError if there is none."""
        s = self.situation(situation)
        p = s.bodies.get(body)
        if p is None:
            p = s.bodies.get(body.upper())
            if p is None:
                raise KeyError(f"no body {body!r} (bodies: {', '.join(s.bodies)})")
        return p

    def situation(self, situation: int | str) -> SituationResult:
        """A situation by index or by name (any case); KeyError if there is none."""
        if isinstance(situation, int) and not isinstance(situation, bool):
            if 0 <= situation < len(self.situations):
                return self.situations[situation]
            raise KeyError(f"no situation {situation} (0..{len(self.situations) - 1})")
        if isinstance(situation, str):
            want = situation.upper()
            for s in self.situations:
                if s.name == want:
                    return s
            raise KeyError(f"no situation {situation!r} ({', '.join(s.name for s in self.situations)})")
        raise TypeError(f"a situation is an index or a name, not {situation!r}")

    def pose(self, body: str, situation: int | str) -> np.ndarray:
        return self.placement(body, situation).pose

    def dof(self, body: str, situation: int | str) -> int:
        return self.placement(body, situation).dof

    @property
    def complete(self) -> bool:
        return not self.residue and all(
            p.method is not Method.UNRESOLVED for s in self.situations for p in s.bodies.values()
        )
