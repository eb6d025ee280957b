"""The scene: what a view shows of a solved (or attempted) program, as pure data.

Each body is drawn once, in its own coordinates (`BodyDrawing`), and placed in every
situation by its pose (`BodyState`), beside the glyphs of the freedom it keeps there.
Writers (`rapt.view.html`, `rapt.view.gltf`) read a `Scene`; nothing here plots.

Other parts add their own primitives per situation through `Extra` (world coordinates)
with `with_extras`: a robot arm drawn as cylinders between its joint frames, say, comes
in without any change to the writers.

>>> from rapt.pipeline import solve_source
>>> solved = solve_source(open("examples/peg_in_hole.rapt").read(), "peg_in_hole.rapt")
>>> scene = build_scene(solved.model, solved.solution)
>>> [s.name for s in scene.situations], [b.name for b in scene.bodies]
(['ABOVE', 'SEATED'], ['TABLE', 'PEG'])
"""
from __future__ import annotations

from dataclasses import field, replace
from typing import Mapping, Sequence

import numpy as np

from rapt.model import Model
from rapt.records import record
from rapt.solve.motions import Freedom
from rapt.solve.result import Method, Placement, Solution
from rapt.solve.solver import model_scale
from rapt.view.drawing import body_centre, body_primitives, body_size
from rapt.view.freedom_glyphs import freedom_glyphs, read_freedom
from rapt.view.primitives import Primitive

# one colour per body, in turn; no reds (red marks a conflict) and none too pale to see
PALETTE = ("#4e79a7", "#f28e2b", "#59a14f", "#b07aa1", "#76b7b2", "#edc948", "#9c755f",
           "#ff9da7", "#8cd17d", "#a0cbe8", "#bab0ac", "#86bcb6")


@record(frozen=True, eq=False)
class BodyDrawing:
    """A body's primitives in its own coordinates, its colour, its size (mm) and its centre
    (the middle of its features' points, body coordinates, shape (3,))."""

    name: str
    colour: str
    size: float
    primitives: tuple[Primitive, ...]
    centre: np.ndarray


@record(frozen=True, eq=False)
class BodyState:
    """A body in one situation: its pose (body2world, 4x4), what is left of its freedom,
    and the glyphs that draw that freedom (world coordinates)."""

    pose: np.ndarray
    dof: int
    freedom: str
    method: Method
    hover: str
    glyphs: tuple[Primitive, ...] = ()


@record(frozen=True, eq=False)
class Extra:
    """Primitives another part adds to one situation, in world coordinates: a robot arm.
    `owner` is the name its hover text starts with; `colour` is '#rrggbb'."""

    owner: str
    colour: str
    primitives: tuple[Primitive, ...]
    hover: str


@record(frozen=True, eq=False)
class SituationScene:
    """One situation: every body's state, in the order of `Scene.bodies`; the features
    drawn in red, as (body, feature) pairs (feature None: the whole body); extras."""

    index: int
    name: str
    bodies: tuple[BodyState, ...]
    marked: frozenset[tuple[str, str | None]] = frozenset()
    extras: tuple[Extra, ...] = ()


@record(frozen=True, eq=False)
class Scene:
    """Everything a writer needs. `notice` is shown prominently (a best attempt says so),
    `diagnostics` is the rendered text of the program's diagnostics (may be empty)."""

    title: str
    bodies: tuple[BodyDrawing, ...]
    situations: tuple[SituationScene, ...]
    task_size: float
    notice: str = ""
    diagnostics: str = ""
    failed: bool = False        # the program as written has no solution
    index: Mapping[str, int] = field(default_factory=dict)

    def body(self, name: str) -> BodyDrawing:
        return self.bodies[self.index[name]]


def with_extras(scene: Scene, extras: Mapping[int, Sequence[Extra]]) -> Scene:
    """The scene with `extras[k]` added to situation k (for each k given)."""
    sits = tuple(replace(s, extras=s.extras + tuple(extras.get(s.index, ()))) for s in scene.situations)
    return replace(scene, situations=sits)


def _num(x: float) -> str:
    return f"{0.0 if abs(x) < 5e-10 else x:.6g}"


def _vec(v: Sequence[float]) -> str:
    return "(" + ", ".join(_num(x) for x in v) + ")"


def axis_angles(R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit axes (n, 3) and angles (n,) in [0, pi] of rotation matrices R (n, 3, 3).

    The axis comes from the skew part, except near a half turn, where that vanishes and the
    symmetric part (R + I) / 2 = a a^T gives it instead (its largest column)."""
    c = np.clip((np.trace(R, axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0)
    angle = np.arccos(c)
    w = np.stack([R[:, 2, 1] - R[:, 1, 2], R[:, 0, 2] - R[:, 2, 0], R[:, 1, 0] - R[:, 0, 1]], axis=1)
    norm = np.linalg.norm(w, axis=1)
    axis = w / np.where(norm > 0, norm, 1.0)[:, None]
    half = (norm < 1e-6) & (angle > 1.0)
    if np.any(half):
        M = (R[half] + np.eye(3)) / 2.0
        j = np.argmax(np.diagonal(M, axis1=1, axis2=2), axis=1)
        col = M[np.arange(len(M)), :, j]
        axis[half] = col / np.linalg.norm(col, axis=1)[:, None]
    return axis, angle


def rotation_texts(R: np.ndarray) -> list[str]:
    """Rotation matrices (n, 3, 3) in words: 'none' or 'A deg about (x, y, z)' each."""
    if len(R) == 0:
        return []
    axes, angles = axis_angles(R)
    out = []
    for a, deg in zip(axes.tolist(), np.degrees(angles).tolist()):
        out.append("none" if deg < 1e-9 else f"{_num(deg)} deg about {_vec(a)}")
    return out


def hover_text(body: str, situation: int, name: str, p: Placement, note: str = "",
               rotation: str | None = None) -> str:
    """What hovering over a body shows: body, situation, dof, freedom, position
    (`rotation`: the pose's rotation in words, when already known)."""
    lines = [f"<b>{body}</b>  situation {situation} {name}"]
    if p.method is Method.UNRESOLVED:
        lines.append(f"dof {p.dof}: {p.freedom.describe()} (unresolved: the pose is only a guess)")
    else:
        lines.append(f"dof {p.dof}: {p.freedom.describe()}" + (" (numeric)" if p.method is Method.NUMERIC else ""))
    rot = rotation if rotation is not None else rotation_texts(p.pose[None, :3, :3])[0]
    lines.append(f"position {_vec(p.pose[:3, 3].tolist())}, rotation {rot}")
    if note:
        lines.append(note)
    return "<br>".join(lines)


def _task_size(model: Model, solution: Solution | None) -> float:
    """The task's extent (mm): the diagonal of the box of every feature point in every
    situation, and no less than `model_scale`."""
    local = [f.feature2body[:3, 3] for b in model.bodies.values() for f in b.features.values()]
    owners = [i for i, b in enumerate(model.bodies.values()) for _ in b.features]
    floor = model_scale(model)
    if not local:
        return floor
    pts, own = np.array(local), np.array(owners)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    if solution is not None:
        names = list(model.bodies)
        for s in solution.situations:
            poses = np.array([s.bodies[n].pose for n in names])
            world = np.einsum("nij,nj->ni", poses[own, :3, :3], pts) + poses[own, :3, 3]
            lo, hi = np.minimum(lo, world.min(axis=0)), np.maximum(hi, world.max(axis=0))
    return max(floor, float(np.linalg.norm(hi - lo)))


def _drawings(model: Model, task_size: float) -> tuple[BodyDrawing, ...]:
    # bodies of equal geometry (a stack of one part) share their primitives: drawn once
    cache: dict[tuple[object, ...], tuple[float, tuple[Primitive, ...], np.ndarray]] = {}
    out = []
    for i, (name, body) in enumerate(model.bodies.items()):
        key = tuple((f.name, f.kind, f.feature2body.tobytes(), f.radius) for f in body.features.values())
        got = cache.get(key)
        if got is None:
            got = cache[key] = (body_size(body, task_size), body_primitives(body, task_size), body_centre(body))
        out.append(BodyDrawing(name, PALETTE[i % len(PALETTE)], got[0], got[1], got[2]))
    return tuple(out)


def build_scene(model: Model, solution: Solution | None, *, title: str = "",
                marked: Mapping[int, frozenset[tuple[str, str | None]]] | None = None,
                notice: str = "", hover_note: str = "", diagnostics: str = "",
                failed: bool = False) -> Scene:
    """The scene of `model` placed by `solution` (every situation); without a solution,
    every body at its own frame (identity pose, freedom unknown). `marked[k]` are the
    features drawn in red in situation k; `hover_note` ends every hover text."""
    task = _task_size(model, solution)
    drawings = _drawings(model, task)
    sits = []
    for k, sit in enumerate(model.situations):
        states = []
        if solution is not None:
            placed = solution.situations[k].bodies
            ps = [placed[d.name] for d in drawings]
        else:
            unknown = Freedom(0, "unknown: no positions were found", np.zeros((0, 6)))
            ps = [Placement(d.name, k, np.eye(4), unknown, Method.UNRESOLVED) for d in drawings]
        rotations = rotation_texts(np.array([p.pose[:3, :3] for p in ps]).reshape(-1, 3, 3))
        for d, p, rot in zip(drawings, ps, rotations):
            glyphs: tuple[Primitive, ...] = ()
            if p.dof:
                centre = p.pose[:3, :3] @ d.centre + p.pose[:3, 3]
                glyphs = freedom_glyphs(read_freedom(p, centre), centre, d.size)
            states.append(BodyState(p.pose, p.dof, p.freedom.describe(), p.method,
                                    hover_text(d.name, k, sit.name, p, hover_note, rot), glyphs))
        sits.append(SituationScene(k, sit.name, tuple(states), (marked or {}).get(k, frozenset())))
    index = {d.name: i for i, d in enumerate(drawings)}
    return Scene(title, drawings, tuple(sits), task, notice, diagnostics, failed, index)
