"""The relational network: body instances as nodes, cosets as links."""
from rapt.network.graph import WORLD, Cell, Link, Network, NonCoset, StatedLink
from rapt.network.provenance import Provenance, Source

__all__ = ["WORLD", "Cell", "Link", "Network", "NonCoset", "Provenance", "Source", "StatedLink"]
