"""Loaders for published benchmark sets (PSPLIB J30, MSPSP, Brandimarte FJSP) as Projects.

The instance files stay where they were downloaded (``data.benchmarks_root``): they are
not ours to redistribute, so nothing here copies them into the repository.
"""

from sitetwin.bench.external.data import DATA_ENV, benchmarks_root
from sitetwin.bench.external.fjsp import load_fjs
from sitetwin.bench.external.mspsp import load_dzn
from sitetwin.bench.external.psplib import load_sm

__all__ = ["DATA_ENV", "benchmarks_root", "load_dzn", "load_fjs", "load_sm"]
