"""From the AST to the checked `Model`, reporting every problem it finds.

A name may be used before the line that defines it. Statements are taken in
source order (`ModelBuilder`, which can be fed while the parser reads, so the
tree of a large program never exists whole): relations belong to the current
situation, each action ends it.

>>> from rapt.diagnostics import Diagnostics
>>> from rapt.syntax import parse
>>> d = Diagnostics()
>>> m = build_model(parse("B = BODY/\\n F = FACE/ 0,0,0, 0,0,1\\nTERBOD\\nFIX / B\\nMOVE / B\\n", d), d)
>>> [s.name for s in m.situations], m.relations[0].text, m.actions[0].situation
(['S0', 'S1'], 'FIX / B', 0)
"""
from __future__ import annotations

from typing import Iterable

import numpy as np

from rapt.diagnostics import Diagnostics, Severity, Span
from rapt.diagnostics import codes as msg
from rapt.diagnostics.core import line_bits, packed_span
from rapt.diagnostics.suggest import Suggester
from rapt.model import frames, robots
from rapt.model.amount_uses import AmountUses, a_what
from rapt.model.broken import DECLARING, Unknowns
from rapt.model.copies import Copies
from rapt.model.holding import Holding
from rapt.relations import RELATIONS, RelationSpec
from rapt.vocabulary import ActionKind, FeatureKind, RelationKind
from rapt.model.model import Action, Body, Feature, FeatureRef, FeatureTable, Model, Relation, Situation
from rapt.model.toler import first_relation, toler_decl
from rapt.syntax import ast as A
from rapt.syntax.words import DIRECTION_NAME as _DIRECTION_NAME

_RADIUS_TOL = 1e-9
_FRAMES_KEPT = 1 << 16
_BLOCKS_KEPT = 1 << 12
# name, kind, feature2body, radius, and the column bits of its name's span (Span.columns)
_MadeFeature = tuple[str, FeatureKind, np.ndarray, "float | None", int]
_IDENTITY = np.eye(4)
_IDENTITY.flags.writeable = False


class ModelBuilder:
    """Builds the model from top-level statements taken one at a time, in source order.

    A body is built as soon as its block is taken, and a relation or action checked as
    soon as the bodies it names are built, so the parser's nodes need not outlive their
    statement: a large program is never held as a whole tree and as a model at once.
    What names something declared further down (the language allows that) waits:
    a body whose points are not all defined yet until `finish`, and a statement whose
    bodies are not built yet, with every statement after it (actions are checked in
    order), until `finish`. The result is the same as taking declarations first.
    """

    def __init__(self, diags: Diagnostics) -> None:
        self.diags = diags
        self.geometry: dict[str, A.GeometryDef] = {}
        self.top_names: dict[str, tuple[str, Span]] = {}   # name -> (what, span)
        self.bodies: dict[str, Body] = {}     # built, by name (the first declaration of each)
        self.body_order: list[str] = []       # body names in declaration order
        self.waiting_bodies: list[tuple[A.BodyDecl, bool]] = []
        self.waiting: list[A.Statement | A.RelationLine] = []  # relations, actions, SITU waiting for a body
        self.situation = 0
        self.situ_names: dict[int, tuple[str, Span, Span]] = {}  # index -> (name, SITU span, name span)
        self.unknown = Unknowns()             # what statements that did not parse leave unknown
        self.suggest = Suggester()            # "did you mean" hints, within a budget per run
        self.holding = Holding(diags, self.unknown, self.body_ref)   # who holds what (GRASP, RELEASE)
        self.amounts = AmountUses(diags, self.top_names, self.unknown, self.suggest)
        self.copies = Copies(self.bodies, self.unknown, self.body_ref)
        self.toler: Span | None = None        # the first TOLER/ statement (or one that did not parse)
        self.first_relation: Span | None = None   # of those taken in their turn (TOLER/ comes before)
        self.model = Model(amounts=self.amounts.amounts)
        self.tool_statements: list[A.ToolStmt] = []
        # (point, direction, refdir) -> the read-only frame, shared by features of equal
        # geometry (an assembly repeats its parts); cleared when it grows past _FRAMES_KEPT.
        self.frames: dict[tuple[object, ...], np.ndarray] = {}
        # the shapes of a block's lines -> its features' index (name -> position) and their
        # (name, kind, frame, radius, name columns), for blocks built without a diagnostic;
        # cleared past _BLOCKS_KEPT
        self.blocks: dict[tuple[A.LineShape, ...], tuple[dict[str, int], tuple[_MadeFeature, ...]]] = {}

    # --- taking statements -------------------------------------------------------
    def take(self, s: A.Statement | A.RelationLine) -> None:
        t = type(s)
        if t is A.RelationLine or t is A.RelationStmt or t is A.ActionStmt:   # most statements: first
            if self.waiting or not self.ready(s):
                self.waiting.append(s)
            else:
                self.statement(s)
        elif isinstance(s, A.BodyDecl):
            unique = self.declare(s.name, "body")
            if unique:
                self.body_order.append(s.name.text)
            if self.resolvable(s):
                self.add_body(s, unique)
            else:
                self.waiting_bodies.append((s, unique))
        elif isinstance(s, A.GeometryDef):
            if self.declare(s.name, s.kind.value.lower()):
                self.geometry[s.name.text] = s
        elif type(s) is A.Broken and s.what in DECLARING:
            self.unknown.declare(s)
        elif isinstance(s, A.RobotDecl):
            robots.take_robot(self, s)
        elif isinstance(s, A.ToolStmt):
            self.tool_statements.append(s)   # checked in finish: it may name later bodies
        elif isinstance(s, A.AmountDef):
            self.amounts.declare(s, self.declare(s.name, "amount"))
        elif isinstance(s, A.CopyDef):
            unique = self.declare(s.name, "body")
            if unique:
                self.body_order.append(s.name.text)
            self.copies.take(s, unique)
        elif isinstance(s, A.TolerStmt):
            decl = toler_decl(s, self.toler, self.first_relation or first_relation(self.waiting), self.diags)
            self.toler, self.model.tolerance = self.toler or s.span, self.model.tolerance or decl
        elif type(s) is A.Broken and s.what is A.Broke.TOLER:
            self.toler = self.toler or s.span
        elif self.waiting or not self.ready(s):
            self.waiting.append(s)
        else:
            self.statement(s)

    def finish(self) -> Model:
        """The model of every statement taken (errors went to `diags`)."""
        for g in self.geometry.values():
            value = self.resolve(g.value, g.kind.value.lower())
            if g.kind is A.GeometryKind.VECTOR and value is not None and frames.is_zero(value):
                self.diags.error(msg.ZERO_VECTOR, _span(g.value), what=f"the vector {g.name.text}")
        for decl, unique in self.waiting_bodies:
            self.add_body(decl, unique)
        self.copies.finish(self.diags)
        robots.no_copies_of_robots(self)
        for s in self.waiting:
            self.statement(s)
        robots.finish_tools(self, self.tool_statements)
        bodies = self.bodies
        self.model.bodies = {name: bodies[name] for name in self.body_order if name in bodies}
        self.name_situations()
        return self.model

    def declare(self, name: A.Name, what: str) -> bool:
        prev = self.top_names.get(name.text)
        if prev is not None:
            self.diags.report(Severity.ERROR, msg.DUPLICATE_NAME, name.span,
                              notes=((msg.FIRST_DEFINED_AS.format(name=name.text, what=a_what(prev[0])), prev[1]),),
                              what=what, name=name.text, line=prev[1].line)
            return False
        self.top_names[name.text] = (what, name.span)
        return True

    def add_body(self, decl: A.BodyDecl, unique: bool) -> None:
        body = self.body(decl)  # a duplicate's features are still checked
        if unique:
            self.bodies[decl.name.text] = body

    def resolvable(self, decl: A.BodyDecl) -> bool:
        """True if every point and vector of the block is known now."""
        if _shapes(decl) is not None:
            return True  # fast-path lines: numbers only
        for f in decl.features:
            if type(f.point) is not A.Triple and not self.known(f.point):
                return False
            if f.direction is not None and type(f.direction) is not A.Triple and not self.known(f.direction):
                return False
            if f.refdir is not None and type(f.refdir) is not A.Triple and not self.known(f.refdir):
                return False
        return True

    def known(self, v: A.Vec) -> bool:
        seen: set[str] = set()
        while isinstance(v, A.Name):
            d = self.geometry.get(v.text)
            if d is None or v.text in seen:
                return False
            seen.add(v.text)
            v = d.value
        return True

    def ready(self, s: A.Statement | A.RelationLine) -> bool:
        """True if every body `s` names is built."""
        built = self.bodies
        if type(s) is A.RelationLine:
            return s.body_a in built and s.body_b in built
        if isinstance(s, A.RelationStmt):
            if s.body is not None:
                return s.body.text in built
            return s.a is not None and s.b is not None and s.a.body.text in built and s.b.body.text in built \
                and (s.offset is None or self.amounts.known(s.offset))
        if isinstance(s, A.ActionStmt):
            if s.body.text not in built or (s.feature is not None and s.feature.body.text not in built):
                return False
            other, amount = s.other, s.amount
            if other is not None and (other.text not in built or s.more_parts
                                      and not all(p.text in built for p in s.more_parts)):
                return False
            return amount is None or type(amount) is A.Number or self.amounts.known(amount)
        return True

    def resolve(self, v: A.Vec, what: str) -> tuple[float, float, float] | None:
        """The three numbers of a point or vector, or None (reported)."""
        seen: set[str] = set()
        while isinstance(v, A.Name):
            d = self.geometry.get(v.text)
            if d is None:
                if v.text in self.unknown.names:
                    return None
                if v.text in self.top_names:
                    hint = msg.NOT_A_VECTOR.format(name=v.text, what=a_what(self.top_names[v.text][0]))
                else:
                    hint = self.suggest(v.text, self.geometry)
                self.diags.error(msg.UNKNOWN_NAME, v.span, what=what, name=v.text, hint=hint)
                return None
            if v.text in seen:
                self.diags.error(msg.CIRCULAR_DEFINITION, v.span, name=v.text)
                return None
            seen.add(v.text)
            v = d.value
        x, y, z = v.values
        return (float(x), float(y), float(z))

    def zero_vector_name(self, v: A.Vec) -> bool:
        """True if `v` names a VECTOR, whose zero value was reported at its definition."""
        return isinstance(v, A.Name) and v.text in self.geometry \
            and self.geometry[v.text].kind is A.GeometryKind.VECTOR

    def body(self, decl: A.BodyDecl) -> Body:
        """The body of a block. A block textually equal to one built before without a
        diagnostic (the same feature lines, see `A.Features.shapes`) is made from that
        one's features: the same names, kinds, frames and radii, at its own lines."""
        shapes = _shapes(decl)
        if shapes is None:
            return self.checked_body(decl)
        made = self.blocks.get(shapes)
        if made is not None:
            index, template = made
            name = decl.name.text
            features = tuple(Feature(fname, kind, name, T, radius, packed_span(line_bits(line) | columns))
                             for (fname, kind, T, radius, columns), line in zip(template, decl.features.lines))
            return Body(name, FeatureTable(index, features), decl.name.span)
        reported = len(self.diags.items)
        body = self.checked_body(decl)
        if len(self.diags.items) == reported and len(body.features) == len(shapes):
            if len(self.blocks) >= _BLOCKS_KEPT:
                self.blocks.clear()
            self.blocks[shapes] = ({f: i for i, f in enumerate(body.features)},
                                   tuple((f.name, f.kind, f.feature2body, f.radius,
                                          f.span.columns)
                                         for f in body.features.values()))
        return body

    def checked_body(self, decl: A.BodyDecl) -> Body:
        features: dict[str, Feature] = {}
        first_span: dict[str, Span] = {}
        for f in decl.features:
            feature = self.feature(decl.name.text, f)
            if f.name.text in features:
                first = first_span[f.name.text]
                self.diags.report(Severity.ERROR, msg.DUPLICATE_NAME, f.name.span,
                                  notes=((msg.FIRST_DEFINED.format(name=f.name.text), first),), what="feature",
                                  name=f"{f.name.text} OF {decl.name.text}", line=first.line)
                continue
            first_span[f.name.text] = f.name.span
            features[f.name.text] = feature
        return Body(decl.name.text, features, decl.name.span)

    def feature(self, body: str, f: A.FeatureDecl) -> Feature:
        """The feature with its frame; on bad geometry, reported, with an identity frame."""
        p, d = f.point, f.direction
        if f.refdir is None and type(p) is A.Triple and (d is None or type(d) is A.Triple):
            T = self.frames.get((p.values, None if d is None else d.values, None))
            if T is not None:  # the same numbers made a valid frame before
                return Feature(f.name.text, f.kind, body, T, self.radius(f), f.name.span)
        point = self.resolve(f.point, "point")
        ok = point is not None
        direction = None
        if f.direction is not None:
            dname = _DIRECTION_NAME[f.kind]
            direction = self.resolve(f.direction, "vector")
            if direction is not None and frames.is_zero(direction):
                if not self.zero_vector_name(f.direction):
                    self.diags.error(msg.ZERO_VECTOR, _span(f.direction), what=f"the {dname} of {f.name.text}")
                direction = None
            ok = ok and direction is not None
        refdir = None
        if f.refdir is not None:
            refdir = self.resolve(f.refdir, "vector")
            if f.kind is FeatureKind.VERTEX:
                self.diags.error(msg.REFDIR_ON_VERTEX, _span(f.refdir), feature=f.name.text)
                refdir = None
            elif refdir is not None and frames.is_zero(refdir):
                if not self.zero_vector_name(f.refdir):
                    self.diags.error(msg.ZERO_VECTOR, _span(f.refdir), what=f"the REFDIR of {f.name.text}")
                refdir = None
            elif refdir is not None and direction is not None and frames.refdir_parallel(refdir, direction):
                self.diags.error(msg.REFDIR_PARALLEL, _span(f.refdir), feature=f.name.text,
                                 axis=_DIRECTION_NAME[f.kind])
                refdir = None
            ok = ok and refdir is not None
        T = self.frame(point, direction, refdir) if ok and point is not None else _IDENTITY
        return Feature(f.name.text, f.kind, body, T, self.radius(f), f.name.span)

    def radius(self, f: A.FeatureDecl) -> float | None:
        if f.radius is None:
            return None
        radius = f.radius.value
        if not radius > 0:
            self.diags.error(msg.BAD_RADIUS, f.radius.span, value=A.format_number(radius))
        return radius

    def frame(self, point: frames.Vec3, direction: frames.Vec3 | None, refdir: frames.Vec3 | None) -> np.ndarray:
        key = (point, direction, refdir)
        T = self.frames.get(key)
        if T is None:
            if len(self.frames) >= _FRAMES_KEPT:
                self.frames.clear()
            T = frames.feature2body(point, direction, refdir)
            T.flags.writeable = False
            self.frames[key] = T
        return T

    # --- references -------------------------------------------------------------
    def body_ref(self, name: A.Name) -> Body | None:
        b = self.bodies.get(name.text)
        if b is None:
            if name.text in self.unknown.names:
                return None
            other = self.top_names.get(name.text)
            if other is not None and other[0] != "body":   # a point, vector or amount
                hint = msg.NOT_A_BODY.format(name=name.text, what=a_what(other[0]))
            else:
                hint = self.suggest(name.text, self.bodies)
            self.diags.error(msg.UNKNOWN_BODY, name.span, name=name.text, hint=hint)
        return b

    def feature_ref(self, ref: A.FeatureRef) -> Feature | None:
        b = self.body_ref(ref.body)
        if b is None:
            return None
        f = b.features.get(ref.feature.text)
        if f is None:
            if self.unknown.feature(b.name, ref.feature.text):
                return None
            hint = self.suggest(ref.feature.text, b.features)
            self.diags.error(msg.UNKNOWN_FEATURE, ref.feature.span, body=b.name, name=ref.feature.text, hint=hint)
        return f

    # --- statements --------------------------------------------------------------
    def statement(self, s: A.Statement | A.RelationLine) -> None:
        """A relation, action or SITU, in source order, all its bodies known or never to be."""
        if isinstance(s, (A.RelationStmt, A.RelationLine)):
            if self.first_relation is None:
                self.first_relation = s.span
            r = self.relation(s, self.situation)
            if r is not None:
                self.model.relations.append(r)
        elif isinstance(s, A.ActionStmt):
            a = self.action(s, self.situation)
            if a is not None:
                self.model.actions.append(a)
            else:  # keep actions[i].situation == i for later stages
                self.model.actions.append(Action(s.kind, self.situation, s.body.text, None, None, None,
                                                 s.span, s.text))
            self.situation += 1
        elif isinstance(s, A.SituStmt):
            self.situ(s, self.situation, self.situ_names)
        elif isinstance(s, A.Broken) and self.unknown.act(s):
            # a broken action ends its situation all the same; a placeholder keeps
            # actions[i].situation == i (there is no model to read it: there are errors)
            self.model.actions.append(Action(ActionKind.MOVE, self.situation, "", None, None, None, s.span, ""))
            self.situation += 1

    def name_situations(self) -> None:
        names = self.situ_names
        explicit = {n: i for i, (n, _, _) in names.items()}
        for i in range(self.situation + 1):
            if i in names:
                name, span, _ = names[i]
                self.model.situations.append(Situation(i, name, span))
            else:
                default = f"S{i}"
                if default in explicit and self.unknown.numbering_known:
                    j = explicit[default]
                    self.diags.error(msg.DUPLICATE_SITU, names[j][2], name=default, index=i)
                self.model.situations.append(Situation(i, default, None))

    def situ(self, s: A.SituStmt, situation: int, names: dict[int, tuple[str, Span, Span]]) -> None:
        if situation in names:
            if self.unknown.numbering_known:
                self.diags.error(msg.SITU_RENAMED, s.name.span, index=situation, name=names[situation][0])
            return
        for i, (n, _, _) in names.items():
            if n == s.name.text:
                self.diags.error(msg.DUPLICATE_SITU, s.name.span, name=n, index=i)
                return
        names[situation] = (s.name.text, s.span, s.name.span)

    def relation(self, s: A.RelationStmt | A.RelationLine, situation: int) -> Relation | None:
        fa = fb = None
        if type(s) is A.RelationLine:  # by name; its nodes are made only to report a problem
            ba, bb = self.bodies.get(s.body_a), self.bodies.get(s.body_b)
            if ba is not None and bb is not None:
                fa, fb = ba.features.get(s.feature_a), bb.features.get(s.feature_b)
        elif s.kind is RelationKind.FIX_BODY:
            assert s.body is not None
            if self.body_ref(s.body) is None:
                return None
            return Relation(s.kind, situation, None, None, s.body.text, s.span, s.text)
        if fa is None or fb is None:
            fa, fb = self.feature_ref(s.a), self.feature_ref(s.b)  # type: ignore[arg-type]
            if fa is None or fb is None:
                return None
        spec = RELATIONS[s.kind]
        bad = False
        if not spec.accepts(fa.kind, fb.kind):
            self.diags.error(msg.BAD_FEATURE_KINDS, s.span, relation=s.kind.value, kind1=fa.kind.value,
                             kind2=fb.kind.value, hint=msg.ACCEPTED_KINDS.format(kinds=_takes(spec)))
            bad = True
        if fa.body == fb.body:
            assert s.b is not None
            self.diags.error(msg.SAME_BODY, s.b.span, relation=s.kind.value, body=fa.body)
            bad = True
        if not bad and s.kind is RelationKind.FITS:
            assert fa.radius is not None and fb.radius is not None
            if not (fa.radius > 0 and fb.radius > 0):  # bad-radius, reported at the feature
                bad = True
            elif fa.radius != fb.radius and abs(fa.radius - fb.radius) > max(
                    _RADIUS_TOL * max(1.0, abs(fa.radius), abs(fb.radius)),
                    self.model.tolerance.length if self.model.tolerance else 0.0):
                # radii that differ by less than TOLER/'s length are equal
                self.diags.error(msg.RADIUS_MISMATCH, s.span, f1=f"{fa.name} OF {fa.body}",
                                 r1=A.format_number(fa.radius), f2=f"{fb.name} OF {fb.body}",
                                 r2=A.format_number(fb.radius))
                bad = True
        offset = use = None
        if s.offset is not None and not bad:
            offset, use, ok = self.amounts.offset(s.kind, s.offset, fa.kind, fb.kind)
            bad = not ok
        if bad:
            return None
        return Relation(s.kind, situation, FeatureRef(fa.body, fa.name, fa), FeatureRef(fb.body, fb.name, fb),
                        None, s.span, s.text, offset, use)

    def action(self, s: A.ActionStmt, situation: int) -> Action | None:
        body = self.body_ref(s.body)
        if s.kind in (ActionKind.GRASP, ActionKind.RELEASE):
            return self.holding.action(s, situation, body)
        ref = None
        if s.feature is not None:
            f = self.feature_ref(s.feature)
            if f is None or body is None:
                return None
            if f.body != body.name:
                self.diags.error(msg.FOREIGN_FEATURE, s.feature.span, action=s.kind.value.split("_")[0],
                                 body=body.name, feature=f.name, owner=f.body)
                return None
            ref = FeatureRef(f.body, f.name, f)
        if body is None:
            return None
        a = s.amount
        if a is None or type(a) is A.Number:   # no amount, or a number: no amount to look up
            return Action(s.kind, situation, body.name, ref, None if a is None else a.value, None, s.span, s.text)
        amount, use, ok = self.amounts.resolve(a)
        if not ok:
            return None
        return Action(s.kind, situation, body.name, ref, amount, None, s.span, s.text, (), use)


def _takes(spec: RelationSpec) -> str:
    """What a relation takes, in words, from its variants (e.g. "FITS takes a SHAFT and a HOLE")."""
    shape, kinds = spec.accepted_kinds()
    word = spec.keyword
    if shape == "pair":
        first, *others = kinds
        rest = others[0] if len(others) == 1 else ", ".join(others[:-1]) + " or " + others[-1]
        return msg.TAKES_PAIR.format(relation=word, first=first, others=rest)
    if shape == "same":
        return msg.TAKES_SAME.format(relation=word, kind=kinds[0])
    if shape == "two":
        return msg.TAKES_TWO.format(relation=word, kinds=", ".join(kinds))
    return msg.TAKES_ANY.format(relation=word)


def _shapes(decl: A.BodyDecl) -> tuple[A.LineShape, ...] | None:
    features = decl.features
    return features.shapes if type(features) is A.Features else None


def _span(v: A.Vec) -> Span:
    return v.span


def build_model(program: A.Program | Iterable[A.Statement], diags: Diagnostics) -> Model | None:
    """The model of the statements, or None when building it reported an error."""
    b = ModelBuilder(diags)
    errors_before = len(diags.errors)
    for s in program.statements if isinstance(program, A.Program) else program:
        b.take(s)
    model = b.finish()
    if len(diags.errors) > errors_before:
        return None
    return model
