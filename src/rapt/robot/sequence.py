"""One configuration through a sequence of targets, where the robot can keep one.

Each target (a fixed flange pose or a :class:`Freedom`) is chosen by the measure of
:mod:`rapt.robot.choose` from the previous target's joints (the start before the first),
keeping the configuration the robot is in. Which configuration to begin in is decided
over the whole sequence: every configuration offered at the first target, and no
preference at all, is tried on the sampled solutions (no refinement), and the plan with
the fewest configuration changes wins (ties: no preference first, then the smallest sum
of largest joint changes). That plan is then chosen again with refinement.

A part of a configuration that is singular (sign 0) keeps the side it had before.

>>> from rapt.robot.builtin import builtin_model
>>> arm = builtin_model("UR5E")
>>> q = np.radians([10.0, -80.0, 70.0, -60.0, -80.0, 20.0])
>>> plan = plan_sequence(arm, [arm.forward(q), arm.forward(q + 0.1)], arm.start)
>>> plan.changes
()
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from rapt.records import record
from rapt.robot.choose import (Candidates, Choice, Freedom, Samples, best_index, choose,
                               current_configuration, measure, offered_candidates, sample, unwrap_near)
from rapt.robot.configuration import Configuration, configuration_signs
from rapt.robot.ik import BatchSolutions, Unreachable, solve_ik_arrays
from rapt.robot.model import Array, RobotModel


@record(frozen=True)
class ConfigurationChange:
    """The robot must change configuration between situations ``before`` and ``after``
    (indices into the targets): the ``parts`` that change, and both labels."""

    before: int
    after: int
    parts: tuple[str, ...]
    before_label: str
    after_label: str


@record(frozen=True)
class SequencePlan:
    """Per target its choice (or why it is not reached), and the configuration changes."""

    steps: tuple[Choice | Unreachable, ...]
    changes: tuple[ConfigurationChange, ...]


def merge(keep: Configuration | None, now: Configuration) -> Configuration:
    """``now`` with its singular parts on the side ``keep`` had."""
    if keep is None:
        return now
    signs = tuple(b if b else a for a, b in zip(keep.signs, now.signs))
    return Configuration(now.parts, signs, now.words)


def plan_sequence(model: RobotModel, targets: Sequence[Freedom | Array],
                  start: Array) -> SequencePlan:
    """The choices through ``targets`` from joints ``start`` (n,), one configuration kept
    where possible (see the module's docstring)."""
    start = np.asarray(start, dtype=np.float64)
    sampled = [_sampled(model, t, start) for t in targets]
    return _final(model, targets, sampled, start, _preferred(model, targets, sampled, start))


def preferred_configuration(model: RobotModel, targets: Sequence[Freedom | Array],
                            start: Array) -> Configuration | None:
    """The configuration :func:`plan_sequence` begins in (None: no preference), from the
    trial plans on the samples alone, for a caller that chooses target by target."""
    start = np.asarray(start, dtype=np.float64)
    return _preferred(model, targets, [_sampled(model, t, start) for t in targets], start)


def _preferred(model: RobotModel, targets: Sequence[Freedom | Array], sampled: list[Samples | None],
               start: Array) -> Configuration | None:
    found = [_found(t, s, model, start) for t, s in zip(targets, sampled)]
    first = found[0]
    labels: list[Configuration | None] = [None]
    if first.offered.any():
        parts, words, signs = configuration_signs(model, first.joints[first.offered])
        labels += [Configuration(parts, tuple(int(v) for v in row), words)
                   for row in np.unique(signs, axis=0)]
    best_prefer: Configuration | None = None
    best_score: tuple[int, int, float] | None = None
    signed = [_signed(model, f, start) for f in found]
    for prefer in labels:
        changes, total = _dry_run(model, signed, start, prefer)
        score = (changes, 0 if prefer is None else 1, total)
        if best_score is None or score < best_score:
            best_score, best_prefer = score, prefer
    return best_prefer


def _sampled(model: RobotModel, target: Freedom | Array, start: Array) -> Samples | None:
    """A freedom's samples (shared by every trial plan and the final one)."""
    return sample(model, target, start) if isinstance(target, Freedom) else None


def _found(target: Freedom | Array, samples: Samples | None, model: RobotModel,
           start: Array) -> BatchSolutions:
    if samples is not None:
        return samples[2]
    assert not isinstance(target, Freedom)
    return solve_ik_arrays(model, target[None], start[None])


@record(frozen=True)
class _Signed:
    """A target's offered candidates and their configurations' signs (k, parts), the same
    for every trial plan: which solutions are offered does not depend on the previous
    joints (only how each is unwrapped near them does)."""

    cands: Candidates
    signs: NDArray[np.int_]
    parts: tuple[str, ...]
    words: tuple[tuple[str, str], ...]


def _signed(model: RobotModel, found: BatchSolutions, start: Array) -> _Signed:
    cands = offered_candidates(model, found, start)
    parts, words, signs = configuration_signs(model, cands.solution)
    return _Signed(cands, signs, parts, words)


def _dry_run(model: RobotModel, signed: list[_Signed], start: Array,
             prefer: Configuration | None) -> tuple[int, float]:
    """Configuration changes and the sum of largest changes of a plan on the samples: the
    choice of :func:`rapt.robot.choose.pick` at each target, its signs computed once."""
    previous, keep = start, prefer
    changes, total = 0, 0.0
    for index, target in enumerate(signed):
        if target.cands.pose.shape[0] == 0:
            continue
        joints, _ = unwrap_near(model, target.cands.solution, previous)
        if keep is None or not any(keep.signs):
            changed = np.zeros(joints.shape[0], dtype=bool)
        else:
            changed = (target.signs * np.array(keep.signs)[None] < 0).any(axis=1)
        mx, margin, sums = measure(model, joints, previous)
        i = best_index(changed, mx, margin, sums)
        now = Configuration(target.parts, tuple(int(v) for v in target.signs[i]), target.words)
        if keep is not None and index > 0 and now.changes_from(keep):
            changes += 1
        total += float(np.abs(joints[i] - previous).max())
        previous, keep = joints[i], merge(keep, now)
    return changes, total


def _final(model: RobotModel, targets: Sequence[Freedom | Array], sampled: list[Samples | None],
           start: Array, prefer: Configuration | None) -> SequencePlan:
    previous, keep = start, prefer
    steps: list[Choice | Unreachable] = []
    changes: list[ConfigurationChange] = []
    last_index, last_label = -1, current_configuration(model, start).label
    for index, target in enumerate(targets):
        c = choose(model, target, previous, keep, sampled[index])
        steps.append(c)
        if isinstance(c, Unreachable):
            continue
        if keep is not None and last_index >= 0:
            parts = c.configuration.changes_from(keep)
            if parts:
                changes.append(ConfigurationChange(last_index, index, parts, last_label,
                                                   c.configuration.label))
        previous, keep = c.joints, merge(keep, c.configuration)
        last_index, last_label = index, c.configuration.label
    return SequencePlan(tuple(steps), tuple(changes))
