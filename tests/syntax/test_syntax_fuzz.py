"""Fuzz: random bytes and random mutations of real programs never raise; they
give diagnostics, each with a code and a span on a line of the input, and the
renderer prints them.
"""
from __future__ import annotations

from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rapt.diagnostics import Diagnostics, render_all
from rapt.model.build import build_model
from rapt.pipeline import check_source
from rapt.syntax import parse, print_program

from tests.syntax.test_syntax_streaming import assert_same_check

ROOT = Path(__file__).resolve().parents[2]
CORPUS_FILES = sorted(
    list((ROOT / "examples").glob("*.rapt"))
    + list((ROOT / "tests" / "data" / "parse").glob("*.rapt"))
    + list((ROOT / "tests" / "data" / "diagnostics").glob("*.rapt"))
)
CORPUS = [p.read_text(encoding="utf-8", errors="replace") for p in CORPUS_FILES]
SETTINGS = settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])

FRAGMENTS = [",", "/", "=", "$", "$$", "\n", " ", "OF", "PARLEL", "REFDIR", "TERBOD", "FINI", "BODY/",
             "FACE/", "SHAFT/", "HOLE/", "VERTEX/", "EDGE/", "POINT/", "VECTOR/", "0", "-1", "1e999",
             "0,0,0", "X", "FITS /", "MOVE /", "GRASP /", "RELEASE /", "SITU /", "FIX /", ";", "\t", "\r\n",
             "\x00", "é", "\u2028",
             # version 2
             "*", "+", "-", " - ", "2*W", ", OFFSET, ", "OFFSET", "AMOUNT/", "W = AMOUNT/", "COPY/", "C = COPY/ B",
             "TOLER/", "TOLER/ 1e-3", "W"]


def check_no_crash(source: str) -> None:
    assert_same_check(source)   # streamed: the same model and diagnostics
    checked = check_source(source, "fuzz.rapt")
    n_lines = max(len(source.splitlines()), 1)
    for d in checked.diagnostics:
        assert d.span is not None, d
        assert 1 <= d.span.line <= n_lines, (d, n_lines)
        assert d.span.column >= 1
        assert d.code.value and d.message
    render_all(checked.diagnostics)
    if checked.program is not None and not checked.diagnostics.has_errors:
        assert checked.model is not None
        # a clean program also survives the printer
        again = Diagnostics()
        parse(print_program(checked.program), again)
        assert not again.has_errors, print_program(checked.program)


@SETTINGS
@given(st.binary(max_size=300))
def test_random_bytes_give_diagnostics_not_exceptions(data: bytes) -> None:
    check_no_crash(data.decode("utf-8", errors="replace"))
    check_no_crash(data.decode("latin-1"))


@SETTINGS
@given(st.lists(st.sampled_from(FRAGMENTS), max_size=40).map("".join))
def test_random_token_soup(source: str) -> None:
    check_no_crash(source)


mutation = st.tuples(
    st.sampled_from(["delete", "insert", "replace", "swap_lines", "drop_line", "dup_line"]),
    st.integers(0, 10**6), st.integers(1, 12), st.sampled_from(FRAGMENTS),
)


def mutate(source: str, ops: list[tuple[str, int, int, str]]) -> str:
    for op, where, length, frag in ops:
        if op in ("swap_lines", "drop_line", "dup_line"):
            lines = source.split("\n")
            i = where % len(lines)
            j = (where // 7) % len(lines)
            if op == "swap_lines":
                lines[i], lines[j] = lines[j], lines[i]
            elif op == "drop_line":
                del lines[i]
            else:
                lines.insert(i, lines[i])
            source = "\n".join(lines)
            continue
        pos = where % (len(source) + 1)
        if op == "delete":
            source = source[:pos] + source[pos + length:]
        elif op == "insert":
            source = source[:pos] + frag + source[pos:]
        else:
            source = source[:pos] + frag + source[pos + len(frag):]
    return source


def test_corpus_is_there() -> None:
    assert len(CORPUS) >= 10


@SETTINGS
@given(st.sampled_from(CORPUS), st.lists(mutation, min_size=1, max_size=6))
def test_mutated_programs_give_diagnostics_not_exceptions(source: str, ops: list[tuple[str, int, int, str]]) -> None:
    check_no_crash(mutate(source, ops))


def test_build_is_robust_on_a_program_with_syntax_errors() -> None:
    """build_model may be called on the partial AST of a broken program; it must not raise."""
    for source in CORPUS:
        for ops in ([("delete", 40, 5, "")], [("insert", 80, 0, "OF")], [("replace", 120, 0, ",")]):
            text = mutate(source, ops)
            diags = Diagnostics(source=text)
            program = parse(text, diags)
            build_model(program, diags)
