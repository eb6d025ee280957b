"""The JSON text writer gives what json.dumps(indent=1) gives, with every list of plain
values on one line, and reads back as the dictionary it was written from."""
from __future__ import annotations

import json
import math
import re
from pathlib import Path

from rapt.export.json_format import _emit, to_dict, to_json_text
from rapt.pipeline import solve_source

ROOT = Path(__file__).resolve().parents[2]
PROGRAMS = sorted(list((ROOT / "examples").glob("*.rapt")) + list((ROOT / "tests" / "data" / "tasks").glob("*.rapt")))
_FLAT_LIST = re.compile(r"\[\n\s*([^\[\]{}]*?)\n\s*\]")


def reference(value: object) -> str:
    text = json.dumps(value, indent=1)
    return _FLAT_LIST.sub(lambda m: "[" + re.sub(r",\n\s*", ", ", m.group(1)) + "]", text)


def emitted(value: object) -> str:
    out: list[str] = []
    _emit(value, 0, out)
    return "".join(out)


def test_every_program_writes_the_reference_text() -> None:
    assert len(PROGRAMS) > 30
    for path in PROGRAMS:
        solved = solve_source(path.read_text(), path.name)
        text = to_json_text(solved)
        assert text == reference(to_dict(solved)), path.name
        assert json.loads(text) == json.loads(reference(to_dict(solved)))


def test_plain_values_and_nesting() -> None:
    value = {"a": [], "b": {}, "c": [1, 2.5, -0.0, True, None, "x\"y\u00e9"], "d": [[1.0, 2.0], [3.0]],
             "e": [{"f": 1}, []], "g": "s", "h": [math.inf, -math.inf]}
    assert emitted(value) == reference(value)
    nan = emitted([math.nan])
    assert nan == "[NaN]" and math.isnan(json.loads(nan)[0])
