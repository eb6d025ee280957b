"""Placement of poses, freedom, the numeric back end and the result types."""
from rapt.solve.result import Method, Placement, SituationResult, Solution

__all__ = ["Method", "Placement", "SituationResult", "Solution"]
