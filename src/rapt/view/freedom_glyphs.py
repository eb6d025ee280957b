"""The freedom a placement leaves, read as axes and directions, and drawn as glyphs.

`read_freedom` is the one place that reads a `Placement`'s freedom: from its
`twists`, a (dof, 6) array of world twists (v, w) spanning the motions left (v in mm, the
velocity of the point at the world origin; w in rad). A twist with w != 0 is a rotation
about the line through w x v / |w|^2 along w (a screw if w . v != 0); with w = 0 it is a
translation along v.

>>> import numpy as np
>>> from rapt.solve.motions import freedom_of_twists
>>> from rapt.solve.result import Method, Placement
>>> w = np.array([0.0, 0.0, 1.0]); p = np.array([50.0, 50.0, 0.0])
>>> spin = freedom_of_twists(np.array([[*np.cross(p, w), *w]]))
>>> pl = Placement("PEG", 0, np.eye(4), spin, Method.SYMBOLIC)
>>> r = read_freedom(pl).rotations[0]
>>> r.direction.tolist(), np.round(r.point, 9).tolist()
([0.0, 0.0, 1.0], [50.0, 50.0, 0.0])
"""
from __future__ import annotations


import numpy as np

from rapt.records import record
from rapt.solve.result import Placement
from rapt.view.primitives import Arrow, Primitive, Segment, Style, TurnArrow

_RANK_TOL = 1e-8       # singular values of the rotation part below this are zero (rad)


@record(frozen=True, eq=False)
class RotationAxis:
    """A rotation left free: about the line through `point` along the unit `direction`;
    `pitch` (mm per rad) is nonzero for a screw motion."""

    point: np.ndarray
    direction: np.ndarray
    pitch: float = 0.0


@record(frozen=True, eq=False)
class FreedomReading:
    """The motions left: independent rotation axes and orthonormal translation directions.
    len(rotations) + len(translations) is the dof."""

    rotations: tuple[RotationAxis, ...]
    translations: tuple[np.ndarray, ...]

    @property
    def dof(self) -> int:
        return len(self.rotations) + len(self.translations)


NO_FREEDOM = FreedomReading((), ())


def read_freedom(placement: Placement, near: np.ndarray | None = None) -> FreedomReading:
    """The freedom of `placement` as axes and directions, each rotation axis placed (within
    what the translations left allow) as near `near` (default: the body's origin) as it can be."""
    twists = placement.twists
    if twists is None or placement.dof == 0 or len(twists) == 0:
        return NO_FREEDOM
    return read_twists(np.asarray(twists, dtype=float), placement.pose[:3, 3] if near is None else near)


def read_twists(twists: np.ndarray, near: np.ndarray) -> FreedomReading:
    """Axes and directions of the span of `twists` (k, 6); rotation axes moved towards `near`."""
    _, s, vt = np.linalg.svd(twists[:, 3:].T, full_matrices=True)
    r = int(np.sum(s > _RANK_TOL))
    # combinations with no rotation are the pure translations in the span
    t_dirs = _orthonormal((vt[r:] @ twists)[:, :3])
    T = np.array(t_dirs).reshape(-1, 3).T                       # (3, m)
    rotations = tuple(_rotation(xi[:3], xi[3:], T, near) for xi in _least_pitch(vt[:r] @ twists))
    return FreedomReading(rotations, tuple(t_dirs))


def _least_pitch(R: np.ndarray) -> np.ndarray:
    """Another basis (r, 6) of the span of the rotational twists R (r, 6), made of twists of
    zero pitch (pure rotations) wherever the span has them.

    The pitch of the combination x @ R is a quadratic form x S x / |w|^2, S the symmetric part
    of w_i . v_j. In S's eigenbasis the zero-pitch combinations are those balancing positive
    against negative eigenvalues: with signs on both sides there are r independent ones."""
    r = len(R)
    if r < 2:
        return R
    W, V = R[:, 3:], R[:, :3]
    S = (W @ V.T + V @ W.T) / 2.0
    lam, E = np.linalg.eigh(S)
    tol = _RANK_TOL * max(1.0, float(np.max(np.abs(lam))))
    zero = [E[:, i] for i in range(r) if abs(lam[i]) <= tol]
    pos = [E[:, i] / np.sqrt(lam[i]) for i in range(r) if lam[i] > tol]
    neg = [E[:, i] / np.sqrt(-lam[i]) for i in range(r) if lam[i] < -tol]
    if not pos or not neg:
        screws: np.ndarray = np.array([*zero, *(E[:, i] for i in range(r) if abs(lam[i]) > tol)]) @ R
        return screws
    few, many = (pos, neg) if len(pos) <= len(neg) else (neg, pos)
    out = list(zero)
    if len(many) == 1:                       # one of each: the two diagonals
        out += [few[0] + many[0], few[0] - many[0]]
    else:                                    # one against two: three turns of a circle
        for t in (0.0, 2.0 * np.pi / 3.0, 4.0 * np.pi / 3.0):
            out.append(few[0] + np.cos(t) * many[0] + np.sin(t) * many[1])
    rotations: np.ndarray = np.array(out) @ R
    return rotations


def _rotation(v: np.ndarray, w: np.ndarray, T: np.ndarray, near: np.ndarray) -> RotationAxis:
    """The rotation (v + T a, w), for the a that makes it no screw where the translations
    allow (pitch w . (v + T a) = 0) and puts its axis nearest `near`: its axis point
    w x (v + T a) / |w|^2 is linear in a, so both are one constrained least-squares problem."""
    nw2 = float(w @ w)
    u = w / np.sqrt(nw2)
    p0 = np.cross(w, v) / nw2
    a = np.zeros(T.shape[1])
    if T.shape[1]:
        M = np.cross(w, T.T).T / nw2                           # (3, m): how a moves the axis point
        target = near - u * float(u @ near) - p0               # the axis point is always across w
        c = w @ T                                              # (m,): how a changes w . v
        if np.linalg.norm(c) > _RANK_TOL:
            a0 = -c * float(w @ v) / float(c @ c)              # the least change that ends the screw
            N = np.linalg.svd(c[None])[2][1:].T                # (m, m-1): changes that keep it so
            b = np.linalg.lstsq(M @ N, target - M @ a0, rcond=None)[0] if N.shape[1] else np.zeros(0)
            a = a0 + N @ b
        else:
            a = np.linalg.lstsq(M, target, rcond=None)[0]
    vv = v + T @ a
    point = np.cross(w, vv) / nw2
    pitch = float(w @ vv) / nw2
    point = point + u * float(u @ (near - point))             # slide to the foot of `near`
    return RotationAxis(point, u, pitch if abs(pitch) > _RANK_TOL * max(1.0, float(np.linalg.norm(vv))) else 0.0)


def _orthonormal(vectors: np.ndarray) -> list[np.ndarray]:
    if len(vectors) == 0:
        return []
    u, s, _ = np.linalg.svd(vectors.T, full_matrices=False)
    k = int(np.sum(s > _RANK_TOL * max(1.0, float(s[0]))))
    return [u[:, i].copy() for i in range(k)]


AXIS_REACH = 0.7     # an axis line, and a translation arrow, reach this far each way (x size)
TURN_AT = 0.55       # the turn arrow sits this far along the axis: outside the body
TURN_RADIUS = 0.15
HEAD = 0.1           # arrow heads


def freedom_glyphs(reading: FreedomReading, centre: np.ndarray, size: float) -> tuple[Primitive, ...]:
    """World-coordinate glyphs of a body's freedom, for a body of `size` (mm) about `centre`:
    each rotation a line along its axis, through and beyond the body, with a turn arrow
    near its end; each translation a double arrow through the centre."""
    out: list[Primitive] = []
    head = HEAD * size
    for rot in reading.rotations:
        reach = AXIS_REACH * size * rot.direction
        out.append(Primitive(Segment(rot.point - reach, rot.point + reach), Style.FREEDOM))
        turn = rot.point + TURN_AT * size * rot.direction
        out.append(Primitive(TurnArrow(turn, rot.direction, TURN_RADIUS * size, head), Style.FREEDOM))
    for d in reading.translations:
        reach = AXIS_REACH * size * d
        out.append(Primitive(Arrow(centre - reach, centre + reach, head, both_ends=True), Style.FREEDOM))
    return tuple(out)
