"""The answer's JSON schema, built from the project so ids can only be the project's ids.

Two shapes. ``typed`` (default) is our change vocabulary, one object per change with a
``kind`` and its fields, every id an enum of the project's ids, plus ``evidence`` (the words
it comes from) and a ``questions`` list for what the model cannot settle: every kind sitetwin
knows is expressible (robot down/up, deadlines, conflict removal, ...). ``paper`` is the
paper's ``{"constraint_type": 1..5, "parameters": [...]}``, for prompts that ask for it.

Both are in the subset OpenAI's strict structured outputs accept (every property required,
no extra properties, nullable as a type list), which Anthropic tool schemas accept too.
"""

from __future__ import annotations

from typing import Any

from sitetwin.domain.models import Project
from sitetwin.nl.llm.settings import OutputFormat

__all__ = ["MAX_ENUM", "SCHEMA_NAME", "answer_schema"]

SCHEMA_NAME = "site_changes"
MAX_ENUM = 500
"""Above this many ids a field is a plain string (OpenAI caps enum sizes); validation and
the retry loop still reject unknown ids."""

JSON = dict[str, Any]


def _ids(values: list[str], description: str) -> JSON:
    if 0 < len(values) <= MAX_ENUM:
        return {"type": "string", "enum": values, "description": description}
    return {"type": "string", "description": description}


def _variant(kind: str, description: str, fields: dict[str, JSON]) -> JSON:
    props: dict[str, JSON] = {"kind": {"type": "string", "enum": [kind]}}
    props.update(fields)
    props["evidence"] = {
        "type": "string",
        "description": "The exact words of the description this change comes from.",
    }
    return {
        "type": "object",
        "description": description,
        "properties": props,
        "required": list(props),
        "additionalProperties": False,
    }


def _typed_changes(project: Project) -> list[JSON]:
    tasks = list(project.tasks)
    task = _ids(tasks, "A task id from CONTEXT.")
    hours = {"type": "number"}
    pair = {"type": "array", "items": _ids(tasks, "A task id."), "minItems": 2, "maxItems": 2}
    variants = [
        _variant(
            "add_dependency",
            "successor may start only after task has finished (paper type 1, +).",
            {"task": task, "successor": task},
        ),
        _variant(
            "remove_dependency",
            "successor no longer waits for task (paper type 1, -).",
            {"task": task, "successor": task},
        ),
        _variant(
            "duration", "The task's new duration in hours (type 2).", {"task": task, "hours": hours}
        ),
        _variant(
            "start_shift",
            "The task's start moves by hours: + later, - earlier (type 3).",
            {"task": task, "hours": hours},
        ),
        _variant(
            "robot_count",
            "delta more (+) or fewer (-) robots of a type (type 4).",
            {
                "robot_type": _ids(list(project.robot_types), "A robot type id."),
                "delta": {"type": "integer"},
            },
        ),
        _variant(
            "add_conflict", "The two tasks may not run at the same time (type 5).", {"tasks": pair}
        ),
        _variant(
            "remove_conflict", "The two tasks may run at the same time again.", {"tasks": pair}
        ),
        _variant(
            "earliest_start",
            "The task may not start before this hour from the start of the plan.",
            {"task": task, "hours": hours},
        ),
        _variant(
            "deadline",
            "The task must finish by this hour from the start of the plan; null lifts it.",
            {"task": task, "hours": {"type": ["number", "null"]}},
        ),
    ]
    robots = [r.id for r in project.robots]
    if robots:
        robot = _ids(robots, "A robot id, <type>-<n>.")
        variants.append(
            _variant("robot_down", "A specific robot is out of service.", {"robot": robot})
        )
        variants.append(
            _variant("robot_up", "A specific robot is back in service.", {"robot": robot})
        )
    return variants


def _questions(project: Project) -> JSON:
    ids = [*project.tasks, *project.robot_types, *(r.id for r in project.robots)]
    item = {
        "type": "object",
        "properties": {
            "question": {"type": "string", "description": "What to ask the site manager."},
            "evidence": {"type": "string", "description": "The unclear words."},
            "candidates": {"type": "array", "items": _ids(ids, "An id that may be meant.")},
        },
        "required": ["question", "evidence", "candidates"],
        "additionalProperties": False,
    }
    return {"type": "array", "items": item}


def _paper(project: Project) -> JSON:
    ids = [*project.tasks, *project.robot_types]
    value = {"anyOf": [_ids([*ids, "+", "-"], "An id, or + / -."), {"type": "number"}]}
    item = {
        "type": "object",
        "properties": {
            "constraint_type": {"type": "integer", "enum": [1, 2, 3, 4, 5]},
            "parameters": {"type": "array", "items": value},
        },
        "required": ["constraint_type", "parameters"],
        "additionalProperties": False,
    }
    return {
        "type": "object",
        "properties": {"changes": {"type": "array", "items": item}},
        "required": ["changes"],
        "additionalProperties": False,
    }


def answer_schema(project: Project, output: OutputFormat = "typed") -> JSON:
    """The JSON schema of one answer about ``project``."""
    if output == "paper":
        return _paper(project)
    return {
        "type": "object",
        "properties": {
            "changes": {"type": "array", "items": {"anyOf": _typed_changes(project)}},
            "questions": _questions(project),
        },
        "required": ["changes", "questions"],
        "additionalProperties": False,
    }
