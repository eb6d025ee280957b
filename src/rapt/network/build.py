"""From a checked model to the network: one node per body instance, a link per statement.

- a relation in situation s links the two bodies' instances in s;
- an action from s to s+1 links the mover's two instances (MOVE free adds nothing);
- every body the action does not move gets an identity link s -> s+1;
- bodies carried by a GRASP get no action link: their holder-to-part pose is one
  unknown shared by every situation of the grasp (a tie), which moves them with
  their holder;
- FIX / B links the world to B's instance.
"""
from __future__ import annotations

import math

from rapt.algebra import relations as rel
from rapt.model import ActionKind, FeatureKind, Model, Relation, RelationKind
from rapt.model.model import Action, Feature
from rapt.network.graph import WORLD, Network, NonCoset, StatedLink
from rapt.network.provenance import Provenance, Source, statement


def _source(kind: str, item: Relation | Action) -> Source:
    return Source(kind, item.span.line, item.span.column, item.text)


class _CosetCache:
    """Each relation's coset; equal geometry gives the very same object (parts repeat in
    assemblies, and the reducer's intersection cache keys on object identity). A first
    level is keyed by object identity: the model shares one frame array among features of
    equal geometry, so most relations hit without reading the arrays' bytes. The identity
    keys stay valid: each entry keeps its arrays alive."""

    __slots__ = ("by_id", "by_value")

    def __init__(self) -> None:
        self.by_id: dict[tuple[object, ...], tuple[object, object, object]] = {}
        self.by_value: dict[tuple[object, ...], object] = {}

    def get(self, r: Relation, fa: Feature, fb: Feature):  # -> Coset | None
        A, B = fa.feature2body, fb.feature2body
        ka, kb = fa.kind, fb.kind
        key = (r.kind, ka, kb, id(A), id(B))  # the kinds hash by identity (rapt.model.kinds)
        hit = self.by_id.get(key)
        if hit is None:
            vkey = (r.kind, ka, kb, A.tobytes(), B.tobytes())
            if vkey not in self.by_value:
                self.by_value[vkey] = _relation_coset_of(r, ka, kb, A, B)
            hit = self.by_id[key] = (self.by_value[vkey], A, B)
        return hit[0]


def _relation_coset_of(r: Relation, ka: FeatureKind, kb: FeatureKind, A, B):  # type: ignore[no-untyped-def]
    kinds = {ka, kb}
    if r.kind is RelationKind.AGAINST:
        return rel.against_faces(A, B) if kinds == {FeatureKind.FACE} else None
    if r.kind is RelationKind.FITS:
        return rel.fits(A, B)
    if r.kind is RelationKind.COPLANAR:
        return rel.coplanar(A, B)
    if r.kind is RelationKind.COAXIAL:
        return rel.coaxial(A, B)
    if r.kind is RelationKind.PARLEL:
        return rel.parlel(A, B)
    if r.kind is RelationKind.FIX:
        return rel.fix(A, B)
    raise AssertionError(f"unhandled relation kind {r.kind}")


def grasp_periods(model: Model) -> list[tuple[str, str, int, int, Action]]:
    """(holder, part, first situation, last situation, grasp action) of every grasp."""
    last = len(model.situations) - 1
    open_: dict[tuple[str, str], Action] = {}
    periods: list[tuple[str, str, int, int, Action]] = []
    for act in model.actions:
        if act.kind is ActionKind.GRASP:
            assert act.other is not None
            open_[(act.body, act.other)] = act
        elif act.kind is ActionKind.RELEASE:
            assert act.other is not None
            g = open_.pop((act.body, act.other), None)
            if g is not None:
                periods.append((act.body, act.other, g.situation + 1, act.situation, g))
    for (h, p), g in open_.items():
        periods.append((h, p, g.situation + 1, last, g))
    return periods


def moved_together(actor: str, situation: int, periods: list[tuple[str, str, int, int, Action]]) -> set[str]:
    """The actor and everything grasp-linked to it in `situation` (grasps chain)."""
    edges: dict[str, set[str]] = {}
    for h, p, first, last, _ in periods:
        if first <= situation <= last:
            edges.setdefault(h, set()).add(p)
            edges.setdefault(p, set()).add(h)
    moved, todo = {actor}, [actor]
    while todo:
        for nxt in edges.get(todo.pop(), ()):
            if nxt not in moved:
                moved.add(nxt)
                todo.append(nxt)
    return moved


def _action_coset(model: Model, act: Action):  # -> Coset | None (None: free)
    if act.kind is ActionKind.MOVE:
        return None
    assert act.feature is not None
    F = model.feature(act.feature).feature2body
    if act.kind is ActionKind.MOVE_PARLEL:
        return rel.prismatic(F, act.amount)
    if act.kind is ActionKind.TWIST:
        return rel.twist(F, None if act.amount is None else math.radians(act.amount))
    raise AssertionError(f"unhandled action kind {act.kind}")


def build_network(model: Model) -> Network:
    net = Network()
    names = list(model.bodies)
    nsit = len(model.situations)
    for s in range(nsit):
        for b in names:
            net.add_node(b, s)
    node = net.node_of
    stated = net.stated
    add = stated.append
    cosets = _CosetCache()
    features = {name: body.features for name, body in model.bodies.items()}
    FIX_BODY = RelationKind.FIX_BODY
    # links that hold at the identity share one coset object (cosets are immutable values)
    ident = rel.identity_link()
    ident.rep.setflags(write=False)

    for i, r in enumerate(model.relations):
        sp = r.span
        prov = Provenance("statement", (), Source("relation", sp.line, sp.column, r.text))
        if r.kind is FIX_BODY:
            assert r.body is not None
            add(StatedLink(WORLD, node[(r.body, r.situation)], ident, prov))
            continue
        ra, rb = r.a, r.b
        assert ra is not None and rb is not None
        na, nb = node[(ra.body, r.situation)], node[(rb.body, r.situation)]
        fa = ra.resolved or features[ra.body][ra.feature]
        fb = rb.resolved or features[rb.body][rb.feature]
        coset = cosets.get(r, fa, fb)
        if coset is None:
            net.non_coset.append(NonCoset(i, na, nb, prov.source))  # type: ignore[arg-type]
        else:
            add(StatedLink(na, nb, coset, prov))  # type: ignore[arg-type]

    periods = grasp_periods(model)
    for t, (h, p, first, last, g) in enumerate(periods):
        src = Source("grasp", g.span.line, g.span.column, g.text)
        for s in range(first, last + 1):
            stated.append(StatedLink(node[(h, s)], node[(p, s)], rel.free(), statement(src), tie=t))

    for act in model.actions:
        k = act.situation
        src = _source("action", act)
        moving: set[str] = set()
        if act.kind not in (ActionKind.GRASP, ActionKind.RELEASE):
            moving = moved_together(act.body, k, periods)
            coset = _action_coset(model, act)
            if coset is not None:
                stated.append(StatedLink(node[(act.body, k)], node[(act.body, k + 1)], coset, statement(src)))
        stay = Source("identity", act.span.line, act.span.column, f"(stays put during: {act.text})")
        prov = statement(stay)
        for b in names:
            if b not in moving:
                add(StatedLink(node[(b, k)], node[(b, k + 1)], ident, prov))
    return net
