"""Helpers for the twin tests: deterministic options, a disruption scenario, log audits."""

from __future__ import annotations

from collections.abc import Sequence

from sitetwin.fleet.scenario import Scenario, parse_scenario
from sitetwin.plan.check import Violation, check
from sitetwin.solver import SolveOptions
from sitetwin.twin.events import Event, PlanAdopted
from sitetwin.twin.orchestrator import TwinOptions
from sitetwin.twin.state import TwinState, apply

OPTIONS = TwinOptions(solve=SolveOptions(workers=1, seed=0, time_limit_s=20))
"""One solver worker: the same inputs give the same plans, so runs repeat exactly."""

DISRUPTIONS = """
disruptions:
  - {at: 0.0, kind: material_delay, material: M-T5, until: 1.5}
  - {at: 0.5, kind: task_slow, task: T10, factor: 1.6}
  - {at: 1.0, kind: robot_breakdown, robot: R2-1}
  - {at: 2.5, kind: robot_repair, robot: R2-1}
operator:
  - {at: 0.8, text: "Installing the window frame will take 2 hours."}
"""


def disruption_scenario() -> Scenario:
    """A breakdown and repair, a late material, a slow task and a text intervention."""
    return parse_scenario(DISRUPTIONS, "disruptions.yaml")


def audit_plans(events: Sequence[Event]) -> list[tuple[int, list[Violation]]]:
    """Re-check every adopted plan against the project of its time, from the log alone."""
    state = TwinState()
    out = []
    for e in events:
        if isinstance(e.data, PlanAdopted):
            d = e.data
            assert state.project is not None
            if d.at_hours is None:
                found = check(state.project, d.plan)
            else:
                found = check(state.project, d.plan, previous=d.baseline, at_hours=d.at_hours)
            out.append((d.version, found))
        state = apply(state, e)
    return out
