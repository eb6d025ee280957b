"""What a body may still do: `Freedom`, structured, and the words for it.

A `Freedom` holds the DOF, the world twists spanning the motions left (rows (v, w), v in
mm, w in rad: a (dof, 6) read-only array), a readable basis of `Motion`s (each a rotation
about a line, a screw along one, or a translation along a direction), the Hervé subgroup
when the freedom is one, and room for what a motion is shared with: the bodies that move
with it (a closed loop, jaws on one slide) and the amounts it turns with. `describe()` is
the sentence the text and JSON outputs print.

Axes are given one sign, the same wherever the same motion is described: the first
component that is not zero is positive (the sense of a rotation axis or a translation
direction says nothing about a freedom, which goes both ways). Components below rounding
are written 0.

>>> from rapt.algebra.subgroups import cylinder
>>> f = freedom_of_group(cylinder((50, 50, 0), (0, 0, -1)))
>>> f.dof, [m.kind.value for m in f.motions], f.describe()
(2, ['rotation', 'translation'], 'rotation about and translation along the line through (50, 50, 0) along (0, 0, 1)')
"""
from __future__ import annotations

from enum import Enum

import numpy as np

from rapt.algebra import Subgroup, SubgroupKind
from rapt.records import record

__all__ = ["Motion", "MotionKind", "Freedom", "freedom_of_group", "freedom_of_twists", "FIXED", "FREE",
           "canonical_axis", "fmt_vec"]

Vec3 = tuple[float, float, float]
K = SubgroupKind
_ROUND = 5e-10       # components below this (after dividing by the vector's scale) are written 0


class MotionKind(Enum):
    ROTATION = "rotation"
    SCREW = "screw"
    TRANSLATION = "translation"


@record(frozen=True, slots=True)
class Motion:
    """One motion of a freedom's basis, in world coordinates.

    ``axis``: the unit direction of the rotation or screw axis, or of the translation;
    ``point``: a point on the axis (None for a translation, and for a rotation about any
    axis along ``axis``, as planar gliding allows); ``pitch``: mm per rad (screws only)."""

    kind: MotionKind
    axis: Vec3
    point: Vec3 | None = None
    pitch: float = 0.0


@record(frozen=True, eq=False, slots=True)
class Freedom:
    """The freedom a body instance keeps relative to the world (see the module docstring).

    ``description`` is the sentence `describe()` returns; ``group`` the subgroup whose
    coset the body's positions are, when they are one; ``shared_with`` the other bodies
    whose motion is coupled to this one (empty when it moves alone); ``amounts`` the
    amounts its motion is tied to; ``instantaneous`` True when the motions are only the
    first-order ones at this position (a closed loop: the axes move as it moves)."""

    dof: int
    description: str
    twists: np.ndarray
    # the readable basis of the motions; None: derived from ``twists`` when first read
    # (the freedom walk gives twists and a sentence; most callers never read the motions)
    given_motions: tuple[Motion, ...] | None = None
    group: Subgroup | None = None
    shared_with: tuple[str, ...] = ()
    amounts: tuple[str, ...] = ()
    instantaneous: bool = False

    def describe(self) -> str:
        return self.description

    @property
    def motions(self) -> tuple[Motion, ...]:
        """One motion per DOF (kind, axis, point, pitch), in world coordinates."""
        m = self.given_motions
        if m is None:
            m = freedom_of_twists(self.twists).given_motions if self.dof else ()
            object.__setattr__(self, "given_motions", m)   # a cache: the value is the same
        return m or ()


# -- formatting --------------------------------------------------------------------------------
def _num(x: float) -> str:
    s = f"{x:.6g}"
    return "0" if s in ("-0", "0") else s


def fmt_vec(v: np.ndarray | Vec3 | tuple[float, ...], scale: float | None = None) -> str:
    """``(x, y, z)`` to 6 significant digits; a component below rounding of the vector's own
    size (or of ``scale``, for points: the task's size) is 0."""
    a = np.asarray(v, dtype=float)
    size = float(np.max(np.abs(a))) if scale is None else max(scale, float(np.max(np.abs(a))))
    lim = _ROUND * max(size, 1e-300)
    return "(" + ", ".join(_num(0.0 if abs(x) < lim else float(x)) for x in a) + ")"


def canonical_axis(u: np.ndarray | Vec3 | tuple[float, ...]) -> Vec3:
    """u or -u, whichever has its first component that is not rounding noise positive."""
    a = np.asarray(u, dtype=float)
    lim = _ROUND * max(float(np.max(np.abs(a))), 1e-300)
    for x in a:
        if abs(x) >= lim:
            if x < 0:
                a = -a
            break
    return (float(a[0]) + 0.0, float(a[1]) + 0.0, float(a[2]) + 0.0)


def _v3(a: np.ndarray | tuple[float, ...]) -> Vec3:
    """A plain triple, with no negative zeros (-0.0 + 0.0 is 0.0)."""
    return (float(a[0]) + 0.0, float(a[1]) + 0.0, float(a[2]) + 0.0)


# -- from a subgroup ----------------------------------------------------------------------------
_BASES: tuple[Vec3, Vec3, Vec3] = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


def _plane(n: Vec3) -> tuple[Vec3, Vec3]:
    """Two unit directions spanning the plane normal to n (deterministic)."""
    a = np.array(n)
    e = np.array((1.0, 0.0, 0.0) if abs(a[0]) < 0.9 else (0.0, 1.0, 0.0))
    e1 = np.cross(a, e)
    e1 /= np.linalg.norm(e1)
    return canonical_axis(e1), canonical_axis(np.cross(a, e1))


def group_motions(g: Subgroup) -> tuple[Motion, ...]:
    """A readable basis of the motions of a subgroup, by its kind and data."""
    k = g.kind
    u = canonical_axis(g.direction) if k not in (K.E, K.T, K.D, K.S) else (0.0, 0.0, 1.0)
    c = _v3(g.point)
    R, S, T = MotionKind.ROTATION, MotionKind.SCREW, MotionKind.TRANSLATION
    if k is K.E:
        return ()
    if k is K.TU:
        return (Motion(T, u),)
    if k is K.R:
        return (Motion(R, u, c),)
    if k is K.H:
        return (Motion(S, u, c, g.pitch),)
    if k is K.TP:
        return tuple(Motion(T, e) for e in _plane(u))
    if k is K.C:
        return (Motion(R, u, c), Motion(T, u))
    if k is K.T:
        return tuple(Motion(T, e) for e in _BASES)
    if k is K.G:
        return (Motion(R, u), *(Motion(T, e) for e in _plane(u)))
    if k is K.S:
        return tuple(Motion(R, e, c) for e in _BASES)
    if k is K.Y:
        return (Motion(S, u, None, g.pitch), *(Motion(T, e) for e in _plane(u)))
    if k is K.X:
        return (Motion(R, u), *(Motion(T, e) for e in _BASES))
    return (*(Motion(R, e, (0.0, 0.0, 0.0)) for e in _BASES), *(Motion(T, e) for e in _BASES))  # D


def freedom_of_group(g: Subgroup) -> Freedom:
    """The freedom of a body whose positions are a coset of the subgroup g (in world terms)."""
    basis = g.basis()
    basis.flags.writeable = False
    if g.dim == 0:
        return Freedom(0, "none: fully determined", basis, (), g)
    shown = g
    if g.kind not in (K.T, K.D, K.S):  # the same set, its axis given the canonical sign
        shown = Subgroup(g.kind, canonical_axis(g.direction), g.point, g.pitch)
    return Freedom(g.dim, shown.describe(), basis, group_motions(g), g)


FIXED = Freedom(0, "none: fully determined", np.zeros((0, 6)))
FIXED.twists.flags.writeable = False
FREE = Freedom(6, "any position: nothing ties it to the world", np.eye(6),
               (*(Motion(MotionKind.ROTATION, e, (0.0, 0.0, 0.0)) for e in _BASES),
                *(Motion(MotionKind.TRANSLATION, e) for e in _BASES)))
FREE.twists.flags.writeable = False


# -- from twists --------------------------------------------------------------------------------
def _twist_motion(xi: np.ndarray) -> Motion:
    v, w = xi[:3], xi[3:]
    nw = float(np.linalg.norm(w))
    if nw < 1e-9:
        return Motion(MotionKind.TRANSLATION, canonical_axis(v / np.linalg.norm(v)))
    point = np.cross(w, v) / nw ** 2
    pitch = float(np.dot(w, v)) / nw ** 2
    axis = w / nw
    if abs(pitch) < 1e-9:
        return Motion(MotionKind.ROTATION, canonical_axis(axis), _v3(point))
    return Motion(MotionKind.SCREW, canonical_axis(axis), _v3(point), pitch)


def _motion_words(m: Motion) -> str:
    if m.kind is MotionKind.TRANSLATION:
        return f"translation along {fmt_vec(m.axis)}"
    assert m.point is not None
    # a point's components are mm: below rounding of 1 mm (or of the point's size) they are 0
    line = f"the line through {fmt_vec(m.point, 1.0)} along {fmt_vec(m.axis)}"
    if m.kind is MotionKind.ROTATION:
        return f"rotation about {line}"
    return f"screw motion about {line}, pitch {m.pitch:.6g} mm/rad"


def nearest_axis(rot: np.ndarray, trans: np.ndarray, near: np.ndarray) -> np.ndarray:
    """The same rotation modulo the span's translations, its axis moved as near `near` as they allow."""
    v, w = rot[:3], rot[3:]
    nw2 = float(np.dot(w, w))
    # the axis point of (v + T a, w) is w x (v + T a) / |w|^2: choose a to approach `near`.
    # Translations along the axis do not move it (their column is zero): leave them out.
    cols = [t for t in trans if np.linalg.norm(np.cross(w, t)) > 1e-9 * np.sqrt(nw2) * np.linalg.norm(t)]
    if not cols:
        return rot
    Tm = np.array(cols)
    A = np.cross(w, Tm).T / nw2
    a, *_ = np.linalg.lstsq(A, near - np.cross(w, v) / nw2, rcond=None)
    out = rot.copy()
    out[:3] = v + Tm.T @ a
    return out


def freedom_of_twists(basis: np.ndarray, near: np.ndarray | None = None, *, instantaneous: bool = False,
                      shared_with: tuple[str, ...] = ()) -> Freedom:
    """The freedom spanned by world twists (rows (v, w)); axes are placed, where the span's
    translations allow, as near the point `near` (say, the body's origin) as they can be."""
    k = basis.shape[0]
    basis = basis.copy()
    basis.flags.writeable = False
    if k == 0:
        return Freedom(0, "none: fully determined", basis, instantaneous=instantaneous, shared_with=shared_with)
    if k == 6:
        return Freedom(6, "any position", basis, FREE.motions, instantaneous=instantaneous, shared_with=shared_with)
    W = basis[:, 3:]
    _, s, vt = np.linalg.svd(W.T, full_matrices=True)
    r = int(np.sum(s > 1e-8))
    # combinations of the basis with no rotation: the pure translations in the span
    trans = (vt[r:] @ basis)[:, :3]
    t = trans.shape[0]
    motions: list[Motion] = []
    if r == 0:
        if t == 1:
            m = _twist_motion(basis[0])
            return Freedom(1, _motion_words(m), basis, (m,), instantaneous=instantaneous, shared_with=shared_with)
        if t == 2:
            n = np.cross(trans[0], trans[1])
            words = f"translation in the plane perpendicular to {fmt_vec(canonical_axis(n / np.linalg.norm(n)))}"
        else:
            words = "translation in any direction"
        q, _ = np.linalg.qr(trans.T)
        motions = [Motion(MotionKind.TRANSLATION, canonical_axis(q[:, j])) for j in range(t)]
        return Freedom(k, words, basis, tuple(motions), instantaneous=instantaneous, shared_with=shared_with)
    rots = vt[:r] @ basis
    if t:  # remove the translational part that the span already has
        q, _ = np.linalg.qr(trans.T)
        rots = rots.copy()
        rots[:, :3] -= (q @ (q.T @ rots[:, :3].T)).T
    if near is not None:
        rots = np.array([nearest_axis(x, trans, near) for x in rots])
    motions = [_twist_motion(x) for x in rots]
    words = "; ".join(_motion_words(m) for m in motions)
    if t:
        q, _ = np.linalg.qr(trans.T)
        motions.extend(Motion(MotionKind.TRANSLATION, canonical_axis(q[:, j])) for j in range(t))
    if t == 1:
        words = f"{words}; and translation along {fmt_vec(canonical_axis(trans[0] / np.linalg.norm(trans[0])))}"
    elif t == 2:
        n = np.cross(trans[0], trans[1])
        words = f"{words}; and translation in the plane perpendicular to {fmt_vec(canonical_axis(n / np.linalg.norm(n)))}"
    elif t == 3:
        words = f"{words}; and translation in any direction"
    return Freedom(k, words, basis, tuple(motions), instantaneous=instantaneous, shared_with=shared_with)
