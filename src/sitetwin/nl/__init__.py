"""Natural-language site updates: text in, typed changes (with evidence) or questions out.

``interpret(text, project)`` reads a site manager's update against the project's own
catalogue. The default ``rules`` backend is deterministic and offline. ``openai``,
``anthropic`` and ``openai-compatible`` ask a model (settings: ``sitetwin.nl.llm``), and
``hybrid`` asks one only about what the rules were unsure of. Every backend's output goes
through the same check (``nl.check``), so what comes back always applies as a whole.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from sitetwin.domain.models import Project
from sitetwin.errors import InputError
from sitetwin.nl.model import Clarification, Extracted, Interpretation
from sitetwin.nl.rules import interpret_rules

__all__ = [
    "BACKENDS",
    "LLM_BACKENDS",
    "MAX_TEXT_CHARS",
    "Backend",
    "Clarification",
    "Extracted",
    "Interpretation",
    "backend_names",
    "check_text",
    "interpret",
    "make_backend",
]

Backend = Callable[[str, Project], Interpretation]
"""Reads one text against one project."""

BACKENDS: dict[str, Backend] = {"rules": interpret_rules}
"""Backends that need no settings."""
LLM_BACKENDS: tuple[str, ...] = ("openai", "anthropic", "openai-compatible", "hybrid")
"""Backends built from ``LLMSettings`` (keyword arguments and ``SITETWIN_LLM_*``)."""
MAX_TEXT_CHARS = 10_000
"""Longer texts are refused: no site update is that long, and a model would be asked in vain."""


def backend_names() -> list[str]:
    return [*BACKENDS, *(b for b in LLM_BACKENDS if b not in BACKENDS)]


def check_text(text: str) -> None:
    """Refuse what no backend should read (see ``MAX_TEXT_CHARS``)."""
    if len(text) > MAX_TEXT_CHARS:
        raise InputError(
            f"too long ({len(text)} characters, at most {MAX_TEXT_CHARS})", field="text"
        )


def _checked(backend: Backend) -> Backend:
    def read(text: str, project: Project) -> Interpretation:
        check_text(text)
        return backend(text, project)

    return read


def make_backend(name: str, **options: Any) -> Backend:
    """A ready backend; LLM ones check their settings (model, key) here, before any request."""
    return _checked(_make(name, **options))


def _make(name: str, **options: Any) -> Backend:
    if name in BACKENDS:
        if any(v is not None for v in options.values()):
            given = ", ".join(k for k, v in options.items() if v is not None)
            raise InputError(f"the {name} backend takes no settings ({given})", field="backend")
        return BACKENDS[name]
    if name not in LLM_BACKENDS:
        known = ", ".join(backend_names())
        raise InputError(f"unknown backend {name!r} (known: {known})", field="backend")
    from sitetwin.nl.hybrid import Hybrid
    from sitetwin.nl.llm import LLMReader, LLMSettings

    if name == "hybrid":
        settings = LLMSettings.from_env(**options)
        return Hybrid(LLMReader(settings, name=settings.provider), settings.hybrid_threshold)
    return LLMReader(LLMSettings.from_env(**{**options, "provider": name}), name=name)


def interpret(
    text: str, project: Project, *, backend: str = "rules", **options: Any
) -> Interpretation:
    """The changes ``text`` states about ``project``, and questions where it is unclear.

    ``options`` are LLM settings (``model``, ``base_url``, ``api_key``, ``timeout_s``,
    ``prompt``, ...); the rules take none.
    """
    return make_backend(backend, **options)(text, project)
