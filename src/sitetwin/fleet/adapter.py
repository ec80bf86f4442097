"""The one protocol between the twin and a robot fleet: orders go out, reports come in.

The simulated fleet (``sitetwin.fleet.sim``) and the MQTT / VDA 5050 adapter implement the same
``RobotAdapter``, so the twin never knows which one it drives. Everything here is plain data
with no transport in it: an order names a task, its robot team and what the team carries; a
report says what a robot observed and when, with an idempotency ``key`` (a report may be
delivered twice or late; the twin stores each key once) and a sender ``seq`` (higher = newer,
so a late report never overwrites a newer one).
"""

from __future__ import annotations

from enum import StrEnum
from typing import Annotated, Literal, Protocol, runtime_checkable

from pydantic import BaseModel, ConfigDict, Field

__all__ = [
    "UP_STATUSES",
    "DisruptionKind",
    "DisruptionNotice",
    "MaterialReport",
    "MaterialStatus",
    "RobotAdapter",
    "RobotReport",
    "RobotStateReport",
    "RobotStatus",
    "TaskFailedReport",
    "TaskFinishedReport",
    "TaskOrder",
    "TaskProgressReport",
    "TaskStartedReport",
]

Hours = Annotated[float, Field(allow_inf_nan=False)]


class RobotStatus(StrEnum):
    """What a robot is doing, as it reports it."""

    IDLE = "idle"
    WORKING = "working"
    CHARGING = "charging"
    OFFLINE = "offline"
    ERROR = "error"


UP_STATUSES = frozenset({RobotStatus.IDLE, RobotStatus.WORKING, RobotStatus.CHARGING})
"""Statuses of a robot that is in service (offline and error mean it is down)."""


class MaterialStatus(StrEnum):
    """Where a material lot is: ordered, on site at a location, on a robot, or built in."""

    ON_ORDER = "on_order"
    DELIVERED = "delivered"
    CARRIED = "carried"
    INSTALLED = "installed"


class DisruptionKind(StrEnum):
    """Disruptions a fleet, the twin or an operator can report."""

    ROBOT_BREAKDOWN = "robot_breakdown"
    ROBOT_REPAIRED = "robot_repaired"
    TASK_SLOW = "task_slow"
    TASK_OVERRUN = "task_overrun"
    MATERIAL_DELAYED = "material_delayed"
    OTHER = "other"


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class TaskOrder(_Frozen):
    """Do ``task`` with exactly this team; the members start together and finish together.

    ``order_id`` is stable: sending the same order again (after a reconnect or a restart)
    must not start the task twice.
    """

    order_id: str
    task: str
    robots: tuple[str, ...] = Field(min_length=1)
    description: str = ""
    duration_hours: Annotated[Hours, Field(gt=0)]
    """The planned duration with this team (the fleet may take more or less)."""
    material: str | None = None
    """The material lot the team moves, for delivery tasks."""
    destination: str | None = None
    """Where the material goes (a location name), for delivery tasks."""


class _Report(_Frozen):
    key: str = Field(min_length=1, max_length=200)
    """Idempotency key, unique per report of a site: a repeated key is the same report."""
    seq: Annotated[int, Field(ge=0)] = 0
    """Sender's counter: among reports about one robot or task, higher is newer."""
    at_hours: Annotated[Hours, Field(ge=0)]
    """Site clock (hours since the site started) when the robot observed it."""


class TaskStartedReport(_Report):
    """The whole team has started the task."""

    kind: Literal["task_started"] = "task_started"
    order_id: str
    task: str
    robots: tuple[str, ...]


class TaskProgressReport(_Report):
    """How much of the task is done (0-1)."""

    kind: Literal["task_progress"] = "task_progress"
    order_id: str
    task: str
    fraction: Annotated[float, Field(ge=0, le=1)]


class TaskFinishedReport(_Report):
    """The task is done; its robots are free."""

    kind: Literal["task_finished"] = "task_finished"
    order_id: str
    task: str
    robots: tuple[str, ...]


class TaskFailedReport(_Report):
    """The task stopped unfinished (a robot broke down, an obstacle…); it must be redone."""

    kind: Literal["task_failed"] = "task_failed"
    order_id: str
    task: str
    robots: tuple[str, ...]
    reason: str = ""


class RobotStateReport(_Report):
    """A robot's status, position (metres), battery (0-1) and current task."""

    kind: Literal["robot_state"] = "robot_state"
    robot: str
    status: RobotStatus
    x: Hours = 0.0
    y: Hours = 0.0
    battery: Annotated[float, Field(ge=0, le=1)] = 1.0
    task: str | None = None
    paused: bool = False


class MaterialReport(_Report):
    """A material lot changed place or status; ``eta_hours`` while it is on order."""

    kind: Literal["material"] = "material"
    material: str
    status: MaterialStatus
    location: str | None = None
    robots: tuple[str, ...] = ()
    eta_hours: Annotated[Hours, Field(ge=0)] | None = None


class DisruptionNotice(_Report):
    """Something went wrong (or was fixed) on site, as the fleet saw it."""

    kind: Literal["disruption"] = "disruption"
    disruption: DisruptionKind
    robot: str | None = None
    task: str | None = None
    material: str | None = None
    detail: str = ""


RobotReport = Annotated[
    TaskStartedReport
    | TaskProgressReport
    | TaskFinishedReport
    | TaskFailedReport
    | RobotStateReport
    | MaterialReport
    | DisruptionNotice,
    Field(discriminator="kind"),
]
"""Anything a fleet tells the twin (a union on ``kind``)."""


@runtime_checkable
class RobotAdapter(Protocol):
    """What the twin needs from a fleet. All calls are made from the twin's event loop.

    Delivery contract: ``next_report`` hands out each report at least once; the twin calls
    ``ack(key)`` once the report is stored durably, and only then may the adapter forget it
    (until then it must redeliver it after a reconnect). Reports may come late and twice.
    """

    def now_hours(self) -> float:
        """The site clock: hours since the site started (virtual time for a simulation)."""
        ...

    async def dispatch(self, order: TaskOrder) -> None:
        """Send an order to its team (idempotent per ``order_id``)."""
        ...

    async def cancel(self, order_id: str) -> None:
        """Withdraw an order; a running task stops and its robots become free."""
        ...

    async def pause(self, robot: str) -> None:
        """Hold a robot where it is (its task keeps its progress)."""
        ...

    async def resume(self, robot: str) -> None:
        """Let a paused robot carry on."""
        ...

    async def next_report(self, until_hours: float | None = None) -> RobotReport | None:
        """The next report, or None if none came by ``until_hours`` on the site clock.

        With ``until_hours=None`` it waits as long as it takes; None then means the fleet
        knows nothing will ever come (a finished simulation), never "not yet".
        """
        ...

    async def ack(self, key: str) -> None:
        """The report with this key is stored; it need not be delivered again."""
        ...

    async def close(self) -> None:
        """Release connections and tasks."""
        ...
