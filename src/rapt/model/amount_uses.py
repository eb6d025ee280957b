"""The model builder's amounts: their declarations and the uses that name them, OFFSET's
among them (only AGAINST and COPLANAR of two faces take one: `offset-kinds`).

`AmountUses.declare` takes `NAME = AMOUNT/ [value]`; `AmountUses.resolve` gives what a
place that takes an amount holds: a known number (a plain number, or `k*G + c` of a known
G evaluated), or the `AmountUse` of an unknown amount. A use that names no amount is
reported: `not-an-amount` for a point, vector or body, `unknown-amount` otherwise (with a
hint), nothing for a name whose declaration did not parse (rapt.model.broken).

>>> from rapt.diagnostics import Diagnostics
>>> from rapt.diagnostics.suggest import Suggester
>>> from rapt.model.broken import Unknowns
>>> from rapt.syntax import ast as A
>>> d = Diagnostics(); uses = AmountUses(d, {}, Unknowns(), Suggester())
>>> s = Span(1, 1, 1, 2)
>>> uses.declare(A.AmountDef(A.Name("G", s), A.Number(12.5, s), s, "G = AMOUNT/ 12.5"), True)
>>> uses.resolve(A.Use(A.Name("G", s), 2.0, -3.0, s))
(22.0, None, True)
>>> uses.resolve(A.Use(A.Name("GG", s), 1.0, 0.0, s)), d.items[0].message
((None, None, False), 'unknown amount GG; did you mean G?')
"""
from __future__ import annotations

from rapt.diagnostics import Diagnostics, Span
from rapt.diagnostics import codes as msg
from rapt.diagnostics.suggest import Suggester
from rapt.model.amounts import Amount, AmountUse
from rapt.model.broken import Unknowns
from rapt.syntax import ast as A
from rapt.vocabulary import FeatureKind, RelationKind

__all__ = ["AmountUses", "Resolved", "a_what"]

# the relations that take `, OFFSET, d` (between two faces)
_OFFSET_KINDS = frozenset({RelationKind.AGAINST, RelationKind.COPLANAR})
# (the known value or None, the use of an unknown amount or None, False when reported)
Resolved = tuple["float | None", "AmountUse | None", bool]


def a_what(what: str) -> str:
    """A kind of top-level name with its article, for messages: "a point", "an amount"."""
    return ("an " if what[0] in "aeiou" else "a ") + what


class AmountUses:
    """The amounts declared so far (`amounts`, in declaration order: the model's) and the
    check of each use. `top_names` is the builder's namespace of points, vectors, bodies
    and amounts (name -> (what, span)), read for `not-an-amount`."""

    __slots__ = ("diags", "top_names", "unknown", "suggest", "amounts")

    def __init__(self, diags: Diagnostics, top_names: dict[str, tuple[str, Span]], unknown: Unknowns,
                 suggest: Suggester) -> None:
        self.diags = diags
        self.top_names = top_names
        self.unknown = unknown
        self.suggest = suggest
        self.amounts: dict[str, Amount] = {}

    def declare(self, s: A.AmountDef, unique: bool) -> None:
        """An AMOUNT/ statement whose name the builder declared (`unique`: the first of it)."""
        if unique:
            value = None if s.value is None else s.value.value
            self.amounts[s.name.text] = Amount(s.name.text, value, s.name.span)

    def known(self, a: A.Amount | None) -> bool:
        """True if the amount `a` names (if any) is declared by now: a use waits until it is."""
        if a is None or isinstance(a, A.Number):
            return True
        return a.amount.text in self.amounts

    def offset(self, relation: RelationKind, a: A.Amount, k1: FeatureKind, k2: FeatureKind) -> Resolved:
        """The OFFSET `a` of a relation between features of kinds k1 and k2: `resolve(a)`, or
        `offset-kinds` unless it is AGAINST or COPLANAR of two faces."""
        if relation not in _OFFSET_KINDS or k1 is not FeatureKind.FACE or k2 is not FeatureKind.FACE:
            self.diags.error(msg.OFFSET_KINDS, a.span, relation=relation.value, kind1=k1.value, kind2=k2.value)
            return None, None, False
        return self.resolve(a)

    def resolve(self, a: A.Amount) -> Resolved:
        """What stands at a place that takes an amount (see the module's text)."""
        if isinstance(a, A.Number):
            return a.value, None, True
        name = a.amount.text
        decl = self.amounts.get(name)
        if decl is None:
            if name not in self.unknown.names:
                what = self.top_names.get(name)
                if what is not None:
                    self.diags.error(msg.NOT_AN_AMOUNT, a.amount.span, name=name, what=a_what(what[0]))
                else:
                    self.diags.error(msg.UNKNOWN_AMOUNT, a.amount.span, name=name,
                                     hint=self.suggest(name, self.amounts))
            return None, None, False
        if decl.value is not None:
            return a.scale * decl.value + a.offset, None, True
        return None, AmountUse(name, a.scale, a.offset, a.span), True
