"""A tiny HTML builder: every text is escaped unless it is already ``Markup``.

No template engine is pinned in the project, and the pages are small, so views build HTML
with ``el("td", text, class_="x")``; forgetting to escape is impossible by construction.
"""

from __future__ import annotations

from collections.abc import Iterable
from html import escape

__all__ = ["Markup", "attrs", "el", "esc", "join", "void"]


class Markup(str):
    """Text that is HTML already (made by this module, never from user input)."""

    __slots__ = ()


def esc(value: object) -> Markup:
    """``value`` as HTML text: Markup passes through, anything else is escaped."""
    if isinstance(value, Markup):
        return value
    return Markup(escape(str(value), quote=True))


def _name(key: str) -> str:
    return key.rstrip("_").replace("_", "-")


def attrs(values: dict[str, object]) -> Markup:
    """`` a="1" b`` from a mapping: None and False are left out, True is a bare name.

    Python-unfriendly names: ``class_`` -> ``class``, ``data_task`` -> ``data-task``,
    ``aria_label`` -> ``aria-label``.
    """
    out = []
    for key, value in values.items():
        if value is None or value is False:
            continue
        name = _name(key)
        if value is True:
            out.append(f" {name}")
        else:
            out.append(f' {name}="{esc(value)}"')
    return Markup("".join(out))


def _flatten(children: Iterable[object]) -> Iterable[Markup]:
    for child in children:
        if child is None or child is False:
            continue
        if isinstance(child, str | int | float):
            yield esc(child)
        elif isinstance(child, Iterable):
            yield from _flatten(child)
        else:
            yield esc(child)


def join(*children: object) -> Markup:
    """Children (texts, Markup, nested iterables; None skipped) as one piece of HTML."""
    return Markup("".join(_flatten(children)))


def el(tag: str, *children: object, **attributes: object) -> Markup:
    """``<tag attributes>children</tag>``."""
    return Markup(f"<{tag}{attrs(attributes)}>{join(*children)}</{tag}>")


def void(tag: str, **attributes: object) -> Markup:
    """An element without content: ``<input ...>``, ``<meta ...>``."""
    return Markup(f"<{tag}{attrs(attributes)}>")
