"""A robot said down, named loosely, for a type the site has none of: the one on site it fits.

"One precise robot is down" names no type exactly; the catalogue's *Precise manipulator*
has no robots on this site, while the *Heavy precise manipulator* has two. A loose name
(one that leaves out a word of the type's name) for a type with no robots in the fleet is
the fleet's type whose name holds every word of it, when exactly one does. A type named in
full ("a precise manipulator") stays what it says; a robot said to come may be a new type.
"""

from __future__ import annotations

import re

from sitetwin.changes import Change, RobotCount
from sitetwin.domain.models import Project

__all__ = ["on_site_down", "on_site_type"]

_WORD = re.compile(r"[a-z]+")


def on_site_type(project: Project, robot_type: str, said: str) -> str | None:
    """The fleet's type ``said`` (the mention's words) means instead of ``robot_type``."""
    if not project.has_fleet or project.count(robot_type) > 0:
        return None
    rt = project.robot_types.get(robot_type)
    if rt is None:
        return None
    name = set(_WORD.findall(rt.name.lower()))
    if name <= set(_WORD.findall(said.lower())):
        return None  # named in full
    fits = [
        tid
        for tid, other in project.robot_types.items()
        if tid != robot_type
        and project.count(tid) > 0
        and name <= set(_WORD.findall(other.name.lower()))
    ]
    return fits[0] if len(fits) == 1 else None


def on_site_down(project: Project, change: Change, said: str) -> Change:
    """``change``, a fewer robots of a type the site has none of, for the type it fits."""
    if not isinstance(change, RobotCount) or change.delta >= 0:
        return change
    rt = on_site_type(project, change.robot_type, said)
    return change if rt is None else change.model_copy(update={"robot_type": rt})
