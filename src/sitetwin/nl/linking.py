"""Catalogue linking: which tasks, robot types and robots a stretch of text names.

The index is built from the project itself (``link_index``), so linking works for any
trade, not only the paper's. A mention that fits several entries equally well is reported
with all of them as candidates and no target: the caller asks instead of guessing. Tasks
are found by ``task_links``, robots by ``robot_links``.
"""

from __future__ import annotations

from sitetwin.nl.mentions import RobotMention, TaskMention
from sitetwin.nl.robot_links import RobotLinks
from sitetwin.nl.task_links import TaskLinks

__all__ = ["Linker", "RobotMention", "TaskMention"]


class Linker(TaskLinks, RobotLinks):
    """Tasks and robots named in a text, for one project."""
