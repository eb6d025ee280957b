"""`NAME = COPY/ SOURCE`: a new body with the source body's features.

A COPY/ of a body that is declared nowhere is `unknown-body`; copies that copy each other
round a circle are `circular-definition`; the copy's name is then unknown, not reported
again where it is named (as after a statement that did not parse).

The copy's features have the source's names, kinds, radii and the very same read-only
feature2body arrays (so downstream, the network's coset cache shares the cosets of their
relations by identity); their `body` is the copy. Their spans are the source's feature
declarations (where the geometry is written); the copy's own span is its name's.

>>> import numpy as np
>>> from rapt.vocabulary import FeatureKind
>>> s = Span(1, 1, 1, 2)
>>> T = np.eye(4); T.flags.writeable = False
>>> plate = Body("PLATE", {"TOP": Feature("TOP", FeatureKind.FACE, "PLATE", T, None, s)}, s)
>>> c = copy_body(plate, "PLATE2", s)
>>> c.copy_of, c.features["TOP"].body, c.features["TOP"].feature2body is T
('PLATE', 'PLATE2', True)
"""
from __future__ import annotations

from typing import Callable

from rapt.diagnostics import Diagnostics, Span
from rapt.diagnostics import codes as msg
from rapt.model.broken import Unknowns
from rapt.model.model import Body, Feature, FeatureTable
from rapt.syntax import ast as A

__all__ = ["Copies", "copy_body"]


def copy_body(source: Body, name: str, span: Span) -> Body:
    """The body `name` (declared at `span`) made of `source`'s features."""
    made = tuple(Feature(f.name, f.kind, name, f.feature2body, f.radius, f.span) for f in source.features.values())
    table = source.features
    if isinstance(table, FeatureTable):   # the same index (name -> position): no dict per copy
        return Body(name, table.remade(made), span, source.name)
    return Body(name, {f.name: f for f in made}, span, source.name)


class Copies:
    """The model builder's COPY/ statements: each copy is made as soon as its source body
    is built (into `bodies`, the builder's), the others wait for `finish`. A copy may name a
    body declared further down, or another copy."""

    __slots__ = ("bodies", "unknown", "body_ref", "waiting")

    def __init__(self, bodies: dict[str, Body], unknown: Unknowns, body_ref: Callable[[A.Name], object]) -> None:
        self.bodies = bodies
        self.unknown = unknown
        self.body_ref = body_ref     # looks a body up, reporting it unknown (with a hint)
        self.waiting: list[tuple[A.CopyDef, bool]] = []

    def take(self, s: A.CopyDef, unique: bool) -> None:
        """`s`, whose name the builder declared (`unique`: the first of that name)."""
        source = self.bodies.get(s.source.text)
        if source is None:
            self.waiting.append((s, unique))
        elif unique:
            name = s.name.text
            self.bodies[name] = copy_body(source, name, s.name.span)
            u = self.unknown   # the source's features whose lines did not parse are the copy's too
            if source.name in u.incomplete:
                u.incomplete.add(name)
            u.features.update([(name, f) for b, f in u.features if b == source.name] if u.features else ())

    def finish(self, diags: Diagnostics) -> None:
        """The copies still waiting, once every block is built: in passes, each making those
        whose source is built by now, until no pass makes one. What is left copies an
        unknown body (reported as `body_ref` does), or copies round a circle."""
        waiting = self.waiting
        while waiting:
            left = [(s, unique) for s, unique in waiting if s.source.text not in self.bodies]
            if len(left) == len(waiting):
                break
            for s, unique in waiting:
                if s.source.text in self.bodies:
                    self.take(s, unique)
            waiting = left
        copies = {s.name.text for s, _ in waiting}
        for s, _ in waiting:
            self.unknown.names.add(s.name.text)   # what names it is not reported as unknown
            if s.source.text in copies:
                diags.error(msg.CIRCULAR_DEFINITION, s.source.span, name=s.name.text)
            else:
                self.body_ref(s.source)
        self.waiting = []
