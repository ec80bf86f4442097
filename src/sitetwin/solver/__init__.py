"""CP-SAT planning: the pooled model (default) and the paper's big-M model (reference)."""

from sitetwin.solver.options import SolveOptions, Weights
from sitetwin.solver.result import ModelSize, Result, Status
from sitetwin.solver.solve import replan, solve

__all__ = ["ModelSize", "Result", "SolveOptions", "Status", "Weights", "replan", "solve"]
