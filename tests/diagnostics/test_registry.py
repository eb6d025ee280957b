"""The registry holds every message: each a template and one code, every code documented,
and no call site writing message text or reporting a bare code."""
from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

from rapt.diagnostics import Code, Diagnostics, Severity, Span
from rapt.diagnostics import codes as msg

ROOT = Path(__file__).resolve().parents[2]
# every module: each call site names a registered message
NAMED = sorted((ROOT / "src/rapt").rglob("*.py"))


def test_every_code_has_a_message_but_the_reserved_ones() -> None:
    used = {m.code for m in msg.messages().values()}
    assert used | msg.RESERVED_CODES == set(Code)
    assert not used & msg.RESERVED_CODES
    assert len({c.value for c in Code}) == len(Code)


def test_every_template_names_its_fields() -> None:
    for name, m in {**msg.messages(), **msg.texts()}.items():
        fields = m.fields  # raises on a positional field
        filled = m.format(**{f: f"<{f}>" for f in fields})
        assert "{" not in filled and "}" not in filled, name
        assert all(f"<{f}>" in filled for f in fields), name


def test_the_docs_table_lists_every_code() -> None:
    text = (ROOT / "docs" / "language.md").read_text()
    table = text[text.index("## Diagnostic codes"):]
    documented = set(re.findall(r"`([a-z]+(?:-[a-z]+)*)`", table))
    missing = {c.value for c in Code} - documented
    assert not missing, missing


def test_a_report_fills_the_message_and_files_it_under_its_code() -> None:
    d = Diagnostics()
    got = d.error(msg.MISSING_COMMA, Span(1, 2, 1, 3), what="x and y")
    assert (got.code, got.message, got.severity) == (Code.MISSING_COMMA, "expected ',' between x and y",
                                                     Severity.ERROR)
    note = d.report(Severity.ERROR, msg.DUPLICATE_NAME, Span(2, 1, 2, 2), what="body", name="B", line=1,
                    notes=((msg.FIRST_DEFINED.format(name="B"), Span(1, 1, 1, 2)),))
    assert note.notes == (("B is first defined here", Span(1, 1, 1, 2)),)


def test_a_bare_code_is_no_message() -> None:
    d = Diagnostics()
    for code in (Code.INCONSISTENT, Code.SYNTAX, Code.REDUNDANT):
        with pytest.raises(TypeError):
            d.error(code, None)  # type: ignore[arg-type]
    with pytest.raises(TypeError):   # an argument the template does not name
        d.error(msg.REDUNDANT, None, statement="FIX / B", notes=())


def _reports(path: Path) -> list[tuple[int, ast.expr]]:
    """The message argument of every diags.error/warning/report call in `path`."""
    out = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) \
                and node.func.attr in ("error", "warning", "report", "fail") and node.args:
            arg = node.args[1] if node.func.attr == "report" else node.args[0]
            out.append((node.lineno, arg))
    return out


@pytest.mark.parametrize("path", NAMED, ids=lambda p: p.name)
def test_call_sites_name_a_registered_message(path: Path) -> None:
    for line, arg in _reports(path):
        if isinstance(arg, ast.Attribute) and isinstance(arg.value, ast.Name):
            assert arg.value.id == "msg", f"{path.name}:{line} reports {ast.unparse(arg)}, not a registered message"
            assert arg.attr in msg.messages(), f"{path.name}:{line}: {arg.attr} is not a Message"
        else:  # a message chosen by the caller (a parameter) is fine; a literal is not
            assert not isinstance(arg, (ast.Constant, ast.JoinedStr)), f"{path.name}:{line}"


def test_hints_are_searched_within_a_budget() -> None:
    from rapt.diagnostics.suggest import Suggester, did_you_mean

    assert did_you_mean("TABEL", ["TABLE", "PEG"]) == "; did you mean TABLE?" and did_you_mean("X", []) == ""
    suggest = Suggester(budget=5)
    assert suggest("TABEL", ["TABLE", "PEG"]) == "; did you mean TABLE?"     # 2 compared, 3 left
    assert suggest("TABEL", ["TABLE", "PEG", "A", "B"]) == ""              # 4 > 3: no search
    assert suggest("PGE", ["PEG", "TABLE"]) == "; did you mean PEG?"         # 2 <= 3
    assert suggest.budget == 1


def test_the_solving_messages_read_as_documented() -> None:
    conflict = msg.CANNOT_BE_RELATED.format(a="BASE in S0", b="PLATE in S0")
    assert msg.INCONSISTENT.format(what=conflict, size="1 mm", lines="16, 17", hint="") == (
        "these relations cannot all hold: BASE in S0 and PLATE in S0 cannot be related as stated; "
        "violated by 1 mm (statements on lines 16, 17)")
    assert msg.CANNOT_SATISFY_ITSELF.format(node="A in S1") == "A in S1 cannot satisfy its own relation"
    assert msg.CYCLE_CANNOT_CLOSE.format(a="A in S0", b="B in S0") == "the cycle through A in S0 and B in S0 cannot close"
    size = msg.LEAST_VIOLATION_AT.format(size="0.5 mm", line=7)
    assert msg.INCONSISTENT_NUMERIC.format(size=size, lines="7, 8") == (
        "these relations cannot all hold: no position satisfies them all (least violation 0.5 mm at line 7); "
        "statements on lines 7, 8")
    assert msg.INVOLVED.format(statement="FIX / B") == "involved: FIX / B"
    assert msg.UNRESOLVED_AFTER_SYMBOLIC.format(statement="FITS / A OF B, C OF D", size=f"{0.25:.3g}") == \
        "FITS / A OF B, C OF D does not hold after the symbolic stage (off by 0.25); not solved"
    assert msg.UNRESOLVED_NOT_A_COSET.format(statement="AGAINST / R OF B, T OF A") == \
        "AGAINST / R OF B, T OF A is not a coset relation; left to the numeric back end, not solved"
    assert msg.NO_SUCH_BRANCH.format(branch=3) == "--branch 3: there is 1 branch (0..0)"
    assert msg.NO_SUCH_BRANCHES.format(branch=5, count=2, last=1) == "--branch 5: there are 2 branches (0..1)"
