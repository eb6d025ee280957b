"""Provenance: every link remembers the rule that made it and its parents.

Derived provenance is a small tree of shared nodes (no copying), so a 100000-body
reduction stays linear; the source statements are collected only when asked.

The classes are values, never changed once made; they are not `frozen=True` because
that makes construction about three times dearer, and one of each is made per statement.
"""
from __future__ import annotations

from rapt.records import record



@record(slots=True, unsafe_hash=True)
class Source:
    """A statement of the program a link comes from."""

    kind: str          # "relation", "action", "identity", "grasp"
    line: int          # 0 when there is no line (an implied identity with no action)
    column: int
    text: str


@record(eq=False, slots=True)
class Provenance:
    rule: str                               # "statement", "solution", "merge", "chain"
    parents: tuple["Provenance", ...] = ()
    source: Source | None = None

    def sources(self) -> list[Source]:
        """The statements behind this link, in line order, without repeats."""
        seen: set[int] = set()
        found: dict[tuple[int, int, str], Source] = {}
        stack: list[Provenance] = [self]
        while stack:
            p = stack.pop()
            if id(p) in seen:
                continue
            seen.add(id(p))
            if p.source is not None:
                found[(p.source.line, p.source.column, p.source.text)] = p.source
            stack.extend(p.parents)
        return [found[k] for k in sorted(found)]

    def depth_lines(self, indent: int = 0, limit: int = 40) -> list[str]:
        """A readable derivation tree, cut at `limit` lines."""
        out: list[str] = []

        def walk(p: Provenance, depth: int) -> None:
            if len(out) >= limit:
                return
            pad = "  " * (indent + depth)
            if p.source is not None and not p.parents:
                where = f"line {p.source.line}: " if p.source.line else ""
                out.append(f"{pad}{where}{p.source.text}")
                return
            out.append(f"{pad}{p.rule}")
            for q in p.parents:
                walk(q, depth + 1)

        walk(self, 0)
        if len(out) >= limit:
            out.append("  " * indent + "...")
        return out


def statement(source: Source) -> Provenance:
    return Provenance("statement", (), source)


def derived(rule: str, *parents: Provenance) -> Provenance:
    return Provenance(rule, tuple(parents))
