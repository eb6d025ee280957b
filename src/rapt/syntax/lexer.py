"""Lexer: source text to logical statements of tokens.

One statement per line; a line ending in `$` continues on the next; `$$` starts a
comment. A string is `'...'` on one line, kept exactly; `$` and `$$` inside it are
part of it. Tokens keep the line and column of the original text, so spans stay
right across continuations. Statements are produced lazily, so nothing after
FINI is ever looked at (the parser simply stops asking).
"""
from __future__ import annotations

import math
import re
from enum import Enum
from typing import Callable, Iterator, NamedTuple, TypeVar

from rapt.diagnostics import Diagnostics, Span
from rapt.diagnostics import codes as msg
from rapt.diagnostics.source import lines, without_bom
from rapt.records import record

T = TypeVar("T")
RESERVED = frozenset({"OF", "PARLEL", "REFDIR", "TERBOD", "FINI"})
# Words float() reads as numbers that are not finite: they are not names, but numbers
# the lexer reports (bad-number), signed or not, in any case.
NOT_FINITE = frozenset({"NAN", "INF", "INFINITY"})
# What the fast path must leave to the general path where a name stands.
NOT_NAMES = RESERVED | NOT_FINITE


class Tok(Enum):
    NAME = "name"
    NUMBER = "number"
    COMMA = "','"
    SLASH = "'/'"
    EQUALS = "'='"
    STRING = "a string"
    STAR = "'*'"       # k*W in an amount use
    PLUS = "'+'"       # a sign with no digit after it: W + 3 (a signed number is one NUMBER)
    MINUS = "'-'"
    END = "the end of the statement"


class Token(NamedTuple):
    """A token (a NamedTuple: the lexer makes many, and these are cheap)."""

    kind: Tok
    text: str          # as written
    value: str         # upper-case text (NAME), the text between the quotes (STRING), the text otherwise
    number: float      # NUMBER only (0.0 otherwise)
    line: int
    column: int        # 1-based: the 0-based match position + 1 (as every Span's column)
    end_column: int    # 1-based, exclusive

    @property
    def span(self) -> Span:
        return Span(self.line, self.column, self.line, self.end_column)

    def describe(self) -> str:
        if self.kind is Tok.END:
            return "the end of the statement"
        if self.kind in _PUNCTUATION:
            return str(self.kind.value)
        if self.kind is Tok.STRING:
            return self.text
        return self.value


_PUNCTUATION = frozenset({Tok.COMMA, Tok.SLASH, Tok.EQUALS, Tok.STAR, Tok.PLUS, Tok.MINUS})


@record(frozen=True)
class Statement:
    """A logical statement: its tokens (ending with an END token) and its text."""

    tokens: tuple[Token, ...]
    text: str
    span: Span
    bad: bool          # a lexical error was reported; the parser skips it


_TOKEN = re.compile(
    r"(?P<ws>[ \t\f\v\ufeff]+)"
    r"|(?P<number>[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)"
    r"|(?P<notfinite>[+-]?(?:[nN][aA][nN]|[iI][nN][fF](?:[iI][nN][iI][tT][yY])?)(?![A-Za-z0-9_]))"
    r"|(?P<name>[A-Za-z][A-Za-z0-9_]*)"
    r"|(?P<punct>[,/=*+-])"
    r"|(?P<string>'[^']*'?)"
)
# A sign followed by a digit (or '.' and a digit) is part of the number, as ever: `-3.5`
# and `W -3` each hold one NUMBER, so coordinates keep their signs. Only a sign that is
# not followed by one is a PLUS or MINUS of its own (`W - 3`, `-W`): the amount-use parser
# reads both forms (rapt.syntax.statement).
_PUNCT = {",": Tok.COMMA, "/": Tok.SLASH, "=": Tok.EQUALS, "*": Tok.STAR, "+": Tok.PLUS, "-": Tok.MINUS}
_RUN_SHOWN = 20   # characters of a bad run a message quotes


def _tokenize_line(content: str, line: int, diags: Diagnostics) -> tuple[list[Token], bool]:
    tokens: list[Token] = []
    bad = False
    pos = 0
    while pos < len(content):
        m = _TOKEN.match(content, pos)
        if m is None:  # a run of characters no token starts with is one error
            end = pos + 1
            while end < len(content) and _TOKEN.match(content, end) is None:
                end += 1
            if end == pos + 1:
                diags.error(msg.BAD_CHARACTER, Span.at(line, pos + 1), char=content[pos])
            else:
                run = content[pos:end]
                diags.error(msg.BAD_CHARACTERS, Span(line, pos + 1, line, end + 1),
                            chars=run if len(run) <= _RUN_SHOWN else run[:_RUN_SHOWN] + "...")
            bad = True
            pos = end
            continue
        text = m.group()
        kind = m.lastgroup
        end = m.end()
        if kind == "name":
            tokens.append(Token(Tok.NAME, text, text.upper(), 0.0, line, pos + 1, end + 1))
        elif kind == "punct":
            tokens.append(Token(_PUNCT[text], text, text, 0.0, line, pos + 1, end + 1))
        elif kind == "string":
            closed = len(text) > 1 and text.endswith("'")
            if not closed:  # no closing quote on this line
                diags.error(msg.UNCLOSED_STRING, Span(line, pos + 1, line, end + 1))
                bad = True
            tokens.append(Token(Tok.STRING, text, text[1:-1] if closed else text[1:], 0.0, line, pos + 1,
                                end + 1))
        elif kind == "number" or kind == "notfinite":
            value = float(text)
            if not math.isfinite(value):
                diags.error(msg.BAD_NUMBER, Span(line, pos + 1, line, end + 1), value=text)
                bad = True
            tokens.append(Token(Tok.NUMBER, text, text, value, line, pos + 1, end + 1))
        pos = end
    return tokens, bad


def comment_start(raw: str) -> int:
    """Where the line's comment starts (its `$$`), or -1: a `$$` inside a string is not one.

    >>> comment_start("TIP, 'a$$b' $$ note"), comment_start("F = FACE/ 0,0,0, 0,0,1")
    (12, -1)
    """
    cut = raw.find("$$")
    if cut < 0 or "'" not in raw[:cut]:
        return cut
    pos = 0
    while True:
        quote = raw.find("'", pos)
        cut = raw.find("$$", pos)
        if cut < 0 or quote < 0 or cut < quote:
            return cut
        close = raw.find("'", quote + 1)
        if close < 0:
            return -1           # an unclosed string runs to the end of the line
        pos = close + 1


def statements(source: str, diags: Diagnostics,
               fast: Callable[[str, int], T | None] | None = None) -> Iterator[Statement | T]:
    """Yield the logical statements of `source`, lexical errors reported into `diags`.

    With `fast`, each line that is a whole statement on its own (no continuation before
    or after it) is first offered to ``fast(content, line)`` (content: the line without
    its comment); what that returns, unless None, is yielded instead of the Statement.
    """
    tokens: list[Token] = []
    pieces: list[str] = []
    bad = False
    last_line, last_col = 1, 1
    number, continued, stripped = 0, False, ""
    for number, raw in enumerate(lines(without_bom(source)), start=1):
        if fast is not None and "$" not in raw and not tokens and not pieces and not bad:
            done = fast(raw, number)  # no comment, no continuation: the common line
            if done is not None:
                continued = False
                yield done
                continue
        cut = comment_start(raw)
        content = raw if cut < 0 else raw[:cut]
        stripped = content.rstrip()
        continued = stripped.endswith("$")
        if fast is not None and not continued and not tokens and not pieces and not bad and "$" in raw:
            done = fast(content, number)
            if done is not None:
                yield done
                continue
        if continued:
            content = stripped[:-1]
        line_tokens, line_bad = _tokenize_line(content, number, diags)
        tokens.extend(line_tokens)
        bad = bad or line_bad
        if content.strip():
            pieces.append(content.strip())
        last_line, last_col = number, len(content.rstrip()) + 1
        if continued:
            continue
        if tokens or bad:
            yield _finish(tokens, pieces, bad, last_line, last_col)
        tokens, pieces, bad = [], [], False
    if continued:  # the last line ends in '$'
        diags.error(msg.DANGLING_CONTINUATION, Span.at(number, len(stripped)))
        if tokens or bad:
            yield _finish(tokens, pieces, bad, last_line, last_col)


def _finish(tokens: list[Token], pieces: list[str], bad: bool, line: int, col: int) -> Statement:
    end = Token(Tok.END, "", "", 0.0, line, col, col + 1)
    if tokens:
        first, last = tokens[0], tokens[-1]
        span = Span(first.line, first.column, last.line, last.end_column)
    else:
        span = end.span
    return Statement(tuple(tokens) + (end,), " ".join(pieces), span, bad)
