"""The reducer's shortcuts against the plain rules they stand for.

`insert_private` meets a link of its own with the one already on its pair without making
it, `_solve_pair` hands such links to the same `_meet`, and merges unlink and refine
inline. With those replaced by the plain sequence (make the link, `insert` it, the general
solution rule), every task of the corpus and small generated workloads must reduce to the
same network: the same absorbed nodes with the same relative poses, the same surviving
links and cosets, the same counts, conflicts and diagnostics.
"""
from __future__ import annotations

import importlib.util
import pathlib
import sys

import pytest

from rapt.diagnostics import Diagnostics
from rapt.network.build import build_network
from rapt.network.graph import Cell, Link
from rapt.pipeline import check_source
from rapt.reduce import engine, merge as merge_mod, solution

ROOT = pathlib.Path(__file__).resolve().parents[2]
TASKS = sorted((ROOT / "tests" / "data" / "tasks").glob("*.rapt")) + sorted((ROOT / "examples").glob("*.rapt"))


def _workloads() -> list[tuple[str, str]]:
    path = ROOT / "bench" / "workloads.py"
    if not path.exists():
        return []
    spec = importlib.util.spec_from_file_location("_rapt_bench_workloads", path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod  # dataclasses look their module up there
    spec.loader.exec_module(mod)
    out = []
    for name in ("grid", "tree", "stack-locked", "stack-free"):
        try:
            out.append((f"{name}-60", mod.make(name, 60).source()))
        except (AttributeError, KeyError, ValueError):
            return []
    return out


def _plain_insert_private(st, a, b, coset, prov):  # type: ignore[no-untyped-def]
    cell = Cell(coset, prov, [])
    link = Link(a, b, cell)
    cell.links.append(link)
    _plain_insert(st, link)


def _plain_insert(st, link):  # type: ignore[no-untyped-def]
    if st.conflicts:
        return
    a, b = link.a, link.b
    if a == b:
        solution._self_loop(st, link)
        return
    old = st.net.link(a, b)
    if old is None:
        st.net.put(link)
        st.touch(link)
        return
    _general_pair(st, old, link)


def _general_pair(st, old, new):  # type: ignore[no-untyped-def]
    # the general rule, as _solve_pair states it past its shortcut
    st.counts["solution"] += 1
    c_new = new.coset if new.a == old.a else new.coset.inverse()
    res = st.intersect(old.coset, c_new)
    if not res.consistent:
        solution.report_conflict(
            st, f"{st.net.name(old.a)} and {st.net.name(old.b)} cannot be related as stated",
            res.violation, old.prov, new.prov,
        )
        solution._detach(new)
        return
    joint = res.coset
    keep, drop = old, new
    if len(new.cell.links) > 1 and len(old.cell.links) <= 1:
        st.net.remove(old)
        st.net.put(new)
        keep, drop = new, old
        if new.a != old.a:
            joint = joint.inverse()
    d = joint.group.dim
    dk = keep.cell.coset.group.dim
    dd = drop.cell.coset.group.dim
    if d == dk and d == dd:
        solution._warn_redundant(st, new.prov)
    elif d == dk:
        solution._warn_redundant(st, drop.prov)
    elif d == dd:
        solution._warn_redundant(st, keep.prov)
    if d < dk:
        solution.refine(st, keep, joint, solution.Provenance("solution", (keep.cell.prov, drop.cell.prov)))
    if drop.cell is keep.cell:
        solution._detach(drop)
        return
    if len(drop.cell.links) > 1:
        solution._fold_cell(st, keep, drop)
    else:
        solution._detach(drop)


def _reduce(src: str, plain: bool, monkeypatch: pytest.MonkeyPatch):  # type: ignore[no-untyped-def]
    checked = check_source(src)
    if checked.model is None:
        return None
    with monkeypatch.context() as m:
        if plain:
            m.setattr(engine, "insert_private", _plain_insert_private)
            m.setattr(engine, "insert", _plain_insert)
            m.setattr(merge_mod, "insert_private", _plain_insert_private)
            m.setattr(merge_mod, "insert", _plain_insert)
        diags = Diagnostics()
        net = build_network(checked.model)
        red = engine.reduce_network(net, diags)
    return net, red, diags


def _summary(net, red, diags):  # type: ignore[no-untyped-def]
    absorbed = {n: (ab.into, ab.node2into.tobytes(), tuple(s.text for s in ab.prov.sources()))
                for n, ab in red.absorbed.items()}
    links = {k: (lk.a, lk.b, lk.coset.group.kind, lk.coset.group.describe(), lk.coset.rep.tobytes(),
                 tuple(s.text for s in lk.prov.sources()))
             for k, lk in net.links.items()}
    conflicts = [(c.message, c.violation, c.sources) for c in red.conflicts]
    counts = {k: v for k, v in red.counts.items() if k != "rounds"}
    return absorbed, links, conflicts, counts, [(d.code, d.message) for d in diags.items]


CASES = [(p.name, p.read_text()) for p in TASKS] + _workloads()


@pytest.mark.parametrize("name, src", CASES, ids=[c[0] for c in CASES])
def test_shortcuts_reduce_like_the_plain_rules(name: str, src: str, monkeypatch: pytest.MonkeyPatch) -> None:
    fast = _reduce(src, False, monkeypatch)
    plain = _reduce(src, True, monkeypatch)
    if fast is None or plain is None:
        assert fast is None and plain is None
        return
    assert _summary(*fast) == _summary(*plain)


def test_the_shortcut_is_taken() -> None:
    """The grid's pairs do meet through the shortcut (else the test above proves little)."""
    cases = dict(_workloads())
    if "grid-60" not in cases:
        pytest.skip("bench/workloads.py not available")
    checked = check_source(cases["grid-60"])
    assert checked.model is not None
    calls = []
    saved = solution._meet

    def spy(*args):  # type: ignore[no-untyped-def]
        calls.append(1)
        return saved(*args)

    solution._meet = spy
    try:
        red = engine.reduce_network(build_network(checked.model), Diagnostics())
    finally:
        solution._meet = saved
    assert calls and not red.conflicts
