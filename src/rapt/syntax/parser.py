"""Parser: logical statements to a `Program`, with error recovery.

Hand-written rather than lark, on purpose. RAPT is line-oriented and tiny: one
statement per logical line, each a head word and a comma-separated argument
list. A recursive-descent parser per statement knows at every point what it
expects ("the axis of the SHAFT", "the body after OF"), so it can name the
mistake (a missing comma, a missing OF) and often carry on as if the missing
token were there, reporting several errors per run. Recovery is trivial: a
statement that cannot be parsed is skipped and the next one is read. Keywords
are not reserved (a feature may be called SHAFT), which a per-statement parser
handles by position, where a generated LALR grammar would need contextual
lexing tricks. Spans come straight from the tokens, correct across `$`
continuation lines.
"""
from __future__ import annotations

import math
import re
from typing import Iterator, Union, cast

from rapt.diagnostics import Code, Diagnostics, Span
from rapt.diagnostics.core import COLUMN_SHIFT, packed_span
from rapt.diagnostics.suggest import did_you_mean
from rapt.model.kinds import ActionKind, FeatureKind, RelationKind
from rapt.syntax import ast as A
from rapt.syntax.lexer import RESERVED, Statement, Tok, Token, statements

RELATION_HEADS = {
    "AGAINST": RelationKind.AGAINST,
    "FITS": RelationKind.FITS,
    "COPLANAR": RelationKind.COPLANAR,
    "COAXIAL": RelationKind.COAXIAL,
    "PARLEL": RelationKind.PARLEL,
    "FIX": RelationKind.FIX,
}
ACTION_HEADS = {
    "MOVE": ActionKind.MOVE,
    "TWIST": ActionKind.TWIST,
    "GRASP": ActionKind.GRASP,
    "RELEASE": ActionKind.RELEASE,
}
OTHER_HEADS = ("SITU", "TERBOD", "FINI")
ALL_HEADS = tuple(RELATION_HEADS) + tuple(ACTION_HEADS) + OTHER_HEADS
FEATURE_WORDS = {k.value: k for k in FeatureKind}
DEFINITION_WORDS = ("POINT", "VECTOR", "BODY") + tuple(FEATURE_WORDS)

# The direction argument's name per feature kind, for messages.
_DIRECTION_NAME = {
    FeatureKind.FACE: "normal",
    FeatureKind.SHAFT: "axis",
    FeatureKind.HOLE: "axis",
    FeatureKind.EDGE: "direction",
}
_FORMS = {
    FeatureKind.FACE: "FACE/ point, normal [, REFDIR, vector]",
    FeatureKind.SHAFT: "SHAFT/ point, axis, radius [, REFDIR, vector]",
    FeatureKind.HOLE: "HOLE/ point, axis, radius [, REFDIR, vector]",
    FeatureKind.EDGE: "EDGE/ point, direction [, REFDIR, vector]",
    FeatureKind.VERTEX: "VERTEX/ point",
}


class _Abandon(Exception):
    """The statement cannot be parsed further; it has been reported."""


def _join(a: Span, b: Span) -> Span:
    return Span(a.line, a.column, b.end_line, b.end_column)


class _StatementParser:
    """Parses one logical statement; errors go to `diags`."""

    def __init__(self, stmt: Statement, diags: Diagnostics) -> None:
        self.toks = stmt.tokens
        self.text = stmt.text
        self.span = stmt.span
        self.diags = diags
        self.pos = 0

    # --- token access ---------------------------------------------------
    def peek(self, ahead: int = 0) -> Token:
        return self.toks[min(self.pos + ahead, len(self.toks) - 1)]

    def advance(self) -> Token:
        tok = self.peek()
        if tok.kind is not Tok.END:
            self.pos += 1
        return tok

    def at_word(self, word: str) -> bool:
        tok = self.peek()
        return tok.kind is Tok.NAME and tok.value == word

    def fail(self, span: Span, message: str, code: Code = Code.SYNTAX, **args: object) -> _Abandon:
        if code is Code.SYNTAX:
            self.diags.error(code, span, message=message)
        else:
            self.diags.error(code, span, **args)
        return _Abandon()

    def expected(self, what: str) -> _Abandon:
        tok = self.peek()
        return self.fail(tok.span, f"expected {what}, found {tok.describe()}")

    def expect(self, kind: Tok, what: str) -> Token:
        if self.peek().kind is not kind:
            raise self.expected(what)
        return self.advance()

    def comma(self, between: str) -> None:
        """Expect ','; if the next token could start the next argument, report and go on."""
        tok = self.peek()
        if tok.kind is Tok.COMMA:
            self.advance()
        elif tok.kind in (Tok.NAME, Tok.NUMBER):
            self.diags.error(Code.MISSING_COMMA, tok.span, what=between)
        else:
            raise self.expected(f"',' between {between}")

    def more(self) -> bool:
        """True if a ',' follows (consumed), False at the end of the statement."""
        tok = self.peek()
        if tok.kind is Tok.END:
            return False
        if tok.kind is Tok.COMMA:
            self.advance()
            return True
        raise self.fail(tok.span, f"unexpected {tok.describe()}: expected ',' or the end of the statement")

    def end(self, form: str) -> None:
        tok = self.peek()
        if tok.kind is not Tok.END:
            raise self.fail(tok.span, f"unexpected {tok.describe()} after the end of the statement; the form is {form}")

    # --- pieces -----------------------------------------------------------
    def name(self, what: str) -> A.Name:
        tok = self.peek()
        if tok.kind is not Tok.NAME:
            raise self.expected(what)
        self.advance()
        if tok.value in RESERVED:
            self.diags.error(Code.RESERVED_WORD, tok.span, name=tok.value)
        return A.Name(tok.value, tok.span)

    def number(self, what: str) -> A.Number:
        tok = self.peek()
        if tok.kind is not Tok.NUMBER:
            raise self.expected(what)
        self.advance()
        return A.Number(tok.number, tok.span)

    def vec(self, what: str) -> A.Vec:
        """A point or vector: a name defined by POINT/ or VECTOR/, or three numbers."""
        tok = self.peek()
        if tok.kind is Tok.NAME and tok.value not in RESERVED:
            self.advance()
            return A.Name(tok.value, tok.span)
        if tok.kind is not Tok.NUMBER:
            raise self.expected(f"{what} (a name or three numbers)")
        x = self.advance()
        self.coordinate_comma(what)
        y = self.number(f"the y coordinate of {what}")
        self.coordinate_comma(what)
        z = self.number(f"the z coordinate of {what}")
        return A.Triple(x.number, y.value, z.value, _join(x.span, z.span))

    def coordinate_comma(self, what: str) -> None:
        if self.peek().kind is Tok.END:
            raise self.fail(self.peek().span, f"{what} needs three coordinates x, y, z")
        self.comma(f"the coordinates of {what}")

    def feature_ref(self, what: str) -> A.FeatureRef:
        feature = self.name(f"{what} (FEATURE OF BODY)")
        tok = self.peek()
        if tok.kind is Tok.NAME and tok.value == "OF":
            self.advance()
            body = self.name(f"the body after OF (in {feature.text} OF BODY)")
        elif tok.kind is Tok.NAME and tok.value not in RESERVED:
            self.diags.error(Code.MISSING_OF, tok.span, feature=feature.text)
            self.advance()
            body = A.Name(tok.value, tok.span)
        else:
            raise self.fail(
                tok.span,
                f"expected OF after the feature {feature.text}, found {tok.describe()}: "
                f"name the body it belongs to, as in {feature.text} OF BODY",
            )
        return A.FeatureRef(feature, body, _join(feature.span, body.span))

    def slash(self, head: Token) -> None:
        if self.peek().kind is Tok.SLASH:
            self.advance()
        else:
            raise self.expected(f"'/' after {head.value}")

    # --- statements ---------------------------------------------------------
    def definition(self) -> A.GeometryDef | A.FeatureDecl | A.Name:
        """`NAME = KIND/ ...`. Returns a bare Name for `NAME = BODY/`."""
        name = self.name("a name")
        self.advance()  # '='
        word = self.peek()
        if word.kind is not Tok.NAME:
            raise self.expected("POINT, VECTOR, BODY or a feature kind after '='")
        kind = word.value
        if kind not in DEFINITION_WORDS:
            raise self.fail(word.span, "", Code.UNKNOWN_STATEMENT, word=kind,
                            hint=did_you_mean(kind, DEFINITION_WORDS))
        self.advance()
        if kind == "BODY":
            if self.peek().kind is Tok.SLASH:
                self.advance()
            self.end("NAME = BODY/ (its features follow on the next lines, then TERBOD)")
            return name
        self.slash(word)
        if kind in ("POINT", "VECTOR"):
            gkind = A.GeometryKind(kind)
            value = self.vec(f"the {kind.lower()}")
            self.end(f"NAME = {kind}/ x, y, z")
            return A.GeometryDef(name, gkind, value, self.span, self.text)
        return self.feature(name, FEATURE_WORDS[kind])

    def feature(self, name: A.Name, kind: FeatureKind) -> A.FeatureDecl:
        form = _FORMS[kind]
        point = self.vec("the point")
        direction: A.Vec | None = None
        radius: A.Number | None = None
        refdir: A.Vec | None = None
        if kind is FeatureKind.VERTEX:
            if self.peek().kind is Tok.COMMA and self.peek(1).kind is Tok.NAME and self.peek(1).value == "REFDIR":
                self.advance()
                self.advance()
                self.comma("REFDIR and its vector")
                refdir = self.vec("the REFDIR vector")
            elif self.peek().kind is not Tok.END:
                raise self.fail(self.peek().span, f"a VERTEX takes only a point: {form}")
            self.end(form)
            return A.FeatureDecl(name, kind, point, None, None, refdir, self.span, self.text)
        dname = _DIRECTION_NAME[kind]
        if self.peek().kind is Tok.END:
            raise self.fail(self.peek().span, f"{kind.value} needs its {dname} after the point: {form}")
        self.comma(f"the point and the {dname}")
        direction = self.vec(f"the {dname}")
        if kind in (FeatureKind.SHAFT, FeatureKind.HOLE):
            if self.peek().kind is Tok.END or self.at_word("REFDIR") or (
                self.peek().kind is Tok.COMMA and self.peek(1).kind is Tok.NAME
            ):
                raise self.fail(self.peek().span, f"a {kind.value} needs a radius after its axis: {form}")
            self.comma("the axis and the radius")
            radius = self.number("the radius")
        if self.peek().kind is Tok.END:
            return A.FeatureDecl(name, kind, point, direction, radius, None, self.span, self.text)
        what = "the radius" if radius is not None else f"the {dname}"
        if self.peek().kind is Tok.COMMA and self.peek(1).kind is Tok.NUMBER and radius is None:
            raise self.fail(self.peek(1).span, f"unexpected number: a {kind.value} has no radius; the form is {form}")
        self.comma(f"{what} and REFDIR")
        if not self.at_word("REFDIR"):
            raise self.expected(f"REFDIR or the end of the statement ({form})")
        self.advance()
        self.comma("REFDIR and its vector")
        refdir = self.vec("the REFDIR vector")
        self.end(form)
        return A.FeatureDecl(name, kind, point, direction, radius, refdir, self.span, self.text)

    def relation(self, head: Token) -> A.RelationStmt:
        kind = RELATION_HEADS[head.value]
        self.slash(head)
        if kind is RelationKind.FIX:
            first = self.peek()
            after = self.peek(1)
            if first.kind is Tok.NAME and after.kind is Tok.END:
                body = self.name("the body")
                return A.RelationStmt(RelationKind.FIX_BODY, None, None, body, self.span, self.text)
            if first.kind is Tok.NAME and after.kind is Tok.COMMA and self.peek(3).kind is not Tok.NAME:
                raise self.fail(self.span, "FIX takes one body (FIX / B) or two features "
                                           "(FIX / F1 OF B1, F2 OF B2)")
        form = f"{head.value} / F1 OF B1, F2 OF B2"
        a = self.feature_ref("the first feature")
        self.comma("the two features")
        b = self.feature_ref("the second feature")
        self.end(form)
        return A.RelationStmt(kind, a, b, None, self.span, self.text)

    def action(self, head: Token) -> A.ActionStmt:
        kind = ACTION_HEADS[head.value]
        self.slash(head)
        if kind in (ActionKind.GRASP, ActionKind.RELEASE):
            holder = self.name("the holder")
            self.comma("the holder and the part")
            part = self.name("the part it holds")
            self.end(f"{head.value} / HOLDER, PART")
            return A.ActionStmt(kind, holder, None, None, part, self.span, self.text)
        body = self.name("the body to move")
        if kind is ActionKind.MOVE:
            if self.peek().kind is Tok.END:
                return A.ActionStmt(kind, body, None, None, None, self.span, self.text)
            form = "MOVE / B or MOVE / B, PARLEL, F OF B [, distance]"
            self.comma("the body and PARLEL")
            if not self.at_word("PARLEL"):
                raise self.expected(f"PARLEL ({form})")
            self.advance()
            self.comma("PARLEL and the feature")
            kind = ActionKind.MOVE_PARLEL
            amount_name = "the distance"
        else:
            form = "TWIST / B, F OF B [, angle]"
            self.comma("the body and the feature")
            amount_name = "the angle"
        feature = self.feature_ref("the feature")
        amount = None
        if self.peek().kind is not Tok.END:
            self.comma(f"the feature and {amount_name}")
            amount = self.number(amount_name)
        self.end(form)
        return A.ActionStmt(kind, body, feature, amount, None, self.span, self.text)

    def situ(self, head: Token) -> A.SituStmt:
        self.slash(head)
        name = self.name("the situation's name")
        self.end("SITU / NAME")
        return A.SituStmt(name, self.span, self.text)


class _OpenBody:
    def __init__(self, name: A.Name, header: Span, text: str) -> None:
        self.name = name
        self.header = header
        self.text = text
        self.items: list[A.FeatureDecl | A.LineShape] = []   # the features, in order
        self.lines: list[int] = []                            # the line of each
        # Set once a statement that belongs outside was found in the block and
        # reported: the block then closes quietly, so one mistake gives one error.
        self.interrupted = False

    def close(self, end: Span | None) -> A.BodyDecl:
        features = A.Features(self.items, self.lines)
        last = end or (features[-1].span if self.items else self.header)
        return A.BodyDecl(self.name, features, self.header, end, _join(self.header, last), self.text)

    def add(self, feature: A.FeatureDecl) -> None:
        self.items.append(feature)
        self.lines.append(feature.span.line)


# --- the fast path ------------------------------------------------------------------
# Most lines of a real program are one of a few plain shapes: a feature with inline
# numbers, a body header, TERBOD, a relation between two FEATURE OF BODY references,
# FIX / B. A single-line statement of one of these shapes is matched whole by one regular
# expression and its node built straight from the match, with the spans the token path
# would give; anything else (names for points, REFDIR, actions, continuations, any
# mistake) returns None and goes through the lexer and the statement parser as before.
# The expressions only accept text the lexer splits into exactly these tokens: ASCII
# digits and letters, the lexer's own blanks, every token ended by a blank, a
# punctuation mark or the end of the line. Names that are reserved words and numbers
# that overflow are left to the general path, which reports them.
_W = r"[ \t\f\v\ufeff]*"
_NUM = r"([+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)"
_ID = r"([A-Za-z][A-Za-z0-9_]*)"
_C = _W + "," + _W
_FLAGS = re.IGNORECASE | re.ASCII
_FEATURE_NUMBERS = {
    FeatureKind.FACE: 6, FeatureKind.EDGE: 6, FeatureKind.SHAFT: 7, FeatureKind.HOLE: 7,
    FeatureKind.VERTEX: 3,
}
_FEATURE_HEAD_RE = re.compile(_W + _ID + _W + "=" + _W + _ID + _W + "/", _FLAGS)
_FIRST_NUMBER_RE = re.compile(_W + _NUM, _FLAGS)
_NEXT_NUMBER_RE = re.compile(_C + _NUM, _FLAGS)
_BLANK_END_RE = re.compile(_W + r"\Z", _FLAGS)
_BODY_RE = re.compile(_W + _ID + _W + "=" + _W + "(BODY)(?:" + _W + "(/))?" + _W + r"\Z", _FLAGS)
_TERBOD_RE = re.compile(_W + "(TERBOD)" + _W + r"\Z", _FLAGS)
_REF = _ID + r"[ \t\f\v\ufeff]+(OF)[ \t\f\v\ufeff]+" + _ID
_RELATION_RE = re.compile(_W + "(AGAINST|FITS|COPLANAR|COAXIAL|PARLEL|FIX)" + _W + "/" + _W
                          + _REF + _C + _REF + _W + r"\Z", _FLAGS)
_FIX_BODY_RE = re.compile(_W + "(FIX)" + _W + "/" + _W + _ID + _W + r"\Z", _FLAGS)

# The most distinct feature and TERBOD lines one parse remembers (see _FastLines).
_SHAPES_KEPT = 4096


class _BodyHeader:
    """`NAME = BODY/`, as the fast path gives it."""

    __slots__ = ("name", "span", "text")

    def __init__(self, name: A.Name, span: Span, text: str) -> None:
        self.name = name
        self.span = span
        self.text = text


class _Terbod:
    __slots__ = ("span",)

    def __init__(self, span: Span) -> None:
        self.span = span


def _head(node: A.RelationStmt | A.RelationLine) -> tuple[str, Span]:
    """The head word of a relation and its span (a single-line statement's first token)."""
    word = "FIX" if node.kind is RelationKind.FIX_BODY else node.kind.value
    span = node.span
    return word, Span(span.line, span.column, span.line, span.column + len(word))


# The fast path makes five or more spans per line, each by packed_span (no range checks).
def _regs_on(line: int) -> int:
    """Line bits for spans from a match's 0-based (start, end): with them,
    ``packed_span(_regs_on(n) + (start << COLUMN_SHIFT | end))`` is Span(n, start + 1, n, end + 1)."""
    return Span.on_line(line) + (1 << COLUMN_SHIFT) + 1


_Cols = tuple[int, int]
_Columns = tuple[_Cols, _Cols, "_Cols | None", "_Cols | None", _Cols]


class _FeatureLine:
    """A feature line's content parsed once: its node is made for any line number.

    `cols` gives the 1-based columns (start, end exclusive) of the name, the point, the
    direction and the radius (None where absent) and of the statement; they are kept as
    the column bits of each span (0 where absent, see Span.on_line)."""

    __slots__ = ("kind", "name", "values", "bits", "text")

    def __init__(self, kind: FeatureKind, name: str, values: list[float], cols: _Columns, text: str) -> None:
        self.kind = kind
        self.name = name
        self.values = values
        self.bits = tuple(0 if c is None else (c[0] << COLUMN_SHIFT) | c[1] for c in cols)
        self.text = text

    def at(self, line: int) -> tuple[_FeatureLine, int]:
        """What the fast path hands on: the node is made only if someone reads it."""
        return (self, line)

    def parsed(self, line: int) -> A.FeatureDecl:
        v = self.values
        n, p, d, r, s = self.bits
        at = Span.on_line(line)
        direction = radius = None
        if d:
            direction = A.Triple(v[3], v[4], v[5], packed_span(at | d))
            if r:
                radius = A.Number(v[6], packed_span(at | r))
        return A.FeatureDecl(A.Name(self.name, packed_span(at | n)), self.kind,
                             A.Triple(v[0], v[1], v[2], packed_span(at | p)),
                             direction, radius, None, packed_span(at | s), self.text)


class _TerbodLine:
    __slots__ = ("cols",)

    def __init__(self, cols: tuple[int, int]) -> None:
        self.cols = cols

    def at(self, line: int) -> _Terbod:
        return _Terbod(packed_span(Span.on_line(line) | self.cols[0] << COLUMN_SHIFT | self.cols[1]))


def _feature_line(content: str) -> _FeatureLine | None:
    """`NAME = KIND/ n, n, ...` with exactly the kind's count of inline numbers."""
    m = _FEATURE_HEAD_RE.match(content)
    if m is None:
        return None
    kind = FEATURE_WORDS.get(m.group(2).upper())
    if kind is None:
        return None
    name = m.group(1).upper()
    if name in RESERVED:
        return None
    n = _FEATURE_NUMBERS[kind]
    values: list[float] = []
    at: list[tuple[int, int]] = []
    number = _FIRST_NUMBER_RE.match(content, m.end())
    while number is not None and len(values) < n:
        values.append(float(number.group(1)))
        at.append(number.span(1))
        number = _NEXT_NUMBER_RE.match(content, number.end())
    if number is not None or len(values) < n or _BLANK_END_RE.match(content, at[-1][1]) is None:
        return None
    if not math.isfinite(sum(values)):  # a number overflowed: the general path reports it
        return None
    d = r = None
    if n > 3:
        d = (at[3][0] + 1, at[5][1] + 1)
        if n == 7:
            r = (at[6][0] + 1, at[6][1] + 1)
    s1, e1 = m.span(1)
    cols: _Columns = ((s1 + 1, e1 + 1), (at[0][0] + 1, at[2][1] + 1), d, r, (s1 + 1, at[-1][1] + 1))
    return _FeatureLine(kind, name, values, cols, content.strip())


_FastStatement = Union[tuple[_FeatureLine, int], A.RelationLine, A.RelationStmt, _BodyHeader, _Terbod]


class _FastLines:
    """The fast path of one parse: ``fast(content, line)`` is the parsed statement of one
    whole line, or None to take the general path.

    A program repeats its parts, so the same feature line (and TERBOD) comes back with
    only a new line number: such lines are parsed once, by their exact text, and their
    nodes made again for each line (see _FeatureLine). At most _SHAPES_KEPT are kept."""

    __slots__ = ("shapes",)

    def __init__(self) -> None:
        self.shapes: dict[str, _FeatureLine | _TerbodLine] = {}

    def __call__(self, content: str, line: int) -> _FastStatement | None:
        shape = self.shapes.get(content)
        if shape is not None:
            return shape.at(line)
        m = _RELATION_RE.match(content)
        if m is not None:
            return _relation(m, content, line)
        shape = _feature_line(content)
        if shape is None:
            m = _TERBOD_RE.match(content)
            if m is not None:
                s1, e1 = m.span(1)
                shape = _TerbodLine((s1 + 1, e1 + 1))
        if shape is not None:
            if len(self.shapes) >= _SHAPES_KEPT:
                self.shapes.clear()
            self.shapes[content] = shape
            return shape.at(line)
        m = _BODY_RE.match(content)
        if m is not None:
            name = m.group(1).upper()
            if name in RESERVED:
                return None
            s1, e1 = m.span(1)
            at = _regs_on(line)
            span = packed_span(at + (s1 << COLUMN_SHIFT | m.end(m.lastindex)))  # type: ignore[arg-type]
            return _BodyHeader(A.Name(name, packed_span(at + (s1 << COLUMN_SHIFT | e1))), span, content.strip())
        m = _FIX_BODY_RE.match(content)
        if m is not None:
            name = m.group(2).upper()
            if name in RESERVED:
                return None
            hs, he = m.span(1)
            s2, e2 = m.span(2)
            span = Span(line, hs + 1, line, e2 + 1)
            text = content.strip()
            return A.RelationStmt(RelationKind.FIX_BODY, None, None,
                                  A.Name(name, Span(line, s2 + 1, line, e2 + 1)), span, text)
        return None


def _relation(m: re.Match[str], content: str, line: int) -> A.RelationLine | None:
    """`KIND / F OF B, F OF B`, matched by _RELATION_RE."""
    (_, _), (hs, he), (s2, e2), _, (s4, e4), (s5, e5), _, (s7, e7) = m.regs
    up = content.upper()  # the matched line is ASCII but for blanks: the same columns
    f1, b1, f2, b2 = up[s2:e2], up[s4:e4], up[s5:e5], up[s7:e7]
    if f1 in RESERVED or b1 in RESERVED or f2 in RESERVED or b2 in RESERVED:
        return None
    at = _regs_on(line)
    return A.RelationLine(RELATION_HEADS[up[hs:he]], (f1, b1, f2, b2), packed_span(at + (hs << COLUMN_SHIFT | e7)),
                          content.strip(), at, (s2, e2, s4, e4, s5, e5, s7, e7))


def _fast_line(content: str, line: int) -> _FastStatement | A.RelationStmt | None:
    """The fast path on one line, without a cache, with relations parsed (for tests)."""
    done = _FastLines()(content, line)
    return done.parsed() if isinstance(done, A.RelationLine) else done

# Off for tests that compare the two paths.
FAST_PATH = True


def _open_body(name: A.Name, header: Span, text: str, body: _OpenBody | None,
               diags: Diagnostics) -> tuple[A.BodyDecl | None, _OpenBody]:
    """`NAME = BODY/`: close the open block, if any (reported unless already), open one."""
    closed = None
    if body is not None:
        if not body.interrupted:
            diags.error(Code.NESTED_BODY, name.span, body=name.text, outer=body.name.text)
        closed = body.close(None)
    return closed, _OpenBody(name, header, text)


def parse(source: str, diags: Diagnostics) -> A.Program:
    """Parse a whole program; errors are reported into `diags`, never raised.

    >>> from rapt.diagnostics import Diagnostics
    >>> p = parse("B = BODY/\\n  F = FACE/ 0,0,0, 0,0,1\\nTERBOD\\nFIX / B\\n", Diagnostics())
    >>> [type(s).__name__ for s in p.statements]
    ['BodyDecl', 'RelationStmt']
    """
    reader = StatementReader(source, diags)
    statements = cast("tuple[A.Statement, ...]", tuple(reader))  # not compact: no RelationLine comes
    return A.Program(statements, reader.fini, reader.span)


class StatementReader:
    """The top-level statements of a source text, each parsed when it is asked for.

    Iterate once; a consumer that keeps only what it needs of each statement (the
    model builder) never holds the whole tree. Afterwards `fini` is the span of the
    FINI statement (None without one) and `span` that of the program.

    With `compact`, a relation that the fast path read comes as an `A.RelationLine`
    (which the model builder takes as it is) instead of a RelationStmt."""

    def __init__(self, source: str, diags: Diagnostics, compact: bool = False) -> None:
        self.source = source
        self.diags = diags
        self.compact = compact
        self.fini: Span | None = None
        self.span = Span(1, 1, 1, 1)

    def __iter__(self) -> Iterator[A.Statement | A.RelationLine]:
        diags = self.diags
        compact = self.compact
        body: _OpenBody | None = None
        self.span = last = Span(1, 1, 1, 1)
        fast = _FastLines() if FAST_PATH else None
        lexed: Iterator[Statement | _FastStatement] = \
            statements(self.source, diags, fast)
        last_feature: tuple[_FeatureLine, int] | None = None   # when the last statement was one
        for stmt in lexed:
            kind = type(stmt)
            if kind is tuple:  # a feature line: (its shape, its line number)
                assert isinstance(stmt, tuple)
                shape, number = last_feature = stmt
                if body is None:
                    node = shape.parsed(number)
                    diags.error(Code.FEATURE_OUTSIDE_BODY, node.name.span, feature=node.name.text)
                else:
                    body.items.append(shape)
                    body.lines.append(number)
                continue
            assert not isinstance(stmt, tuple)
            last, last_feature = stmt.span, None
            if kind is A.RelationLine and not compact:
                assert isinstance(stmt, A.RelationLine)
                stmt, kind = stmt.parsed(), A.RelationStmt
            if kind is A.RelationStmt or kind is A.RelationLine:
                assert isinstance(stmt, (A.RelationStmt, A.RelationLine))
                if body is not None and not body.interrupted:
                    word, head_span = _head(stmt)
                    diags.error(Code.STATEMENT_IN_BODY, head_span, statement=word)
                    body.interrupted = True
                yield stmt
                continue
            if kind is _BodyHeader:
                assert isinstance(stmt, _BodyHeader)
                closed, body = _open_body(stmt.name, stmt.span, stmt.text, body, diags)
                if closed is not None:
                    yield closed
                continue
            if kind is _Terbod:
                assert isinstance(stmt, _Terbod)
                if body is None:
                    diags.error(Code.STRAY_TERBOD, stmt.span)
                else:
                    yield body.close(stmt.span)
                    body = None
                continue
            assert isinstance(stmt, Statement)
            if stmt.bad:
                continue
            p = _StatementParser(stmt, diags)
            first, second = p.peek(0), p.peek(1)
            try:
                if first.kind is Tok.NAME and second.kind is Tok.EQUALS:
                    defined = p.definition()
                    if isinstance(defined, A.Name):
                        closed, body = _open_body(defined, stmt.span, stmt.text, body, diags)
                        if closed is not None:
                            yield closed
                    elif isinstance(defined, A.FeatureDecl):
                        if body is None:
                            diags.error(Code.FEATURE_OUTSIDE_BODY, defined.name.span, feature=defined.name.text)
                        else:
                            body.add(defined)
                    else:
                        yield defined
                    continue
                if first.kind is not Tok.NAME:
                    raise p.fail(first.span, f"a statement starts with a word, not {first.describe()}")
                head = first.value
                if head == "FINI":
                    self.fini = stmt.span
                    break
                if head == "TERBOD":
                    p.advance()
                    if body is None:
                        diags.error(Code.STRAY_TERBOD, first.span)
                        p.end("TERBOD")
                        continue
                    p.end("TERBOD")
                    yield body.close(stmt.span)
                    body = None
                    continue
                if head in DEFINITION_WORDS and second.kind in (Tok.SLASH, Tok.END):
                    raise p.fail(first.span, f"a {head} needs a name: NAME = {head}/ ...")
                if head in DEFINITION_WORDS + ALL_HEADS or second.kind is not Tok.NAME \
                        or second.value not in DEFINITION_WORDS:
                    pass
                else:
                    raise p.fail(second.span, f"expected '=' between {first.value} and {second.value}")
                if head not in ALL_HEADS:
                    raise p.fail(first.span, "", Code.UNKNOWN_STATEMENT, word=head,
                                 hint=did_you_mean(head, ALL_HEADS + DEFINITION_WORDS))
                if body is not None and not body.interrupted:
                    diags.error(Code.STATEMENT_IN_BODY, first.span, statement=head)
                    body.interrupted = True
                p.advance()
                if head in RELATION_HEADS:
                    yield p.relation(first)
                elif head in ACTION_HEADS:
                    yield p.action(first)
                else:
                    yield p.situ(first)
            except _Abandon:
                continue

        if body is not None:
            if not body.interrupted:
                diags.error(Code.UNCLOSED_BODY, body.name.span, body=body.name.text)
            yield body.close(None)
        if last_feature is not None:
            last = last_feature[0].parsed(last_feature[1]).span
        self.span = Span(1, 1, last.end_line, last.end_column)
