"""The paper's narrative benchmark: seeded site narratives, their gold changes, the scores.

``generate`` draws narratives in five groups of 1-5 changes from a template set (``tuned``
or ``held-out``, see ``templates``); ``score`` computes the paper's Constraint Accuracy,
Parameter Accuracy and Correct Rate; ``report`` writes JSON, Markdown and a bar chart.
"""

from sitetwin.bench.narratives.generate import Narrative, generate, narrative_project
from sitetwin.bench.narratives.templates import (
    HELD_OUT,
    HELD_OUT_2,
    TEMPLATE_SETS,
    TUNED,
    TemplateSet,
)

__all__ = [
    "HELD_OUT",
    "HELD_OUT_2",
    "TEMPLATE_SETS",
    "TUNED",
    "Narrative",
    "TemplateSet",
    "generate",
    "narrative_project",
]
