"""'Did you mean' hints."""
from __future__ import annotations

import difflib
from typing import Iterable


def did_you_mean(name: str, candidates: Iterable[str]) -> str:
    """Return '; did you mean X?' for the closest candidate, or ''.

    >>> did_you_mean("TABEL", ["TABLE", "PEG"])
    '; did you mean TABLE?'
    """
    pool = sorted(set(candidates))
    close = difflib.get_close_matches(name.upper(), pool, n=1, cutoff=0.6)
    return f"; did you mean {close[0]}?" if close else ""
