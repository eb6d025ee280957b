"""`rapt solve --explain`: how each position was derived, down to the statements."""
from __future__ import annotations

from rapt.model import Model
from rapt.network.graph import EYE, WORLD, Network
from rapt.reduce import Reduction
from rapt.solve.placement import Placed

_MAX_STEPS = 12


def _instance_lines(net: Network, red: Reduction, placed: Placed, node: int) -> list[str]:
    out: list[str] = []
    n, steps = node, 0
    while n != WORLD and steps < _MAX_STEPS:
        steps += 1
        ab = red.absorbed.get(n)
        if ab is not None:
            out.append(f"{net.name(n)} is fixed relative to {net.name(ab.into)} by:")
            out.extend(ab.prov.depth_lines(indent=1, limit=12))
            n = ab.into
            continue
        parent = placed.parent.get(n)
        if parent is None:
            out.append(f"{net.name(n)} is tied to nothing placed before it: placed at its reference pose")
            return out
        link = net.link(parent, n)
        assert link is not None
        world = link.coset_from(parent).transport(placed.pose[parent], EYE)
        out.append(f"{net.name(n)} placed from {net.name(parent)}, which allows (in world terms): "
                   f"{world.describe()}; from:")
        out.extend(link.prov.depth_lines(indent=1, limit=12))
        n = parent
    if n != WORLD:
        out.append("... (derivation continues)")
    return out


def explanations(model: Model, net: Network, red: Reduction, placed: Placed, which: str) -> dict[tuple[str, int], list[str]]:
    want = None if which in ("*", "") else which.upper()
    out: dict[tuple[str, int], list[str]] = {}
    for (body, sit), node in net.node_of.items():
        if want is not None and body != want:
            continue
        out[(body, sit)] = _instance_lines(net, red, placed, node)
    return out
