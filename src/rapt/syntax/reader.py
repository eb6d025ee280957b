"""The top-level reader: logical statements to top-level nodes, BODY blocks assembled.

Each line is first offered to the fast path (rapt.syntax.fast_path); what it does not
take is lexed and parsed by the statement parser (rapt.syntax.statement). A statement
that cannot be parsed has been reported; in its place comes an `A.Broken` node saying
what it would have made, for the checker (or nothing, when nothing can depend on it),
and the next one is read. A text that is not text at all (`text_problem`) is one
`not-text` error and no statements.
"""
from __future__ import annotations

from typing import Iterator

from rapt.diagnostics import Diagnostics, Span
from rapt.diagnostics import codes as msg
from rapt.diagnostics.source import text_problem
from rapt.diagnostics.suggest import did_you_mean
from rapt.vocabulary import RelationKind
from rapt.syntax import ast as A
from rapt.syntax.fast_path import BodyHeader, FastLines, FastStatement, FeatureLine, Terbod
from rapt.syntax.lexer import Statement, Tok, Token, statements
from rapt.syntax.statement import Abandon, StatementParser
from rapt.syntax.words import ACTION_HEADS, ALL_HEADS, DEFINITION_WORDS, FEATURE_WORDS, RELATION_HEADS

# Off for tests that compare the two paths.
FAST_PATH = True


class _OpenBody:
    """A BODY block being read. One whose header broke before its name could be read is
    `anonymous`: it takes its lines, so they are not reported as outside a block, then
    closes quietly into nothing (nothing can refer to it)."""

    def __init__(self, name: A.Name | None, header: Span, text: str) -> None:
        self.anonymous = name is None
        self.name = name or A.Name("", header)
        self.header = header
        self.text = text
        self.items: list[A.FeatureDecl | A.LineShape] = []   # the features, in order
        self.lines: list[int] = []                            # the line of each
        # Set once a statement that belongs outside was found in the block and
        # reported: the block then closes quietly, so one mistake gives one error.
        self.interrupted = self.anonymous

    def close(self, end: Span | None) -> A.BodyDecl | None:
        if self.anonymous:
            return None
        features = A.Features(self.items, self.lines)
        last = end or (features[-1].span if self.items else self.header)
        return A.BodyDecl(self.name, features, self.header, end, self.header.to(last), self.text)

    def add(self, feature: A.FeatureDecl) -> None:
        self.items.append(feature)
        self.lines.append(feature.span.line)


def _head(node: A.RelationStmt | A.RelationLine) -> tuple[str, Span]:
    """The head word of a relation and its span (a single-line statement's first token)."""
    word = "FIX" if node.kind is RelationKind.FIX_BODY else node.kind.value
    span = node.span
    return word, Span.at(span.line, span.column, len(word))


def _open_body(name: A.Name | None, header: Span, text: str, body: _OpenBody | None,
               diags: Diagnostics) -> tuple[A.BodyDecl | None, _OpenBody]:
    """`NAME = BODY/`: close the open block, if any (reported unless already, or unless the
    new header has no name: it was reported itself), open one (anonymous without a name)."""
    closed = None
    if body is not None:
        if not body.interrupted and name is not None:
            diags.error(msg.NESTED_BODY, name.span, body=name.text, outer=body.name.text)
        closed = body.close(None)
    return closed, _OpenBody(name, header, text)


class _Block:
    """A block to open for a statement that did not parse: `name` (None: anonymous)."""

    __slots__ = ("name",)

    def __init__(self, name: A.Name | None) -> None:
        self.name = name


def _broken(stmt: Statement, body: _OpenBody | None) -> tuple[A.Broken | None, _Block | None]:
    """What a statement that did not parse would have made (see A.Broke), from its tokens:
    the `Broken` node to hand on (None when nothing can depend on it: a relation, SITU, a
    feature outside a block), and the block to open, if any.

    A BODY header opens its block all the same (anonymous if its name cannot be read).
    Outside a block, a definition of an unknown kind (`X = BODDY/`, `P = PIONT/ 1, 2, 3`)
    opens an anonymous block too, closed quietly: if it was a body, its lines and its
    TERBOD are not reported again; if not, the block closes at the next header or TERBOD."""
    toks = stmt.tokens[:-1]   # without END
    inside = body.name.text if body is not None and not body.anonymous else None
    span = stmt.span
    definition = _definition(toks)
    if definition is not None:
        name_tok, word = definition
        name = None if name_tok is None else A.Name(name_tok.value, name_tok.span)
        defined = None if name is None else name.text
        if word == "BODY":
            return None, _Block(name)
        # a top-level name (a robot is a body with no block; a COPY's name is a body's)
        if word in ("POINT", "VECTOR", "ROBOT", "AMOUNT", "COPY"):
            return (None if defined is None else A.Broken(A.Broke.NAME, defined, None, span)), None
        if word in FEATURE_WORDS:
            return (None if body is None else A.Broken(A.Broke.FEATURE, defined, inside, span)), None
        if body is not None:
            return A.Broken(A.Broke.DEFINITION if defined else A.Broke.FEATURE, defined, inside, span), None
        return (None if defined is None else A.Broken(A.Broke.DEFINITION, defined, None, span)), _Block(None)
    head = toks[0].value if toks and toks[0].kind is Tok.NAME else None
    if head in ACTION_HEADS:
        return A.Broken(A.Broke.GRASP if head in ("GRASP", "RELEASE") else A.Broke.ACTION, None, None, span), None
    if head == "TOLER":
        return A.Broken(A.Broke.TOLER, None, None, span), None
    if head in ALL_HEADS:
        return None, None
    return A.Broken(A.Broke.UNKNOWN, None, inside, span), None


def _definition(toks: tuple[Token, ...]) -> tuple[Token | None, str | None] | None:
    """If the tokens look like a definition, its name token (None if there is none, or
    more than one token before '=') and its kind word (None if unreadable); else None.
    Takes `NAME = KIND ...`, `NAME KIND/ ...` (no '='), `12 = KIND`, `= KIND`, `KIND/ ...`."""
    n = len(toks)
    for i in range(min(n, 3)):
        if toks[i].kind is Tok.EQUALS:
            if any(t.kind not in (Tok.NAME, Tok.NUMBER) for t in toks[:i]):
                return None
            name = toks[0] if i == 1 and toks[0].kind is Tok.NAME else None
            word = toks[i + 1].value if i + 1 < n and toks[i + 1].kind is Tok.NAME else None
            return name, word
    if n >= 2 and toks[0].kind is Tok.NAME and toks[0].value not in ALL_HEADS \
            and toks[1].kind is Tok.NAME and toks[1].value in DEFINITION_WORDS:
        return toks[0], toks[1].value
    if n >= 1 and toks[0].kind is Tok.NAME and toks[0].value in DEFINITION_WORDS \
            and (n == 1 or toks[1].kind is Tok.SLASH):
        return None, toks[0].value
    return None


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
        problem = text_problem(self.source)
        if problem is not None:
            diags.error(msg.NOT_TEXT, Span(1, 1, 1, 2), reason=problem)
            return
        fast = FastLines() if FAST_PATH else None
        lexed: Iterator[Statement | FastStatement] = statements(self.source, diags, fast)
        last_feature: tuple[FeatureLine, int] | None = None   # when the last statement was one
        for stmt in lexed:
            kind = type(stmt)
            if kind is tuple:  # a feature line: (its shape, its line number)
                assert isinstance(stmt, tuple)
                shape, number = last_feature = stmt
                if body is None:
                    node = shape.parsed(number)
                    diags.error(msg.FEATURE_OUTSIDE_BODY, node.name.span, feature=node.name.text)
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
                    diags.error(msg.STATEMENT_IN_BODY, head_span, statement=word)
                    body.interrupted = True
                yield stmt
                continue
            if kind is BodyHeader:
                assert isinstance(stmt, BodyHeader)
                closed, body = _open_body(stmt.name, stmt.span, stmt.text, body, diags)
                if closed is not None:
                    yield closed
                continue
            if kind is Terbod:
                assert isinstance(stmt, Terbod)
                if body is None:
                    diags.error(msg.STRAY_TERBOD, stmt.span)
                else:
                    closed = body.close(stmt.span)
                    if closed is not None:
                        yield closed
                    body = None
                continue
            assert isinstance(stmt, Statement)
            p = StatementParser(stmt, diags)
            first, second = p.peek(0), p.peek(1)
            try:
                if stmt.bad:  # reported by the lexer: not parsed, only looked at below
                    raise Abandon()
                if first.kind is Tok.NAME and second.kind is Tok.EQUALS:
                    defined = p.definition()
                    if isinstance(defined, A.Name):
                        closed, body = _open_body(defined, stmt.span, stmt.text, body, diags)
                        if closed is not None:
                            yield closed
                    elif isinstance(defined, A.RobotDecl) and body is not None:
                        if not body.interrupted:
                            diags.error(msg.STATEMENT_IN_BODY, first.span, statement="ROBOT/")
                            body.interrupted = True
                        yield defined
                    elif isinstance(defined, A.FeatureDecl):
                        if body is None:
                            diags.error(msg.FEATURE_OUTSIDE_BODY, defined.name.span, feature=defined.name.text)
                        else:
                            body.add(defined)
                    else:
                        if type(defined) is A.CopyDef and body is not None and not body.interrupted:
                            diags.error(msg.STATEMENT_IN_BODY, stmt.span, statement="COPY/")
                            body.interrupted = True
                        yield defined
                    continue
                if first.kind is not Tok.NAME:
                    raise p.fail(msg.STATEMENT_STARTS_WITH_A_WORD, first.span, found=first.describe())
                head = first.value
                if head == "FINI":
                    self.fini = stmt.span
                    break
                if head == "TERBOD":
                    p.advance()
                    if body is None:
                        diags.error(msg.STRAY_TERBOD, first.span)
                        p.end("TERBOD")
                        continue
                    closing, body = body, None
                    closed = closing.close(stmt.span)
                    if closed is not None:
                        yield closed
                    p.end("TERBOD")   # reported if not; the block is closed either way
                    continue
                if head in DEFINITION_WORDS and second.kind in (Tok.SLASH, Tok.END):
                    raise p.fail(msg.DEFINITION_NEEDS_A_NAME, first.span, kind=head)
                if head not in DEFINITION_WORDS + ALL_HEADS and second.kind is Tok.NAME \
                        and second.value in DEFINITION_WORDS:
                    raise p.fail(msg.EXPECTED_EQUALS, second.span, name=first.value, kind=second.value)
                if head not in ALL_HEADS:
                    raise p.fail(msg.UNKNOWN_STATEMENT, first.span, word=head,
                                 hint=did_you_mean(head, ALL_HEADS + DEFINITION_WORDS))
                if body is not None and not body.interrupted:
                    diags.error(msg.STATEMENT_IN_BODY, first.span, statement=head)
                    body.interrupted = True
                p.advance()
                if head in RELATION_HEADS:
                    yield p.relation(first)
                elif head in ACTION_HEADS:
                    yield p.action(first)
                elif head == "TOOL":
                    yield p.tool(first)
                elif head == "TOLER":
                    yield p.toler(first)
                else:
                    yield p.situ(first)
            except Abandon:
                broken, block = _broken(stmt, body)
                if broken is not None:
                    yield broken
                if block is not None:   # the block is there all the same
                    closed, body = _open_body(block.name, stmt.span, stmt.text, body, diags)
                    if closed is not None:
                        yield closed

        if body is not None:
            if not body.interrupted:
                diags.error(msg.UNCLOSED_BODY, body.name.span, body=body.name.text)
            closed = body.close(None)
            if closed is not None:
                yield closed
        if last_feature is not None:
            last = last_feature[0].parsed(last_feature[1]).span
        self.span = Span(1, 1, last.end_line, last.end_column)
