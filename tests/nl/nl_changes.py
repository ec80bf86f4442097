"""Short constructors for the expected changes in the hand-written NL tests."""

from __future__ import annotations

from collections import Counter

from nl_catalogues import case_study

from sitetwin.bench.narratives.messages import paper_keys
from sitetwin.changes import (
    AddConflict,
    AddDependency,
    Change,
    RemoveDependency,
    RobotCount,
    SetDuration,
    ShiftStart,
)
from sitetwin.nl import Interpretation, interpret


def dur(task: str, hours: float) -> SetDuration:
    return SetDuration(task=task, hours=hours)


def shift(task: str, hours: float) -> ShiftStart:
    return ShiftStart(task=task, hours=hours)


def dep(pred: str, succ: str) -> AddDependency:
    return AddDependency(task=pred, successor=succ)


def undep(pred: str, succ: str) -> RemoveDependency:
    return RemoveDependency(task=pred, successor=succ)


def conflict(a: str, b: str) -> AddConflict:
    return AddConflict(tasks=(a, b))


def count(rt: str, delta: int) -> RobotCount:
    return RobotCount(robot_type=rt, delta=delta)


def case_keys(changes: list[Change]) -> Counter[object]:
    """Changes as the paper's keys on the case study, a multiset: how the corpora compare."""
    return Counter(paper_keys(changes, case_study()))


def assert_reads(text: str, expected: list[Change]) -> Interpretation:
    """Assert the rules read ``text`` on the case study as ``expected``; the reading, for more."""
    result = interpret(text, case_study())
    assert case_keys(result.change_list) == case_keys(expected), (
        result.change_list,
        result.questions,
    )
    return result
