"""The configuration of a solution: which IK branch it is on, named for a person.

For a six-revolute arm three signs tell its branches apart, each the sign of a quantity
that passes through zero only at a singularity (so an arm cannot change it without
passing one). With a_i joint i's axis and o_i its origin (base frame, at the solution's
joints, unit vectors throughout), w the wrist point, where axes 5 and 6 come nearest (the
wrist centre of a spherical wrist, DH frame 5's origin for a UR arm), and r the end of the
arm's positioning part: o4 where axis 4 is parallel to axis 3 (the UR family's three
parallel axes), w otherwise:

- shoulder: S = (a1 x a2) . (w - o1). ``shoulder left`` where S < 0: seen from above,
  looking from the first axis toward the wrist, the wrist is left of the plane the upper
  arm and forearm swing in. S = 0 is the shoulder singularity (where the two roots of
  theta1 meet; for a UR arm the wrist point over the plane through axis 1 normal to x1).
- elbow: E = -sign(S) ((r - o2) x (o3 - o2)) . a3. ``elbow up`` where E < 0: the elbow
  (o3) is above the line from the shoulder (o2) to r as the arm reaches out. E = 0 is
  the elbow straight or folded (o2, o3, r in line).
- wrist: W = (a4 x a5) . a6. ``wrist flipped`` where W < 0 (for a UR arm sin theta5 > 0).
  W = 0 is the wrist singularity (axes 4 and 6 parallel).

The words follow Universal Robots' usage and fit arms that stand on their first axis;
for any 6R arm from a URDF they are the same signs. A value within 1e-9 of zero (the
quantities use unit vectors) is on the boundary, "singular", and matches either side.
Arms that are not 6R get the sign of sin(q) of each revolute joint instead.

For a UR arm at a generic pose the 8 solutions have 8 distinct configurations.
"""
from __future__ import annotations


import numpy as np
from numpy.typing import NDArray

from rapt.records import record
from rapt.robot.model import Array, JointKind, RobotModel, chain_frames

BOUNDARY = 1e-9
_UR_WORDS = (("shoulder", "left", "right"), ("elbow", "up", "down"),
             ("wrist", "flipped", "not flipped"))


@record(frozen=True)
class Configuration:
    """Per part: its name, its sign (+1 for the first word, -1 the second, 0 singular)."""

    parts: tuple[str, ...]
    signs: tuple[int, ...]
    words: tuple[tuple[str, str], ...]

    @property
    def label(self) -> str:
        """``shoulder left, elbow up, wrist not flipped`` (``elbow singular`` on a boundary)."""
        return ", ".join(f"{part} {self._word(i)}" for i, part in enumerate(self.parts))

    def _word(self, i: int) -> str:
        sign = self.signs[i]
        return self.words[i][0] if sign > 0 else self.words[i][1] if sign < 0 else "singular"

    def changes_from(self, other: Configuration) -> tuple[str, ...]:
        """The parts on a different side in ``other`` (a singular part differs from none)."""
        return tuple(part for part, a, b in zip(self.parts, self.signs, other.signs)
                     if a * b < 0)

    def __str__(self) -> str:
        return self.label


def configuration(model: RobotModel, q: Array) -> Configuration:
    """The configuration of joints q (n,)."""
    return configurations(model, np.asarray(q, dtype=np.float64)[None])[0]


def configurations(model: RobotModel, q: Array) -> list[Configuration]:
    """The configurations of a batch of joints q (m, n)."""
    parts, words, signs = configuration_signs(model, q)
    return [Configuration(parts, tuple(int(v) for v in row), words) for row in signs]


def configuration_signs(model: RobotModel, q: Array) -> tuple[tuple[str, ...],
                                                               tuple[tuple[str, str], ...],
                                                               NDArray[np.int_]]:
    """Part names, words and the signs (m, parts) of a batch of joints q (m, n), as
    arrays for comparing many solutions at once."""
    if model.dof == 6 and all(j.kind is JointKind.REVOLUTE for j in model.joints):
        S, E, W = _six_r_values(model, q)
        words = tuple((a, b) for _, a, b in _UR_WORDS)
        parts = tuple(p for p, _, _ in _UR_WORDS)
        return parts, words, _sides(-np.stack([S, E, W], axis=1))
    revolute = [i for i, j in enumerate(model.joints) if j.kind is JointKind.REVOLUTE]
    parts = tuple(model.joints[i].name for i in revolute)
    words = tuple(("+", "-") for _ in revolute)
    return parts, words, _sides(np.sin(q[:, revolute]))


def _sides(values: Array) -> NDArray[np.int_]:
    return np.where(np.abs(values) < BOUNDARY, 0, np.sign(values)).astype(int)


def _unit(v: Array) -> Array:
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return np.asarray(v / np.where(n > 0.0, n, 1.0))


def _six_r_values(model: RobotModel, q: Array) -> tuple[Array, Array, Array]:
    """S, E, W of the module's docstring for a batch (m, 6), from unit vectors."""
    frames, _ = chain_frames(model, q)
    a = frames[:, :, :3, 2]            # joint axes (the axis frames' z)
    o = frames[:, :, :3, 3]
    w = _nearest_point(o[:, 4], a[:, 4], o[:, 5], a[:, 5])
    parallel34 = np.abs(np.einsum("mi,mi->m", a[:, 2], a[:, 3])) > 1.0 - 1e-12
    r = np.where(parallel34[:, None], o[:, 3], w)
    S = _triple(_unit(_cross(a[:, 0], a[:, 1])), _unit(w - o[:, 0]))
    bend = _cross(_unit(r - o[:, 1]), _unit(o[:, 2] - o[:, 1]))
    E = -np.sign(S) * _triple(bend, a[:, 2])
    W = _triple(_cross(a[:, 3], a[:, 4]), a[:, 5])
    return S, E, W


def _cross(u: Array, v: Array) -> Array:
    return np.stack([u[:, 1] * v[:, 2] - u[:, 2] * v[:, 1], u[:, 2] * v[:, 0] - u[:, 0] * v[:, 2],
                     u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]], axis=1)


def _triple(u: Array, v: Array) -> Array:
    return np.asarray((u * v).sum(axis=1))


def _nearest_point(p1: Array, d1: Array, p2: Array, d2: Array) -> Array:
    """The point of line 1 nearest line 2 (p2 itself where they are parallel)."""
    r = p2 - p1
    b = np.einsum("mi,mi->m", d1, d2)
    denom = 1.0 - b * b
    t = (np.einsum("mi,mi->m", d1, r) - b * np.einsum("mi,mi->m", d2, r))
    parallel = denom < 1e-12
    t = np.where(parallel, 0.0, t / np.where(parallel, 1.0, denom))
    return np.asarray(np.where(parallel[:, None], p2, p1 + t[:, None] * d1))
