"""The plain plan the program writers read: one step per situation.

The pipeline fills it from its solution (situations, the robot's chosen joints, the
flange poses, how each situation is reached, the GRASP and RELEASE statements); the
writers (:mod:`rapt.robot.urscript`, :mod:`rapt.robot.trajectory`) turn it into text.
Lengths are mm and angles radians here, as everywhere in :mod:`rapt.robot`.
"""
from __future__ import annotations

from dataclasses import field
from enum import Enum

from rapt.records import record
from rapt.robot.model import Array


class Motion(Enum):
    """How the robot reaches a situation: a straight flange move or a joint move."""

    MOVEL = "movel"
    MOVEJ = "movej"


class ToolAction(Enum):
    GRASP = "GRASP"
    RELEASE = "RELEASE"


@record(frozen=True)
class ToolEvent:
    """A GRASP or RELEASE at a situation: its statement's text and line."""

    action: ToolAction
    statement: str
    line: int


@record(frozen=True)
class PlanStep:
    """One situation: index, name, the line of the statement that leads to it (or fixes
    the tool, for situation 0), the joints (n,: rad, mm for prismatic joints), the flange
    pose flange2base (4, 4, mm), the motion, and the tool events once it is reached."""

    situation: int
    name: str
    line: int
    joints: tuple[float, ...]
    flange2base: Array = field(repr=False)
    motion: Motion
    events: tuple[ToolEvent, ...] = ()


@record(frozen=True)
class RobotPlan:
    """A robot's program: its name in the task, its model, its joints' names as its
    description names them (ROS names), which joints are prismatic, the joints before
    situation 0 (the start), and the steps."""

    robot: str
    model: str
    joint_names: tuple[str, ...]
    prismatic: tuple[bool, ...]
    start: tuple[float, ...]
    steps: tuple[PlanStep, ...]
