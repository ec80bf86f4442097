"""The CONTEXT part of the prompt, generated from the project (the paper hand-wrote it).

Task table (id | predecessors | hours | description | robot types), robot capabilities, the
fleet, and the "be careful to distinguish" hints: tasks that share words, robot types whose
capabilities contain another's.
"""

from __future__ import annotations

import re
from itertools import combinations

from sitetwin.domain.coverage import team_covers
from sitetwin.domain.models import Project

__all__ = ["fleet_lines", "robot_lines", "similar_robots", "similar_tasks", "task_lines"]

_INDENT = "      "
_LITTLE = frozenset(re.findall(r"\w+", "a an the of and or for on in at to with from by"))


def _capability(project: Project, cap: str) -> str:
    return project.capabilities.get(cap) or cap.replace("_", " ")


def _doers(project: Project, tid: str) -> str:
    """Robot types that can do the task alone, else the types that contribute to a team."""
    task = project.tasks[tid]
    caps = {rt: dict(t.capabilities) for rt, t in project.robot_types.items()}
    alone = [
        rt
        for rt in project.robot_types
        if team_covers(task.requires, {rt: 1}, caps, project.capability_mode)
    ]
    if alone:
        return " or ".join(alone)
    helpers = [rt for rt, c in caps.items() if set(c) & set(task.requires)]
    return " + ".join(helpers) + " (team)" if helpers else "-"


def task_lines(project: Project) -> str:
    """``T7 | T1, T6 | 1 | Install Electrical Conduit | R5 or R2``, one per task."""
    rows = []
    for tid, task in project.tasks.items():
        preds = ", ".join(task.after) or "-"
        extra = []
        if task.release_hours:
            extra.append(f"not before hour {task.release_hours:g}")
        if task.deadline_hours is not None:
            extra.append(f"finish by hour {task.deadline_hours:g}")
        if task.aliases:
            extra.append("also called " + ", ".join(task.aliases))
        desc = task.label + (f" ({'; '.join(extra)})" if extra else "")
        rows.append(
            f"- {tid} | {preds} | {task.duration_hours:g} | {desc} | {_doers(project, tid)}"
        )
    return "\n".join(rows)


def robot_lines(project: Project) -> str:
    """``R2: High-payload, Precise parallel gripper, Normal parallel gripper``, one per type."""
    rows = []
    for rt, rtype in project.robot_types.items():
        caps = ", ".join(_capability(project, c) for c in rtype.capabilities)
        name = f" ({rtype.name})" if rtype.name else ""
        rows.append(f"- {rt}{name}: {caps}")
    return "\n".join(rows)


def fleet_lines(project: Project) -> str:
    """Robots per type and which are down; robot ids are ``<type>-<n>``."""
    if not project.has_fleet:
        return "- no fleet given (robot counts are unknown)"
    rows = []
    down = set(project.robots_down)
    for rt in project.robot_types:
        n = project.count(rt)
        ids = [f"{rt}-{k}" for k in range(1, n + 1)]
        off = [i for i in ids if i in down]
        ids_text = f" ({', '.join(ids)})" if ids else ""
        off_text = f"; down: {', '.join(off)}" if off else ""
        rows.append(f"- {rt}: {n} robot{'s' if n != 1 else ''}{ids_text}{off_text}")
    return "\n".join(rows)


def _content_words(text: str) -> set[str]:
    words = {w.lower() for w in re.findall(r"[A-Za-z]+", text)}
    return {w[:-1] if w.endswith("s") and len(w) > 3 else w for w in words - _LITTLE}


def similar_tasks(project: Project, limit: int = 8) -> str:
    """Tasks that share a noun ("Move Window" vs "Install Window Frame" vs "Install Window").

    A word in many tasks is a verb ("install", "move") and says nothing about which is meant.
    """
    originals = {tid: t for tid, t in project.tasks.items() if t.template is None}
    words = {tid: _content_words(t.label) for tid, t in originals.items()}
    most = max(4, len(originals) // 4)
    groups: list[list[str]] = []
    for word in sorted({w for ws in words.values() for w in ws}):
        group = [tid for tid in originals if word in words[tid]]
        if 2 <= len(group) <= most and group not in groups:
            groups.append(group)
    groups = [g for g in groups if not any(set(g) < set(h) for h in groups)]
    lines = []
    for g in sorted(groups, key=len, reverse=True)[:limit]:
        names = " vs. ".join(f"{t} ({originals[t].label})" for t in g)
        lines.append(f"{_INDENT}- {names} - these are different tasks.")
    copies = [tid for tid, t in project.tasks.items() if t.template is not None]
    if copies:
        lines.append(
            f"{_INDENT}- {', '.join(copies[:6])}{' ...' if len(copies) > 6 else ''} are copies "
            "of tasks (same description, another place): use a copy's id only when the text "
            'says which one ("the second ...", "both ...").'
        )
    return "\n".join(lines) or f"{_INDENT}- (no similar tasks)"


def similar_robots(project: Project) -> str:
    """Robot types whose capabilities contain another's: the smaller set names the smaller type."""
    types = project.robot_types
    lines = []
    for a, b in combinations(types, 2):
        ca, cb = set(types[a].capabilities), set(types[b].capabilities)
        if ca == cb or not (ca < cb or cb < ca):
            continue
        small, big = (a, b) if ca < cb else (b, a)
        said = " and ".join(_capability(project, c) for c in types[small].capabilities)
        extra = " and ".join(
            _capability(project, c)
            for c in types[big].capabilities
            if c not in types[small].capabilities
        )
        lines.append(
            f"{_INDENT}- If text only mentions {said}, it refers to {small}, not {big} "
            f"(only {big} also has {extra})."
        )
    return "\n".join(lines) or f"{_INDENT}- (every robot type has its own capabilities)"
