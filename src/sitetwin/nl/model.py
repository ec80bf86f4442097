"""What an interpretation returns: changes with their evidence, and questions instead of guesses."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field

from sitetwin.changes import Change

__all__ = ["About", "Clarification", "Extracted", "Interpretation"]

About = Literal["task", "robot", "amount", "time", "invalid", "confirm"]
"""What a question asks for: which task / robot type, how much, which time, or what was meant
by a change that cannot be applied or is too uncertain to apply."""

Span = tuple[Annotated[int, Field(ge=0)], Annotated[int, Field(ge=0)]]


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class Extracted(_Frozen):
    """One change read from the text, where it was read, and how sure the reader is."""

    change: Change
    span: Span
    """Character offsets ``[start, end)`` into the interpreted text."""
    text: str
    """``text[span[0]:span[1]]``, so a UI can show the evidence without the original."""
    confidence: Annotated[float, Field(ge=0.0, le=1.0)]


class Clarification(_Frozen):
    """A question for the user where the text is ambiguous, vague or cannot be applied."""

    question: str
    span: Span
    text: str
    candidates: list[str] = []
    """Ids the user may pick from (task, robot type or robot ids); empty if open."""
    about: About = "task"


class Interpretation(_Frozen):
    """The changes a text states, in the order it states them, and the questions it raises."""

    text: str
    backend: str
    changes: list[Extracted] = []
    questions: list[Clarification] = []
    notes: list[str] = []
    """What the reader wants the user to know besides questions (e.g. a fallback taken)."""

    @property
    def change_list(self) -> list[Change]:
        """The bare changes, ready for ``sitetwin.changes.apply``."""
        return [e.change for e in self.changes]
