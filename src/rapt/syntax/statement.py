"""The statement parser: one logical statement's tokens to its node, by recursive descent.

It knows at every point what it expects ("the axis of the SHAFT", "the body after OF"),
so it names the mistake and, where the next token can only start the next argument (a
missing comma, a missing OF), reports it and carries on as if the token were there.
Anything else abandons the statement (`Abandon`, already reported); the reader goes on
with the next one.
"""
from __future__ import annotations

from rapt.diagnostics import Diagnostics, Span
from rapt.diagnostics import codes as msg
from rapt.diagnostics.codes import Message
from rapt.diagnostics.suggest import did_you_mean
from rapt.vocabulary import ActionKind, FeatureKind, RelationKind
from rapt.syntax import ast as A
from rapt.syntax.lexer import RESERVED, Statement, Tok, Token
from rapt.syntax.words import (ACTION_HEADS, DEFINITION_WORDS, DIRECTION_NAME, FEATURE_FORMS, FEATURE_WORDS,
                               OFFSET_WORD, RELATION_HEADS, ROBOT_FORM, ROBOT_MODELS, TOOL_FORM)

# the relations whose form names OFFSET (the model says which feature kinds take it)
_OFFSET_FORM = frozenset({RelationKind.AGAINST, RelationKind.COPLANAR})


class Abandon(Exception):
    """The statement cannot be parsed further; it has been reported."""


class StatementParser:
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

    def fail(self, message: Message, span: Span, **args: object) -> Abandon:
        """Report `message` at `span`; the caller raises what this returns."""
        self.diags.error(message, span, **args)
        return Abandon()

    def expected(self, message: Message = msg.EXPECTED, **args: object) -> Abandon:
        """Report `message` (one of the EXPECTED family) at the next token, which it names."""
        tok = self.peek()
        return self.fail(message, tok.span, found=tok.describe(), **args)

    def comma(self, between: str) -> None:
        """Expect ','; if the next token could start the next argument, report and go on."""
        tok = self.peek()
        if tok.kind is Tok.COMMA:
            self.advance()
        elif tok.kind in (Tok.NAME, Tok.NUMBER):
            self.diags.error(msg.MISSING_COMMA, tok.span, what=between)
        else:
            raise self.expected(msg.EXPECTED_COMMA, what=between)

    def more(self) -> bool:
        """True if a ',' follows (consumed), False at the end of the statement."""
        tok = self.peek()
        if tok.kind is Tok.END:
            return False
        if tok.kind is Tok.COMMA:
            self.advance()
            return True
        raise self.expected(msg.EXPECTED_COMMA_OR_END)

    def end(self, form: str) -> None:
        if self.peek().kind is not Tok.END:
            raise self.expected(msg.AFTER_THE_END, form=form)

    # --- pieces -----------------------------------------------------------
    def name(self, what: str) -> A.Name:
        tok = self.peek()
        if tok.kind is not Tok.NAME:
            raise self.expected(what=what)
        self.advance()
        if tok.value in RESERVED:
            self.diags.error(msg.RESERVED_WORD, tok.span, name=tok.value)
        return A.Name(tok.value, tok.span)

    def number(self, what: str) -> A.Number:
        tok = self.peek()
        if tok.kind is not Tok.NUMBER:
            raise self.expected(what=what)
        self.advance()
        return A.Number(tok.number, tok.span)

    def signed_number(self, what: str) -> A.Number:
        """A number, or `-` and a number (`- 3`: a sign apart from its digits)."""
        start = self.peek()
        if start.kind is not Tok.MINUS:
            return self.number(what)
        self.advance()
        n = self.number(what)
        return A.Number(-n.value, start.span.to(n.span))

    def amount(self, what: str) -> A.Amount:
        """What stands where an amount may: a plain number, or a use of an amount
        ``[k *] [-] NAME [(+|-) c]`` (k and c numbers; a `-` may stand before k too).

        The lexer keeps a sign with the digits after it, so the offset c comes either as a
        PLUS or MINUS and a number (`W - 3`) or as one signed number (`W -3`, `W+3`)."""
        start = self.peek()
        if start.kind is Tok.NUMBER:   # the common case, a plain number (the END token follows)
            following = self.toks[self.pos + 1].kind
            if following is Tok.END or following is Tok.COMMA:
                self.pos += 1
                return A.Number(start.number, start.span)
        sign = 1.0
        if start.kind is Tok.MINUS:
            self.advance()
            sign = -1.0
        tok = self.peek()
        if tok.kind is Tok.NUMBER:
            self.advance()
            after = self.peek()
            if after.kind is Tok.NAME:
                raise self.fail(msg.EXPECTED_STAR, after.span, number=tok.text, name=after.value)
            if after.kind is not Tok.STAR:
                return A.Number(sign * tok.number, start.span.to(tok.span))
            self.advance()
            sign *= tok.number
            if self.peek().kind is Tok.MINUS:
                self.advance()
                sign = -sign
            if self.peek().kind is not Tok.NAME:
                raise self.expected(msg.EXPECTED_AMOUNT_NAME, number=tok.text)
        elif tok.kind is not Tok.NAME:
            raise self.expected(msg.EXPECTED_AMOUNT, what=what)
        name = self.name("the amount")
        offset, end = 0.0, name.span
        nxt = self.peek()
        if nxt.kind is Tok.PLUS or nxt.kind is Tok.MINUS:
            self.advance()
            c = self.peek()
            if c.kind is not Tok.NUMBER:
                raise self.expected(msg.EXPECTED_AMOUNT_OFFSET, sign=nxt.text, name=name.text)
            self.advance()
            offset, end = (c.number if nxt.kind is Tok.PLUS else -c.number), c.span
        elif nxt.kind is Tok.NUMBER and nxt.text[0] in "+-":
            self.advance()
            offset, end = nxt.number, nxt.span
        return A.Use(name, sign, offset, start.span.to(end))

    def coordinate(self, axis: str, what: str) -> float:
        tok = self.peek()
        if tok.kind is not Tok.NUMBER:
            raise self.expected(msg.EXPECTED_COORDINATE, axis=axis, what=what)
        self.advance()
        return tok.number

    def vec(self, what: str) -> A.Vec:
        """A point or vector: a name defined by POINT/ or VECTOR/, or three numbers."""
        tok = self.peek()
        if tok.kind is Tok.NAME and tok.value not in RESERVED:
            self.advance()
            return A.Name(tok.value, tok.span)
        if tok.kind is not Tok.NUMBER:
            raise self.expected(msg.EXPECTED_VECTOR, what=what)
        x = self.advance()
        self.coordinate_comma(what)
        y = self.coordinate("y", what)
        self.coordinate_comma(what)
        z_tok = self.peek()
        z = self.coordinate("z", what)
        return A.Triple(x.number, y, z, x.span.to(z_tok.span))

    def coordinate_comma(self, what: str) -> None:
        if self.peek().kind is Tok.END:
            raise self.fail(msg.THREE_COORDINATES, self.peek().span, what=what)
        self.comma(f"the coordinates of {what}")

    def feature_ref(self, what: str) -> A.FeatureRef:
        tok = self.peek()
        if tok.kind is not Tok.NAME:
            raise self.expected(msg.EXPECTED_FEATURE_REF, what=what)
        feature = self.name(what)
        tok = self.peek()
        if tok.kind is Tok.NAME and tok.value == "OF":
            self.advance()
            if self.peek().kind is not Tok.NAME:
                raise self.expected(msg.EXPECTED_BODY_AFTER_OF, feature=feature.text)
            body = self.name("the body")
        elif tok.kind is Tok.NAME and tok.value not in RESERVED:
            self.diags.error(msg.MISSING_OF, tok.span, feature=feature.text)
            self.advance()
            body = A.Name(tok.value, tok.span)
        else:
            raise self.expected(msg.EXPECTED_OF, feature=feature.text)
        return A.FeatureRef(feature, body, feature.span.to(body.span))

    def slash(self, head: Token) -> None:
        if self.peek().kind is Tok.SLASH:
            self.advance()
        else:
            raise self.expected(msg.EXPECTED_SLASH, head=head.value)

    # --- statements ---------------------------------------------------------
    def string(self, what: str) -> A.Str:
        tok = self.peek()
        if tok.kind is not Tok.STRING:
            raise self.expected(msg.EXPECTED_STRING, what=what)
        self.advance()
        return A.Str(tok.value, tok.span)

    def definition(self) -> A.GeometryDef | A.FeatureDecl | A.RobotDecl | A.AmountDef | A.CopyDef | A.Name:
        """`NAME = KIND/ ...`. Returns a bare Name for `NAME = BODY/`."""
        name = self.name("a name")
        self.advance()  # '='
        word = self.peek()
        if word.kind is not Tok.NAME:
            raise self.expected(msg.EXPECTED_DEFINITION_KIND)
        kind = word.value
        if kind not in DEFINITION_WORDS:
            raise self.fail(msg.UNKNOWN_STATEMENT, word.span, word=kind, hint=did_you_mean(kind, DEFINITION_WORDS))
        self.advance()
        if kind == "BODY":
            if self.peek().kind is Tok.SLASH:
                self.advance()
            self.end("NAME = BODY/ (its features follow on the next lines, then TERBOD)")
            return name
        self.slash(word)
        if kind == "ROBOT":
            return self.robot(name)
        if kind == "AMOUNT":
            known = None if self.peek().kind is Tok.END else self.signed_number("the amount's value")
            self.end("NAME = AMOUNT/ [value]")
            return A.AmountDef(name, known, self.span, self.text)
        if kind == "COPY":
            source = self.name("the body to copy")
            self.end("NAME = COPY/ BODY")
            return A.CopyDef(name, source, self.span, self.text)
        if kind in ("POINT", "VECTOR"):
            gkind = A.GeometryKind(kind)
            value = self.vec(f"the {kind.lower()}")
            self.end(f"NAME = {kind}/ x, y, z")
            return A.GeometryDef(name, gkind, value, self.span, self.text)
        return self.feature(name, FEATURE_WORDS[kind])

    def robot(self, name: A.Name) -> A.RobotDecl:
        """After `NAME = ROBOT/`: the model, then TIP and START in either order, each once."""
        tok = self.peek()
        model: A.Name | None = None
        urdf: A.Str | None = None
        if tok.kind is Tok.STRING:
            urdf = self.string("the URDF file")
        elif tok.kind is Tok.NAME and tok.value not in ("TIP", "START"):
            model = self.name("the robot model")
        else:
            raise self.expected(msg.EXPECTED_ROBOT_MODEL, models=", ".join(ROBOT_MODELS))
        tip: A.Str | None = None
        start: tuple[A.Number, ...] | None = None
        start_span: Span | None = None
        while self.more():
            word = self.peek()
            if word.kind is not Tok.NAME or word.value not in ("TIP", "START"):
                raise self.expected(msg.EXPECTED_ROBOT_OPTION, form=ROBOT_FORM)
            if (tip if word.value == "TIP" else start) is not None:
                raise self.fail(msg.ROBOT_OPTION_TWICE, word.span, option=word.value, form=ROBOT_FORM)
            self.advance()
            self.comma(f"{word.value} and its value")
            if word.value == "TIP":
                tip = self.string("the flange link after TIP")
                continue
            values = [self.number("the joint values after START")]
            while self.peek().kind is Tok.COMMA and self.peek(1).kind is Tok.NUMBER:
                self.advance()
                values.append(self.number("a joint value"))
            start, start_span = tuple(values), word.span.to(values[-1].span)
        return A.RobotDecl(name, model, urdf, tip, start, start_span, self.span, self.text)

    def tool(self, head: Token) -> A.ToolStmt:
        self.slash(head)
        robot = self.name("the robot")
        self.comma("the robot and the feature")
        feature = self.feature_ref("the feature on its flange")
        self.end(TOOL_FORM)
        return A.ToolStmt(robot, feature, self.span, self.text)

    def feature(self, name: A.Name, kind: FeatureKind) -> A.FeatureDecl:
        form = FEATURE_FORMS[kind]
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
                raise self.fail(msg.VERTEX_TAKES_A_POINT, self.peek().span, form=form)
            self.end(form)
            return A.FeatureDecl(name, kind, point, None, None, refdir, self.span, self.text)
        dname = DIRECTION_NAME[kind]
        if self.peek().kind is Tok.END:
            raise self.fail(msg.NEEDS_DIRECTION, self.peek().span, kind=kind.value, direction=dname, form=form)
        self.comma(f"the point and the {dname}")
        direction = self.vec(f"the {dname}")
        if kind in (FeatureKind.SHAFT, FeatureKind.HOLE):
            if self.peek().kind is Tok.END or self.at_word("REFDIR") or (
                self.peek().kind is Tok.COMMA and self.peek(1).kind is Tok.NAME
            ):
                raise self.fail(msg.NEEDS_RADIUS, self.peek().span, kind=kind.value, form=form)
            self.comma("the axis and the radius")
            radius = self.number("the radius")
        if self.peek().kind is Tok.END:
            return A.FeatureDecl(name, kind, point, direction, radius, None, self.span, self.text)
        what = "the radius" if radius is not None else f"the {dname}"
        if self.peek().kind is Tok.COMMA and self.peek(1).kind is Tok.NUMBER and radius is None:
            raise self.fail(msg.NO_RADIUS, self.peek(1).span, kind=kind.value, form=form)
        self.comma(f"{what} and REFDIR")
        if not self.at_word("REFDIR"):
            raise self.expected(msg.EXPECTED_REFDIR, form=form)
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
                raise self.fail(msg.FIX_FORMS, self.span)
        form = f"{head.value} / F1 OF B1, F2 OF B2" + (", OFFSET, d" if kind in _OFFSET_FORM else "")
        a = self.feature_ref("the first feature")
        self.comma("the two features")
        b = self.feature_ref("the second feature")
        offset = None
        after = self.peek(1)
        if self.peek().kind is Tok.COMMA and (kind in _OFFSET_FORM or (after.kind is Tok.NAME
                                                                       and after.value == OFFSET_WORD)):
            self.advance()
            if not self.at_word(OFFSET_WORD):
                raise self.expected(msg.EXPECTED_OFFSET, form=form)
            self.advance()
            self.comma("OFFSET and the distance")
            offset = self.amount("the offset")
        self.end(form)
        return A.RelationStmt(kind, a, b, None, self.span, self.text, offset)

    def action(self, head: Token) -> A.ActionStmt:
        kind = ACTION_HEADS[head.value]
        self.slash(head)
        if kind in (ActionKind.GRASP, ActionKind.RELEASE):
            holder = self.name("the holder")
            self.comma("the holder and the part")
            part = self.name("the part it holds")
            more: list[A.Name] = []
            while self.peek().kind is not Tok.END:
                self.comma("the parts")
                more.append(self.name("the part it holds"))
            return A.ActionStmt(kind, holder, None, None, part, self.span, self.text, tuple(more) if more else ())
        body = self.name("the body to move")
        if kind is ActionKind.MOVE:
            if self.peek().kind is Tok.END:
                return A.ActionStmt(kind, body, None, None, None, self.span, self.text)
            form = "MOVE / B or MOVE / B, PARLEL, F OF B [, distance]"
            self.comma("the body and PARLEL")
            if not self.at_word("PARLEL"):
                raise self.expected(msg.EXPECTED_PARLEL, form=form)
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
            amount = self.amount(amount_name)
        self.end(form)
        return A.ActionStmt(kind, body, feature, amount, None, self.span, self.text)

    def toler(self, head: Token) -> A.TolerStmt:
        self.slash(head)
        length = self.number("the length tolerance (mm)")
        angle = None
        if self.peek().kind is not Tok.END:
            self.comma("the length and the angle")
            angle = self.number("the angle tolerance (degrees)")
        self.end("TOLER/ length [, angle]")
        return A.TolerStmt(length, angle, self.span, self.text)

    def situ(self, head: Token) -> A.SituStmt:
        self.slash(head)
        name = self.name("the situation's name")
        self.end("SITU / NAME")
        return A.SituStmt(name, self.span, self.text)
