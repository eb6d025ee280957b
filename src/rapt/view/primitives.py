"""The drawing vocabulary of a view: shapes, the style they are drawn in, and the primitive
that pairs them. Pure data (numpy arrays, mm), no plotting library.

A shape is given in one frame: a body's own coordinates for the primitives of a
`BodyDrawing`, the world for freedom glyphs and extras (see `rapt.view.scene`).

>>> import numpy as np
>>> c = Cylinder(np.zeros(3), np.array([0.0, 0.0, -20.0]), 5.0)
>>> float(c.length), c.axis.tolist()
(20.0, [0.0, 0.0, -1.0])
"""
from __future__ import annotations

from enum import Enum

import numpy as np

from rapt.records import record


class Style(Enum):
    """How a primitive is drawn; each style is one kind of trace in a writer."""

    SOLID = "solid"        # faces and shafts, in the owner's colour
    HOLE = "hole"          # holes: the owner's colour, darker and translucent
    EDGE = "edge"          # edges: lines in the owner's colour
    VERTEX = "vertex"      # vertices: points in the owner's colour
    FRAME_X = "frame-x"    # a body frame's axes: red, green, blue
    FRAME_Y = "frame-y"
    FRAME_Z = "frame-z"
    FREEDOM = "freedom"    # rotation axes and translation arrows of the freedom left
    CONFLICT = "conflict"  # features of the statements an error names: red


# the colours of the styles that do not take their owner's colour
STYLE_COLOURS: dict[Style, str] = {
    Style.FRAME_X: "#e41a1c",
    Style.FRAME_Y: "#2ca02c",
    Style.FRAME_Z: "#1f4fe0",
    Style.FREEDOM: "#d400d4",
    Style.CONFLICT: "#ff0000",
}


@record(frozen=True, eq=False)
class Cylinder:
    """A cylinder of `radius` from `start` to `end` (points, shape (3,)); `capped` closes its
    ends (a shaft), an open tube is a hole."""

    start: np.ndarray
    end: np.ndarray
    radius: float
    capped: bool = True

    @property
    def length(self) -> float:
        return float(np.linalg.norm(self.end - self.start))

    @property
    def axis(self) -> np.ndarray:
        """The unit direction from start to end, shape (3,)."""
        d = self.end - self.start
        out: np.ndarray = d / np.linalg.norm(d)
        return out


@record(frozen=True, eq=False)
class Patch:
    """A rectangle in the plane z = 0 of `patch2frame` (4x4), spanning [x0, x1] along its
    x axis and [y0, y1] along its y (the origin, the feature's point, inside it); its normal
    is the frame's z axis. `round`: instead a disc about the origin of radius x1."""

    patch2frame: np.ndarray
    x0: float
    x1: float
    y0: float
    y1: float
    round: bool = False


@record(frozen=True, eq=False)
class Segment:
    """A straight line from `start` to `end` (shape (3,) each)."""

    start: np.ndarray
    end: np.ndarray


@record(frozen=True, eq=False)
class Dot:
    """A point, drawn as a marker of fixed screen size."""

    position: np.ndarray


@record(frozen=True, eq=False)
class Arrow:
    """A line from `start` to `end` with a cone at `end` (and at `start` when `both_ends`):
    a translation left free, which goes both ways."""

    start: np.ndarray
    end: np.ndarray
    head: float        # the cones' length (mm); their radius is 0.4 of it
    both_ends: bool = False


@record(frozen=True, eq=False)
class TurnArrow:
    """Three quarters of a circle of `radius` about the line through `centre` along the
    unit `axis`, with a cone at its end: a rotation in the right-hand sense about axis."""

    centre: np.ndarray
    axis: np.ndarray
    radius: float
    head: float


Shape = Cylinder | Patch | Segment | Dot | Arrow | TurnArrow


@record(frozen=True, eq=False)
class Primitive:
    """A shape in a style; `feature` names the feature it draws (None for a frame axis, a
    glyph or an extra), so that a conflict can draw that feature in red."""

    shape: Shape
    style: Style
    feature: str | None = None
