"""An LLM as a backend: prompt, structured answer, check, at most two retries, questions.

The answer goes through the same check as the rules' output (``nl.check.settle``), so an
LLM can no more apply an unknown id, a cycle or a negative robot count than the rules can;
what the model gets wrong after its retries is asked, not applied.
"""

from __future__ import annotations

from collections.abc import Sequence

from sitetwin.domain.models import Project
from sitetwin.nl.check import settle
from sitetwin.nl.llm.answer import Reading, feedback, read_answer
from sitetwin.nl.llm.prompt import focus_note, load_template, render
from sitetwin.nl.llm.schema import answer_schema
from sitetwin.nl.llm.settings import LLMSettings
from sitetwin.nl.llm.transport import open_session
from sitetwin.nl.model import Interpretation

__all__ = ["LLMReader"]


class LLMReader:
    """Reads texts with one configured model; checks the settings when it is made."""

    def __init__(self, settings: LLMSettings, name: str | None = None) -> None:
        self.settings = settings
        self.name = name or settings.provider
        settings.resolved_model()
        settings.resolved_key()
        self._template = load_template(settings.prompt, settings.output)

    def __call__(self, text: str, project: Project) -> Interpretation:
        return self.read(text, project)

    def prompt(self, text: str, project: Project, focus: Sequence[tuple[int, int]] = ()) -> str:
        """The prompt sent for ``text`` (also what tests and ``--show-prompt`` look at)."""
        prompt = render(self._template, project, text, self.settings.output)
        return prompt + focus_note(text, list(focus)) if focus else prompt

    def read(
        self, text: str, project: Project, focus: Sequence[tuple[int, int]] = ()
    ) -> Interpretation:
        """The changes and questions in ``text``; with ``focus``, only those in these spans."""
        if not text.strip():
            return Interpretation(text=text, backend=self.name)
        schema = answer_schema(project, self.settings.output)
        retries = self.settings.retries
        with open_session(self.settings, schema) as session:
            reading: Reading = read_answer(
                session.ask(self.prompt(text, project, focus)), text, project
            )
            used = 0
            while reading.problems and used < retries:
                used += 1
                reading = read_answer(session.retry(feedback(reading.problems)), text, project)
        notes = []
        if reading.problems:
            notes.append(
                f"{self.name}: the answer still had {len(reading.problems)} problem(s) after "
                f"{used} retr{'y' if used == 1 else 'ies'} ({reading.problems[0]})"
            )
        return settle(text, project, self.name, [*reading.items, *reading.invalid], notes)
