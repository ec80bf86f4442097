"""Errors of the twin, in the tree of ``sitetwin.errors``.

SiteTwinError
├── InputError
│   ├── ReportError          a robot report about a robot/task/material the site lacks
│   ├── InterventionError    an unknown intervention, or one already decided
│   └── UnknownSiteError     no such site in the service
└── TwinError                the twin could not do what was asked
    ├── StoreError           the event store cannot be opened or written
    ├── ReplanError          no new plan could be found (the old one stays)
    └── SiteNotReadyError    the site has no project or plan yet
"""

from __future__ import annotations

from sitetwin.errors import InputError, SiteTwinError

__all__ = [
    "InterventionError",
    "ReplanError",
    "ReportError",
    "SiteNotReadyError",
    "StoreError",
    "TwinError",
    "UnknownSiteError",
]


class ReportError(InputError):
    """A robot report the site cannot use; ``field`` names the report field (``report.robot``)."""


class InterventionError(InputError):
    """An intervention that does not exist or was already confirmed or rejected."""


class UnknownSiteError(InputError):
    """A site id the service does not hold."""


class TwinError(SiteTwinError):
    """The twin could not carry out a request."""


class StoreError(TwinError):
    """The event store cannot be opened, migrated or written."""


class ReplanError(TwinError):
    """The solver found no plan; the current plan stays in force."""


class SiteNotReadyError(TwinError):
    """The site has no project (or no plan) yet."""
