"""The solution rule: two links on one node pair become their intersection.

Also the insertion of a link into the network (which is where pairs meet) and the
self-loop case (both ends folded into one node): the link must then hold at the identity.

`insert` and `solve_pair` are the rule as stated, the reference. Beside them, the
shortcuts the reducer runs by default (`rapt.reduce.engine.FAST`), each tested against
it: `insert_fast` (the network's bookkeeping inlined) and `insert_private`, which meets
a link of its own with the one already on its pair as a coset, without making the link
(`meet_private`): where a pair holds a link already, most new links are only met and
dropped.
"""
from __future__ import annotations

import numpy as np

from rapt.algebra import Coset, Intersection, intersect
from rapt.algebra import relations as rel
from rapt.diagnostics import Span
from rapt.diagnostics import codes as msg
from rapt.network.graph import Cell, Link
from rapt.network.provenance import Provenance, Source, derived
from rapt.reduce.state import Conflict, State


def new_link(a: int, b: int, cell: Cell, left: np.ndarray | None = None, right: np.ndarray | None = None) -> Link:
    link = Link(a, b, cell, left, right)
    cell.links.append(link)
    return link


def report_conflict(st: State, message: str, res: Intersection, *provs: Provenance) -> None:
    """Record a conflict (`res`, the intersection that is empty) with the statements behind
    it; `conflicts.emit` reports it."""
    found: dict[tuple[int, int, str], Source] = {}
    for p in provs:
        for src in p.sources():
            found[(src.line, src.column, src.text)] = src
    st.conflicts.append(Conflict(message, res.violation, tuple(found[k] for k in sorted(found)),
                                 res.violation_linear, res.violation_angular))


def _single_relation(prov: Provenance) -> Source | None:
    """The one relation statement a link stands for (through merges), if it is one."""
    while prov.rule == "merge":
        prov = prov.parents[0]
    if prov.rule == "statement" and prov.source is not None and prov.source.kind == "relation":
        return prov.source
    return None


def _warn_redundant(st: State, prov: Provenance) -> None:
    src = _single_relation(prov)
    if src is not None and src not in st.redundant:
        st.redundant[src] = None
        st.diags.warning(msg.REDUNDANT, Span.at(src.line, src.column), statement=src.text)


def insert(st: State, link: Link) -> None:
    """Put a link into the network; where its pair holds one already, the two meet."""
    if st.conflicts:
        return
    if link.a == link.b:
        _self_loop(st, link)
        return
    old = st.net.link(link.a, link.b)
    if old is None:
        st.net.put(link)
        st.touch(link)
        return
    solve_pair(st, old, link)


def solve_pair(st: State, old: Link, new: Link) -> None:
    """The solution rule: the links `old` (in the network) and `new` on one pair become one
    link holding the intersection of their cosets, or a conflict when it is empty.

    The old link is kept unless only the new one is a view of a grasp cell shared with
    other situations (that cell must stay). A result no smaller than one of the two says
    that one was redundant. Where the dropped link was a view of a shared cell too, that
    cell is folded into the kept one."""
    st.counts["solution"] += 1
    c_new = new.coset_from(old.a)   # oriented like old: b2a of old's (a, b)
    res = st.intersect(old.coset, c_new)
    if not res.consistent:
        report_conflict(
            st, msg.CANNOT_BE_RELATED.format(a=st.net.name(old.a), b=st.net.name(old.b)),
            res, old.prov, new.prov,
        )
        _detach(new)
        return
    joint = res.coset
    assert joint is not None
    keep, drop = old, new
    if len(new.cell.links) > 1 and len(old.cell.links) <= 1:
        # the tied link must stay: its cell is shared with other situations
        st.net.remove(old)
        st.net.put(new)
        keep, drop = new, old
        if new.a != old.a:
            joint = joint.inverse()
    d = joint.group.dim
    dk = keep.cell.coset.group.dim
    dd = drop.cell.coset.group.dim
    if d == dk and d == dd:
        _warn_redundant(st, new.prov)          # the same set twice: the later one adds nothing
    elif d == dk:
        _warn_redundant(st, drop.prov)
    elif d == dd:
        _warn_redundant(st, keep.prov)
    if d < dk:
        refine(st, keep, joint, Provenance("solution", (keep.cell.prov, drop.cell.prov)))
    if drop.cell is keep.cell:
        _detach(drop)   # one grasp seen twice on a pair; the final check tests it as stated
        return
    if len(drop.cell.links) > 1:
        _fold_cell(st, keep, drop)
    else:
        _detach(drop)


def refine(st: State, link: Link, coset: Coset, prov: Provenance) -> None:
    link.cell.coset = link.to_cell(coset)
    link.cell.prov = prov
    st.touch(link)


def _self_loop(st: State, link: Link) -> None:
    res = intersect(link.coset, rel.identity_link(), st.tol)
    st.counts["solution"] += 1
    link.cell.links.remove(link)
    if not res.consistent:
        report_conflict(st, msg.CANNOT_SATISFY_ITSELF.format(node=st.net.name(link.a)), res, link.prov)
        return
    if link.cell.links:  # a grasp cell: this view of it must hold at the identity
        assert res.coset is not None
        if res.coset.dim < link.cell.coset.dim:
            refine(st, link, res.coset, derived("solution", link.prov))  # touches the cell's other links
    else:
        _warn_redundant(st, link.prov)


def _detach(link: Link) -> None:
    if link in link.cell.links:
        link.cell.links.remove(link)


def _fold_cell(st: State, keep: Link, drop: Link) -> None:
    """Two grasp cells meet on one pair: express drop's cell through keep's and unify."""
    # On this pair both say b2a: keep.left @ K @ keep.right == D' where D' is drop's view.
    # drop's view (oriented like keep) = M(D); solve D = f(K) and re-point drop's links.
    eye = np.eye(4)
    kl = keep.left if keep.left is not None else eye
    kr = keep.right if keep.right is not None else eye
    dl = drop.left if drop.left is not None else eye
    dr = drop.right if drop.right is not None else eye
    if drop.a == keep.a:
        # dl D dr = kl K kr  ->  D = dl^-1 kl K kr dr^-1
        pre, post = np.linalg.inv(dl) @ kl, kr @ np.linalg.inv(dr)
    else:
        # (dl D dr)^-1 = kl K kr -> D = dl^-1 (kl K kr)^-1 dr^-1: not a left/right transport of K
        _detach(drop)   # not a left/right view of keep's cell; the final check tests it
        return
    _detach(drop)
    for lk in list(drop.cell.links):
        lk.left = (lk.left if lk.left is not None else eye) @ pre
        lk.right = post @ (lk.right if lk.right is not None else eye)
        lk.cell = keep.cell
        keep.cell.links.append(lk)
        st.touch(lk)
    drop.cell.links.clear()


# -- shortcuts: each gives what insert and solve_pair give -----------------------------------
def insert_fast(st: State, link: Link) -> None:
    """insert, with the network's bookkeeping inlined and a new link of its own met as a
    coset (`meet_private`) where its pair holds a link already."""
    if st.conflicts:
        return
    a, b = link.a, link.b
    if a == b:
        _self_loop(st, link)
        return
    net = st.net
    key = (a, b) if a < b else (b, a)
    old = net.links.get(key)
    if old is None:  # net.put, inlined (one call per stated link)
        net.links[key] = link
        net.connect(a, b)
        st.touch(link)
        return
    if (len(link.cell.links) <= 1 and link.cell is not old.cell
            and link.left is None and link.right is None):  # a link of its own: old is kept
        _detach(link)
        meet_private(st, old, link.coset if a == old.a else link.coset.inverse(), link.cell.prov)
        return
    solve_pair(st, old, link)


def insert_private(st: State, a: int, b: int, coset: Coset, prov: Provenance) -> None:
    """insert(st, new_link(a, b, Cell(coset, prov))) for a link of its own (no grasp cell):
    where the pair holds a link already, the new one would only be met and dropped, so it is
    met as a coset and never made."""
    if st.conflicts:
        return
    if a != b:
        links = st.net.links
        key = (a, b) if a < b else (b, a)
        old = links.get(key)
        if old is None:  # net.put and st.touch, inlined but for connect (one per stated or moved link)
            cell = Cell(coset, prov, [])
            link = Link(a, b, cell)
            cell.links.append(link)
            links[key] = link
            st.net.connect(a, b)
            st.changed[link] = None
            if coset.group.dim == 0:
                st.merge_queue.append(link)
            return
        meet_private(st, old, coset if a == old.a else coset.inverse(), prov)
        return
    cell = Cell(coset, prov, [])
    link = Link(a, b, cell)
    cell.links.append(link)
    _self_loop(st, link)


def meet_private(st: State, old: Link, c_new: Coset, new_prov: Provenance) -> None:
    """solve_pair(st, old, new) for a new link of its own whose coset, oriented like old,
    is c_new: old is kept (refined) and the new one dropped."""
    st.counts["solution"] += 1
    cell = old.cell
    own = old.left is None and old.right is None
    res = st.intersect(cell.coset if own else old.coset, c_new)
    if not res.consistent:
        report_conflict(
            st, msg.CANNOT_BE_RELATED.format(a=st.net.name(old.a), b=st.net.name(old.b)),
            res, old.prov, new_prov,
        )
        return
    joint = res.coset
    assert joint is not None
    d = joint.group.dim
    dk = cell.coset.group.dim
    dd = c_new.group.dim
    if d == dk:
        _warn_redundant(st, new_prov)          # the same set twice, or the new one adds nothing
    elif d == dd:
        _warn_redundant(st, cell.prov)
    if d < dk:
        prov = Provenance("solution", (cell.prov, new_prov))
        if own and len(cell.links) == 1:  # refine(st, old, joint, prov), inlined
            cell.coset = joint
            cell.prov = prov
            st.changed[old] = None
            if d == 0:
                st.merge_queue.append(old)
        else:
            refine(st, old, joint, prov)
