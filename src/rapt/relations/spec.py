"""The shape of a relation kind's definition: one `Variant` per pair of feature kinds.

A variant says, for one relation kind on one pair of feature kinds, everything every stage
needs: the DOF it leaves, its coset of the relative position (or that it is none), its
residual and the residual's derivatives. Residuals are written once, batched over a leading
axis n (the final check evaluates thousands at once; a single statement is n = 1):

    residual(Wa, Wb, p) -> (n, m)            Wa, Wb: (n, 4, 4) world frames of the features
    jacobian(Wa, Wb, p) -> (r, Ja, Jb, Jp)   r (n, m); Ja, Jb (n, m, 6) per spatial twist
                                             of each frame (see rapt.relations.geometry);
                                             Jp (n, m, k) per parameter

``p`` (n, k) holds the variant's scalar parameters (`param_names`: a shaft's radius, a face
offset), which ``params(fa, fb, offset)`` reads from one statement. A residual is zero exactly when the relation holds, keeps orientation signs (an
AGAINST written as a coplanarity would find mirror solutions), and its rows are lengths in
mm or dimensionless direction differences (~rad), as `length_rows` says.
"""
from __future__ import annotations

from dataclasses import field
from typing import Callable, Protocol

import numpy as np

from rapt.algebra import Coset
from rapt.records import record
from rapt.vocabulary import ActionKind, FeatureKind, RelationKind

__all__ = ["Variant", "RelationSpec", "ActionSpec", "ResidualFn", "JacobianFn", "CosetFn",
           "FeatureLike", "Jacobian"]

Jacobian = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]
ResidualFn = Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]
JacobianFn = Callable[[np.ndarray, np.ndarray, np.ndarray], Jacobian]
CosetFn = Callable[[np.ndarray, np.ndarray, tuple[float, ...]], Coset]


class FeatureLike(Protocol):
    """What a variant reads of a feature (rapt.model.Feature is one)."""

    @property
    def kind(self) -> FeatureKind: ...

    @property
    def radius(self) -> float | None: ...


# params(fa, fb, offset): the parameters of one statement, from its two features (in the
# variant's order) and its OFFSET distance (mm; None without one, or where it is not known)
ParamsFn = Callable[[FeatureLike, FeatureLike, "float | None"], tuple[float, ...]]


def _no_params(fa: FeatureLike, fb: FeatureLike, offset: float | None) -> tuple[float, ...]:
    return ()


@record(frozen=True, eq=False)
class Variant:
    """One relation kind on one (unordered) pair of feature kinds.

    ``first`` is the kind that must come first when the order matters (``ordered``: the face
    of AGAINST face/shaft); the formulas are written for that order, and a statement written
    the other way round is swapped before they are applied. ``coset(Fa, Fb, params)`` gives
    the coset of ``b2a`` from the two feature2body frames; None when the relation is no coset
    (it then goes to the numeric back end)."""

    kinds: frozenset[FeatureKind]
    first: FeatureKind
    dof: int
    length_rows: tuple[bool, ...]
    residual: ResidualFn
    jacobian: JacobianFn
    coset: CosetFn | None = None
    ordered: bool = False
    param_names: tuple[str, ...] = ()
    params: ParamsFn = _no_params

    @property
    def rows(self) -> int:
        return len(self.length_rows)

    def swapped(self, k1: FeatureKind, k2: FeatureKind) -> bool:
        """True when a statement on (k1, k2) must be swapped to this variant's order."""
        return self.ordered and k1 is not self.first and k2 is self.first


@record(frozen=True, eq=False)
class RelationSpec:
    """A relation kind: its keyword and its variants by feature-kind pair."""

    kind: RelationKind
    keyword: str
    variants: tuple[Variant, ...]
    _by_pair: dict[tuple[FeatureKind, FeatureKind], Variant] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        # both orders of every pair, looked up without making a set per question
        table = {(a, b): v for v in self.variants for a in v.kinds for b in v.kinds
                 if len(v.kinds) == 1 or a is not b}
        object.__setattr__(self, "_by_pair", table)

    def accepts(self, k1: FeatureKind, k2: FeatureKind) -> bool:
        return (k1, k2) in self._by_pair

    def variant(self, k1: FeatureKind, k2: FeatureKind) -> Variant:
        """The variant for features of kinds (k1, k2), in either order (KeyError if none)."""
        return self._by_pair[(k1, k2)]

    def dof_of(self, k1: FeatureKind, k2: FeatureKind) -> int:
        return self._by_pair[(k1, k2)].dof

    @property
    def pairs(self) -> frozenset[frozenset[FeatureKind]]:
        return frozenset(v.kinds for v in self.variants)

    def accepted_kinds(self) -> tuple[str, tuple[str, ...]]:
        """What it takes, for messages: ("pair", (A, B, C...)) a feature of kind A and one of B,
        C...; ("two", (A, B...)) any two of A, B...; ("same", (A,)) two of A; ("any", ())
        any two features; ("none", ()) no features (FIX / B)."""
        if not self.variants:
            return ("none", ())
        kinds = [k for k in FeatureKind if any(k in v.kinds for v in self.variants)]
        pairs = self.pairs
        if all(frozenset({a, b}) in pairs for a in kinds for b in kinds):
            if len(kinds) == len(FeatureKind):
                return ("any", ())
            return ("same", (kinds[0].value,)) if len(kinds) == 1 else ("two", tuple(k.value for k in kinds))
        common = [k for k in kinds if all(k in v.kinds for v in self.variants)]
        first = common[0]
        others = [k.value for k in kinds if frozenset({first, k}) in pairs and k is not first]
        if frozenset({first}) in pairs:
            others.insert(0, first.value)
        return ("pair", (first.value, *others))


# An action's residual on the mover's poses before and after, in the frame F of its feature:
#   residual(P0, P1, F, amount) -> (m,)    amount: mm or rad, None when unknown
#   jacobian(P0, P1, F, amount) -> (r, J0, J1, Ja)   J0, J1 (m, 6) per spatial twist; Ja (m,)
ActionResidualFn = Callable[[np.ndarray, np.ndarray, np.ndarray, "float | None"], np.ndarray]
ActionJacobianFn = Callable[[np.ndarray, np.ndarray, np.ndarray, "float | None"], Jacobian]
ActionCosetFn = Callable[[np.ndarray, "float | None"], Coset]


@record(frozen=True, eq=False)
class ActionSpec:
    """An action kind. ``moves`` is False for GRASP and RELEASE (they start a situation in
    which nothing has moved); ``coset`` None with ``moves`` is a free move (MOVE / B).
    ``unit`` is the unit of the amount as the language writes it ("mm", "deg") or None."""

    kind: ActionKind
    keyword: str
    moves: bool
    unit: str | None = None
    coset: ActionCosetFn | None = None
    residual: ActionResidualFn | None = None
    jacobian: ActionJacobianFn | None = None
    length_rows: Callable[[bool], tuple[bool, ...]] | None = None  # by whether the amount is known
    to_internal: Callable[[float], float] = float   # the amount as written -> mm or rad

    def amount(self, written: float | None) -> float | None:
        """The amount in the library's units (mm, rad), or None when unknown."""
        return None if written is None else self.to_internal(written)
