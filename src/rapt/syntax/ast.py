"""The abstract syntax tree: slotted dataclasses, every node with its `Span`.

Nodes are values: equal when their fields are, hashable, never changed once made.
They are not `frozen=True` only because a frozen dataclass sets each field through
`object.__setattr__`, which makes construction four times dearer, and a large
program makes millions of nodes.

Names are upper case (the language is case-insensitive). Numbers are floats as
written (mm or degrees). A place that takes a point or a vector holds a `Vec`:
an inline `Triple` or a `Name` defined by POINT/ or VECTOR/.

Version 2 adds TOLER/ (`TolerStmt`), AMOUNT/ (`AmountDef`), COPY/ (`CopyDef`), uses of
amounts (`Use`, where an action's distance or angle or an OFFSET stands; a plain number
there stays a `Number`), OFFSET on relations and several parts in GRASP and RELEASE. Their
new fields on old nodes default to "absent" and are left out of `dump` when absent, so a
program without them dumps as before.

Statement nodes also keep `text`, the statement as written (continuation lines
joined with one space, comment removed, stripped), for messages. A statement that did
not parse is a `Broken` node in its place: what it would have defined, for the checker.

`strip_positions(node)` replaces every span by `NO_SPAN` and every text by ""
so two trees can be compared by structure alone; `dump(node)` renders a tree
as indented text (the golden files in tests/data/parse/).
"""
from __future__ import annotations

import dataclasses
from dataclasses import field
from enum import Enum
from typing import Iterable, Iterator, Protocol, Sequence, Union, overload

from rapt.diagnostics import Span
from rapt.diagnostics.core import packed_span, slice_bits
from rapt.records import record
from rapt.vocabulary import ActionKind, FeatureKind, RelationKind

NO_SPAN = Span(0, 0, 0, 0)
# metadata of a version 2 field on a version 1 node: `dump` leaves it out at its default
_V2 = {"omit_default": True}


@record(slots=True, unsafe_hash=True)
class Name:
    text: str  # upper case
    span: Span


@record(slots=True, unsafe_hash=True)
class Number:
    value: float
    span: Span


@record(slots=True, unsafe_hash=True)
class Triple:
    x: float
    y: float
    z: float
    span: Span

    @property
    def values(self) -> tuple[float, float, float]:
        return (self.x, self.y, self.z)


@record(slots=True, unsafe_hash=True)
class Str:
    """A string `'...'`: `value` is the text between the quotes, exactly as written."""

    value: str
    span: Span


Vec = Union[Triple, Name]


@record(slots=True, unsafe_hash=True)
class Use:
    """A use of an amount, `k*W + c`: the amount's name, k and c with the signs folded in
    (`-W` is k = -1, `2*W - 3` is c = -3, `W` is k = 1, c = 0)."""

    amount: Name
    scale: float
    offset: float
    span: Span


# What stands where an amount may: a plain number, or a use of an amount.
Amount = Union[Number, Use]


class GeometryKind(Enum):
    POINT = "POINT"
    VECTOR = "VECTOR"


@record(slots=True, unsafe_hash=True)
class GeometryDef:
    """`NAME = POINT/ x, y, z` or `NAME = VECTOR/ x, y, z` (or another name)."""

    name: Name
    kind: GeometryKind
    value: Vec
    span: Span
    text: str


@record(slots=True, unsafe_hash=True)
class FeatureRef:
    """`FEATURE OF BODY`."""

    feature: Name
    body: Name
    span: Span


@record(slots=True, unsafe_hash=True)
class FeatureDecl:
    """`NAME = KIND/ point[, direction][, radius][, REFDIR, refdir]` inside a BODY block.

    `direction` is the normal (FACE), axis (SHAFT, HOLE) or direction (EDGE);
    None for a VERTEX. `radius` is set for SHAFT and HOLE only.
    """

    name: Name
    kind: FeatureKind
    point: Vec
    direction: Vec | None
    radius: Number | None
    refdir: Vec | None
    span: Span
    text: str


class LineShape(Protocol):
    """A feature line's parse that makes its node for any line number (the parser's)."""

    def parsed(self, line: int) -> FeatureDecl: ...


class Features(Sequence[FeatureDecl]):
    """The features of a BODY block, in order; to every reader a tuple of FeatureDecl.

    The parser gives most feature lines as a `LineShape` and a line number: the nodes are
    made the first time anyone reads them. When every line came so, `shapes` is the tuple
    of the shape objects (equal tuples: textually equal blocks of one parse) and `lines`
    their line numbers, and a reader that knows the shapes (the model builder, for a block
    it has seen before) need not make the nodes at all."""

    __slots__ = ("_items", "_lines", "_nodes", "shapes")

    def __init__(self, items: Iterable[FeatureDecl | LineShape], lines: Iterable[int] = ()) -> None:
        self._items = tuple(items)
        self._lines = tuple(lines)
        self._nodes: tuple[FeatureDecl, ...] | None = None
        # every item a shape (then `lines` has one line number per item)
        self.shapes: tuple[LineShape, ...] | None = None
        if self._lines and len(self._lines) == len(self._items) \
                and not any(isinstance(i, FeatureDecl) for i in self._items):
            self.shapes = self._items  # type: ignore[assignment]

    @property
    def lines(self) -> tuple[int, ...]:
        return self._lines

    @property
    def nodes(self) -> tuple[FeatureDecl, ...]:
        if self._nodes is None:
            items, lines = self._items, self._lines
            self._nodes = tuple(item if isinstance(item, FeatureDecl) else item.parsed(lines[i])
                                for i, item in enumerate(items))
        return self._nodes

    def __len__(self) -> int:
        return len(self._items)

    @overload
    def __getitem__(self, i: int) -> FeatureDecl: ...
    @overload
    def __getitem__(self, i: slice) -> tuple[FeatureDecl, ...]: ...

    def __getitem__(self, i: int | slice) -> FeatureDecl | tuple[FeatureDecl, ...]:
        return self.nodes[i]

    def __iter__(self) -> Iterator[FeatureDecl]:
        return iter(self.nodes)

    def __eq__(self, other: object) -> bool:
        if isinstance(other, (Features, tuple)):
            return self.nodes == tuple(other)
        return NotImplemented

    def __hash__(self) -> int:
        return hash(self.nodes)

    def __repr__(self) -> str:
        return f"Features({self.nodes!r})"


@record(slots=True, unsafe_hash=True)
class BodyDecl:
    """`NAME = BODY/`, its features, `TERBOD`. `span` covers the whole block."""

    name: Name
    features: Features
    header: Span          # the `NAME = BODY/` statement
    end: Span | None      # the TERBOD statement; None when the block was not closed
    span: Span
    text: str             # the header statement


@record(slots=True, unsafe_hash=True)
class RelationStmt:
    """A relation; for FIX_BODY `a` and `b` are None and `body` is set. `offset` is the
    distance after `, OFFSET,` (AGAINST and COPLANAR), None without one."""

    kind: RelationKind
    a: FeatureRef | None
    b: FeatureRef | None
    body: Name | None
    span: Span
    text: str
    offset: Amount | None = field(default=None, metadata=_V2)


class RelationLine:
    """A relation on a line of its own, `KIND / F OF B, F OF B`, as the parser's fast path
    reads it: the four names, the statement's span and text, and the columns of the names.
    `parsed()` is its RelationStmt, and `a` and `b` are made when read. The model builder
    reads only the names unless it has a problem to report, so a large program's
    relations need never become trees (`StatementReader(compact=True)`)."""

    __slots__ = ("kind", "feature_a", "body_a", "feature_b", "body_b", "span", "text", "_at", "_cols")
    body: None = None  # as RelationStmt's: set only for FIX_BODY, which never comes this way
    offset: None = None  # as RelationStmt's: a line with OFFSET never comes this way

    def __init__(self, kind: RelationKind, names: tuple[str, str, str, str], span: Span, text: str,
                 at: int, cols: tuple[int, ...]) -> None:
        self.kind = kind
        self.feature_a, self.body_a, self.feature_b, self.body_b = names
        self.span = span
        self.text = text
        self._at = at      # the line bits of the spans (`line_bits`)
        self._cols = cols  # 0-based slices (start, end) of feature a, body a, feature b, body b

    def _ref(self, feature: str, body: str, fs: int, fe: int, bs: int, be: int) -> FeatureRef:
        at = self._at
        return FeatureRef(Name(feature, packed_span(at | slice_bits(fs, fe))),
                          Name(body, packed_span(at | slice_bits(bs, be))),
                          packed_span(at | slice_bits(fs, be)))

    @property
    def a(self) -> FeatureRef:
        return self._ref(self.feature_a, self.body_a, *self._cols[:4])

    @property
    def b(self) -> FeatureRef:
        return self._ref(self.feature_b, self.body_b, *self._cols[4:])

    def parsed(self) -> RelationStmt:
        return RelationStmt(self.kind, self.a, self.b, None, self.span, self.text)

    def __repr__(self) -> str:
        return f"RelationLine({self.parsed()!r})"


@record(slots=True, unsafe_hash=True)
class ActionStmt:
    """An action. For GRASP/RELEASE, `body` is the holder, `other` the first part and
    `more_parts` the parts after it (`GRASP / H, P1, P2, P3`)."""

    kind: ActionKind
    body: Name
    feature: FeatureRef | None
    amount: Amount | None
    other: Name | None
    span: Span
    text: str
    more_parts: tuple[Name, ...] = field(default=(), metadata=_V2)

    @property
    def parts(self) -> tuple[Name, ...]:
        """Every part a GRASP or RELEASE names, in order (empty for other actions)."""
        return () if self.other is None else (self.other, *self.more_parts)


@record(slots=True, unsafe_hash=True)
class RobotDecl:
    """`NAME = ROBOT/ MODEL | 'file.urdf' [, TIP, 'link'] [, START, j1, ..., jn]`.

    Exactly one of `model` (a built-in model's name) and `urdf` (the file, as written) is
    set; `start_span` covers START and its numbers."""

    name: Name
    model: Name | None
    urdf: Str | None
    tip: Str | None
    start: tuple[Number, ...] | None
    start_span: Span | None
    span: Span
    text: str


@record(slots=True, unsafe_hash=True)
class ToolStmt:
    """`TOOL / R, F OF B`: in every situation F's frame is robot R's flange frame."""

    robot: Name
    feature: FeatureRef
    span: Span
    text: str


@record(slots=True, unsafe_hash=True)
class SituStmt:
    name: Name
    span: Span
    text: str


@record(slots=True, unsafe_hash=True)
class TolerStmt:
    """`TOLER/ length [, angle]`: mm, and degrees as written."""

    length: Number
    angle: Number | None
    span: Span
    text: str


@record(slots=True, unsafe_hash=True)
class AmountDef:
    """`NAME = AMOUNT/` (unknown: `value` None) or `NAME = AMOUNT/ number` (known)."""

    name: Name
    value: Number | None
    span: Span
    text: str


@record(slots=True, unsafe_hash=True)
class CopyDef:
    """`NAME = COPY/ SOURCE`: a new body with the source body's features."""

    name: Name
    source: Name
    span: Span
    text: str


class Broke(Enum):
    """What a statement that did not parse would have made, as far as its tokens tell."""

    FEATURE = "feature"        # a feature of the block it is in (`name` None: one we cannot name)
    NAME = "name"              # a point or vector: a top-level name
    DEFINITION = "definition"  # `NAME = WORD...` of an unknown kind: a top-level name, or a feature
    ACTION = "action"          # MOVE or TWIST: it still ends its situation
    GRASP = "grasp"            # GRASP or RELEASE: it ends its situation; who holds what is unknown after it
    UNKNOWN = "unknown"        # an unknown statement word: it may have been an action
    TOLER = "toler"            # TOLER/: a TOLER statement all the same (a second one is a duplicate)


@record(slots=True, unsafe_hash=True)
class Broken:
    """A statement that did not parse (it has been reported), kept so that the model
    builder skips what depends on it instead of reporting it again as unknown.

    `name` is the name it defines, if one can be read; `body` the BODY block it is in."""

    what: Broke
    name: str | None
    body: str | None
    span: Span


Statement = Union[GeometryDef, BodyDecl, RelationStmt, ActionStmt, SituStmt, RobotDecl, ToolStmt, TolerStmt,
                  AmountDef, CopyDef, Broken]


@record(slots=True, unsafe_hash=True)
class Program:
    statements: tuple[Statement, ...]
    fini: Span | None     # the FINI statement, if any
    span: Span


Node = Union[Program, GeometryDef, BodyDecl, FeatureDecl, RelationStmt, ActionStmt,
             SituStmt, RobotDecl, ToolStmt, TolerStmt, AmountDef, CopyDef, Broken, FeatureRef, Name, Number,
             Triple, Str, Use]


def strip_positions(node: object) -> object:
    """A copy of `node` with all spans set to NO_SPAN and all texts to "".

    >>> a = Name("P", Span(1, 1, 1, 2)); strip_positions(a) == Name("P", NO_SPAN)
    True
    """
    if isinstance(node, Span):
        return NO_SPAN
    if isinstance(node, Features):
        return Features(strip_positions(n) for n in node)  # type: ignore[misc]
    if isinstance(node, tuple):
        return tuple(strip_positions(n) for n in node)
    if dataclasses.is_dataclass(node) and not isinstance(node, type):
        changes: dict[str, object] = {}
        for f in dataclasses.fields(node):
            value = getattr(node, f.name)
            changes[f.name] = "" if f.name == "text" and isinstance(value, str) and not isinstance(node, Name) \
                else strip_positions(value)
        return dataclasses.replace(node, **changes)
    return node


def format_number(value: float) -> str:
    """Shortest text that reads back as the same float.

    >>> format_number(10.0), format_number(-3.5), format_number(1e-3)
    ('10', '-3.5', '0.001')
    """
    if value == int(value) and abs(value) < 1e15:
        return str(int(value))
    return repr(value)


def format_use(use: Use) -> str:
    """The canonical text of a use: `W`, `-W`, `2*W + 3`, `-0.5*W - 1` (it reads back as the
    same scale and offset).

    >>> format_use(Use(Name("W", NO_SPAN), 2.0, -3.0, NO_SPAN)), format_use(Use(Name("W", NO_SPAN), -1.0, 0.0, NO_SPAN))
    ('2*W - 3', '-W')
    """
    k, c, name = use.scale, use.offset, use.amount.text
    head = name if k == 1 else "-" + name if k == -1 else f"{format_number(k)}*{name}"
    if c > 0:
        return f"{head} + {format_number(c)}"
    if c < 0:
        return f"{head} - {format_number(-c)}"
    return head


def _span_text(span: Span) -> str:
    return f"@{span.line}:{span.column}-{span.end_line}:{span.end_column}"


def dump(node: object, spans: bool = True) -> str:
    """Indented text of a tree, one node or field per line (stable: golden files)."""
    out: list[str] = []
    _dump(node, 0, "", out, spans)
    return "\n".join(out) + "\n"


def _dump(node: object, depth: int, label: str, out: list[str], spans: bool) -> None:
    pad = "  " * depth + (f"{label}: " if label else "")
    if node is None:
        out.append(pad + "None")
    elif isinstance(node, Name):
        out.append(pad + f"Name {node.text}" + (f" {_span_text(node.span)}" if spans else ""))
    elif isinstance(node, Number):
        out.append(pad + f"Number {format_number(node.value)}" + (f" {_span_text(node.span)}" if spans else ""))
    elif isinstance(node, Str):
        out.append(pad + f"Str {node.value!r}" + (f" {_span_text(node.span)}" if spans else ""))
    elif isinstance(node, Use):
        out.append(pad + f"Use {format_use(node)}" + (f" {_span_text(node.span)}" if spans else ""))
    elif isinstance(node, Triple):
        vals = ", ".join(format_number(v) for v in node.values)
        out.append(pad + f"Triple ({vals})" + (f" {_span_text(node.span)}" if spans else ""))
    elif isinstance(node, Span):
        out.append(pad + _span_text(node))
    elif isinstance(node, Enum):
        out.append(pad + node.name)
    elif isinstance(node, (tuple, Features)):
        out.append(pad + f"[{len(node)}]")
        for item in node:
            _dump(item, depth + 1, "", out, spans)
    elif dataclasses.is_dataclass(node) and not isinstance(node, type):
        head = type(node).__name__
        span = getattr(node, "span", None)
        if spans and isinstance(span, Span):
            head += f" {_span_text(span)}"
        out.append(pad + head)
        for f in dataclasses.fields(node):
            if f.name == "span":
                continue
            value = getattr(node, f.name)
            if f.metadata.get("omit_default") and value == f.default:
                continue
            if not spans and (f.name == "text" or isinstance(value, Span)):
                continue
            if f.name == "text":
                out.append("  " * (depth + 1) + f"text: {value!r}")
            else:
                _dump(value, depth + 1, f.name, out, spans)
    else:
        out.append(pad + repr(node))
