"""Conflicts found by the reduction, reported with a small set of statements.

The provenance of the two links that cannot meet names every statement behind
them: a sufficient set, often more than needed. Deletion filtering over its
relations (keep one out; if the rest still conflict, it was not needed) gives a
minimal set of relations; the actions involved are named as well (an implied
"stays put" is named by the action it comes from).
"""
from __future__ import annotations

from dataclasses import replace
from typing import Callable

from rapt.diagnostics import Diagnostics, Severity, Span
from rapt.diagnostics import codes as msg
from rapt.diagnostics.figures import violation_text
from rapt.model import Model
from rapt.network.provenance import Source
from rapt.reduce.state import Conflict

_PLAIN_FILTER = 24    # up to this many relations, deletion one at a time (the reference)
_MAX_FILTER = 4000    # up to this many, deletion by halving chunks; larger sets are reported as found


def emit(conflict: Conflict, diags: Diagnostics, sources: list[Source] | None = None, hint: str = "") -> None:
    """Report `conflict` naming its statements (`sources`, a minimal set where found);
    `hint` is appended (a registry Text formatted, or nothing)."""
    stated = sorted({(s.line, s.column, s.text): s for s in (sources or list(conflict.sources)) if s.line}.values(),
                    key=lambda s: (s.line, s.column))
    lines = ", ".join(str(s.line) for s in stated)
    span = Span.at(stated[0].line, stated[0].column) if stated else None
    notes = tuple((msg.INVOLVED.format(statement=s.text), Span.at(s.line, s.column)) for s in stated[1:])
    diags.report(Severity.ERROR, msg.INCONSISTENT, span, notes=notes, what=conflict.message,
                 size=violation_text(conflict.linear, conflict.angular), lines=lines, hint=hint)


def _as_statements(model: Model, sources: tuple[Source, ...]) -> tuple[set[int], list[Source]]:
    """Relation indices among the sources, and the action statements (identities mapped to theirs)."""
    by_pos = {(r.span.line, r.span.column): i for i, r in enumerate(model.relations)}
    acts = {(a.span.line, a.span.column): a for a in model.actions}
    rels: set[int] = set()
    actions: dict[tuple[int, int], Source] = {}
    for s in sources:
        key = (s.line, s.column)
        if s.kind == "relation" and key in by_pos:
            rels.add(by_pos[key])
        elif key in acts:
            a = acts[key]
            actions[key] = Source("action", a.span.line, a.span.column, a.text)
    return rels, list(actions.values())


def minimal_sources(model: Model, conflict: Conflict, conflicts_in: Callable[[Model], bool]) -> list[Source]:
    """A minimal conflicting set of relations (by deletion filtering), plus the actions involved."""
    rels, actions = _as_statements(model, conflict.sources)
    if not rels or len(rels) > _MAX_FILTER:
        return list(conflict.sources)

    def sub(keep: set[int]) -> Model:
        return replace(model, relations=[r for i, r in enumerate(model.relations) if i in keep])

    if not conflicts_in(sub(rels)):
        return list(conflict.sources)

    def conflicts(keep: list[int]) -> bool:
        return bool(keep) and conflicts_in(sub(set(keep)))

    needed = deletion_filter(sorted(rels), conflicts) if len(rels) <= _PLAIN_FILTER else \
        chunked_filter(sorted(rels), conflicts)
    out = [Source("relation", model.relations[i].span.line, model.relations[i].span.column, model.relations[i].text)
           for i in sorted(needed)]
    return out + actions


def deletion_filter(items: list[int], conflicts: Callable[[list[int]], bool]) -> list[int]:
    """A minimal conflicting subset of `items` (which conflict): each item in turn is
    dropped where the rest still conflicts. The plain rule; len(items) trials."""
    needed = list(items)
    for i in items:
        trial = [j for j in needed if j != i]
        if conflicts(trial):
            needed = trial
    return needed


def chunked_filter(items: list[int], conflicts: Callable[[list[int]], bool]) -> list[int]:
    """deletion_filter by halving chunks: a chunk whose removal keeps the conflict goes at
    once, a needed one is split until its needed items are found. The same minimality (no
    item of the result can go), in about k log(n / k) trials for k needed of n items; the
    set may differ from deletion_filter's where several minimal sets exist."""
    needed: list[int] = []
    work = list(items)
    size = max(1, len(work) // 2)
    while work:
        chunk, rest = work[:size], work[size:]
        if conflicts(needed + rest):
            work = rest                        # nothing in the chunk is needed
        elif size == 1:
            needed.append(chunk[0])
            work = rest
            size = max(1, len(work) // 2)
        else:
            size = max(1, size // 2)
    return sorted(needed)
