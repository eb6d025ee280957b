"""What the statements that did not parse leave unknown, for the model builder.

After syntax errors the builder still checks the statements that parsed; an `A.Broken`
node stands for each one that did not and says what it would have made. What depends on
it is not reported again: a reference to a name or feature it would have defined (it
may be exactly that one), and the checks whose premise it makes unknown: the numbering
of the situations after a statement whose word is unknown (it may have been an action),
who holds what after a broken GRASP or RELEASE (or such an unknown statement). A broken
MOVE, TWIST, GRASP or RELEASE still ends its situation (the builder counts it).

Version 2: a broken `NAME = AMOUNT/ ...` or `NAME = COPY/ ...` declares its name as a
broken POINT/ does (`A.Broke.NAME`), so a use of the amount or a reference to the copy is
not reported; a COPY/ whose source is such a name (or fails) leaves the copy's name unknown
too (rapt.model.copies). A broken TOLER/ (`A.Broke.TOLER`) counts as the program's TOLER
statement: a later one is `duplicate-toler` (the builder keeps its span).
"""
from __future__ import annotations

from rapt.syntax import ast as A

# Broken statements that declare something: taken at once, since a reference to what
# they declare may come first. The others take their turn among the actions.
DECLARING = frozenset({A.Broke.FEATURE, A.Broke.NAME, A.Broke.DEFINITION})


class Unknowns:
    """The names, features and facts that broken statements leave unknown so far."""

    __slots__ = ("names", "features", "incomplete", "numbering_known", "grasps_known")

    def __init__(self) -> None:
        self.names: set[str] = set()                  # points, vectors, bodies
        self.features: set[tuple[str, str]] = set()   # (body, feature)
        self.incomplete: set[str] = set()   # bodies with a broken feature line whose name is unreadable
        self.numbering_known = True         # no unknown statement yet
        self.grasps_known = True            # no broken GRASP or RELEASE, nor unknown statement, yet

    def declare(self, s: A.Broken) -> None:
        """What a broken definition would have declared (`s.what` in DECLARING)."""
        if s.what is not A.Broke.FEATURE and s.name is not None:
            self.names.add(s.name)
        if s.what is not A.Broke.NAME and s.body is not None:
            if s.name is None:
                self.incomplete.add(s.body)
            else:
                self.features.add((s.body, s.name))

    def act(self, s: A.Broken) -> bool:
        """A broken statement that may have been an action, in its turn: True if it was one
        (it ends its situation)."""
        if s.what is A.Broke.UNKNOWN:
            self.numbering_known = self.grasps_known = False
            return False
        if s.what is A.Broke.GRASP:
            self.grasps_known = False
        return True

    def feature(self, body: str, feature: str) -> bool:
        """True if `feature OF body` may be what a broken line would have declared."""
        return body in self.incomplete or (body, feature) in self.features
