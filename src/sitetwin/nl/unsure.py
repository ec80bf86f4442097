"""A message that says its writer does not know which task is meant.

"From the window supplier: 'Frames delayed 1 hour.' No idea which delivery they mean" - the
reader may link "frames" to a task, but the writer has said it is open. Its task changes are
asked back, not applied: ``rules`` turns them into questions.
"""

from __future__ import annotations

import re

__all__ = ["says_unsure"]

_UNSURE = re.compile(
    r"\b(?:no\s+idea|not\s+sure|unsure|don't\s+know|do\s+not\s+know|unclear|can't\s+tell"
    r"|asked|asking|checking|check(?:ing)?\s+with\s+them|waiting\s+(?:on|for)\s+(?:a\s+)?(?:reply"
    r"|answer|confirmation))\b[^.;\n]{0,40}?\bwhich\s+(?:one|ones|set|sets|lot|delivery|task|job"
    r"|of|they|it|he|she)\b"
    r"|\bwhich\s+(?:one|set|lot|delivery|task|job)\s+(?:they|he|she|it)\s+(?:mean|means|meant)\b"
    r"|\bwhich\s+(?:one|set|lot|delivery|task|job)\s+is\s+meant\b"
)


def says_unsure(text: str) -> bool:
    """The text says it does not know which task (set, delivery) is meant."""
    return _UNSURE.search(text) is not None
