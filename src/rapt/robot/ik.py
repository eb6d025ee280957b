"""Inverse kinematics with every solution, each verified by forward kinematics.

:func:`solve_ik` finds the joint vectors that put the flange at a pose, by the first of:

- the UR closed form (:mod:`rapt.robot.ik_ur`) for the built-in models;
- EAIK's closed form (:mod:`rapt.robot.ik_eaik`) for a 6R arm whose axes it decomposes;
- a multistart damped least-squares search (:mod:`rapt.robot.ik_numeric`), whose list
  may miss solutions: ``complete`` is then False.

Where EAIK's answers for a pose contain no verified solution (EAIK is fragile at some
singular poses, its least-squares answers included), they seed the numeric search for
that pose, whose answers are then marked incomplete.

Every candidate is polished (Newton steps remove a closed form's round-off) and kept only
if :meth:`RobotModel.forward` reproduces the pose to ``POSITION_TOL_MM`` and
``ANGLE_TOL_RAD``. Angles are wrapped to (-pi, pi]; one solution stands for all its
whole-turn equivalents. A solution is offered when some equivalent is within every joint's
limits and no moving point of the arm (see :func:`rapt.robot.model.floor_clearance`) is
below the base's z = 0 plane. When none is offered, ``unreachable`` says why.

>>> from rapt.robot.builtin import builtin_model
>>> arm = builtin_model("UR5E")
>>> q = np.radians([10.0, -80.0, 70.0, -60.0, -80.0, 20.0])
>>> result = solve_ik(arm, arm.forward(q))
>>> len(result.solutions), result.complete
(8, True)
"""
from __future__ import annotations

import math
from enum import Enum
from typing import Any

import numpy as np
from numpy.typing import NDArray

from rapt.records import record
from rapt.robot import ik_numeric
from rapt.robot.ik_eaik import eaik_solver
from rapt.robot.ik_ur import WRIST_SINGULAR, is_ur_table, ur_candidates
from rapt.robot.model import (ANGLE_TOL_RAD, FLOOR_TOL_MM, POSITION_TOL_MM, Array, RobotModel,
                              chain_frames, lowest_point, pose_errors, wrap_angles)

#: two verified solutions closer than this (rad or mm, every joint) are one
SAME_SOLUTION = 1e-7
_TURN = 2.0 * math.pi
#: random starts of the least-squares fit that says how far out of reach a pose is
REACH_STARTS = 24
_LIMIT_SLACK = 1e-12


class IKMethod(Enum):
    UR_CLOSED_FORM = "closed form (UR)"
    EAIK = "closed form (EAIK)"
    NUMERIC = "numeric search"


class UnreachableReason(Enum):
    OUT_OF_REACH = "out of reach"
    PAST_LIMIT = "past a joint limit"
    BELOW_FLOOR = "below the mounting plane"


@record(frozen=True)
class Unreachable:
    """Why no solution is offered.

    OUT_OF_REACH: ``distance_mm`` is the least position error of a least-squares fit that
    holds the target's orientation and ignores the limits. PAST_LIMIT: of the solutions
    (above the floor where some are), the one whose worst joint is least past its limit
    has ``joint`` past by ``past_limit`` (rad, or mm for a prismatic joint). BELOW_FLOOR:
    every solution within the limits puts a moving point below z = 0 (``distance_mm`` is
    the least depth)."""

    reason: UnreachableReason
    distance_mm: float = 0.0
    joint: str = ""
    past_limit: float = 0.0


@record(frozen=True, eq=False)
class IKResult:
    """The offered ``solutions`` (k, n): rad wrapped to (-pi, pi], mm for prismatic
    joints; every verified solution ``found`` (k', n) with its two checks (k',).

    ``complete``: every solution branch is in ``found`` (closed forms), or the list may
    miss some (a numeric search). At a UR wrist singularity (``wrist_singular``) a branch
    is a one-parameter family, and ``found`` has one member of each (see ik_ur)."""

    solutions: Array
    complete: bool
    method: IKMethod
    found: Array
    within_limits: NDArray[np.bool_]
    above_floor: NDArray[np.bool_]
    wrist_singular: bool = False
    unreachable: Unreachable | None = None


def ik_method(model: RobotModel) -> IKMethod:
    """Which solver :func:`solve_ik` uses for this model."""
    if model.family == "UR" and model.dh is not None and is_ur_table(model.dh):
        return IKMethod.UR_CLOSED_FORM
    return IKMethod.EAIK if eaik_solver(model) is not None else IKMethod.NUMERIC


def solve_ik(model: RobotModel, flange2base: Array, near: Array | None = None,
             seeds: Array | None = None, explain: bool = True,
             starts: int = ik_numeric.SEARCH_STARTS) -> IKResult:
    """Every solution for one pose (4, 4), mm. ``near`` (n,) picks the representative at a
    singularity and starts the numeric search, with ``seeds`` (k, n) and ``starts`` random
    starts; ``explain`` computes ``unreachable`` when nothing is offered (a least-squares
    fit: skip it when sampling)."""
    nears = None if near is None else np.asarray(near, dtype=np.float64)[None]
    return solve_ik_batch(model, flange2base[None], nears, seeds, explain, starts)[0]


def solve_ik_batch(model: RobotModel, flange2base: Array, near: Array | None = None,
                   seeds: Array | None = None, explain: bool = True,
                   starts: int = ik_numeric.SEARCH_STARTS) -> list[IKResult]:
    """:func:`solve_ik` for poses (m, 4, 4), ``near`` (m, n) or None; ``seeds`` (k, n) are
    extra starts for the numeric search, shared by every pose."""
    b = solve_ik_arrays(model, flange2base, near, seeds, starts)
    results = []
    for i in range(flange2base.shape[0]):
        rows = b.valid[i]
        why = None
        if explain and not b.offered[i].any():
            why = (_out_of_reach(model, flange2base[i], None if near is None else near[i], seeds)
                   if not rows.any() else
                   _why_not_offered(model, b.excess[i, rows], b.within[i, rows], b.above[i, rows],
                                    b.clearance[i, rows]))
        results.append(IKResult(b.joints[i, b.offered[i]], bool(b.complete[i]), b.method, b.joints[i, rows],
                                b.within[i, rows], b.above[i, rows], bool(b.singular[i]), why))
    return results


@record(frozen=True, eq=False)
class BatchSolutions:
    """:func:`solve_ik_batch`'s findings as arrays, for callers that sample many poses:
    candidate ``joints`` (m, k, n), which are verified distinct solutions (``valid``),
    within the limits, above the floor, and ``offered`` (all m, k); per pose whether the
    list is ``complete`` (m,)."""

    joints: Array
    valid: NDArray[np.bool_]
    within: NDArray[np.bool_]
    above: NDArray[np.bool_]
    clearance: Array
    excess: Array
    singular: NDArray[np.bool_]
    method: IKMethod
    complete: NDArray[np.bool_]

    @property
    def offered(self) -> NDArray[np.bool_]:
        return self.within & self.above


def solve_ik_arrays(model: RobotModel, flange2base: Array, near: Array | None = None,
                    seeds: Array | None = None,
                    starts: int = ik_numeric.SEARCH_STARTS) -> BatchSolutions:
    """The solutions of poses (m, 4, 4) as arrays (no explanations)."""
    method = ik_method(model)
    m = flange2base.shape[0]
    singular = np.zeros(m, dtype=bool)
    if method is IKMethod.UR_CLOSED_FORM:
        assert model.dh is not None
        Q = ur_candidates(model.dh, flange2base, near)
        s5 = np.abs(np.sin(np.where(np.isnan(Q[:, :, 4]), 1.0, Q[:, :, 4])))
        singular = s5.min(axis=1) < WRIST_SINGULAR
    elif method is IKMethod.EAIK:
        solver = eaik_solver(model)
        assert solver is not None
        Q = _padded(solver.candidates(flange2base), model.dof)
    else:
        Q = _numeric_candidates(model, flange2base, near, seeds, starts)
    raw = Q
    Q, valid, clearance = _verified(model, flange2base, Q)
    complete = np.full(m, method is not IKMethod.NUMERIC)
    if method is IKMethod.EAIK and not valid.any(axis=1).all():
        Q, valid, clearance, complete = _eaik_fallback(model, flange2base, near, raw, Q, valid,
                                                       clearance, complete)
    excess = limit_excess(model, Q)
    within = valid & ~(excess > 0.0).any(axis=2)
    above = valid & (clearance >= -FLOOR_TOL_MM)
    return BatchSolutions(Q, valid, within, above, clearance, excess, singular, method, complete)


def _eaik_fallback(model: RobotModel, targets: Array, near: Array | None, raw: Array, Q: Array,
                   valid: NDArray[np.bool_], clearance: Array,
                   complete: NDArray[np.bool_]) -> tuple[Array, NDArray[np.bool_], Array, NDArray[np.bool_]]:
    """For poses where none of EAIK's answers verified: the numeric search from those
    answers (and ``near``), all such poses in one batch; their lists are incomplete."""
    missed = np.flatnonzero(~valid.any(axis=1))
    starts = np.where(np.isfinite(raw[missed]), raw[missed], 0.0)           # (p, k, n)
    if near is not None:
        starts = np.concatenate([near[missed][:, None], starts], axis=1)
    p, k, n = starts.shape
    ends = ik_numeric.search(model, np.repeat(targets[missed], k, axis=0),
                             starts.reshape(p * k, n)).reshape(p, k, n)
    width = max(Q.shape[1], k)
    merged = np.full((targets.shape[0], width, n), np.nan)
    merged[:, :Q.shape[1]] = np.where(valid[:, :, None], Q, np.nan)
    merged[missed] = np.nan
    merged[missed, :k] = ends
    Q2, valid2, clearance2 = _verified(model, targets, merged)
    complete = complete.copy()
    complete[missed] = False
    return Q2, valid2, clearance2, complete


def concatenate(parts: list[BatchSolutions]) -> BatchSolutions:
    """Batches of the same model and method one after the other (k padded with invalid rows)."""
    k = max(p.joints.shape[1] for p in parts)

    def pad(x: NDArray[Any], fill: float | bool) -> NDArray[Any]:
        out = np.full((x.shape[0], k) + x.shape[2:], fill, dtype=x.dtype)
        out[:, :x.shape[1]] = x
        return out

    return BatchSolutions(
        np.concatenate([pad(p.joints, 0.0) for p in parts]),
        np.concatenate([pad(p.valid, False) for p in parts]),
        np.concatenate([pad(p.within, False) for p in parts]),
        np.concatenate([pad(p.above, False) for p in parts]),
        np.concatenate([pad(p.clearance, -np.inf) for p in parts]),
        np.concatenate([pad(p.excess, 0.0) for p in parts]),
        np.concatenate([p.singular for p in parts]), parts[0].method,
        np.concatenate([p.complete for p in parts]))


def _padded(per_pose: list[Array], n: int) -> Array:
    """Candidate lists of different lengths as one (m, k, n) array, NaN-padded."""
    k = max([c.shape[0] for c in per_pose] + [1])
    Q = np.full((len(per_pose), k, n), np.nan)
    for i, c in enumerate(per_pose):
        Q[i, :c.shape[0]] = c
    return Q


def _numeric_candidates(model: RobotModel, targets: Array, near: Array | None,
                        seeds: Array | None, count: int) -> Array:
    """The multistart search for every pose at once (one batch of rows): (m, k, n)."""
    m = targets.shape[0]
    per_pose = [ik_numeric.search_starts(model, None if near is None else near[i], seeds, count,
                                         include_start=count > 0) for i in range(m)]
    k = per_pose[0].shape[0]
    # seeds alone (tracking) converge in a few steps or not at all
    iterations = ik_numeric.SEARCH_ITERATIONS if count > 0 else ik_numeric.TRACK_ITERATIONS
    ends = ik_numeric.search(model, np.repeat(targets, k, axis=0), np.concatenate(per_pose),
                             iterations)
    return ends.reshape(m, k, model.dof)


def _verified(model: RobotModel, targets: Array,
              Q: Array) -> tuple[Array, NDArray[np.bool_], Array]:
    """Candidates (m, k, n) polished, verified, wrapped, and de-duplicated: the joints,
    which rows are distinct verified solutions (m, k), and their floor clearance (m, k)."""
    m, k, n = Q.shape
    flat = Q.reshape(m * k, n).copy()
    finite = np.isfinite(flat).all(axis=1)
    ok = np.zeros(m * k, dtype=bool)
    low = np.full(m * k, -np.inf)
    if finite.any():
        # polish only what is not already well within the tolerances (a closed form's
        # round-off usually is), then verify what was polished
        goal = targets[np.flatnonzero(finite) // k]
        q = flat[finite]
        frames, flange = chain_frames(model, q)
        dp, da = pose_errors(flange, goal)
        rough = (dp > 0.1 * POSITION_TOL_MM) | (da > 0.1 * ANGLE_TOL_RAD)
        if rough.any():
            q[rough] = ik_numeric.polish(model, q[rough], goal[rough])
            frames[rough], flange[rough] = chain_frames(model, q[rough])
            dp[rough], da[rough] = pose_errors(flange[rough], goal[rough])
        flat[finite] = q
        ok[finite] = (dp <= POSITION_TOL_MM) & (da <= ANGLE_TOL_RAD)
        low[finite] = lowest_point(frames, flange)
    flat = wrap_angles(np.where(ok[:, None], flat, 0.0), model.periodic)
    Q, ok2 = flat.reshape(m, k, n), ok.reshape(m, k)
    diff = np.abs(Q[:, :, None, :] - Q[:, None, :, :])
    diff = np.where(model.periodic, np.minimum(diff, _TURN - diff), diff)
    same = (diff < SAME_SOLUTION).all(axis=3) & ok2[:, None, :]
    earlier = np.tril(np.ones((k, k), dtype=bool), -1)
    duplicate = (same & earlier[None]).any(axis=2)
    return Q, ok2 & ~duplicate, low.reshape(m, k)


def limit_excess(model: RobotModel, q: Array) -> Array:
    """How far each joint of q (..., n) is past its limits (0 within them), taking the
    best whole-turn equivalent of each angle: (..., n), rad or mm."""
    lo = np.where(np.isfinite(model.lower), model.lower, -1e300)
    hi = np.where(np.isfinite(model.upper), model.upper, 1e300)
    plain = np.maximum(np.maximum(lo - q, q - hi), 0.0)
    # an angle may move by whole turns: its smallest equivalent at or above lo, if that
    # is past hi the better of it and the next one down
    up = q + _TURN * np.ceil((lo - _LIMIT_SLACK - q) / _TURN)
    turned = np.where(up <= hi + _LIMIT_SLACK, 0.0, np.minimum(up - hi, lo - (up - _TURN)))
    bounded = model.periodic & np.isfinite(model.lower) & np.isfinite(model.upper)
    excess = np.where(bounded, turned, plain)
    return np.asarray(np.where(excess <= _LIMIT_SLACK, 0.0, excess))


def _why_not_offered(model: RobotModel, excess: Array, within: NDArray[np.bool_],
                     above: NDArray[np.bool_], clearance: Array) -> Unreachable:
    if within.any():
        return Unreachable(UnreachableReason.BELOW_FLOOR, distance_mm=float(-clearance[within].max()))
    pool = np.flatnonzero(above) if above.any() else np.arange(excess.shape[0])
    worst = excess[pool].max(axis=1)
    best = pool[int(np.argmin(worst))]
    j = int(np.argmax(excess[best]))
    return Unreachable(UnreachableReason.PAST_LIMIT, joint=model.joints[j].name,
                       past_limit=float(excess[best, j]))


def _out_of_reach(model: RobotModel, target: Array, near: Array | None,
                  seeds: Array | None) -> Unreachable:
    return out_of_reach(model, target[None], near, seeds)[0]


def out_of_reach(model: RobotModel, targets: Array, near: Array | None = None,
                 seeds: Array | None = None) -> list[Unreachable]:
    """OUT_OF_REACH explanations for poses (m, 4, 4) that nothing reaches (one fit)."""
    starts = ik_numeric.search_starts(model, near, seeds, count=REACH_STARTS)
    distances = ik_numeric.least_position_errors(model, targets, starts)
    return [Unreachable(UnreachableReason.OUT_OF_REACH, distance_mm=float(d)) for d in distances]
