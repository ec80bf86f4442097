"""Every error sitetwin raises on purpose, in one tree.

    SiteTwinError                  base: a message meant for a person, never a traceback
    ├── InputError                 the user gave something we cannot use (CLI exit code 2)
    │   ├── FileFormatError        unreadable or malformed file (names file, line, field)
    │   ├── UnknownIdError         a task, robot type or robot id that does not exist
    │   ├── DependencyCycleError   precedences that loop (names the cycle)
    │   ├── UncoverableTaskError   no robot type in the fleet has a required capability
    │   ├── InvalidValueError      a value out of range (non-positive duration, negative count…)
    │   ├── WindowError            a time window that cannot hold
    │   └── ChangeError            a change that cannot be applied to the project
    └── SolverError                the solver could not be run as asked

Each input error carries ``field``: the dotted path (``tasks.T7.after``) or id it is about.
"""

from __future__ import annotations

__all__ = [
    "ChangeError",
    "DependencyCycleError",
    "FileFormatError",
    "InputError",
    "InvalidValueError",
    "SiteTwinError",
    "SolverError",
    "UncoverableTaskError",
    "UnknownIdError",
    "WindowError",
]


class SiteTwinError(Exception):
    """Base of all deliberate sitetwin errors; ``str(error)`` is a one-line message."""


class InputError(SiteTwinError):
    """Bad input from a user or file; ``field`` names the offending field or id."""

    def __init__(self, message: str, *, field: str | None = None) -> None:
        self.field = field
        super().__init__(f"{field}: {message}" if field else message)


class FileFormatError(InputError):
    """A file that cannot be parsed or does not match the schema."""

    def __init__(
        self, message: str, *, path: str, line: int | None = None, field: str | None = None
    ) -> None:
        self.path = path
        self.line = line
        where = f"{path}:{line}" if line is not None else path
        self.where = where
        InputError.__init__(self, message, field=field)
        self.args = (f"{where}: {self.args[0]}",)


class UnknownIdError(InputError):
    """An id that the project does not define."""


class DependencyCycleError(InputError):
    """Task precedences that form a cycle; ``cycle`` lists it, first task repeated last."""

    def __init__(self, cycle: list[str]) -> None:
        self.cycle = cycle
        super().__init__("dependency cycle " + " -> ".join(cycle), field=f"tasks.{cycle[0]}.after")


class UncoverableTaskError(InputError):
    """A task needs a capability (amount) that no team from the fleet can provide."""


class InvalidValueError(InputError):
    """A value outside its allowed range."""


class WindowError(InputError):
    """A release/deadline window that no schedule can satisfy."""


class ChangeError(InputError):
    """A change that does not fit the project it is applied to."""


class SolverError(SiteTwinError):
    """The solver could not be run with the given options."""
