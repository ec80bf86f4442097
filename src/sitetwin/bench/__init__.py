"""Benchmarks: scenario sources, a parallel harness that checks every plan, and reports.

A bench is a list of ``Case`` (a name, a family and a picklable builder of the ``Problem``)
run through one or two solve functions; the product never imports this package.
"""

from sitetwin.bench.cases import Case, Problem
from sitetwin.bench.harness import Outcome, RunConfig, run_cases
from sitetwin.bench.records import Figures, Record

__all__ = ["Case", "Figures", "Outcome", "Problem", "Record", "RunConfig", "run_cases"]
