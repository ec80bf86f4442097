"""Which tasks a replan at T_R must keep exactly as they were."""

from __future__ import annotations

from sitetwin.domain.models import Plan, Project

__all__ = ["EPS", "frozen_tasks"]

EPS = 1e-6


def frozen_tasks(project: Project, previous: Plan, at_hours: float) -> set[str]:
    """Tasks of ``previous`` started at or before ``at_hours`` (times and robots fixed).

    An ongoing task (not finished at ``at_hours``) whose team includes a robot that is now
    down, or no longer in the fleet, is not frozen: it restarts in the new plan.
    Tasks that are no longer in the project are ignored.
    """
    down = set(project.robots_down)
    known = project.robot_by_id
    frozen: set[str] = set()
    for a in previous.tasks:
        if a.id not in project.tasks or a.start_hours > at_hours + EPS:
            continue
        finished = a.end_hours <= at_hours + EPS
        if finished or all(r in known and r not in down for r in a.robots):
            frozen.add(a.id)
    return frozen
