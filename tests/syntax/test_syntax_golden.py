"""Golden AST dumps: each tests/data/parse/*.rapt against its *.ast.

Set RAPT_UPDATE_GOLDEN=1 to rewrite the .ast files from the current parser.
"""
from __future__ import annotations

import os
from pathlib import Path

import pytest

from rapt.diagnostics import Diagnostics
from rapt.pipeline import check_source
from rapt.syntax import dump, parse

DATA = Path(__file__).resolve().parents[1] / "data" / "parse"
CASES = sorted(DATA.glob("*.rapt"))
UPDATE = os.environ.get("RAPT_UPDATE_GOLDEN") == "1"


def test_corpus_is_there() -> None:
    assert len(CASES) >= 5


@pytest.mark.parametrize("path", CASES, ids=lambda p: p.stem)
def test_ast_matches_golden(path: Path) -> None:
    source = path.read_text()
    diags = Diagnostics(source=source, filename=path.name)
    program = parse(source, diags)
    assert [d.message for d in diags] == []
    text = dump(program)
    golden = path.with_suffix(".ast")
    if UPDATE or not golden.exists():
        if not UPDATE:
            pytest.fail(f"{golden.name} is missing; run with RAPT_UPDATE_GOLDEN=1 to create it")
        golden.write_text(text)
    assert text == golden.read_text()


@pytest.mark.parametrize("path", CASES, ids=lambda p: p.stem)
def test_corpus_checks_clean(path: Path) -> None:
    checked = check_source(path.read_text(), path.name)
    assert [(d.code.value, d.span) for d in checked.diagnostics] == []
    assert checked.model is not None
