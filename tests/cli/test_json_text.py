"""The JSON text writer gives what json.dumps(indent=1) gives, with every list of plain
values on one line, and reads back as the dictionary it was written from."""
from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pytest

from hypothesis import given, settings
from hypothesis import strategies as st

from rapt.export import json_format
from rapt.export.json_format import _emit, pose_row, to_dict, to_json_text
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


@settings(max_examples=300, deadline=None)
@given(st.lists(st.one_of(st.floats(allow_nan=False), st.integers(-10**12, 10**12).map(float),
                          st.sampled_from([0.0, -0.0, 1.0, -1.0, 5e-13, -5e-13, 2.0 ** 53])), min_size=1, max_size=4))
def test_pose_row_rounds_as_round_does(row: list[float]) -> None:
    # the shortcut for whole numbers must agree with round(v, 12) bit for bit (and -0.0 -> 0.0)
    plain = [0.0 if (r := round(v, 12)) == 0 else r for v in row]
    assert [repr(v) for v in pose_row(row)] == [repr(v) for v in plain]


def test_workloads_write_the_same_text_as_the_plain_emitter(monkeypatch: pytest.MonkeyPatch) -> None:
    # the pose-row and string memos fill up (a small bound here) and stop growing; the text must not change
    import sys

    monkeypatch.setattr(json_format, "_ROWS_KEPT", 7)

    sys.path.insert(0, str(ROOT / "bench"))
    import workloads

    for name, n in (("stack-free", 300), ("tree", 300), ("grid", 300)):
        solved = solve_source(workloads.make(name, n).source(), f"{name}.rapt")
        assert to_json_text(solved) == emitted(to_dict(solved)), name
