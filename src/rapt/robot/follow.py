"""One robot through the task, situation by situation, following the tool's freedom.

In each situation the flange target is read from the current solution (rapt.robot.targets).
A fixed target is chosen by the measure of rapt.robot.choose from the previous joints,
keeping the configuration; a target within the tool body's freedom is chosen within it,
and the choice is pinned (rapt.robot.pins): the task is solved again with the tool body
fixed there, so every body that depends on it follows, and so do the later situations
that share its pose (which are then fixed targets). A pin the solver does not confirm
(the tool body is not where it was pinned: its freedom was only first-order) is dropped
and the solved pose is used, with a warning.

The configuration to begin in is decided first over the whole task on the targets as
the first solution gives them (rapt.robot.sequence.preferred_configuration); later
changes are warnings naming the two situations. A straight move into a situation is
checked along its length from the previous joints (rapt.robot.straight), and its end is
the branch it tracks.

Situations are taken in order because each choice changes what the next ones can be:
the freedom of the tool body in situation 3 may be the same coset as in situation 1.
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import field, replace

import numpy as np

from rapt.diagnostics import Diagnostics
from rapt.diagnostics import codes as msg
from rapt.model.model import Model, ToolDecl
from rapt.records import record
from rapt.robot.choose import Choice, Freedom, choose, current_configuration, unwrap_near
from rapt.robot.configuration import Configuration, configuration
from rapt.robot.ik import Unreachable, UnreachableReason, solve_ik
from rapt.robot.model import (ANGLE_TOL_RAD, POSITION_TOL_MM, Array, JointKind, RobotModel, pose_errors,
                              wrap_angles)
from rapt.robot.pins import Pin, pinned_model
from rapt.robot.sequence import merge, preferred_configuration
from rapt.robot.statements import TaskStatements
from rapt.robot.straight import MoveProblem, check_straight_move
from rapt.robot.targets import Target, flange_target, read_freedom
from rapt.solve.result import Method, RobotStep, Solution

#: a pinned tool body must be where it was pinned to within these (mm, rad)
_PIN_MM = 1e-7
_PIN_RAD = 1e-9
#: samples per parameter of a freedom when deciding the configuration to begin in (the
#: choice itself samples more finely)
PREFERENCE_SAMPLES = 24
#: the limit margin of an arm whose joints have no limits (a whole turn, as a built-in
#: joint at the middle of its +-360 degrees)
NO_LIMITS_MARGIN = 2.0 * math.pi

Resolve = Callable[[Model], "tuple[Solution | None, Diagnostics]"]


@record
class Followed:
    """What following one robot gave: its steps (empty when a situation failed), the
    solution with its pins, the pins, and the diagnostics of the last solve (None if the
    first solution was kept)."""

    steps: list[RobotStep]
    solution: Solution
    pins: list[Pin]
    solve_diagnostics: Diagnostics | None = None
    chosen: dict[int, str] = field(default_factory=dict)   # situation -> the freedom chosen within


class RobotTask:
    """One robot with a TOOL through every situation (see the module's docstring)."""

    def __init__(self, model: Model, arm: RobotModel, robot: str, tool: ToolDecl, start: Array,
                 reports: Diagnostics, resolve: Resolve) -> None:
        self.model = model
        self.arm = arm
        self.robot = robot
        self.tool = tool
        self.start = start
        self.reports = reports
        self.resolve = resolve
        self.statements = TaskStatements(model, tool)
        self.feature2body = model.feature(tool.feature).feature2body

    # --- reading the solution -------------------------------------------------------------
    def target(self, solution: Solution, k: int) -> Target | None:
        """The flange target of situation k; None (reported) where the tool body is not solved."""
        body = solution.placement(self.tool.feature.body, k)
        if body.method is Method.UNRESOLVED:
            self.reports.warning(msg.TOOL_NOT_SOLVED, self.tool.span, body=body.body, index=k,
                                 name=self.model.situations[k].name, robot=self.robot)
            return None
        base = solution.pose(self.robot, k)
        return flange_target(k, body.pose, self.feature2body, base, read_freedom(body), self.arm)

    def targets(self, solution: Solution) -> list[Target] | None:
        out = []
        for k in range(len(self.model.situations)):
            t = self.target(solution, k)
            if t is None:
                return None
            out.append(t)
        return out

    # --- the sequence ------------------------------------------------------------------------
    def follow(self, solution: Solution, pins: list[Pin]) -> Followed:
        result = Followed([], solution, list(pins))
        first = self.targets(solution)
        if first is None:
            return result
        self._base_placed(solution)
        goals: list[Freedom | Array] = [t.flange2base if t.family is None else
                                        replace(t.family, samples=PREFERENCE_SAMPLES * len(t.family.lower))
                                        for t in first]
        keep = preferred_configuration(self.arm, goals, self.start)
        previous = self.start
        last_index, last_label = -1, current_configuration(self.arm, self.start).label
        chosen: list[tuple[Choice, Array] | None] = []
        failed = False
        for k in range(len(self.model.situations)):
            target = self.target(result.solution, k)
            if target is None:
                return Followed([], solution, list(pins))
            c = self._choose(target, previous, keep, result)
            if c is None:
                chosen.append(None)
                failed = True
                continue
            joints: Array = c.joints
            before = chosen[k - 1] if k > 0 else None
            if before is not None and self.statements.straight(k):
                end = self._straight(k, before[0].flange2base, before[1], c)
                if end is None:
                    chosen.append(None)
                    failed = True
                    continue
                joints = end
            now = configuration(self.arm, wrap_angles(joints, self.arm.periodic))
            if keep is not None and last_index >= 0:
                parts = now.changes_from(keep)
                if parts:
                    self._configuration_change(last_index, k, parts, last_label, now.label)
            chosen.append((c, joints))
            previous, keep = joints, merge(keep, now)
            last_index, last_label = k, now.label
        if failed:
            return Followed([], result.solution, result.pins, result.solve_diagnostics)
        result.steps = self._steps(result.solution, chosen)
        return result

    def _choose(self, target: Target, previous: Array, keep: Configuration | None,
                result: Followed) -> Choice | None:
        """The choice in one situation, pinned into ``result`` where it is within a freedom."""
        k = target.situation
        if target.freedom.dof > 2:
            self.reports.warning(msg.FREEDOM_TOO_LARGE, self.tool.span, body=self.tool.feature.body,
                                 robot=self.robot, dof=target.freedom.dof, index=k,
                                 name=self.model.situations[k].name)
        elif target.freedom.dof and target.family is None:   # no motions known to move along
            self.reports.warning(msg.FREEDOM_NOT_FOLLOWED, self.tool.span, body=self.tool.feature.body, index=k,
                                 name=self.model.situations[k].name)
        goal: Freedom | Array = target.family if target.family is not None else target.flange2base
        c = choose(self.arm, goal, previous, keep)
        if isinstance(c, Unreachable):
            self._unreachable(k, c, target if target.family is not None else None)
            return None
        if target.family is None:
            return c
        pin = Pin(self.tool, k, target.base2world @ c.flange2base)
        pins = result.pins + [pin]
        solution, diags = self.resolve(pinned_model(self.model, pins))
        if solution is not None and _same_pose(solution.pose(self.tool.feature.body, k), target.body_pose(c.t)):
            result.solution, result.pins, result.solve_diagnostics = solution, pins, diags
            result.chosen[k] = target.freedom.description
            return c
        self.reports.warning(msg.FREEDOM_NOT_FOLLOWED, self.tool.span, body=self.tool.feature.body, index=k,
                             name=self.model.situations[k].name)
        fixed = choose(self.arm, target.flange2base, previous, keep)
        if isinstance(fixed, Unreachable):
            self._unreachable(k, fixed, None)
            return None
        return fixed

    def _straight(self, k: int, start2base: Array, start_joints: Array, c: Choice) -> Array | None:
        """The joints at the end of the straight move into situation k (None: reported)."""
        move = check_straight_move(self.arm, start2base, c.flange2base, start_joints)
        name = self.model.situations[k].name
        span = self.statements.span(k)
        percent = _percent(move.fraction)
        if move.ok:
            return move.end_joints
        if move.problem is MoveProblem.UNREACHABLE:
            assert move.unreachable is not None
            self.reports.error(msg.UNREACHABLE_STRAIGHT, span, index=k, name=name, robot=self.robot,
                               percent=percent, how=self._how(move.unreachable))
            return None
        if move.problem is MoveProblem.CONFIGURATION_CHANGE:
            self.reports.warning(msg.STRAIGHT_MOVE_CHANGE, span, index=k, name=name, robot=self.robot,
                                 parts=" and ".join(move.changed), percent=percent)
        else:
            self.reports.warning(msg.STRAIGHT_MOVE_SINGULAR, span, index=k, name=name, robot=self.robot,
                                 percent=percent)
        return c.joints

    # --- reports ----------------------------------------------------------------------------
    def _base_placed(self, solution: Solution) -> None:
        for s in solution.situations:
            p = s.bodies[self.robot]
            if p.dof:
                self.reports.warning(msg.ROBOT_NOT_PLACED, self.model.robots[self.robot].span, robot=self.robot,
                                     dof=p.dof, index=s.index, name=s.name)
                return

    def _how(self, why: Unreachable) -> str:
        if why.reason is UnreachableReason.OUT_OF_REACH:
            return msg.OUT_OF_REACH_BY.format(distance=f"{why.distance_mm:.4g}")
        if why.reason is UnreachableReason.BELOW_FLOOR:
            return msg.BELOW_FLOOR_BY.format(distance=f"{why.distance_mm:.4g}")
        joint = next(j for j in self.arm.joints if j.name == why.joint)
        if joint.kind is JointKind.PRISMATIC:
            return msg.PAST_LIMIT_BY.format(joint=why.joint, amount=f"{why.past_limit:.4g}", unit="mm")
        return msg.PAST_LIMIT_BY.format(joint=why.joint, amount=f"{math.degrees(why.past_limit):.4g}", unit="deg")

    def _unreachable(self, k: int, why: Unreachable, target: Target | None) -> None:
        name = self.model.situations[k].name
        span = self.statements.span(k)
        if target is None:
            self.reports.error(msg.UNREACHABLE, span, robot=self.robot, index=k, name=name, how=self._how(why))
        else:
            self.reports.error(msg.UNREACHABLE_IN_FREEDOM, span, robot=self.robot, index=k, name=name,
                               body=self.tool.feature.body, freedom=target.freedom.description,
                               how=self._how(why))

    def _configuration_change(self, before: int, after: int, parts: tuple[str, ...], was: str, now: str) -> None:
        s = self.model.situations
        self.reports.warning(msg.CONFIGURATION_CHANGE, self.statements.span(after), robot=self.robot,
                             before=before, before_name=s[before].name, after=after, after_name=s[after].name,
                             parts=" and ".join(parts), was=was, now=now)

    # --- the steps, against the final solution ----------------------------------------------------
    def _steps(self, solution: Solution, chosen: list[tuple[Choice, Array] | None]) -> list[RobotStep]:
        """Each situation's step at the final solution's target: the chosen joints, and every
        solution there, verified by forward kinematics against that target (solved again,
        nearest the chosen joints, where a later pin moved the target by rounding)."""
        steps = []
        previous = self.start
        for k, item in enumerate(chosen):
            assert item is not None
            c, joints = item
            final = self.target(solution, k)
            assert final is not None
            goal = final.flange2base
            solutions = c.solutions
            complete = c.complete
            if not _reproduce(self.arm, np.concatenate([joints[None], np.reshape(solutions, (-1, self.arm.dof))]), goal):
                again = solve_ik(self.arm, goal, near=joints)
                solutions, complete = again.solutions, again.complete
                joints = _nearest(self.arm, solutions, joints, previous)
            wrapped = wrap_angles(joints, self.arm.periodic)
            steps.append(RobotStep(k, tuple(float(v) for v in joints),
                                   tuple(tuple(float(v) for v in q) for q in solutions), complete,
                                   configuration(self.arm, wrapped).label, limit_margin(self.arm, joints),
                                   goal, self.statements.straight(k)))
            previous = joints
        return steps


def limit_margin(arm: RobotModel, joints: Array) -> float:
    """The least margin (rad) to a limit of a revolute joint with limits; NO_LIMITS_MARGIN
    where no revolute joint has limits (prismatic joints are not counted: another unit)."""
    margins = [min(q - j.lower, j.upper - q) for j, q in zip(arm.joints, joints)
               if j.kind is JointKind.REVOLUTE and math.isfinite(j.lower) and math.isfinite(j.upper)]
    return float(min(margins)) if margins else NO_LIMITS_MARGIN


def _percent(fraction: float) -> str:
    return f"{100.0 * fraction:.0f}"


def _same_pose(A: Array, B: Array) -> bool:
    dp, da = pose_errors(A, B)
    return bool(dp <= _PIN_MM * max(1.0, float(np.abs(B[:3, 3]).max())) and da <= _PIN_RAD)


def _reproduce(arm: RobotModel, q: Array, goal: Array) -> bool:
    """Whether every row of joints q (m, n) puts the flange at goal (4, 4) by forward kinematics."""
    dp, da = pose_errors(arm.forward(np.asarray(q, dtype=np.float64)), goal[None])
    return bool(np.all(dp <= POSITION_TOL_MM) and np.all(da <= ANGLE_TOL_RAD))


def _nearest(arm: RobotModel, solutions: Array, joints: Array, previous: Array) -> Array:
    """The solution nearest ``joints`` (by whole turns), unwrapped near ``previous``."""
    assert solutions.shape[0] > 0, "a target reached before is reached again"
    moved, _ = unwrap_near(arm, np.asarray(solutions), previous)
    best: Array = moved[int(np.argmin(np.abs(moved - joints).max(axis=1)))]
    return best
