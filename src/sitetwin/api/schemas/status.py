"""The trackers: tasks, robots, materials, BIM elements, disruptions."""

from __future__ import annotations

from sitetwin.api.schemas.common import Public
from sitetwin.twin.diff import Window

__all__ = [
    "ActualPublic",
    "BoxPublic",
    "DisruptionPublic",
    "ElementPublic",
    "MaterialPublic",
    "RobotPublic",
    "TaskPublic",
]


class ActualPublic(Public):
    """What the robots reported: started, finished (None while running), with whom."""

    start_hours: float
    end_hours: float | None
    robots: tuple[str, ...]


class TaskPublic(Public):
    id: str
    name: str
    status: str
    """uninitiated, ongoing, completed, blocked, failed or cancelled."""
    planned: Window | None
    """The window and team in the plan in force (desired state)."""
    actual: ActualPublic | None
    """What was reported (reported state)."""
    progress: float
    duration_hours: float
    after: tuple[str, ...]
    release_hours: float
    deadline_hours: float | None
    order_id: str | None
    attempts: int
    blocked_by: str | None
    failure: str | None
    material: str | None


class RobotPublic(Public):
    id: str
    type: str
    type_name: str
    status: str
    """idle, working, charging, offline or error."""
    task: str | None
    task_description: str
    battery: float | None
    x: float | None
    y: float | None
    paused: bool
    down: bool
    """Out of service in the project (its planned work goes to others)."""
    in_fleet: bool
    last_report_hours: float | None


class MaterialPublic(Public):
    id: str
    name: str
    status: str
    """on_order, delivered, carried or installed."""
    delivered_by: str
    installed_by: tuple[str, ...]
    location: str | None
    robots: tuple[str, ...]
    eta_hours: float | None
    updated_hours: float | None


class DisruptionPublic(Public):
    revision: int
    at_hours: float
    disruption: str
    source: str
    robot: str | None
    task: str | None
    material: str | None
    detail: str


class BoxPublic(Public):
    """Axis-aligned bounds in metres (world coordinates of the model)."""

    xmin: float
    ymin: float
    zmin: float
    xmax: float
    ymax: float
    zmax: float


class ElementPublic(Public):
    """A BIM element for the site view: where it is, which tasks build it, how far they are."""

    global_id: str
    ifc_class: str
    name: str | None
    bbox: BoxPublic
    footprint: list[tuple[float, float]]
    tasks: tuple[str, ...]
    state: str
    """unbuilt, in_progress or as_built (from the twin's tasks; the model's own state when
    no task of the site builds it)."""
