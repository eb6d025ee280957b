"""Reduction of the relational network by rewrite rules: solution, merge, chaining."""
from rapt.reduce.engine import Reduction, reduce_network

__all__ = ["Reduction", "reduce_network"]
