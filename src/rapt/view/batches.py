"""A scene's primitives merged into few batches per situation: one per (kind, style, colour).

A writer that draws thousands of bodies cannot afford a trace per primitive. Here the
primitives of each distinct body drawing are lowered once, in body coordinates (bodies of
equal geometry share one drawing, see `rapt.view.scene`), repeated for every body that
uses it, and stacked per batch key with the index of the body that owns each vertex;
placing them in a situation is then one vectorised transform by the owners' poses.
Features an error names move to the red batches of their situation; freedom glyphs and
extras (world coordinates) are lowered per situation. `owners` index `texts`: the bodies
in scene order, then the extras' owners.

Arrays: mesh vertices (n, 3) float, faces (m, 3) int, segments (k, 2, 3), points (p, 3),
owners one per vertex / segment / point.
"""
from __future__ import annotations

from dataclasses import field
from enum import Enum
from typing import Iterable

import numpy as np

from rapt.records import record
from rapt.view.meshes import DEFAULT_SEGMENTS, Geometry, lower
from rapt.view.primitives import STYLE_COLOURS, Primitive, Style
from rapt.view.scene import BodyDrawing, Scene


class Kind(Enum):
    MESH = "mesh"
    LINES = "lines"
    POINTS = "points"


BatchKey = tuple[Kind, Style, str]   # (kind, style, '#rrggbb')
_FEATURE_STYLES = (Style.SOLID, Style.HOLE, Style.EDGE, Style.VERTEX)


def _empty(*shape: int, dtype: type = float) -> np.ndarray:
    return np.zeros(shape, dtype=dtype)


@record(eq=False)
class Batch:
    """One situation's share of one key: geometry in world coordinates and its owners."""

    vertices: np.ndarray = field(default_factory=lambda: _empty(0, 3))
    faces: np.ndarray = field(default_factory=lambda: _empty(0, 3, dtype=np.int64))
    segments: np.ndarray = field(default_factory=lambda: _empty(0, 2, 3))
    points: np.ndarray = field(default_factory=lambda: _empty(0, 3))
    owners: np.ndarray = field(default_factory=lambda: _empty(0, dtype=np.int64))

    def __len__(self) -> int:
        return len(self.owners)


@record(frozen=True, eq=False)
class Batched:
    keys: tuple[BatchKey, ...]                  # the trace order: every key some situation uses
    situations: tuple[dict[BatchKey, Batch], ...]
    texts: tuple[tuple[str, ...], ...]          # per situation, per owner
    owner_names: tuple[str, ...]


@record(eq=False)
class _Part:
    """A key's geometry in one frame, each element tagged with the feature it draws.
    For a mesh, `items` are vertices (and `faces` index them); else segments or points."""

    items: list[np.ndarray] = field(default_factory=list)
    faces: list[np.ndarray] = field(default_factory=list)
    tags: list[np.ndarray] = field(default_factory=list)     # per item
    face_tags: list[np.ndarray] = field(default_factory=list)
    owners: list[np.ndarray] = field(default_factory=list)   # per item (world parts only)
    count: int = 0


def _key(kind: Kind, style: Style, colour: str) -> BatchKey:
    return (kind, style, STYLE_COLOURS.get(style, colour))


def _add(parts: dict[BatchKey, _Part], g: Geometry, style: Style, colour: str, tag: int, owner: int = 0) -> None:
    for kind, items in ((Kind.MESH, g.vertices), (Kind.LINES, g.segments), (Kind.POINTS, g.points)):
        if not len(items) or (kind is Kind.MESH and not len(g.faces)):
            continue
        part = parts.setdefault(_key(kind, style, colour), _Part())
        part.items.append(items)
        part.tags.append(np.full(len(items), tag))
        part.owners.append(np.full(len(items), owner))
        if kind is Kind.MESH:
            part.faces.append(g.faces + part.count)
            part.face_tags.append(np.full(len(g.faces), tag))
        part.count += len(items)


@record(frozen=True, eq=False)
class _Local:
    """A key's geometry for every body that has it, in body coordinates: `items` (n, ...),
    `owner` and `tag` (n,) with tag = owner * width + the feature's place in its drawing."""

    kind: Kind
    items: np.ndarray
    faces: np.ndarray
    owner: np.ndarray
    tag: np.ndarray
    face_tag: np.ndarray


def _cat(parts: list[np.ndarray], empty: np.ndarray) -> np.ndarray:
    return np.concatenate(parts) if parts else empty


def _template(d: BodyDrawing, segments: int) -> tuple[dict[BatchKey, _Part], list[str | None]]:
    """One drawing's parts per key (colour left blank: each body gives its own), tagged by
    the index of the primitive's feature."""
    names: list[str | None] = []
    parts: dict[BatchKey, _Part] = {}
    for p in d.primitives:
        if p.feature not in names:
            names.append(p.feature)
        _add(parts, lower(p.shape, segments), p.style, "", names.index(p.feature))
    return parts, names


def _locals(scene: Scene, segments: int) -> tuple[dict[BatchKey, _Local], int, list[list[str | None]]]:
    """Every body's geometry per key; the tag width; each body's feature names by tag."""
    templates: dict[int, tuple[dict[BatchKey, _Part], list[str | None]]] = {}
    users: dict[tuple[int, str], list[int]] = {}     # (drawing, colour) -> bodies
    for i, d in enumerate(scene.bodies):
        if id(d.primitives) not in templates:
            templates[id(d.primitives)] = _template(d, segments)
        users.setdefault((id(d.primitives), d.colour), []).append(i)
    width = max((len(t[1]) for t in templates.values()), default=1)
    names = [templates[id(d.primitives)][1] for d in scene.bodies]
    acc: dict[BatchKey, dict[str, list[np.ndarray]]] = {}
    for (tid, colour), bodies in users.items():
        idx = np.array(bodies)
        for key, part in templates[tid][0].items():
            _repeat(acc.setdefault(_recolour(key, colour), {}), key[0], part, idx, width)
    out = {}
    for key, a in acc.items():
        out[key] = _Local(key[0], np.concatenate(a["items"]), _cat(a.get("faces", []), _empty(0, 3, dtype=np.int64)),
                          np.concatenate(a["owner"]), np.concatenate(a["tag"]),
                          _cat(a.get("face_tag", []), _empty(0, dtype=np.int64)))
    return out, width, names


def _recolour(key: BatchKey, colour: str) -> BatchKey:
    return _key(key[0], key[1], colour)


def _repeat(acc: dict[str, list[np.ndarray]], kind: Kind, part: _Part, idx: np.ndarray, width: int) -> None:
    """Append `part` once per body in idx (vectorised): items tiled, faces offset."""
    items, tags = np.concatenate(part.items), np.concatenate(part.tags)
    n, b = len(items), len(idx)
    start = sum(len(x) for x in acc.get("items", []))
    acc.setdefault("items", []).append(np.tile(items, (b,) + (1,) * (items.ndim - 1)))
    acc.setdefault("owner", []).append(np.repeat(idx, n))
    acc.setdefault("tag", []).append((np.repeat(idx, n) * width) + np.tile(tags, b))
    if kind is Kind.MESH:
        faces, ftags = np.concatenate(part.faces), np.concatenate(part.face_tags)
        offsets = start + n * np.arange(b)
        acc.setdefault("faces", []).append((faces[None] + offsets[:, None, None]).reshape(-1, 3))
        acc.setdefault("face_tag", []).append((np.repeat(idx, len(faces)) * width) + np.tile(ftags, b))


def _place(P: np.ndarray, owner: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Points x (n, 3) or segments (n, 2, 3) of owners' bodies to the world, by poses P (B, 4, 4)."""
    R, t = P[owner, :3, :3], P[owner, :3, 3]
    if x.ndim == 3:
        segs: np.ndarray = np.einsum("nij,nkj->nki", R, x) + t[:, None, :]
        return segs
    out: np.ndarray = np.einsum("nij,nj->ni", R, x) + t
    return out


def _batch(kind: Kind, items: np.ndarray, faces: np.ndarray, owners: np.ndarray) -> Batch:
    if kind is Kind.MESH:
        return Batch(vertices=items, faces=faces, owners=owners)
    if kind is Kind.LINES:
        return Batch(segments=items, owners=owners)
    return Batch(points=items, owners=owners)


def _take(loc: _Local, P: np.ndarray, keep: np.ndarray | None) -> Batch:
    """The placed batch of a key; `keep` (None: all) selects by tag."""
    items, faces, owner = loc.items, loc.faces, loc.owner
    if keep is not None:
        m = keep[loc.tag]
        if loc.kind is Kind.MESH:
            renumber = np.cumsum(m) - 1
            faces = renumber[faces[keep[loc.face_tag]]]
        items, owner = items[m], owner[m]
    return _batch(loc.kind, _place(P, owner, items), faces, owner)


def _append(into: dict[BatchKey, Batch], key: BatchKey, b: Batch) -> None:
    if not len(b):
        return
    old = into.get(key)
    if old is None:
        into[key] = b
        return
    into[key] = Batch(np.concatenate([old.vertices, b.vertices]),
                      np.concatenate([old.faces, b.faces + len(old.vertices)]),
                      np.concatenate([old.segments, b.segments]), np.concatenate([old.points, b.points]),
                      np.concatenate([old.owners, b.owners]))


def _world(prims: Iterable[tuple[Primitive, int, str]], segments: int) -> dict[BatchKey, Batch]:
    """World-coordinate primitives (glyphs, extras) of one situation, batched."""
    parts: dict[BatchKey, _Part] = {}
    for p, owner, colour in prims:
        _add(parts, lower(p.shape, segments), p.style, colour, 0, owner)
    out = {}
    for key, part in parts.items():
        faces = _cat(part.faces, _empty(0, 3, dtype=np.int64))
        out[key] = _batch(key[0], np.concatenate(part.items), faces, np.concatenate(part.owners))
    return out


def _marked_tags(scene: Scene, marked: frozenset[tuple[str, str | None]], width: int,
                 names: list[list[str | None]]) -> np.ndarray:
    out = np.zeros(len(scene.bodies) * width, dtype=bool)
    for body, feature in marked:
        i = scene.index.get(body)
        if i is None:
            continue
        for j, f in enumerate(names[i]):
            if f is not None and (feature is None or f == feature):
                out[i * width + j] = True
    return out


def batch_scene(scene: Scene, segments: int = DEFAULT_SEGMENTS) -> Batched:
    """Every situation of `scene` as batches; keys in a fixed order for every situation."""
    local, width, names = _locals(scene, segments)
    n_bodies = len(scene.bodies)
    extra_owners: dict[str, int] = {}
    for s in scene.situations:
        for e in s.extras:
            extra_owners.setdefault(e.owner, n_bodies + len(extra_owners))
    red = STYLE_COLOURS[Style.CONFLICT]
    situations, texts = [], []
    for s in scene.situations:
        P = np.array([b.pose for b in s.bodies]).reshape(-1, 4, 4)
        out: dict[BatchKey, Batch] = {}
        keep = ~_marked_tags(scene, s.marked, width, names) if s.marked else None
        for key, loc in local.items():
            _append(out, key, _take(loc, P, keep))
            if keep is not None and key[1] in _FEATURE_STYLES:
                _append(out, (key[0], Style.CONFLICT, red), _take(loc, P, ~keep))
        prims: list[tuple[Primitive, int, str]] = []
        for i, state in enumerate(s.bodies):
            prims.extend((g, i, scene.bodies[i].colour) for g in state.glyphs)
        for e in s.extras:
            prims.extend((p, extra_owners[e.owner], e.colour) for p in e.primitives)
        for key, b in _world(prims, segments).items():
            _append(out, key, b)
        situations.append(out)
        hover = {e.owner: e.hover for e in s.extras}
        texts.append(tuple(state.hover for state in s.bodies) + tuple(hover.get(o, o) for o in extra_owners))
    seen: dict[BatchKey, None] = dict.fromkeys(local)
    for out in situations:
        seen.update(dict.fromkeys(out))
    styles = list(Style)
    keys = tuple(sorted(seen, key=lambda k: styles.index(k[1])))   # stable: first seen first
    names_out = tuple(d.name for d in scene.bodies) + tuple(extra_owners)
    return Batched(keys, tuple(situations), tuple(texts), names_out)
