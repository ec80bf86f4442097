"""How the UI writes times and statuses: one place, so every view reads the same.

Times are the site clock, hours since the project started, written ``h:mm`` (``1:15``);
durations as people say them (``45 min``, ``1 h 30 min``). Every status comes with a
symbol and a word, never as a colour alone.
"""

from __future__ import annotations

from sitetwin.ui.html import Markup, el

__all__ = [
    "DASH",
    "ELEMENT_STATUSES",
    "MATERIAL_STATUSES",
    "ROBOT_STATUSES",
    "TASK_STATUSES",
    "arrows",
    "battery",
    "clock",
    "duration",
    "signed",
    "status_badge",
]

DASH = "\u2013"


def arrows(text: str) -> str:
    """``R6 Sprayer robots: 1 -> 0`` as people write it: ``1 → 0`` (the change vocabulary
    keeps ASCII for logs and JSON; the page reads better with the arrow)."""
    return text.replace(" -> ", " \u2192 ")


TASK_STATUSES: dict[str, tuple[str, str]] = {
    "uninitiated": ("○", "uninitiated"),
    "ongoing": ("◐", "ongoing"),
    "completed": ("●", "completed"),
    "blocked": ("⊘", "blocked"),
    "failed": ("✕", "failed"),
    "cancelled": ("↺", "cancelled"),
}
"""symbol, word; the first five are always counted, ``cancelled`` when there are any."""

ROBOT_STATUSES: dict[str, tuple[str, str]] = {
    "idle": ("○", "idle"),
    "working": ("▶", "working"),
    "charging": ("⚡", "charging"),
    "offline": ("⚠", "offline"),
    "error": ("⚠", "error"),
}

MATERIAL_STATUSES: dict[str, tuple[str, str]] = {
    "on_order": ("◌", "on order"),
    "delivered": ("▣", "on site"),
    "carried": ("⇢", "carried"),
    "installed": ("■", "installed"),
}

ELEMENT_STATUSES: dict[str, tuple[str, str]] = {
    "unbuilt": ("◌", "unbuilt"),
    "in_progress": ("◐", "in progress"),
    "as_built": ("■", "as-built"),
}


def clock(hours: float | None) -> str:
    """Site time ``h:mm`` (``0:15``, ``12:05``); a dash when unknown."""
    if hours is None:
        return DASH
    minutes = round(max(hours, 0.0) * 60)
    return f"{minutes // 60}:{minutes % 60:02d}"


def duration(hours: float) -> str:
    """``45 min``, ``1 h``, ``2 h 30 min`` (rounded to the minute)."""
    minutes = round(abs(hours) * 60)
    h, m = divmod(minutes, 60)
    if h and m:
        return f"{h} h {m} min"
    if h:
        return f"{h} h"
    return f"{m} min"


def signed(hours: float) -> str:
    """A change of time: ``+1 h``, ``±0``, or 15 min with a real minus sign in front."""
    if round(abs(hours) * 60) == 0:
        return "±0"
    return ("+" if hours > 0 else "\u2212") + duration(hours)


def battery(level: float | None) -> str:
    return DASH if level is None else f"{round(level * 100)} %"


def status_badge(kind: str, status: str, vocabulary: dict[str, tuple[str, str]]) -> Markup:
    """``◐ ongoing`` with a class for colour; the symbol and the word carry the meaning."""
    symbol, word = vocabulary.get(status, ("•", status.replace("_", " ")))
    return el(
        "span",
        el("span", symbol, class_="sym", aria_hidden="true"),
        " ",
        word,
        class_=f"badge {kind}-{status}",
    )
