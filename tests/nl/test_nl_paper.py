"""The paper's prompt examples (Appendix) and in-text examples are the ground truth."""

from __future__ import annotations

from typing import Any

import pytest
from nl_catalogues import big_fleet, case_study

from sitetwin.changes import apply, to_paper
from sitetwin.domain import Project
from sitetwin.nl import interpret

EXAMPLE_1 = (
    "Due to how things are unfolding on-site, it's understood that the drilling machine is not "
    "functioning, so the wall will be drilled manually. The task is expected to take two hours, "
    "and in light of recent discussions, after coordinating with field staff, it seems that the "
    "original worker assigned to install the HVAC duct is no longer available; however, we have "
    "secured another worker who can arrive in 150 minutes."
)
EXAMPLE_2 = (
    "Recent developments suggest that wall painting takes 1.5 hours instead of 1 hour due to the "
    "need for multiple coats, and in light of recent adjustments, a revised understanding across "
    "teams indicates that a specialist required for electrical conduit installation calls in "
    "sick, preventing work from starting for 2 hours., followed by further refinements as recent "
    "developments suggest that wall painting takes 1.5 hours instead of 1 hour due to the need "
    "for multiple coats."
)
EXAMPLE_3 = (
    "Task dependencies have shifted, and one of the robots capable of handling heavy loads and "
    "performing fine, precise tasks is currently out of service due to a mechanical failure. "
    "Additionally, in light of recent discussions and the evolving situation on-site, it appears "
    "that two robots with high-capacity arms and fine-movement grippers were not charged, and "
    "have now run out of power."
)


def paper_output(text: str, project: Project) -> list[dict[str, Any]]:
    result = interpret(text, project)
    apply(project, result.change_list)
    assert result.questions == []
    changes: list[dict[str, Any]] = to_paper(result.change_list)["changes"]
    return changes


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        (
            EXAMPLE_1,
            [
                {"constraint_type": 2, "parameters": ["T6", 2]},
                {"constraint_type": 3, "parameters": ["T11", 2.5]},
            ],
        ),
        (
            EXAMPLE_2,
            [
                {"constraint_type": 2, "parameters": ["T13", 1.5]},
                {"constraint_type": 3, "parameters": ["T7", 2]},
                {"constraint_type": 2, "parameters": ["T13", 1.5]},
            ],
        ),
        (
            EXAMPLE_3,
            [
                {"constraint_type": 4, "parameters": ["R2", -1]},
                {"constraint_type": 4, "parameters": ["R2", -2]},
            ],
        ),
        (
            "Our skilled wall-drilling worker will be arriving an hour late",
            [{"constraint_type": 3, "parameters": ["T6", 1]}],
        ),
        (
            "The owner has requested that painting be completed before window installation",
            [{"constraint_type": 1, "parameters": ["T13", "T9", "+"]}],
        ),
    ],
)
def test_prompt_examples(text: str, expected: list[dict[str, Any]]) -> None:
    # Example 3 removes three R2 robots: read it against a fleet that has them.
    assert paper_output(text, big_fleet()) == expected


def test_examples_one_and_two_on_the_case_study() -> None:
    assert [c["parameters"][0] for c in paper_output(EXAMPLE_1, case_study())] == ["T6", "T11"]
    assert [c["parameters"][0] for c in paper_output(EXAMPLE_2, case_study())] == [
        "T13",
        "T7",
        "T13",
    ]


def test_example_three_on_the_case_study_asks_about_the_third_robot() -> None:
    result = interpret(EXAMPLE_3, case_study())
    assert [c.change for c in result.changes] == [
        c.change for c in interpret(EXAMPLE_3, big_fleet()).changes[:1]
    ]
    assert [q.about for q in result.questions] == ["invalid"]


def test_evidence_spans() -> None:
    result = interpret(EXAMPLE_2, case_study())
    texts = [e.text for e in result.changes]
    assert texts[0] == "wall painting takes 1.5 hours instead of 1 hour"
    assert "electrical conduit installation" in texts[1]
    assert texts[1].endswith("preventing work from starting for 2 hours")
    assert result.changes[2].span[0] > result.changes[1].span[1]
    result = interpret(EXAMPLE_3, big_fleet())
    assert result.changes[0].text.startswith("one of the robots capable of handling heavy loads")
    assert result.changes[1].text.startswith("two robots with high-capacity arms")


def test_carried_subject_points_at_the_cue() -> None:
    result = interpret(EXAMPLE_1, case_study())
    assert [e.text for e in result.changes] == ["take two hours", "arrive in 150 minutes"]
    direct = interpret("Drilling the wall is expected to take two hours", case_study())
    assert result.changes[0].confidence < direct.changes[0].confidence
