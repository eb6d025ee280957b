"""Triangles, line segments and points of the shapes in `rapt.view.primitives`.

Every shape lowers to a `Geometry` in the shape's own frame: a triangle mesh (vertices
(n, 3) float64, faces (m, 3) int64 indexing them), line segments (k, 2, 3) and points
(p, 3). Writers place it with a pose and merge many into one trace.

>>> import numpy as np
>>> from rapt.view.primitives import Cylinder
>>> g = lower(Cylinder(np.zeros(3), np.array([0.0, 0.0, 10.0]), 2.0), segments=8)
>>> g.vertices.shape, g.faces.shape
((34, 3), (32, 3))
"""
from __future__ import annotations

import math
from dataclasses import field
from typing import Iterable

import numpy as np

from rapt.records import record
from rapt.view.primitives import Arrow, Cylinder, Dot, Patch, Segment, Shape, TurnArrow

DEFAULT_SEGMENTS = 16   # sides of a cylinder; a cone gets three quarters of them
_ARC_STEPS = 24         # straight pieces of a turn arrow's three quarters of a circle
_ARC_SWEEP = 1.5 * math.pi
_EMPTY_V = np.zeros((0, 3))
_EMPTY_F = np.zeros((0, 3), dtype=np.int64)
_EMPTY_S = np.zeros((0, 2, 3))
for _a in (_EMPTY_V, _EMPTY_F, _EMPTY_S):
    _a.flags.writeable = False   # shared by every Geometry without that part


@record(frozen=True, eq=False)
class Geometry:
    """What a writer draws of a shape: triangles, line segments and points."""

    vertices: np.ndarray = field(default_factory=lambda: _EMPTY_V)    # (n, 3)
    faces: np.ndarray = field(default_factory=lambda: _EMPTY_F)       # (m, 3) into vertices
    segments: np.ndarray = field(default_factory=lambda: _EMPTY_S)    # (k, 2, 3)
    points: np.ndarray = field(default_factory=lambda: _EMPTY_V)      # (p, 3)


def perpendicular_basis(axis: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors u, v with (u, v, axis) right-handed and orthonormal (axis unit)."""
    helper = np.array([1.0, 0.0, 0.0]) if abs(axis[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    u = helper - axis * float(axis @ helper)
    u /= np.linalg.norm(u)
    return u, np.cross(axis, u)


def _ring(centre: np.ndarray, u: np.ndarray, v: np.ndarray, radius: float, n: int) -> np.ndarray:
    """n points on the circle of radius about centre in the plane of u, v: shape (n, 3)."""
    t = np.arange(n) * (2.0 * math.pi / n)
    out: np.ndarray = centre + radius * (np.cos(t)[:, None] * u + np.sin(t)[:, None] * v)
    return out


def _fan(centre_index: int, first: int, n: int, reverse: bool) -> np.ndarray:
    """Triangles joining a centre vertex to a ring of n vertices starting at `first`."""
    i = np.arange(n)
    a, b = first + i, first + (i + 1) % n
    c = np.full(n, centre_index)
    return np.stack([c, b, a] if reverse else [c, a, b], axis=1)


def cylinder_mesh(start: np.ndarray, end: np.ndarray, radius: float, *, capped: bool = True,
                  segments: int = DEFAULT_SEGMENTS) -> tuple[np.ndarray, np.ndarray]:
    """The side of a cylinder (and its two end discs if capped): (vertices, faces).

    Side: 2n vertices (the ring at start, then at end). Caps have their own rings, so a
    renderer that shades by vertex normals keeps the rim sharp: 2n + 2 more vertices."""
    axis = end - start
    axis = axis / np.linalg.norm(axis)
    u, v = perpendicular_basis(axis)
    n = segments
    bottom, top = _ring(start, u, v, radius, n), _ring(end, u, v, radius, n)
    i = np.arange(n)
    j = (i + 1) % n
    side = np.concatenate([np.stack([i, j, n + j], axis=1), np.stack([i, n + j, n + i], axis=1)])
    if not capped:
        return np.concatenate([bottom, top]), side
    verts = np.concatenate([bottom, top, bottom, top, start[None], end[None]])
    c0, c1 = 4 * n, 4 * n + 1
    faces = np.concatenate([side, _fan(c0, 2 * n, n, reverse=True), _fan(c1, 3 * n, n, reverse=False)])
    return verts, faces


def cone_mesh(base: np.ndarray, tip: np.ndarray, radius: float,
              segments: int = DEFAULT_SEGMENTS) -> tuple[np.ndarray, np.ndarray]:
    """A cone from a disc of radius at base to tip: (vertices, faces), closed."""
    axis = tip - base
    axis = axis / np.linalg.norm(axis)
    u, v = perpendicular_basis(axis)
    n = max(6, (3 * segments) // 4)
    ring = _ring(base, u, v, radius, n)
    verts = np.concatenate([ring, tip[None], base[None]])
    faces = np.concatenate([_fan(n, 0, n, reverse=False), _fan(n + 1, 0, n, reverse=True)])
    return verts, faces


def patch_mesh(patch2frame: np.ndarray, x: tuple[float, float], y: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
    """The rectangle [x0, x1] x [y0, y1] of the patch's plane: four corners, two triangles
    (facing along the patch's z)."""
    (x0, x1), (y0, y1) = x, y
    local = np.array([[x0, y0, 0.0], [x1, y0, 0.0], [x1, y1, 0.0], [x0, y1, 0.0]])
    verts = local @ patch2frame[:3, :3].T + patch2frame[:3, 3]
    return verts, np.array([[0, 1, 2], [0, 2, 3]])


def disc_mesh(patch2frame: np.ndarray, radius: float,
              segments: int = DEFAULT_SEGMENTS) -> tuple[np.ndarray, np.ndarray]:
    """A disc in the patch's plane about its origin: a ring and its centre (normal along z)."""
    o = patch2frame[:3, 3]
    ring = _ring(o, patch2frame[:3, 0], patch2frame[:3, 1], radius, segments)
    return np.concatenate([ring, o[None]]), _fan(segments, 0, segments, reverse=False)


def dot_mesh(centre: np.ndarray, radius: float) -> tuple[np.ndarray, np.ndarray]:
    """An octahedron of `radius` about centre: a point made solid (for formats without points)."""
    e = np.concatenate([np.eye(3), -np.eye(3)]) * radius + centre
    faces = np.array([[0, 1, 2], [1, 3, 2], [3, 4, 2], [4, 0, 2], [1, 0, 5], [3, 1, 5], [4, 3, 5], [0, 4, 5]])
    return e, faces


def merge_meshes(parts: Iterable[tuple[np.ndarray, np.ndarray]]) -> tuple[np.ndarray, np.ndarray]:
    """One mesh of many (vertices, faces): faces renumbered into the stacked vertices."""
    verts: list[np.ndarray] = []
    faces: list[np.ndarray] = []
    offset = 0
    for v, f in parts:
        verts.append(v)
        faces.append(f + offset)
        offset += len(v)
    if not verts:
        return _EMPTY_V, _EMPTY_F
    return np.concatenate(verts), np.concatenate(faces).astype(np.int64, copy=False)


def _arrow(shape: Arrow, segments: int) -> Geometry:
    d = shape.end - shape.start
    length = float(np.linalg.norm(d))
    d = d / length
    head = min(shape.head, 0.45 * length)
    cones = [cone_mesh(shape.end - head * d, shape.end, 0.4 * head, segments)]
    a = shape.start
    if shape.both_ends:
        cones.append(cone_mesh(shape.start + head * d, shape.start, 0.4 * head, segments))
        a = shape.start + head * d
    v, f = merge_meshes(cones)
    return Geometry(v, f, np.array([[a, shape.end - head * d]]))


def _turn_arrow(shape: TurnArrow, segments: int) -> Geometry:
    u, v = perpendicular_basis(shape.axis)
    t = np.linspace(0.0, _ARC_SWEEP, _ARC_STEPS + 1)
    arc = shape.centre + shape.radius * (np.cos(t)[:, None] * u + np.sin(t)[:, None] * v)
    # the tangent at the end, in the right-hand sense about the axis
    end_t = _ARC_SWEEP
    tangent = -math.sin(end_t) * u + math.cos(end_t) * v
    tip = arc[-1] + shape.head * tangent
    verts, faces = cone_mesh(arc[-1], tip, 0.4 * shape.head, segments)
    return Geometry(verts, faces, np.stack([arc[:-1], arc[1:]], axis=1))


def lower(shape: Shape, segments: int = DEFAULT_SEGMENTS) -> Geometry:
    """The triangles, segments and points that draw `shape`, in its own frame."""
    if isinstance(shape, Cylinder):
        v, f = cylinder_mesh(shape.start, shape.end, shape.radius, capped=shape.capped, segments=segments)
        return Geometry(v, f)
    if isinstance(shape, Patch):
        if shape.round:
            v, f = disc_mesh(shape.patch2frame, shape.x1, segments)
        else:
            v, f = patch_mesh(shape.patch2frame, (shape.x0, shape.x1), (shape.y0, shape.y1))
        return Geometry(v, f)
    if isinstance(shape, Segment):
        return Geometry(segments=np.array([[shape.start, shape.end]], dtype=float))
    if isinstance(shape, Dot):
        return Geometry(points=np.asarray(shape.position, dtype=float)[None])
    if isinstance(shape, Arrow):
        return _arrow(shape, segments)
    return _turn_arrow(shape, segments)
