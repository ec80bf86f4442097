"""Natural-language site updates: text in, typed changes (with evidence) or questions out.

``interpret(text, project)`` reads a site manager's update against the project's own
catalogue. The default ``rules`` backend is deterministic and offline; other backends (LLMs)
plug in through ``BACKENDS`` with the same signature and output.
"""

from __future__ import annotations

from collections.abc import Callable

from sitetwin.domain.models import Project
from sitetwin.errors import InputError
from sitetwin.nl.model import Clarification, Extracted, Interpretation
from sitetwin.nl.rules import interpret_rules

__all__ = ["BACKENDS", "Backend", "Clarification", "Extracted", "Interpretation", "interpret"]

Backend = Callable[[str, Project], Interpretation]
"""Reads one text against one project."""

BACKENDS: dict[str, Backend] = {"rules": interpret_rules}


def interpret(text: str, project: Project, *, backend: str = "rules") -> Interpretation:
    """The changes ``text`` states about ``project``, and questions where it is unclear."""
    try:
        read = BACKENDS[backend]
    except KeyError:
        known = ", ".join(sorted(BACKENDS))
        raise InputError(f"unknown backend {backend!r} (known: {known})", field="backend") from None
    return read(text, project)
