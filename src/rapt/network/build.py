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

import numpy as np

from rapt.algebra import Coset
from rapt.algebra import relations as rel
from rapt.model import Model, Relation, RelationKind
from rapt.model.grasps import grasp_periods, moved_together
from rapt.model.model import Action, Feature
from rapt.relations import ACTIONS, RELATIONS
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
        self.by_id: dict[tuple[object, ...], tuple[Coset | None, np.ndarray, np.ndarray]] = {}
        self.by_value: dict[tuple[object, ...], Coset | None] = {}

    def get(self, r: Relation, fa: Feature, fb: Feature) -> Coset | None:
        """The coset of b2a that r states, or None when its kind on these features is none."""
        A, B = fa.feature2body, fb.feature2body
        ka, kb = fa.kind, fb.kind
        d = r.offset   # a face offset moves the coset: it is part of the key
        key = (r.kind, ka, kb, id(A), id(B), d)  # the kinds hash by identity (rapt.vocabulary)
        hit = self.by_id.get(key)
        if hit is None:
            vkey = (r.kind, ka, kb, A.tobytes(), B.tobytes(), d)
            if vkey not in self.by_value:
                variant = RELATIONS[r.kind].variant(ka, kb)
                self.by_value[vkey] = None if variant.coset is None else variant.coset(A, B,
                                                                                      variant.params(fa, fb, d))
            hit = self.by_id[key] = (self.by_value[vkey], A, B)
        return hit[0]


def _action_coset(model: Model, act: Action) -> Coset | None:
    """The coset of the mover's after2before; None for a free move."""
    spec = ACTIONS[act.kind]
    if spec.coset is None:
        return None
    assert act.feature is not None
    return spec.coset(model.feature(act.feature).feature2body, spec.amount(act.amount))


def build_network(model: Model) -> Network:
    """One node per body instance and a stated link per relation, action and implied identity."""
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
            assert prov.source is not None
            net.non_coset.append(NonCoset(i, na, nb, prov.source))
        else:
            add(StatedLink(na, nb, coset, prov))

    periods = grasp_periods(model)
    for t, (h, p, first, last, g) in enumerate(periods):
        src = Source("grasp", g.span.line, g.span.column, g.text)
        for s in range(first, last + 1):
            stated.append(StatedLink(node[(h, s)], node[(p, s)], rel.free(), statement(src), tie=t))

    for act in model.actions:
        k = act.situation
        src = _source("action", act)
        moving: set[str] = set()
        if ACTIONS[act.kind].moves:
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
