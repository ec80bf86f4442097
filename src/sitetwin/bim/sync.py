"""Keep a site's IFC model as-run: the twin's event log, written back into the BIM.

The log is the truth; the model follows it. The first adopted plan becomes the model's
4D schedule (``write_schedule``), then every ``task_started`` / ``task_finished`` event marks
its IfcTask and products (``mark_started`` / ``mark_as_built``). Site hours become datetimes
from the schedule's start. Writing the same event twice changes nothing, so a restarted
follower may replay from any revision. The service runs one per site with a BIM model
(``api.runtime``), writing in a thread because ifcopenshell blocks.
"""

from __future__ import annotations

from collections.abc import Iterable
from datetime import UTC, datetime, timedelta
from pathlib import Path

from sitetwin.bim.asbuilt import mark_as_built, mark_started, schedule_start
from sitetwin.bim.export import write_schedule
from sitetwin.bim.links import BimLink
from sitetwin.domain.models import Project
from sitetwin.twin.events import Event, PlanAdopted, TaskFinished, TaskStarted

__all__ = ["AsRunModel"]


class AsRunModel:
    """One site's model file, brought up to date event by event."""

    def __init__(
        self, model: str | Path, project: Project, link: BimLink, *, start: datetime | None = None
    ) -> None:
        self.model = Path(model)
        self.project = project
        self.link = link
        self.start = schedule_start(self.model)
        """Wall time of site hour 0: the model's schedule start, once it has one."""
        self.new_start = start
        """Start for the schedule this follower writes (default: now minus the site clock)."""
        self.revision = 0
        """The last event revision written (events at or below it are skipped)."""
        self.starts: dict[str, datetime] = {}
        """Actual starts seen, so a finish records its task's real start."""

    def write(self, event: Event) -> bool:
        """Apply one stored event to the model; True when the model was written."""
        if event.revision <= self.revision:
            return False
        self.revision = event.revision
        data = event.data
        if isinstance(data, PlanAdopted) and self.start is None:
            now = datetime.now(UTC).replace(microsecond=0, tzinfo=None)
            self.start = self.new_start or now - timedelta(hours=event.at_hours)
            write_schedule(
                self.model, self.project, data.plan, start=self.start, model=self.model,
                link=self.link,
            )  # fmt: skip
            return True
        if self.start is None or data.type not in ("task_started", "task_finished"):
            return False
        when = self.start + timedelta(hours=event.at_hours)
        if isinstance(data, TaskStarted):
            self.starts[data.task] = when
            mark_started(self.model, data.task, data.robots, when)
        elif isinstance(data, TaskFinished):
            mark_as_built(
                self.model, data.task, data.robots, self.starts.get(data.task, when), when
            )
        return True

    def write_all(self, events: Iterable[Event]) -> int:
        """Apply events in revision order; returns how many wrote the model."""
        return sum(self.write(e) for e in events)
