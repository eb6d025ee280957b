"""Reduction of the relational network by rewrite rules: solution, merge, chaining.

`reduce_network` runs the fast rule set (`FAST`) unless asked for the plain one (`PLAIN`,
the rules as stated: the reference the shortcuts are tested against)."""
from rapt.reduce.engine import FAST, PLAIN, Reduction, Rules, reduce_network

__all__ = ["FAST", "PLAIN", "Reduction", "Rules", "reduce_network"]
