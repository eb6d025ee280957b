"""Choosing what the robot takes: a solution, and a pose within the tool's freedom.

The measure, from the previous joints p (the previous situation's, or the start):

1. keep the configuration: a solution whose configuration differs from ``keep`` (the
   previous one, when given) comes after every one that does not;
2. the largest joint change max_i |q_i - p_i|, smallest first;
3. the smallest margin to a joint limit min_i min(q_i - lower_i, upper_i - q_i), largest
   first (a continuous joint has no margin to lose);
4. the total change sum_i |q_i - p_i|, smallest first, so that among equals on 2 and 3
   (as when one joint's change dominates whatever the freedom does) the nearest is taken.

Values within ``TIE`` (1e-9) are equal at steps 2 and 3. Angles count in radians,
prismatic joints in metres. Each angle q_i is first moved by whole turns to the
equivalent within its limits nearest p_i (:func:`unwrap_near`): the chosen ``joints`` may
differ from the (-pi, pi] ``solution`` by whole turns.

A :class:`Freedom` is a family of flange targets over a parameter t. It is sampled densely
(``samples`` values of t, 120 by default: every 3 degrees of a spin; 36 for an arm solved
numerically, tracked from sample to sample), every offered solution at every sample is
measured, and the best is refined on its branch, keeping at each value the solution
nearest the best so far: for one parameter, rounds of 17 evenly spaced values in the
interval between the best's neighbours; for two, a pattern search over the 3 x 3 values
around the best (it moves to a better one, or halves its step where none is better).
Refinement stops when the step is below 1e-7 (rad or mm), after 10 rounds (150 for two),
or when a round finds nothing better on a flat stretch of the measure.
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import field

import numpy as np
from numpy.typing import NDArray

from rapt.records import record
from rapt.robot.configuration import Configuration, configuration, configuration_signs
from rapt.robot.ik import (BatchSolutions, IKMethod, Unreachable, UnreachableReason, concatenate,
                           ik_method, out_of_reach, solve_ik, solve_ik_arrays, solve_ik_batch)
from rapt.robot.ik_numeric import SEARCH_STARTS
from rapt.robot.model import Array, JointKind, RobotModel, wrap_angles

TIE = 1e-9
_TURN = 2.0 * math.pi
_NUMERIC_SAMPLES = 36
#: random starts per sample when tracking a numerically solved arm: none, only the
#: previous sample's solutions and the previous joints (the first sample searches fully)
_NUMERIC_TRACK_STARTS = 0
_ROUNDS = {1: 10, 2: 150}
_ROUND_POINTS = {1: 17, 2: 3}
_T_RESOLUTION = 1e-7
#: a branch may not jump more than this (rad) between neighbouring refinement points
_BRANCH_JUMP = 0.5


@record(frozen=True)
class Freedom:
    """Flange targets ``flange2base(t)`` for t in [lower, upper] (k parameters, k = 1 or 2).

    ``flange2base`` maps a batch of parameters (m, k) to poses (m, 4, 4) in mm. A periodic
    parameter's range is one period (its upper end is its lower end)."""

    flange2base: Callable[[Array], Array] = field(repr=False)
    lower: tuple[float, ...]
    upper: tuple[float, ...]
    periodic: tuple[bool, ...]
    samples: int = 120


def spin_freedom(axis2base: Array, flange2base_at_zero: Array, samples: int = 120) -> Freedom:
    """The flange turned by t in [-pi, pi) about the z axis of ``axis2base`` (4, 4), from
    its pose at t = 0: the freedom a pin keeps about its own axis."""
    base2axis = np.linalg.inv(axis2base)

    def family(t: Array) -> Array:
        c, s = np.cos(t[:, 0]), np.sin(t[:, 0])
        Rz = np.zeros((t.shape[0], 4, 4))
        Rz[:, 0, 0], Rz[:, 0, 1], Rz[:, 1, 0], Rz[:, 1, 1] = c, -s, s, c
        Rz[:, 2, 2] = Rz[:, 3, 3] = 1.0
        poses: Array = axis2base @ Rz @ (base2axis @ flange2base_at_zero)
        return poses

    return Freedom(family, (-math.pi,), (math.pi,), (True,), samples)


@record(frozen=True)
class Choice:
    """What the robot takes: the parameter ``t`` (empty without freedom), the flange pose
    (4, 4, mm), the ``joints`` (n,: near the previous ones) and the same ``solution``
    wrapped to (-pi, pi], every solution offered at that pose (k, n), whether that list is
    complete, the configuration and the parts ``changed`` from the one kept, and the
    measure's values (rad, or m for prismatic joints; ``limit_margin`` is inf when every
    joint is continuous)."""

    t: Array
    flange2base: Array
    joints: Array
    solution: Array
    solutions: Array
    complete: bool
    configuration: Configuration
    changed: tuple[str, ...]
    max_change: float
    limit_margin: float
    total_change: float


def unwrap_near(model: RobotModel, q: Array, previous: Array) -> tuple[Array, NDArray[np.bool_]]:
    """Each angle of q (..., n) moved by whole turns to its equivalent within the limits
    nearest ``previous`` (n,); and whether every joint has one (and lengths are within)."""
    lo, hi = model.lower, model.upper
    turns = np.round((previous - q) / _TURN)
    # an infinite limit gives an infinite bound on the turns, and k stays finite: turns is,
    # and a finite limit bounds it on that side (np.clip is minimum(maximum(.), .))
    k_lo = np.ceil((lo - q) / _TURN - 1e-12)
    k_hi = np.floor((hi - q) / _TURN + 1e-12)
    k = np.clip(turns, k_lo, k_hi)
    periodic = model.periodic
    moved = np.where(periodic, q + _TURN * k, q)
    ok = np.where(periodic, k_lo <= k_hi, (q >= lo - 1e-12) & (q <= hi + 1e-12)).all(axis=-1)
    return moved, np.asarray(ok)


def _scale(model: RobotModel) -> Array:
    """Per joint: 1 for angles (rad), 1/1000 for lengths (mm to m)."""
    return np.array([1.0 if j.kind is JointKind.REVOLUTE else 1e-3 for j in model.joints])


def measure(model: RobotModel, joints: Array, previous: Array) -> tuple[Array, Array, Array]:
    """Largest change, smallest limit margin, total change of joints (..., n) from
    ``previous`` (already unwrapped near it)."""
    w = _scale(model)
    change = np.abs(joints - previous) * w
    margin = np.minimum(joints - model.lower, model.upper - joints) * w
    return change.max(axis=-1), margin.min(axis=-1), change.sum(axis=-1)


def best_index(changed: NDArray[np.bool_], max_change: Array, margin: Array,
               total: Array) -> int:
    """The index the measure puts first (see the module's docstring); -1 if empty."""
    idx = np.arange(max_change.shape[0])
    if idx.size == 0:
        return -1
    for values, sense in ((changed.astype(float), 0.0), (max_change, TIE), (-margin, TIE)):
        v = values[idx]
        idx = idx[v <= v.min() + sense]
    return int(idx[np.argmin(total[idx])])


@record(frozen=True)
class Candidates:
    """Offered solutions of many poses, flattened: which pose, wrapped and unwrapped."""

    pose: NDArray[np.intp]
    solution: Array
    joints: Array

    def rows(self, rows: NDArray[np.intp]) -> Candidates:
        return Candidates(self.pose[rows], self.solution[rows], self.joints[rows])


def offered_candidates(model: RobotModel, found: BatchSolutions, previous: Array) -> Candidates:
    """Every offered solution of a batch, unwrapped near ``previous`` (those with no
    equivalent within the limits dropped)."""
    pose, row = np.nonzero(found.offered)
    solution = found.joints[pose, row]
    joints, ok = unwrap_near(model, solution, previous)
    return Candidates(pose[ok], solution[ok], joints[ok])


def pick(model: RobotModel, cands: Candidates, previous: Array,
         keep: Configuration | None) -> int:
    """The candidate the measure puts first (-1 if there is none)."""
    if keep is None or cands.pose.shape[0] == 0 or not any(keep.signs):
        changed = np.zeros(cands.pose.shape[0], dtype=bool)
    else:
        _, _, signs = configuration_signs(model, cands.solution)
        changed = (signs * np.array(keep.signs)[None] < 0).any(axis=1)
    mx, margin, total = measure(model, cands.joints, previous)
    return best_index(changed, mx, margin, total)


Samples = tuple[Array, Array, BatchSolutions]


def choose(model: RobotModel, target: Freedom | Array, previous: Array,
           keep: Configuration | None = None, samples: Samples | None = None) -> Choice | Unreachable:
    """The choice for a fixed flange pose (4, 4) or within a :class:`Freedom`, by the
    measure from ``previous`` (n,) keeping configuration ``keep`` where possible; or why
    the robot reaches none of it. ``samples`` are the freedom's from :func:`sample`, if
    the caller has them already."""
    previous = np.asarray(previous, dtype=np.float64)
    if not isinstance(target, Freedom):
        found = solve_ik_arrays(model, target[None], previous[None])
        cands = offered_candidates(model, found, previous)
        i = pick(model, cands, previous, keep)
        if i < 0:
            why = solve_ik(model, target, near=previous).unreachable
            assert why is not None
            return why
        return _choice(model, _best(np.zeros(0), target, found, 0, cands, i), previous, keep)
    ts, poses, found = samples if samples is not None else sample(model, target, previous)
    cands = offered_candidates(model, found, previous)
    i = pick(model, cands, previous, keep)
    if i < 0:
        return _least_unreachable(model, poses)
    j = int(cands.pose[i])
    best = _refine(model, target, ts, _best(ts[j], poses[j], found, j, cands, i), previous)
    return _choice(model, best, previous, keep)


@record(frozen=True)
class _Best:
    """The best so far: its parameter, pose, the solutions offered there, the solution."""

    t: Array
    pose: Array
    offered: Array
    complete: bool
    solution: Array
    joints: Array


def _best(t: Array, pose: Array, found: BatchSolutions, j: int, cands: Candidates,
          i: int) -> _Best:
    return _Best(t, pose, found.joints[j, found.offered[j]], bool(found.complete[j]),
                 cands.solution[i], cands.joints[i])


def _choice(model: RobotModel, best: _Best, previous: Array,
            keep: Configuration | None) -> Choice:
    mx, margin, total = measure(model, best.joints, previous)
    config = configuration(model, best.solution)
    return Choice(t=best.t, flange2base=best.pose, joints=best.joints,
                  solution=best.solution, solutions=best.offered,
                  complete=best.complete, configuration=config,
                  changed=() if keep is None else config.changes_from(keep),
                  max_change=float(mx), limit_margin=float(margin), total_change=float(total))


def sample_parameters(freedom: Freedom, count: int) -> Array:
    """Evenly spread parameter values (m, k): ``count`` per parameter for one, the square
    root of it per parameter for two; a periodic range leaves out its upper end."""
    k = len(freedom.lower)
    if k not in (1, 2):
        raise ValueError(f"a freedom has 1 or 2 parameters, not {k}")
    per = count if k == 1 else max(2, int(math.isqrt(count)))
    axes = []
    for lo, hi, periodic in zip(freedom.lower, freedom.upper, freedom.periodic):
        axes.append(np.linspace(lo, hi, per, endpoint=not periodic) if hi > lo else np.array([lo]))
    grid = np.meshgrid(*axes, indexing="ij")
    return np.stack([g.reshape(-1) for g in grid], axis=1)


def sample(model: RobotModel, freedom: Freedom, previous: Array) -> Samples:
    """Parameters (m, k), poses (m, 4, 4) and solutions over the freedom's samples.

    A numerically solved arm is tracked: each sample's search starts from the previous
    sample's solutions (and a few random starts), the first from the full search."""
    numeric = ik_method(model) is IKMethod.NUMERIC
    ts = sample_parameters(freedom, min(freedom.samples, _NUMERIC_SAMPLES) if numeric
                           else freedom.samples)
    poses = freedom.flange2base(ts)
    nears = np.broadcast_to(previous, (ts.shape[0], model.dof))
    if not numeric:
        return ts, poses, solve_ik_arrays(model, poses, nears)
    parts: list[BatchSolutions] = []
    seeds: Array | None = None
    for i in range(ts.shape[0]):
        b = solve_ik_arrays(model, poses[i:i + 1], nears[i:i + 1], seeds,
                            _NUMERIC_TRACK_STARTS if i else SEARCH_STARTS)
        parts.append(b)
        if b.valid.any():
            seeds = b.joints[0, b.valid[0]]
    return ts, poses, concatenate(parts)


def _refine(model: RobotModel, freedom: Freedom, ts: Array, best: _Best, previous: Array) -> _Best:
    """Zoom in on the best sample's neighbourhood along its branch (the module's docstring);
    the branch keeps the best's configuration, so the measure's first step plays no part."""
    k = ts.shape[1]
    lower, upper = np.array(freedom.lower), np.array(freedom.upper)
    span = upper - lower
    half = np.array([np.diff(np.unique(ts[:, d])).min() if np.unique(ts[:, d]).size > 1 else 0.0
                     for d in range(k)])
    per = _ROUND_POINTS[k]
    for _ in range(_ROUNDS[k]):
        if np.all(2.0 * half <= _T_RESOLUTION):
            break
        points = np.concatenate([best.t[None], _round_points(freedom, best.t, half, per)])
        poses = freedom.flange2base(points)
        found = solve_ik_arrays(model, poses, np.broadcast_to(previous, (points.shape[0], model.dof)),
                                seeds=best.joints[None], starts=0)
        cands = offered_candidates(model, found, previous)
        # the branch: at each point, the solution nearest the best so far
        gap = np.abs(cands.joints - best.joints).max(axis=1)
        order = np.lexsort((gap, cands.pose))
        first = order[np.r_[True, np.diff(cands.pose[order]) != 0]] if order.size else order
        rows = first[gap[first] <= _BRANCH_JUMP]
        if rows.size == 0:
            break
        sub = cands.rows(rows)
        i = pick(model, sub, previous, None)
        p = int(sub.pose[i])
        _, _, totals = measure(model, sub.joints, previous)
        if p == 0 and np.ptp(totals) <= TIE:
            break                       # flat: no point in this round is any better
        t = points[p].copy()
        periodic = np.array(freedom.periodic)
        t[periodic] = lower[periodic] + np.mod(t[periodic] - lower[periodic], span[periodic])
        best = _best(t, poses[p], found, p, sub, i)
        if k == 1:
            half = half / 8.0           # to the best's neighbours: a 1-D optimum lies between
        elif p == 0:
            half = half / 2.0           # 2-D: narrow only where no neighbour is better, so the
                                        # search can walk along a valley running diagonally
    return best


def _round_points(freedom: Freedom, center: Array, half: Array, per: int) -> Array:
    axes = []
    for d, (lo, hi, periodic) in enumerate(zip(freedom.lower, freedom.upper, freedom.periodic)):
        a, b = center[d] - half[d], center[d] + half[d]
        if not periodic:
            a, b = max(a, lo), min(b, hi)
        axes.append(np.linspace(a, b, per))
    grid = np.meshgrid(*axes, indexing="ij")
    return np.stack([g.reshape(-1) for g in grid], axis=1)


def _least_unreachable(model: RobotModel, poses: Array) -> Unreachable:
    """Why nothing in the freedom is reached: of the explanations at 8 samples spread over
    it, the one nearest success (below the floor, then past a limit, then out of reach;
    least first)."""
    picks = np.unique(np.linspace(0, poses.shape[0] - 1, 8).round().astype(int))
    found = np.array([r.found.shape[0] > 0 for r in solve_ik_batch(model, poses[picks], explain=False)])
    # reasons from solutions found are cheap; the out-of-reach fits run as one batch
    whys = [r.unreachable for r in solve_ik_batch(model, poses[picks[found]])]
    if not found.all():
        whys += out_of_reach(model, poses[picks[~found]])
    known = [w for w in whys if w is not None]
    assert known, "an unreached pose always has a reason"
    order = {UnreachableReason.BELOW_FLOOR: 0, UnreachableReason.PAST_LIMIT: 1,
             UnreachableReason.OUT_OF_REACH: 2}
    return min(known, key=lambda w: (order[w.reason], w.distance_mm + w.past_limit))


def current_configuration(model: RobotModel, joints: Array) -> Configuration:
    """The configuration of joints (n,) (the start's, before situation 0)."""
    return configuration(model, wrap_angles(np.asarray(joints, dtype=np.float64), model.periodic))
