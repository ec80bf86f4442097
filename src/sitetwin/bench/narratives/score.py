"""The paper's three metrics, defined precisely, plus per-type precision/recall and latency.

Changes are written in the paper's form (type 1-5 and parameters; conflicts as unordered
pairs; numbers compared at 1e-6) and compared as multisets, so a change stated twice must
be extracted twice. For one narrative with gold G and prediction P:

* type hits: the size of the multiset intersection of G's and P's constraint types;
* exact hits: the size of the multiset intersection of G and P;
* correct: P equals G as a multiset.

Per group, Constraint Accuracy = sum(type hits) / sum(max(|G|, |P|)), Parameter Accuracy =
sum(exact hits) / sum(max(|G|, |P|)) (missed and extra changes both count against), Correct
Rate = share of correct narratives. "Overall" is the mean over the five groups, as the paper
reports the "average performance across all difficulty levels". A change outside the five
types (our robot_down, deadline, ...) has type 0: it is always an extra.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field

from sitetwin.changes import (
    AddConflict,
    AddDependency,
    Change,
    RemoveDependency,
    RobotCount,
    SetDuration,
    ShiftStart,
)

__all__ = [
    "Key",
    "Metrics",
    "Outcome",
    "Score",
    "TypeScore",
    "key",
    "kind_of",
    "metrics",
    "per_type",
    "score",
]

Key = tuple[object, ...]
TYPES = (1, 2, 3, 4, 5)


def kind_of(k: Key) -> int:
    """The constraint type of a key (0 for kinds outside the paper's five)."""
    t = k[0]
    assert isinstance(t, int)
    return t


def _n(x: float) -> float:
    return round(float(x), 6) + 0.0


def key(change: Change) -> Key:
    """The paper's (type, parameters) of a change; type 0 for kinds the paper lacks."""
    match change:
        case AddDependency(task=p, successor=s):
            return (1, p, s, "+")
        case RemoveDependency(task=p, successor=s):
            return (1, p, s, "-")
        case SetDuration(task=t, hours=h):
            return (2, t, _n(h))
        case ShiftStart(task=t, hours=h):
            return (3, t, _n(h))
        case RobotCount(robot_type=rt, delta=d):
            return (4, rt, d)
        case AddConflict(tasks=(a, b)):
            return (5, *sorted((a, b)))
    return (0, change.kind, *(str(v) for v in change.model_dump(exclude={"kind"}).values()))


@dataclass(frozen=True)
class Outcome:
    """One narrative's gold and prediction, compared."""

    group: int
    gold: tuple[Key, ...]
    predicted: tuple[Key, ...]
    seconds: float
    error: str | None = None

    @property
    def size(self) -> int:
        return max(len(self.gold), len(self.predicted))

    @property
    def type_hits(self) -> int:
        g = Counter(kind_of(k) for k in self.gold)
        p = Counter(kind_of(k) for k in self.predicted)
        return sum((g & p).values())

    @property
    def exact_hits(self) -> int:
        return sum((Counter(self.gold) & Counter(self.predicted)).values())

    @property
    def correct(self) -> bool:
        return Counter(self.gold) == Counter(self.predicted)


@dataclass(frozen=True)
class Metrics:
    """The paper's three metrics (fractions, 0..1) over some narratives."""

    n: int
    constraint_accuracy: float
    parameter_accuracy: float
    correct_rate: float


def metrics(outcomes: Sequence[Outcome]) -> Metrics:
    size = sum(o.size for o in outcomes)
    return Metrics(
        n=len(outcomes),
        constraint_accuracy=sum(o.type_hits for o in outcomes) / size if size else 1.0,
        parameter_accuracy=sum(o.exact_hits for o in outcomes) / size if size else 1.0,
        correct_rate=sum(o.correct for o in outcomes) / len(outcomes) if outcomes else 0.0,
    )


@dataclass(frozen=True)
class TypeScore:
    """Exact-match precision, recall and F1 for one constraint type."""

    type: int
    gold: int
    predicted: int
    hits: int

    @property
    def precision(self) -> float:
        return self.hits / self.predicted if self.predicted else 1.0

    @property
    def recall(self) -> float:
        return self.hits / self.gold if self.gold else 1.0

    @property
    def f1(self) -> float:
        p, r = self.precision, self.recall
        return 2 * p * r / (p + r) if p + r else 0.0


def per_type(outcomes: Sequence[Outcome]) -> list[TypeScore]:
    """Types 1-5, and 0 for predicted kinds outside the paper's five."""
    gold: Counter[int] = Counter()
    pred: Counter[int] = Counter()
    hits: Counter[int] = Counter()
    for o in outcomes:
        gold.update(kind_of(k) for k in o.gold)
        pred.update(kind_of(k) for k in o.predicted)
        hits.update(kind_of(k) for k in (Counter(o.gold) & Counter(o.predicted)).elements())
    types = [*TYPES, *([0] if pred[0] else [])]
    return [TypeScore(t, gold[t], pred[t], hits[t]) for t in types]


@dataclass(frozen=True)
class Score:
    """Everything the report shows for one template set."""

    groups: dict[int, Metrics]
    overall: Metrics
    types: list[TypeScore]
    latency_ms: dict[str, float] = field(default_factory=dict)


def _quantile(values: Sequence[float], q: float) -> float:
    ordered = sorted(values)
    if not ordered:
        return 0.0
    i = min(len(ordered) - 1, max(0, round(q * (len(ordered) - 1))))
    return ordered[i]


def score(outcomes: Sequence[Outcome]) -> Score:
    groups = {
        g: metrics([o for o in outcomes if o.group == g])
        for g in sorted({o.group for o in outcomes})
    }
    parts = list(groups.values())
    overall = Metrics(
        n=len(outcomes),
        constraint_accuracy=sum(m.constraint_accuracy for m in parts) / len(parts),
        parameter_accuracy=sum(m.parameter_accuracy for m in parts) / len(parts),
        correct_rate=sum(m.correct_rate for m in parts) / len(parts),
    )
    ms = [o.seconds * 1000 for o in outcomes]
    latency = {
        "p50": _quantile(ms, 0.5),
        "p95": _quantile(ms, 0.95),
        "max": max(ms, default=0.0),
        "mean": sum(ms) / len(ms) if ms else 0.0,
    }
    return Score(groups, overall, per_type(outcomes), latency)
