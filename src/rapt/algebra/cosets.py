"""Cosets H a: the set of relative positions one link of the network allows.

``Coset(group, rep)`` is ``{h @ rep : h in group}``; the group is expressed in the frame
the relative position maps into (for ``b2a``, a's body frame).

>>> from .subgroups import planar
>>> c = Coset(planar((0, 0, 1)), translation((0, 0, 5)))
>>> c.dim, c.contains(translation((3, 4, 5)))
(3, True)
"""
from __future__ import annotations


import numpy as np

from . import _vec as V
from rapt.constructors import fast_constructor
from .subgroups import Subgroup, join, split
from .tolerance import DEFAULT_TOL, Tolerance
from .transforms import ArrayLike, inverse, translation

from rapt.records import record

__all__ = ["Coset"]


def _mul_inv(T: np.ndarray, a: np.ndarray) -> tuple[V.Mat, V.Vec]:
    """T @ a^-1 as (rotation, translation) tuples."""
    RT, tT = split(T)
    Ra, ta = split(a)
    R = V.matmul_t(RT, Ra)
    return R, V.sub(tT, V.matvec(R, ta))


@record(frozen=True, eq=False, slots=True)
class Coset:
    """The right coset ``group @ rep``; ``rep`` is one member (4x4)."""

    group: Subgroup
    rep: np.ndarray

    def __post_init__(self) -> None:
        # Cheap shape check only: cosets are built in the inner loop; frames are validated
        # where they enter (rapt.algebra.relations, transforms.check_transform).
        if getattr(self.rep, "shape", None) != (4, 4):
            raise ValueError(f"coset representative must be 4x4, got {getattr(self.rep, 'shape', None)}")

    @property
    def dim(self) -> int:
        return self.group.dim

    def contains(self, T: np.ndarray, tol: Tolerance = DEFAULT_TOL) -> bool:
        """T @ rep^-1 is in the group within tol."""
        return self.group._contains(*_mul_inv(T, self.rep), tol)

    def project(self, T: np.ndarray) -> np.ndarray:
        """A member near T: the group member nearest T rep^-1, times rep (exact for members)."""
        P: np.ndarray = join(*self.group._project(*_mul_inv(T, self.rep))) @ self.rep
        return P

    def inverse(self) -> Coset:
        """The set of inverses: rep^-1 H = (rep^-1 H rep) rep^-1."""
        ri = inverse(self.rep)
        return _coset(self.group.conjugate(ri), ri)

    def transport(self, left: np.ndarray, right: np.ndarray) -> Coset:
        """left @ C @ right = (left H left^-1) (left rep right)."""
        return _coset(self.group.conjugate(left), left @ self.rep @ right)

    def times(self, right: np.ndarray) -> Coset:
        """C @ right = H (rep right): transport(I, right), which leaves the group as it is."""
        return _coset(self.group, self.rep @ right)

    def moved(self, left: np.ndarray) -> Coset:
        """left @ C = (left H left^-1) (left rep): transport(left, I)."""
        return _coset(self.group.conjugate(left), left @ self.rep)

    def element(self, params: ArrayLike) -> np.ndarray:
        """group.element(params) @ rep."""
        x: np.ndarray = self.group.element(params) @ self.rep
        return x

    def describe(self) -> str:
        """Plain English: the group's motion applied after the representative."""
        if self.group.dim == 0:
            return "fixed"
        return self.group.describe()

    def __repr__(self) -> str:
        return f"Coset({self.group.describe()}; rep translation {np.round(self.rep[:3, 3], 6).tolist()})"


# Coset(group, rep) for a rep known to be 4x4 (a product or inverse of 4x4 arrays): a
# frozen dataclass's generated __init__ costs more than the rest of a step of the reducer
_coset = fast_constructor(Coset)
