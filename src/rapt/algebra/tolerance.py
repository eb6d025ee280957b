"""The one tolerance object of the algebra: how close counts as equal."""
from __future__ import annotations

from rapt.records import record



@record(frozen=True)
class Tolerance:
    """Absolute tolerances: ``linear`` in mm, ``angular`` in rad.

    Every decision of the algebra (parallel, coincident, consistent, member) compares
    against one of these two numbers, so a caller controls all of them in one place.

    >>> Tolerance().scaled(1000.0).angular
    1e-09
    """

    linear: float = 1e-9
    angular: float = 1e-9

    def __post_init__(self) -> None:
        if not (self.linear > 0.0 and self.angular > 0.0):
            raise ValueError(f"tolerances must be positive, got {self}")

    def scaled(self, size: float) -> Tolerance:
        """The same tolerance with ``linear`` scaled by a problem size in mm (>= 1)."""
        return Tolerance(self.linear * max(1.0, abs(size)), self.angular)


DEFAULT_TOL = Tolerance()
