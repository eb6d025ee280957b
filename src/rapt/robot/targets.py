"""Where a robot's flange must be in a situation, read from the solved body poses.

``TOOL / R, F OF B`` puts R's flange at F's frame, so in every situation the flange target
is ``flange2base = base2world^-1 @ B2world @ F2B``. Where B keeps freedom, the target is a
family: B may move by ``exp(t1 xi1 + t2 xi2)`` (world twists xi of the motions it keeps,
the rotation's parameter an angle in rad, a translation's a length in mm), and the flange
with it. That is exact when B's positions are one coset of a displacement subgroup (the
exponential of the subgroup's algebra stays in it: a spin about a pin, a slide, a spin
and slide about one axis, a slide in a plane); where the motions are only first-order
(a closed loop, the numeric back end's null space), the family leaves B's set at second
order, and the caller's check after pinning the choice says so.

:func:`read_freedom` is the one place that reads a placement's freedom.

>>> import numpy as np
>>> xi = np.array([[0.0, -50.0, 0.0, 0.0, 0.0, 1.0]])      # spin about x = 50 along z
>>> M = exp_twists(xi * np.pi / 2)[0]
>>> [round(float(c), 9) + 0.0 for c in M[:3, 3]]
[50.0, -50.0, 0.0]
"""
from __future__ import annotations

import math

import numpy as np

from rapt.records import record
from rapt.robot.choose import Freedom
from rapt.robot.model import Array, JointKind, RobotModel
from rapt.solve.result import Method, Placement

#: below this (rad per unit of the twist) a twist turns nothing: a translation
_TURNS = 1e-9
#: a rotation whose pitch (mm per rad) is below this is a pure rotation (its parameter periodic)
_PITCH = 1e-9
_SAMPLES = 120


@record(frozen=True)
class ToolFreedom:
    """What a body may still do in one situation, in world terms: its DOF, twists (dof, 6)
    (v in mm, w in rad) spanning those motions, their description, and whether they are
    only first-order (``first_order``: the numeric back end's null space)."""

    dof: int
    twists: Array
    description: str
    first_order: bool


def read_freedom(p: Placement) -> ToolFreedom:
    """The freedom of a placement, the one reading of it in the robot stage.

    Today a placement has ``dof``, ``twists`` and a description; a structured ``Freedom``
    (its subgroup, its twists, whether they are instantaneous) replaces them here alone."""
    twists = p.twists if p.twists is not None and p.dof else np.zeros((0, 6))
    return ToolFreedom(p.dof, np.asarray(twists, dtype=np.float64), p.freedom.describe(), p.method is Method.NUMERIC)


def exp_twists(xi: Array) -> Array:
    """exp of world twists xi (m, 6) (v, w): the displacements (m, 4, 4), by Rodrigues."""
    v, w = xi[:, :3], xi[:, 3:]
    t = np.linalg.norm(w, axis=1)
    small = t < 1e-6
    ts = np.where(small, 1.0, t)
    a = np.where(small, 1.0 - t * t / 6.0, np.sin(ts) / ts)
    b = np.where(small, 0.5 - t * t / 24.0, (1.0 - np.cos(ts)) / ts ** 2)
    c = np.where(small, 1.0 / 6.0 - t * t / 120.0, (ts - np.sin(ts)) / ts ** 3)
    W = np.zeros((xi.shape[0], 3, 3))
    W[:, 0, 1], W[:, 0, 2], W[:, 1, 2] = -w[:, 2], w[:, 1], -w[:, 0]
    W[:, 1, 0], W[:, 2, 0], W[:, 2, 1] = w[:, 2], -w[:, 1], w[:, 0]
    W2 = W @ W
    eye = np.eye(3)[None]
    R = eye + a[:, None, None] * W + b[:, None, None] * W2
    V = eye + b[:, None, None] * W + c[:, None, None] * W2
    M = np.zeros((xi.shape[0], 4, 4))
    M[:, :3, :3] = R
    M[:, :3, 3] = np.einsum("mij,mj->mi", V, v)
    M[:, 3, 3] = 1.0
    return M


@record(frozen=True)
class Motions:
    """A basis of a freedom for choosing: twists (k, 6) scaled so that each parameter is
    an angle (rad) or a length (mm), and per parameter whether it is periodic (a pure
    rotation) or a translation (bounded by the robot's reach)."""

    twists: Array
    periodic: tuple[bool, ...]
    translation: tuple[bool, ...]


def motion_basis(freedom: ToolFreedom) -> Motions | None:
    """Parameters for a freedom of 1 or 2 DOF (None for more): the rotations of the span
    first, cleared of the span's own translations, then those translations, orthonormal."""
    X = freedom.twists
    if not 1 <= X.shape[0] <= 2 or X.shape[0] != freedom.dof:
        return None
    _, s, vt = np.linalg.svd(X[:, 3:].T, full_matrices=True)
    top = float(s[0]) if s.size else 0.0
    r = int(np.sum(s > _TURNS * max(1.0, top)))
    rotations, translations = vt[:r] @ X, vt[r:X.shape[0]] @ X
    if translations.shape[0]:
        q, _ = np.linalg.qr(translations[:, :3].T)
        translations = np.concatenate([q.T, np.zeros((q.shape[1], 3))], axis=1)
        rotations = rotations.copy()
        rotations[:, :3] -= (q @ (q.T @ rotations[:, :3].T)).T
    rows, periodic = [], []
    for xi in rotations:
        xi = xi / float(np.linalg.norm(xi[3:]))
        rows.append(xi)
        periodic.append(abs(float(xi[:3] @ xi[3:])) < _PITCH)
    rows.extend(translations)
    k = len(rows)
    return Motions(np.array(rows), tuple(periodic) + (False,) * translations.shape[0],
                   (False,) * r + (True,) * (k - r))


def reach_mm(model: RobotModel) -> float:
    """A bound on how far the flange's origin can be from the base's (mm)."""
    lengths = [float(np.linalg.norm(j.origin[:3, 3])) for j in model.joints]
    lengths.append(float(np.linalg.norm(model.flange2last[:3, 3])))
    slides = [max(abs(j.lower), abs(j.upper)) for j in model.joints if j.kind is JointKind.PRISMATIC]
    return sum(lengths) + sum(s for s in slides if math.isfinite(s))


@record(frozen=True)
class Target:
    """The flange's target in one situation: flange2base (4, 4) at the solved pose, and,
    where the tool body keeps freedom the stage can choose within, the family of flange
    poses (``family``) with the body's pose at each parameter (:meth:`body_pose`)."""

    situation: int
    flange2base: Array
    body2world: Array
    base2world: Array
    feature2body: Array
    freedom: ToolFreedom
    motions: Motions | None
    family: Freedom | None

    def body_pose(self, t: Array) -> Array:
        """The tool body's pose B2world (4, 4) at the family's parameter t (k,)."""
        if self.motions is None:
            return self.body2world
        M = exp_twists((np.asarray(t, dtype=np.float64) @ self.motions.twists)[None])[0]
        pose: Array = M @ self.body2world
        return pose


def flange_target(situation: int, body2world: Array, feature2body: Array, base2world: Array,
                  freedom: ToolFreedom, model: RobotModel) -> Target:
    """The target for the tool body at ``body2world`` with its freedom (1 or 2 DOF give a
    family; 0, or more than 2, a fixed pose)."""
    world2base = np.linalg.inv(base2world)
    flange2world = body2world @ feature2body
    fixed = world2base @ flange2world
    motions = motion_basis(freedom) if freedom.dof else None
    if motions is None:
        return Target(situation, fixed, body2world, base2world, feature2body, freedom, None, None)
    basis = motions.twists
    lower, upper = [], []
    reach = reach_mm(model)
    origin = fixed[:3, 3]
    for xi, periodic, slide in zip(basis, motions.periodic, motions.translation):
        if slide:   # the flange's origin moves along u (base frame): keep it within reach
            u = world2base[:3, :3] @ xi[:3]
            centre = -float(origin @ u)
            lower.append(centre - reach)
            upper.append(centre + reach)
        else:
            lower.append(-math.pi)
            upper.append(math.pi)

    def family(t: Array) -> Array:
        poses: Array = world2base @ exp_twists(t @ basis) @ flange2world
        return poses

    samples = _SAMPLES if len(basis) == 1 else 2 * _SAMPLES
    return Target(situation, fixed, body2world, base2world, feature2body, freedom, motions,
                  Freedom(family, tuple(lower), tuple(upper), motions.periodic, samples))
