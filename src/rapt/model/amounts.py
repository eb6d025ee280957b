"""Amounts: named numbers of the program (`W = AMOUNT/`, `G = AMOUNT/ 12.5`) and their
linear uses `k*W + c`, where an action's distance or angle or an OFFSET stands.

A known amount is a named constant: the model builder evaluates every use of it, so later
stages see plain numbers (`Action.amount`, `Relation.offset`). A use of an unknown amount
is kept as an `AmountUse` (`Action.use`, `Relation.offset_use`) for the stage that solves
for amounts.

>>> amounts = {"G": Amount("G", 12.5, Span(1, 1, 1, 2)), "W": Amount("W", None, Span(2, 1, 2, 2))}
>>> AmountUse("G", 2.0, -3.0, Span(3, 1, 3, 8)).value(amounts)
22.0
>>> AmountUse("W", 1.0, 0.0, Span(4, 1, 4, 2)).value(amounts) is None
True
>>> AmountUse(None, 0.0, 7.5, Span(5, 1, 5, 4)).value(amounts)
7.5
"""
from __future__ import annotations

from typing import Mapping

from rapt.diagnostics import Span
from rapt.records import record

__all__ = ["Amount", "AmountUse"]


@record(frozen=True, slots=True)
class Amount:
    """`name = AMOUNT/ [value]`: `value` None for an unknown amount (one number for the whole
    program, to be solved for); `span` is its name's."""

    name: str
    value: float | None
    span: Span


@record(frozen=True, slots=True)
class AmountUse:
    """``scale * amount + offset``; a plain number is ``amount`` None, ``scale`` 0 and the
    number as ``offset``. In mm or degrees, as the place it stands in reads it."""

    amount: str | None
    scale: float
    offset: float
    span: Span

    def value(self, amounts: Mapping[str, Amount]) -> float | None:
        """k * W + c when W is known (or a plain number), else None."""
        if self.amount is None:
            return self.offset
        w = amounts[self.amount].value
        return None if w is None else self.scale * w + self.offset
