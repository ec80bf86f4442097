"""Where the fleet stood, from the twin's state: the restart point of a simulated fleet."""

from __future__ import annotations

from sitetwin.fleet.adapter import RobotStatus
from sitetwin.fleet.snapshot import FleetSnapshot, MaterialSnapshot, RobotSnapshot, RunningSnapshot
from sitetwin.twin.state import TaskStatus, TwinState

__all__ = ["fleet_snapshot"]


def fleet_snapshot(state: TwinState) -> FleetSnapshot:
    """Robots as last reported, running work with its progress, materials, the last seq."""
    running = {
        rid
        for t in state.tasks.values()
        if t.status is TaskStatus.ONGOING and t.order is not None
        for rid in t.order.robots
    }
    robots = []
    for r in state.robots.values():
        if r.last_report_hours is None:
            continue
        status = r.status
        if status is RobotStatus.WORKING and r.id not in running:
            status = RobotStatus.IDLE
        robots.append(
            RobotSnapshot(
                id=r.id,
                status=status,
                battery=r.battery if r.battery is not None else 1.0,
                x=r.x or 0.0,
                y=r.y or 0.0,
            )
        )
    return FleetSnapshot(
        at_hours=state.clock_hours,
        robots=robots,
        running=[
            RunningSnapshot(order=t.order, started_hours=t.started_hours, fraction=t.progress)
            for t in state.tasks.values()
            if t.status is TaskStatus.ONGOING
            and t.order is not None
            and t.started_hours is not None
        ],
        materials=[
            MaterialSnapshot(id=m.id, status=m.status, eta_hours=m.eta_hours)
            for m in state.materials.values()
        ],
        last_seq=state.max_seq,
    )
