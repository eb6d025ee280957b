"""Checking a straight move of the flange along its whole length.

The flange moves from ``start2base`` to ``end2base``: its origin along the straight line
between them, its orientation turning at a constant rate about one axis (the slerp of the
two rotations; constant if they are equal). The move is sampled every ``step_mm`` (1 mm)
of the line and every ``step_rad`` (1 degree) of the turn, whichever gives more samples,
and at least 10. The IK branch is tracked from the start joints: at each sample the
offered solution nearest the previous sample's joints (largest joint change, after
whole-turn unwrapping) is the robot's. Where that step is larger than ``JUMP`` (20
degrees) the interval is subdivided 32 times; a step still larger than ``JUMP`` / 8
there means the branch is not continuous (the move passes a singularity).

The move fails at the first sample where no solution is offered (``unreachable`` says
why), where the nearest solution has another configuration (the robot would have to
change it, as at a wrist flip), or where the branch jumps.
"""
from __future__ import annotations

import math
from enum import Enum

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from rapt.records import record
from rapt.robot.choose import unwrap_near
from rapt.robot.configuration import configuration_signs
from rapt.robot.ik import BatchSolutions, Unreachable, solve_ik, solve_ik_arrays
from rapt.robot.model import Array, RobotModel

JUMP = math.radians(20.0)
_SUBDIVISIONS = 32


class MoveProblem(Enum):
    UNREACHABLE = "unreachable"
    CONFIGURATION_CHANGE = "configuration change"
    BRANCH_JUMP = "branch jump"


@record(frozen=True)
class StraightMove:
    """The check's outcome: ``fraction`` of the way (0 to 1) where it fails (1 if it does
    not), the tracked ``joints`` (k, n) up to there, and what went wrong."""

    ok: bool
    samples: int
    fraction: float
    joints: Array
    problem: MoveProblem | None = None
    unreachable: Unreachable | None = None
    changed: tuple[str, ...] = ()

    @property
    def end_joints(self) -> Array:
        """The joints where the check ended (the end pose's when ``ok``)."""
        end: Array = self.joints[-1]
        return end


def straight_line(start2base: Array, end2base: Array, s: Array) -> Array:
    """Poses (m, 4, 4) at fractions s (m,) of the straight move."""
    rotations = Rotation.from_matrix(np.stack([start2base[:3, :3], end2base[:3, :3]]))
    R = Slerp([0.0, 1.0], rotations)(s).as_matrix()
    poses = np.zeros((s.shape[0], 4, 4))
    poses[:, :3, :3] = R
    poses[:, :3, 3] = (1.0 - s)[:, None] * start2base[:3, 3] + s[:, None] * end2base[:3, 3]
    poses[:, 3, 3] = 1.0
    return poses


def sample_count(start2base: Array, end2base: Array, step_mm: float = 1.0,
                 step_rad: float = math.radians(1.0)) -> int:
    """How many intervals the check divides the move into."""
    length = float(np.linalg.norm(end2base[:3, 3] - start2base[:3, 3]))
    turn = float(np.linalg.norm(Rotation.from_matrix(start2base[:3, :3].T @ end2base[:3, :3]).as_rotvec()))
    return max(10, math.ceil(length / step_mm), math.ceil(turn / step_rad))


def check_straight_move(model: RobotModel, start2base: Array, end2base: Array,
                        start_joints: Array, step_mm: float = 1.0,
                        step_rad: float = math.radians(1.0)) -> StraightMove:
    """Track the IK branch from ``start_joints`` (n,) along the straight move."""
    n = sample_count(start2base, end2base, step_mm, step_rad)
    s = np.linspace(0.0, 1.0, n + 1)
    poses = straight_line(start2base, end2base, s)
    previous = np.asarray(start_joints, dtype=np.float64)
    found = solve_ik_arrays(model, poses, np.broadcast_to(previous, (n + 1, model.dof)))
    tracked = [previous]
    failure: StraightMove | None = None
    for k in range(1, n + 1):
        step = _nearest(model, found, k, previous)
        if step is None:
            why = solve_ik(model, poses[k], near=previous).unreachable
            failure = StraightMove(False, n, float(s[k]), np.array(tracked),
                                   MoveProblem.UNREACHABLE, why)
            break
        if np.abs(step - previous).max() > JUMP:
            sub = _subdivided(model, start2base, end2base, s[k - 1], s[k], previous)
            if sub is None:
                failure = StraightMove(False, n, float(s[k]), np.array(tracked),
                                       MoveProblem.BRANCH_JUMP)
                break
            step = sub
        tracked.append(step)
        previous = step
    joints = np.array(tracked)
    change = _first_change(model, joints)
    if change is not None and (failure is None or change[0] < len(tracked)):
        k, parts = change
        return StraightMove(False, n, float(s[k]), joints[:k],
                            MoveProblem.CONFIGURATION_CHANGE, changed=parts)
    return failure if failure is not None else StraightMove(True, n, 1.0, joints)


def _first_change(model: RobotModel, joints: Array) -> tuple[int, tuple[str, ...]] | None:
    """The first tracked sample whose configuration differs from the one kept so far (a
    singular part keeps its side), and the parts that change."""
    parts, _, signs = configuration_signs(model, joints)
    kept = signs[0].copy()
    for k in range(1, signs.shape[0]):
        flipped = signs[k] * kept < 0
        if flipped.any():
            return k, tuple(p for p, f in zip(parts, flipped) if f)
        kept = np.where(signs[k] != 0, signs[k], kept)
    return None


def _nearest(model: RobotModel, found: BatchSolutions, k: int, previous: Array) -> Array | None:
    """The offered solution at sample k nearest ``previous``, unwrapped near it."""
    rows = found.joints[k, found.offered[k]]
    if rows.shape[0] == 0:
        return None
    joints, ok = unwrap_near(model, rows, previous)
    if not ok.any():
        return None
    joints = joints[ok]
    return np.asarray(joints[int(np.argmin(np.abs(joints - previous).max(axis=1)))])


def _subdivided(model: RobotModel, start2base: Array, end2base: Array, s0: float, s1: float,
                previous: Array) -> Array | None:
    """Track across [s0, s1] in finer steps; None where the branch still jumps."""
    s = np.linspace(s0, s1, _SUBDIVISIONS + 1)[1:]
    poses = straight_line(start2base, end2base, s)
    found = solve_ik_arrays(model, poses, np.broadcast_to(previous, (s.shape[0], model.dof)))
    for k in range(s.shape[0]):
        step = _nearest(model, found, k, previous)
        if step is None or np.abs(step - previous).max() > JUMP / 8.0:
            return None
        previous = step
    return previous

