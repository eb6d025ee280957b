"""What a checked model may hold that solving does not apply yet, said before solving.

- A use of an unknown amount (`W = AMOUNT/` named by a MOVE ..., PARLEL distance, a TWIST
  angle or an OFFSET): the stages would read the action as one by an unknown amount, or
  the relation as one without offset, and give a wrong answer. Solving stops with one
  `amount-unsupported` error at the first use in the source. Known amounts
  (`G = AMOUNT/ 12.5`) are numbers in the model and are solved as such.

>>> from rapt.diagnostics import Diagnostics
>>> from rapt.pipeline import check_source
>>> src = "W = AMOUNT/\\nB = BODY/\\n F = FACE/ 0,0,0, 0,0,1\\nTERBOD\\nMOVE / B, PARLEL, F OF B, 2*W\\n"
>>> d = Diagnostics(); unsupported(check_source(src).model, d), [x.code.value for x in d]
(True, ['amount-unsupported'])
"""
from __future__ import annotations

from rapt.diagnostics import Diagnostics
from rapt.diagnostics import codes as msg
from rapt.model import Model
from rapt.model.amounts import AmountUse

__all__ = ["unsupported"]


def unsupported(model: Model, diags: Diagnostics) -> bool:
    """Report what solving does not apply yet (see the module's text); True when solving
    must stop (an error was reported)."""
    uses: list[tuple[AmountUse, str]] = [(r.offset_use, r.text) for r in model.relations if r.offset_use is not None]
    uses += [(a.use, a.text) for a in model.actions if a.use is not None]
    if uses:
        use, text = min(uses, key=lambda u: u[0].span)   # spans order as (line, column, ...)
        diags.error(msg.AMOUNT_UNSUPPORTED, use.span, statement=text, name=use.amount)
        return True
    return False
