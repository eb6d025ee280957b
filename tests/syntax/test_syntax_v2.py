"""The version 2 statements as the parser reads them: TOLER/, AMOUNT/, COPY/, uses of
amounts (`k*W + c`) where a distance, an angle or an OFFSET stands, several parts in GRASP
and RELEASE; how `*`, `+` and `-` lex without changing a signed coordinate; the mistakes
and their messages; the fast path leaving every such line to the general path; printing."""
from __future__ import annotations

import pytest

from rapt.diagnostics import Diagnostics, Span
from rapt.syntax import ast as A
from rapt.syntax import parse, print_program, strip_positions
from rapt.syntax.fast_path import fast_line
from rapt.syntax.lexer import Tok, statements
from rapt.vocabulary import ActionKind, RelationKind

from tests.syntax.test_syntax_fast_path import assert_same


def parse_ok(source: str) -> A.Program:
    diags = Diagnostics(source=source)
    program = parse(source, diags)
    assert [d.message for d in diags] == []
    return program


def errors(source: str) -> list[tuple[int, str, str]]:
    diags = Diagnostics(source=source)
    parse(source, diags)
    return [(d.span.column if d.span else 0, d.code.value, d.message) for d in diags]


def kinds(line: str) -> list[tuple[Tok, str]]:
    (stmt,) = statements(line, Diagnostics())
    assert not isinstance(stmt, tuple)
    return [(t.kind, t.text) for t in stmt.tokens[:-1]]  # type: ignore[union-attr]


N, S, W, P, M = Tok.NUMBER, Tok.STAR, Tok.NAME, Tok.PLUS, Tok.MINUS


def test_star_plus_and_minus_lex_apart_from_a_numbers_sign() -> None:
    assert kinds("2*W - 3") == [(N, "2"), (S, "*"), (W, "W"), (M, "-"), (N, "3")]
    assert kinds("2 * W + 3") == [(N, "2"), (S, "*"), (W, "W"), (P, "+"), (N, "3")]
    assert kinds("-W") == [(M, "-"), (W, "W")]
    assert kinds("-0.5*W + 1") == [(N, "-0.5"), (S, "*"), (W, "W"), (P, "+"), (N, "1")]
    # a sign with digits after it is the number's, as in version 1: coordinates keep it
    assert kinds("0, -3.5, +2") == [(N, "0"), (Tok.COMMA, ","), (N, "-3.5"), (Tok.COMMA, ","), (N, "+2")]
    assert kinds("W -3") == [(W, "W"), (N, "-3")]
    assert kinds("W-3") == [(W, "W"), (N, "-3")]


def _use(source_use: str) -> A.Amount:
    p = parse_ok(f"MOVE / B, PARLEL, F OF B, {source_use}\n")
    (move,) = p.statements
    assert isinstance(move, A.ActionStmt) and move.amount is not None
    return move.amount


@pytest.mark.parametrize("text,scale,offset", [
    ("W", 1.0, 0.0), ("-W", -1.0, 0.0), ("- W", -1.0, 0.0), ("2*W", 2.0, 0.0), ("2 * W", 2.0, 0.0),
    ("2*W + 3", 2.0, 3.0), ("2*W - 3", 2.0, -3.0), ("2*W -3", 2.0, -3.0), ("2*W-3", 2.0, -3.0),
    ("2*W+3", 2.0, 3.0), ("-0.5*W + 1", -0.5, 1.0), ("2*-W", -2.0, 0.0), ("-2*-W - 1e-3", 2.0, -1e-3),
    ("W + 0", 1.0, 0.0), ("1e2*W", 100.0, 0.0)])
def test_a_use_of_an_amount(text: str, scale: float, offset: float) -> None:
    use = _use(text)
    assert isinstance(use, A.Use)
    assert (use.amount.text, use.scale, use.offset) == ("W", scale, offset)
    col = len("MOVE / B, PARLEL, F OF B, ") + 1
    assert use.span == Span(1, col, 1, col + len(text))


def test_a_plain_number_stays_a_number() -> None:
    assert _use("-20.5") == A.Number(-20.5, Span(1, 27, 1, 32))
    assert _use("- 20.5") == A.Number(-20.5, Span(1, 27, 1, 33))    # a sign apart from its digits
    assert _use("1e2") == A.Number(100.0, Span(1, 27, 1, 30))


def test_the_new_statements() -> None:
    p = parse_ok("TOLER/ 0.001, 0.01\nW = AMOUNT/\nG = amount/ -12.5\nH = AMOUNT/ - 2\n"
                 "B = BODY/\n F = FACE/ 0,0,0, 0,0,1\nTERBOD\nC = COPY/ b\n"
                 "AGAINST / F OF B, F OF C, OFFSET, 2*W - 3\ncoplanar / f of c, f of b, offset, 4\n"
                 "FITS / F OF B, F OF C, OFFSET, G\n"
                 "TWIST / B, F OF B, -G\nGRASP / B, C, D, E\nRELEASE / B, C\n")
    toler, w, g, h, _, copy, against, coplanar, fits, twist, grasp, release = p.statements
    assert isinstance(toler, A.TolerStmt) and toler.length == A.Number(0.001, Span(1, 8, 1, 13))
    assert toler.angle == A.Number(0.01, Span(1, 15, 1, 19))
    assert isinstance(w, A.AmountDef) and w.name.text == "W" and w.value is None
    assert isinstance(g, A.AmountDef) and g.value is not None and g.value.value == -12.5
    assert isinstance(h, A.AmountDef) and h.value is not None and h.value.value == -2.0
    assert isinstance(copy, A.CopyDef) and (copy.name.text, copy.source.text) == ("C", "B")
    assert isinstance(against, A.RelationStmt) and against.offset == A.Use(A.Name("W", Span(9, 37, 9, 38)), 2.0,
                                                                           -3.0, Span(9, 35, 9, 42))
    assert isinstance(coplanar, A.RelationStmt) and coplanar.kind is RelationKind.COPLANAR
    assert coplanar.offset == A.Number(4.0, Span(10, 36, 10, 37))
    assert isinstance(fits, A.RelationStmt) and isinstance(fits.offset, A.Use)   # the model says FITS takes none
    assert isinstance(twist, A.ActionStmt) and twist.amount == A.Use(A.Name("G", Span(12, 21, 12, 22)), -1.0, 0.0,
                                                                     Span(12, 20, 12, 22))
    assert isinstance(grasp, A.ActionStmt) and grasp.kind is ActionKind.GRASP
    assert [n.text for n in grasp.parts] == ["C", "D", "E"] and grasp.other == grasp.parts[0]
    assert isinstance(release, A.ActionStmt) and [n.text for n in release.parts] == ["C"]
    assert release.more_parts == ()


def test_offset_is_a_keyword_only_after_the_two_features() -> None:
    p = parse_ok("OFFSET = BODY/\n OFFSET = FACE/ 0,0,0, 0,0,1\nTERBOD\n"
                 "AGAINST / OFFSET OF OFFSET, F OF B, OFFSET, OFFSET\n")
    rel = p.statements[1]
    assert isinstance(rel, A.RelationStmt) and rel.a is not None and rel.a.body.text == "OFFSET"
    assert isinstance(rel.offset, A.Use) and rel.offset.amount.text == "OFFSET"


def test_the_mistakes_say_what_was_expected() -> None:
    move = "MOVE / B, PARLEL, F OF B, "
    assert errors(move + "2W\n") == [
        (28, "syntax-error", "expected '*' between 2 and W: a multiple of an amount is written 2*W")]
    assert errors(move + "2*\n") == [
        (29, "syntax-error", "expected the amount's name after 2 *, as in 2*W, found the end of the statement")]
    assert errors(move + "2*3\n") == [(29, "syntax-error", "expected the amount's name after 2 *, as in 2*W, found 3")]
    assert errors(move + "W +\n") == [
        (30, "syntax-error", "expected a number after W +, as in W + 3, found the end of the statement")]
    assert errors(move + "W * 2\n") == [
        (29, "syntax-error", "unexpected '*' after the end of the statement; the form is MOVE / B or "
                             "MOVE / B, PARLEL, F OF B [, distance]")]
    assert errors(move + ",\n") == [
        (27, "syntax-error", "expected the distance (a number, or an amount use such as W, -W, 2*W + 3), found ','")]
    assert errors("AGAINST / F OF B, G OF C, 5\n") == [
        (27, "syntax-error", "expected OFFSET after the two features (AGAINST / F1 OF B1, F2 OF B2, OFFSET, d), "
                             "found 5")]
    assert errors("AGAINST / F OF B, G OF C, OFFSET 5\n") == [
        (34, "missing-comma", "expected ',' between OFFSET and the distance")]
    assert errors("FITS / F OF B, G OF C, 5\n")[0][:2] == (22, "syntax-error")   # no OFFSET form: after the end
    assert errors("TOLER/\n") == [(7, "syntax-error", "expected the length tolerance (mm), found the end of the "
                                                      "statement")]
    assert errors("TOLER/ 1, 2, 3\n")[0][:2] == (12, "syntax-error")
    assert errors("W = AMOUNT/ V\n") == [(13, "syntax-error", "expected the amount's value, found V")]
    assert errors("W = AMOUNT/ 2*V\n")[0][:2] == (14, "syntax-error")   # a known amount is a number
    assert errors("C = COPY/\n") == [(10, "syntax-error", "expected the body to copy, found the end of the statement")]
    assert errors("C = COPY/ A, B\n")[0][:2] == (12, "syntax-error")
    assert errors("GRASP / H, A B\n") == [(14, "missing-comma", "expected ',' between the parts")]
    assert errors("GRASP / H, A,\n") == [(14, "syntax-error", "expected the part it holds, found the end of the "
                                                              "statement")]
    # coordinates and radii stay numbers
    assert errors("B = BODY/\n F = FACE/ 0,0,0, 0,0,2*W\nTERBOD\n")[0][:2] == (24, "syntax-error")


def test_copy_inside_a_body_block_is_a_statement_in_the_block() -> None:
    assert [e[1] for e in errors("B = BODY/\n C = COPY/ A\nTERBOD\n")] == ["statement-in-body"]
    assert [e[1] for e in errors("B = BODY/\n TOLER/ 1\nTERBOD\n")] == ["statement-in-body"]
    # an amount is a top-level name, as a POINT: it may be declared inside a block
    assert errors("B = BODY/\n W = AMOUNT/ 1\nTERBOD\n") == []


def test_what_a_broken_v2_statement_would_have_made() -> None:
    diags = Diagnostics()
    p = parse("W = AMOUNT/ x\nC = COPY/ ,\nTOLER/ x\nAGAINST / F OF B, G OF C, OFFSET, W +\n", diags)
    assert [d.code.value for d in diags] == ["syntax-error"] * 4
    assert [(b.what, b.name) for b in p.statements if isinstance(b, A.Broken)] == [
        (A.Broke.NAME, "W"), (A.Broke.NAME, "C"), (A.Broke.TOLER, None)]


def test_the_fast_path_leaves_every_v2_line_to_the_general_path() -> None:
    for line in ["AGAINST / F OF B, G OF C, OFFSET, 3", "COPLANAR / F OF B, G OF C, OFFSET, W",
                 "W = AMOUNT/", "G = AMOUNT/ 12.5", "C = COPY/ B", "TOLER/ 0.001", "TOLER/ 0.001, 0.01",
                 "GRASP / H, A, B", "RELEASE / H, A, B", "MOVE / B, PARLEL, F OF B, 2*W"]:
        assert fast_line(line, 1) is None, line
    assert_same(V2_PROGRAM)


V2_PROGRAM = """\
TOLER/ 0.001, 0.01
W = AMOUNT/
G = AMOUNT/ 12.5
PLATE = BODY/
  TOP = FACE/ 0, 0, 10, 0, 0, 1
  BOT = FACE/ 0, 0, 0, 0, 0, -1
  SIDE = FACE/ 0, 0, 0, 1, 0, 0
TERBOD
P2 = COPY/ PLATE
P3 = COPY/ P2
HAND = BODY/
  PALM = FACE/ 0, 0, 0, 0, 0, -1
TERBOD
FIX / PLATE
AGAINST / BOT OF P2, TOP OF PLATE, OFFSET, 2*G - 1
COPLANAR / SIDE OF P3, SIDE OF P2, OFFSET, -W + 3
MOVE / HAND, PARLEL, PALM OF HAND, -0.5*W
TWIST / HAND, PALM OF HAND, G
GRASP / HAND, P2, P3
RELEASE / HAND, P3, P2
FINI
"""


def test_printing_writes_every_v2_statement_back() -> None:
    first = parse_ok(V2_PROGRAM)
    printed = print_program(first)
    assert printed == V2_PROGRAM
    assert strip_positions(parse_ok(printed)) == strip_positions(first)
    # uses are written canonically
    for text, canonical in [("2 * W+3", "2*W + 3"), ("1*W", "W"), ("-1*W - 0", "-W"), ("W -3", "W - 3"),
                            ("- 2*W", "-2*W"), ("- 4", "-4")]:
        printed = print_program(parse_ok(f"MOVE / B, PARLEL, F OF B, {text}\n"))
        assert printed == f"MOVE / B, PARLEL, F OF B, {canonical}\n"
