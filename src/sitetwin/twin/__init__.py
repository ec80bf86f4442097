"""The digital twin of a site: an event log, its fold into live state, and the closed loop.

    events        the typed, append-only vocabulary (``Event`` = envelope + ``EventData``)
    store         ``EventStore``: SQLite (WAL) or PostgreSQL, alembic migrations on open
    state         ``TwinState`` = ``fold(events)``; ``apply(state, event)``
    orchestrator  ``Site`` (one site's loop), ``TwinService`` (many sites), ``TwinOptions``
    run           ``run_site`` / ``python -m sitetwin.twin.run``: a site end to end with the sim
                  (import it from ``sitetwin.twin.run``, so ``-m`` runs it cleanly)

Data flows one way: the fleet reports, the twin stores and folds, the solver plans, the
checker verifies, the twin dispatches. Nothing here renders anything.
"""

from sitetwin.twin.diff import PlanDiff, TaskMove, Window, diff_plans
from sitetwin.twin.errors import (
    InterventionError,
    ReplanError,
    ReportError,
    SiteNotReadyError,
    StoreError,
    TwinError,
    UnknownSiteError,
)
from sitetwin.twin.events import ChangeSource, Event, EventData, Preview, event_adapter
from sitetwin.twin.materials import Material, materials_of
from sitetwin.twin.orchestrator import RunSummary, Site, TwinOptions, TwinService, state_digest
from sitetwin.twin.state import (
    ElementStatus,
    InterventionStatus,
    MaterialState,
    PlanVersion,
    RobotState,
    TaskState,
    TaskStatus,
    TwinState,
    apply,
    fold,
)
from sitetwin.twin.store import Appended, EventStore, database_url
from sitetwin.twin.triggers import Tolerance

__all__ = [
    "Appended",
    "ChangeSource",
    "ElementStatus",
    "Event",
    "EventData",
    "EventStore",
    "InterventionError",
    "InterventionStatus",
    "Material",
    "MaterialState",
    "PlanDiff",
    "PlanVersion",
    "Preview",
    "ReplanError",
    "ReportError",
    "RobotState",
    "RunSummary",
    "Site",
    "SiteNotReadyError",
    "StoreError",
    "TaskMove",
    "TaskState",
    "TaskStatus",
    "Tolerance",
    "TwinError",
    "TwinOptions",
    "TwinService",
    "TwinState",
    "UnknownSiteError",
    "Window",
    "apply",
    "database_url",
    "diff_plans",
    "event_adapter",
    "fold",
    "materials_of",
    "state_digest",
]
