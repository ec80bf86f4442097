"""Catalogue linking: which tasks, robot types and robots a stretch of text names.

The index is built from the project itself (``link_index``), so linking works for any
trade, not only the paper's. A mention that fits several entries equally well is reported
with all of them as candidates and no target: the caller asks instead of guessing. Tasks
are found by ``task_links``, robots by ``robot_links``.
"""

from __future__ import annotations

from collections import OrderedDict

from sitetwin.domain.models import Project
from sitetwin.nl.mentions import RobotMention, TaskMention
from sitetwin.nl.robot_links import RobotLinks
from sitetwin.nl.task_links import TaskLinks

__all__ = ["Linker", "RobotMention", "TaskMention", "linker_for"]

_CACHED = 8


class Linker(TaskLinks, RobotLinks):
    """Tasks and robots named in a text, for one project."""


_linkers: OrderedDict[int, tuple[Project, Linker]] = OrderedDict()


def linker_for(project: Project) -> Linker:
    """The linker of a project, built once: projects are immutable, texts about one are many."""
    key = id(project)
    hit = _linkers.get(key)
    if hit is not None and hit[0] is project:
        _linkers.move_to_end(key)
        return hit[1]
    linker = Linker(project)
    _linkers[key] = (project, linker)
    while len(_linkers) > _CACHED:
        _linkers.popitem(last=False)
    return linker
