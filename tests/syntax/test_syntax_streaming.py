"""The streaming front end (the model built while the parser reads, no tree kept) gives
the same model and the same diagnostics as parsing the whole tree first; the chunked
line reader splits as str.splitlines does.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from rapt.diagnostics import Diagnostics
from rapt.model import Model
from rapt.model.check import check_model, stream_model
from rapt.pipeline import check_source
from rapt.syntax import parse
from rapt.syntax.parser import StatementReader
from rapt.diagnostics.source import lines

ROOT = Path(__file__).resolve().parents[2]
PROGRAMS = sorted(
    list((ROOT / "examples").glob("*.rapt"))
    + list((ROOT / "tests" / "data" / "tasks").glob("*.rapt"))
    + list((ROOT / "tests" / "data" / "diagnostics").glob("*.rapt"))
    + list((ROOT / "tests" / "data" / "parse").glob("*.rapt"))
)


def model_summary(model: Model | None) -> object:
    if model is None:
        return None
    bodies = [
        (b.name, b.span, [(f.name, f.kind, f.body, f.radius, f.span, np.asarray(f.feature2body).tolist())
                          for f in b.features.values()], b.copy_of)
        for b in model.bodies.values()
    ]
    return bodies, model.relations, model.actions, model.situations, model.tolerance, list(model.amounts.items())


def diagnostics_summary(checked: object) -> list[object]:
    return [(d.severity, d.code, d.message, d.span, d.notes) for d in checked.diagnostics.sorted()]  # type: ignore[attr-defined]


class Front:
    """What the front end gives: `check_model` of the tree, or `stream_model` of the reader
    (each checks the statements that parsed even after syntax errors)."""

    def __init__(self, source: str, streamed: bool) -> None:
        self.diagnostics = Diagnostics(source=source, filename="p.rapt")
        if streamed:
            self.model, spent = stream_model(StatementReader(source, self.diagnostics, compact=True),
                                             self.diagnostics)
            assert spent >= 0
        else:
            self.model = check_model(parse(source, self.diagnostics), self.diagnostics)
        assert (self.model is None) == self.diagnostics.has_errors


def front(source: str, streamed: bool = False) -> Front:
    return Front(source, streamed)


def assert_same_check(source: str) -> None:
    tree = check_source(source, "p.rapt")
    stream = check_source(source, "p.rapt", keep_tree=False)
    assert stream.program is None
    assert diagnostics_summary(stream) == diagnostics_summary(tree)
    assert model_summary(stream.model) == model_summary(tree.model)
    assert set(stream.timing) == {"parse_s", "check_s"} and min(stream.timing.values()) >= 0
    # and the two paths of the front end that checks on after syntax errors
    tree_front, stream_front = front(source), front(source, streamed=True)
    assert diagnostics_summary(stream_front) == diagnostics_summary(tree_front)
    assert model_summary(stream_front.model) == model_summary(tree_front.model)
    if not tree.diagnostics.has_errors:   # a clean program: what check_source gives
        assert diagnostics_summary(tree_front) == diagnostics_summary(tree)
        assert model_summary(tree_front.model) == model_summary(tree.model)


def test_every_corpus_program_checks_the_same_streamed() -> None:
    assert len(PROGRAMS) > 40
    for path in PROGRAMS:
        assert_same_check(path.read_text(encoding="utf-8", errors="replace"))


BODY_A = "A = BODY/\n  TOP = FACE/ 0, 0, 10, 0, 0, 1\n  HOLE = HOLE/ 0, 0, 10, 0, 0, 1, 5\nTERBOD\n"
BODY_B = "B = BODY/\n  BOT = FACE/ P, N\n  SHAFT = SHAFT/ 0, 0, 0, 0, 0, -1, 5\nTERBOD\n"
GEOMETRY = "P = POINT/ 0, 0, 0\nN = VECTOR/ 0, 0, -1\n"
RELATIONS = "FIX / A\nAGAINST / BOT OF B, TOP OF A\nFITS / SHAFT OF B, HOLE OF A\n"


def test_forward_references_wait_and_give_the_same_model() -> None:
    # relations before the bodies, points after the body that uses them, both
    assert_same_check(RELATIONS + BODY_A + BODY_B + GEOMETRY + "FINI\n")
    assert_same_check(BODY_A + BODY_B + RELATIONS + GEOMETRY + "FINI\n")
    assert_same_check(GEOMETRY + BODY_B + "FITS / SHAFT OF B, HOLE OF A\n" + BODY_A
                      + "MOVE / B\nAGAINST / BOT OF B, TOP OF A\nFIX / A\nFINI\n")
    checked = check_source(RELATIONS + BODY_A + BODY_B + GEOMETRY, "p.rapt", keep_tree=False)
    assert not checked.diagnostics.has_errors
    assert checked.model is not None
    assert list(checked.model.bodies) == ["A", "B"]
    assert [r.text for r in checked.model.relations] == RELATIONS.strip().split("\n")


def test_a_waiting_statement_keeps_the_order_of_actions() -> None:
    # the GRASP waits for G (declared last); the RELEASE after it must wait too
    grip = "G = BODY/\n  PAD = FACE/ 0, 0, 0, 0, 0, -1\nTERBOD\n"
    source = BODY_A + GEOMETRY + BODY_B + "FIX / A\nGRASP / G, B\nMOVE / G\nRELEASE / G, B\n" + grip
    assert_same_check(source)
    checked = check_source(source, "p.rapt", keep_tree=False)
    assert not checked.diagnostics.has_errors, checked.diagnostics.items
    assert checked.model is not None
    assert [(a.kind.name, a.situation) for a in checked.model.actions] == \
        [("GRASP", 0), ("MOVE", 1), ("RELEASE", 2)]


def test_errors_are_the_same_streamed() -> None:
    assert_same_check(BODY_A + "FITS / SHAFT OF BB, HOLE OF A\n" + BODY_B + GEOMETRY)      # unknown body
    assert_same_check(BODY_A + BODY_B + "AGAINST / BOT OF B, TOP OF A\n")               # P, N undefined
    assert_same_check(BODY_A + BODY_A + GEOMETRY + BODY_B + RELATIONS)                  # duplicate body
    assert_same_check(BODY_A + "FIX / A\nFIX / A,\n" + BODY_B + GEOMETRY + RELATIONS)  # syntax error: no model
    assert_same_check("N = VECTOR/ 0, 0, 0\n" + BODY_B + "P = POINT/ 1, 2, 3\n")        # zero vector by name


def test_version_2_statements_check_the_same_streamed() -> None:
    from tests.syntax.test_syntax_v2 import V2_PROGRAM

    assert_same_check(V2_PROGRAM)
    # declared after their use: an amount, a copy's source, a copy of a copy
    uses = "AGAINST / BOT OF P3, TOP OF A, OFFSET, 2*K\nMOVE / P3, PARLEL, BOT OF P3, -K\nGRASP / A, P3, P2\n"
    tail = "P2 = COPY/ B\nK = AMOUNT/ 4\n"
    for source in (BODY_A + "P3 = COPY/ P2\n" + uses + GEOMETRY + BODY_B + tail,
                   "TOLER/ 1e-3\n" + uses + tail + "P3 = COPY/ P2\n" + BODY_B + GEOMETRY + BODY_A,
                   "TOLER/ 1e-3, 0.01\nW = AMOUNT/\n" + BODY_A + GEOMETRY + BODY_B + tail + "P3 = COPY/ P2\n"
                   + uses.replace("2*K", "W - 1")):
        assert_same_check(source)
        checked = check_source(source, "p.rapt", keep_tree=False)
        assert not checked.diagnostics.has_errors, checked.diagnostics.items
        assert checked.model is not None and checked.model.bodies["P3"].copy_of == "P2"
    # and their mistakes, waiting or not
    assert_same_check(uses + BODY_A + GEOMETRY + BODY_B + "P2 = COPY/ BB\nP3 = COPY/ P2\nTOLER/ 0\n")
    assert_same_check(BODY_A + "FIX / A\nTOLER/ 1\nTOLER/ 2\n" + uses + BODY_B + GEOMETRY + tail)


def test_relation_lines_with_problems_are_reported_the_same_streamed() -> None:
    # the streamed build takes one-line relations by name (A.RelationLine) and makes their
    # nodes only to report: each problem must still be found, at the same place
    head = BODY_A + GEOMETRY + BODY_B + "FIX / A\n"
    for line in ("FITS / SHAFT OF B, HOLE OF AA",          # unknown body, second place
                 "FITS / SHAFTT OF B, HOLE OF A",          # unknown feature, first place
                 "FITS / SHAFT OF B, TOP OF A",            # a shaft does not fit a face
                 "AGAINST / BOT OF A, TOP OF A",           # unknown feature BOT of A
                 "AGAINST / TOP OF A, TOP OF A",           # one body twice
                 "fits / shaft of b, hole of a",           # lower case: the same relation
                 "FITS / SHAFT OF B , HOLE OF A   "):       # spacing
        assert_same_check(head + line + "\n")
        assert_same_check(line + "\n" + head)            # waits for the bodies, then the same
    radius = BODY_A.replace("0, 0, 1, 5", "0, 0, 1, 6")
    assert_same_check(radius + GEOMETRY + BODY_B + "FITS / SHAFT OF B, HOLE OF A\n")


def test_a_relation_line_is_its_relation_statement() -> None:
    from rapt.diagnostics import Diagnostics
    from rapt.syntax import ast as A
    from rapt.syntax.parser import StatementReader

    source = BODY_A + GEOMETRY + BODY_B + "AGAINST / BOT OF B, TOP OF A  $$ a comment\n  fits/shaft of b,hole of a\n"
    plain = list(StatementReader(source, Diagnostics()))
    compact = list(StatementReader(source, Diagnostics(), compact=True))
    assert not any(isinstance(s, A.RelationLine) for s in plain)
    lines_ = [s for s in compact if isinstance(s, A.RelationLine)]
    assert len(lines_) == 2
    assert [s.parsed() if isinstance(s, A.RelationLine) else s for s in compact] == plain
    for line in lines_:
        assert (line.a, line.b, line.body) == (line.parsed().a, line.parsed().b, None)


@settings(max_examples=200, deadline=None)
@given(st.text(alphabet="ab\r\n\x0b\x0c\x1c\x85\u2028 $", max_size=60), st.integers(1, 8))
def test_lines_split_as_splitlines(text: str, chunk: int) -> None:
    assert list(lines(text, chunk=chunk)) == text.splitlines()
    assert list(lines(text)) == text.splitlines()
