"""Strings, ROBOT/ and TOOL in the front end: tokens, the comment rule around strings,
the statements' nodes and spans, the printer's round trip, and the model they build."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rapt.diagnostics import Diagnostics
from rapt.pipeline import check_source
from rapt.syntax import ast as A
from rapt.syntax import parse, print_program, strip_positions
from rapt.syntax.lexer import Tok, comment_start, statements
from rapt.syntax.words import ROBOT_MODELS

ROOT = Path(__file__).resolve().parents[2]
CORPUS = ROOT / "tests" / "data" / "parse" / "robots.rapt"


def _tokens(text: str) -> list[tuple[Tok, str, str]]:
    d = Diagnostics()
    (stmt,) = list(statements(text, d))
    assert not d.items
    return [(t.kind, t.text, t.value) for t in stmt.tokens[:-1]]


def test_a_string_is_one_token_kept_exactly() -> None:
    toks = _tokens("A = ROBOT/ 'Cell/Arm 1.URDF', TIP, 'tool0'")
    strings = [(text, value) for kind, text, value in toks if kind is Tok.STRING]
    assert strings == [("'Cell/Arm 1.URDF'", "Cell/Arm 1.URDF"), ("'tool0'", "tool0")]


@pytest.mark.parametrize("line, cut", [
    ("FIX / B $$ c", 8),
    ("A = ROBOT/ 'x$$y.urdf'", -1),                 # $$ inside a string: no comment
    ("A = ROBOT/ 'x$$y.urdf' $$ note", 23),
    ("A = ROBOT/ 'a', TIP, 'b$$' $$ it's here", 27),  # a quote in the comment changes nothing
    ("A = ROBOT/ 'open $$ no close", -1),            # an unclosed string runs to the end
    ("$$ 'quoted' words", 0),
])
def test_the_comment_starts_outside_strings(line: str, cut: int) -> None:
    assert comment_start(line) == cut


def test_dollars_inside_a_string_neither_comment_nor_continue() -> None:
    d = Diagnostics()
    stmts = list(statements("A = ROBOT/ 'a$$b', TIP, 'c$'\nB = BODY/\n", d))
    assert not d.items
    assert len(stmts) == 2
    assert [t.value for t in stmts[0].tokens if t.kind is Tok.STRING] == ["a$$b", "c$"]


def test_an_unclosed_string_is_reported_at_its_quote() -> None:
    d = Diagnostics()
    (stmt,) = list(statements("A = ROBOT/ 'arm.urdf\n", d))
    assert [(x.code.value, x.span.line, x.span.column, x.span.end_column) for x in d.items] == \
        [("unclosed-string", 1, 12, 21)]
    assert stmt.bad


def test_robot_statement_nodes_and_spans() -> None:
    src = "ARM = ROBOT/ 'cell/a.urdf', START, 1, -2.5, TIP, 'tool0'\n"
    d = Diagnostics(source=src)
    (r,) = parse(src, d).statements
    assert not d.items
    assert isinstance(r, A.RobotDecl)
    assert r.model is None and r.urdf is not None and r.tip is not None and r.start is not None
    assert (r.urdf.value, r.tip.value, [n.value for n in r.start]) == ("cell/a.urdf", "tool0", [1.0, -2.5])
    assert src[r.urdf.span.column - 1:r.urdf.span.end_column - 1] == "'cell/a.urdf'"
    assert r.start_span is not None
    assert src[r.start_span.column - 1:r.start_span.end_column - 1] == "START, 1, -2.5"


def test_tool_statement_node() -> None:
    src = "TOOL / arm, wrist of gripper\n"
    d = Diagnostics(source=src)
    (t,) = parse(src, d).statements
    assert not d.items
    assert isinstance(t, A.ToolStmt)
    assert (t.robot.text, t.feature.feature.text, t.feature.body.text) == ("ARM", "WRIST", "GRIPPER")


def test_tip_and_start_are_words_only_in_a_robot() -> None:
    src = ("TIP = BODY/\n  START = FACE/ 0,0,0, 0,0,1\n  TOOL = VERTEX/ 0,0,0\nTERBOD\n"
           "ROBOT = BODY/\nTERBOD\nFIX / TIP\n")
    checked = check_source(src)
    assert [d.code.value for d in checked.diagnostics] == []
    assert checked.model is not None and set(checked.model.bodies) == {"TIP", "ROBOT"}


def test_the_printer_round_trips_the_robot_corpus() -> None:
    source = CORPUS.read_text()
    d = Diagnostics()
    program = parse(source, d)
    text = print_program(program)
    d2 = Diagnostics()
    again = parse(text, d2)
    assert not d.items and not d2.items
    assert strip_positions(again) == strip_positions(program)
    assert "'cell/Right Arm $$1.urdf'" in text and "TIP, 'tool0', START, 0" in text
    assert print_program(again) == text


def test_the_model_of_the_robot_corpus() -> None:
    checked = check_source(CORPUS.read_text(), "robots.rapt")
    m = checked.model
    assert m is not None, [d.message for d in checked.diagnostics]
    assert list(m.robots) == ["ARM", "LEFT", "RIGHT", "SCARA"]
    arm, left, right, scara = m.robots.values()
    assert (arm.model, arm.urdf, arm.tip, arm.start_deg) == ("UR5E", None, None, None)
    assert left.start_deg == (0.0, -90.0, 0.0, -90.0, 0.0, 0.0)
    assert (right.model, right.urdf, right.tip) == (None, "cell/Right Arm $$1.urdf", "tool0")
    assert scara.tip == "Flange$"
    for name in m.robots:   # a robot is a body with one feature BASE at its origin
        body = m.bodies[name]
        assert list(body.features) == ["BASE"]
        base = body.features["BASE"]
        assert base.kind.value == "VERTEX" and np.array_equal(base.feature2body, np.eye(4))
    assert [(t.robot, t.feature.body, t.feature.feature) for t in m.tools] == \
        [("ARM", "GRIPPER", "MOUNT"), ("RIGHT", "HAND", "WRIST"), ("LEFT", "GRIPPER", "JAWS")]
    assert m.relations[0].a is not None and m.relations[0].a.body == "ARM"


def test_the_front_end_knows_the_robot_librarys_models() -> None:
    from rapt.robot.builtin import BUILTIN_NAMES

    assert set(ROBOT_MODELS) == set(BUILTIN_NAMES)


def test_a_program_without_robots_has_empty_robot_fields() -> None:
    checked = check_source("B = BODY/\nTERBOD\nFIX / B\n")
    assert checked.model is not None
    assert checked.model.robots == {} and checked.model.tools == []


# strings of any text but their quote and line ends (a NUL makes the file binary: not-text)
_text = st.text(alphabet=st.characters(blacklist_characters="\x00'\n\r\x0b\x0c\x1c\x1d\x1e\x85\u2028\u2029",
                                       blacklist_categories=("Cs",)), min_size=1, max_size=12)


@settings(max_examples=60, deadline=None)
@given(model=st.one_of(st.sampled_from(ROBOT_MODELS).map(lambda m: ("model", m)), _text.map(lambda s: ("urdf", s))),
       tip=st.one_of(st.none(), _text),
       start=st.one_of(st.none(), st.lists(st.floats(-720, 720, allow_nan=False), min_size=1, max_size=7)),
       tip_first=st.booleans())
def test_any_robot_statement_prints_and_parses_back(model: tuple[str, str], tip: str | None,
                                                   start: list[float] | None, tip_first: bool) -> None:
    kind, value = model
    args = [value if kind == "model" else f"'{value}'"]
    options = []
    if tip is not None and kind == "urdf":
        options.append(["TIP", f"'{tip}'"])
    if start is not None:
        options.append(["START", *(A.format_number(v) for v in start)])
    if not tip_first:
        options.reverse()
    src = "R = ROBOT/ " + ", ".join(args + [a for o in options for a in o]) + "\n"
    d = Diagnostics(source=src)
    program = parse(src, d)
    assert not d.items, (src, [x.message for x in d.items])
    (r,) = program.statements
    assert isinstance(r, A.RobotDecl)
    if kind == "urdf":
        assert r.urdf is not None and r.urdf.value == value
    if start is not None:
        assert r.start is not None and [n.value for n in r.start] == start
    d2 = Diagnostics()
    assert strip_positions(parse(print_program(program), d2)) == strip_positions(program) and not d2.items
