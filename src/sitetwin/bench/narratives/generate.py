"""Seeded narratives in the style of the paper's 500 test samples, with their gold changes.

Five groups (1-5 changes per narrative), each change one of the paper's five constraint
types drawn at random, phrased by a template set, with the paper's filler clauses, robots
described by capability, durations in words and minutes, distractor sentences, and now and
then the same change stated twice (as in the paper's Example 2). Every narrative's gold
changes apply to the benchmark project, in order.
"""

from __future__ import annotations

import random
from dataclasses import dataclass
from itertools import count

from sitetwin.bench.narratives.phrases import (
    ROBOTS,
    ROBOTS_HELD_OUT,
    ROBOTS_HELD_OUT_2,
    TASK_REFS,
    TASK_REFS_HELD_OUT,
    TASK_REFS_HELD_OUT_2,
    TASK_VERBS,
    WORKERS,
    article,
    cap,
    say_count,
    say_hours,
)
from sitetwin.bench.narratives.templates import TemplateSet
from sitetwin.changes import (
    AddConflict,
    AddDependency,
    Change,
    RemoveDependency,
    RobotCount,
    SetDuration,
    ShiftStart,
    apply_one,
)
from sitetwin.domain import Project, paper_catalogue
from sitetwin.errors import InputError

__all__ = ["FLEET_PER_TYPE", "Narrative", "generate", "group_of", "narrative_project"]

FLEET_PER_TYPE = 6
"""Robots of every type in the benchmark project, so every drawn removal applies."""
DURATIONS = (0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0)
SHIFTS = (0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0)
CONFLICT_TASKS = ("T6", "T7", "T8", "T9", "T10", "T11", "T12", "T13", "T14")
"""Tasks people work on (the paper's conflict family shares one worker among such tasks)."""
P_REMOVE_DEPENDENCY = 0.25
P_EARLIER = 0.2
P_MORE_ROBOTS = 0.25
P_FILLER = 0.5
P_DISTRACTOR = 0.3
P_DUPLICATE = 0.15
_ATTEMPTS = 50


@dataclass(frozen=True)
class Narrative:
    """One test sample: the text and the changes it states."""

    id: str
    group: int
    templates: str
    text: str
    gold: tuple[Change, ...]


def narrative_project() -> Project:
    """The paper's catalogue (T1-T14, R1-R7) with six robots of each type."""
    catalogue = paper_catalogue()
    return catalogue.with_fleet(dict.fromkeys(catalogue.robot_types, FLEET_PER_TYPE))


def group_of(k: int, n: int) -> int:
    """Narrative ``k`` of ``n`` is in group 1..5 (equal groups when 5 divides n)."""
    return 1 + k * 5 // n


_EXTRA_TASKS = {"held-out": TASK_REFS_HELD_OUT, "held-out-2": TASK_REFS_HELD_OUT_2}
_EXTRA_ROBOTS = {"held-out": ROBOTS_HELD_OUT, "held-out-2": ROBOTS_HELD_OUT_2}


def _tasks_for(template: str, project: Project) -> list[str]:
    """Tasks a template may be about: one that speaks of a person needs a person's task."""
    person = any(w in template for w in ("{worker}", "worker", "specialist", "crew", "team"))
    return sorted(WORKERS) if person else list(project.tasks)


class _Unlucky(Exception):
    """This draw cannot be completed; draw again."""


@dataclass
class _Clause:
    text: str
    order: bool
    change: Change
    kind: int


class _Draw:
    """One narrative being drawn."""

    def __init__(self, rng: random.Random, ts: TemplateSet, project: Project) -> None:
        self.rng = rng
        self.ts = ts
        self.project = project
        self.running = project
        self.used: set[tuple[object, ...]] = set()

    # ------------------------------------------------------------------ words

    def task(self, tid: str) -> str:
        pool = TASK_REFS[tid]
        extra = _EXTRA_TASKS.get(self.ts.names)
        if extra and self.rng.random() < 0.5:
            pool = extra[tid]
        return self.rng.choice(pool)

    def hours(self, h: float) -> str:
        return say_hours(h, self.rng.choice(self.ts.hour_styles), self.rng)

    def robots(self, rt: str) -> tuple[str, str]:
        """Plural and singular descriptions of a robot type."""
        pool = ROBOTS[rt]
        extra = _EXTRA_ROBOTS.get(self.ts.names)
        if extra and self.rng.random() < 0.5:
            pool = extra[rt]
        desc = self.rng.choice(pool)
        return desc.format(s="s"), desc.format(s="")

    def template(self, options: tuple[str, ...], needs_worker: bool = True) -> str:
        return self.rng.choice([t for t in options if needs_worker or "{worker}" not in t])

    def accept(self, change: Change, key: tuple[object, ...]) -> None:
        if key in self.used:
            raise _Unlucky
        try:
            self.running = apply_one(self.running, change)
        except InputError:
            raise _Unlucky from None
        self.used.add(key)

    @staticmethod
    def fill(template: str, **slots: str) -> tuple[str, bool]:
        order = template.startswith("!")
        return template.lstrip("!").format(**slots), order

    # --------------------------------------------------------------- changes

    def dependency(self) -> _Clause:
        tasks = self.running.tasks
        if self.rng.random() < P_REMOVE_DEPENDENCY:
            edges = [(p, s) for s, t in tasks.items() for p in t.after]
            pred, succ = self.rng.choice(edges)
            change: Change = RemoveDependency(task=pred, successor=succ)
            options = self.ts.dependency_remove
        else:
            pred, succ = self.rng.sample(list(tasks), 2)
            if pred in tasks[succ].after:
                raise _Unlucky
            change = AddDependency(task=pred, successor=succ)
            options = self.ts.dependency_add
        self.accept(change, (1, *sorted((pred, succ))))
        text, order = self.fill(self.template(options), pred=self.task(pred), succ=self.task(succ))
        return _Clause(text, order, change, 1)

    def duration(self) -> _Clause:
        template = self.template(self.ts.duration)
        tid = self.rng.choice(_tasks_for(template, self.running))
        old = self.project.tasks[tid].duration_hours
        hours = self.rng.choice([h for h in DURATIONS if h != old])
        change = SetDuration(task=tid, hours=hours)
        self.accept(change, (2, tid))
        text, order = self.fill(
            template,
            task=self.task(tid),
            hours=self.hours(hours),
            old=self.hours(old),
            worker=WORKERS.get(tid, ""),
        )
        return _Clause(text, order, change, 2)

    def shift(self) -> _Clause:
        earlier = self.rng.random() < P_EARLIER
        template = self.template(self.ts.shift_earlier if earlier else self.ts.shift_later)
        tid = self.rng.choice(_tasks_for(template, self.running))
        hours = self.rng.choice(SHIFTS)
        change = ShiftStart(task=tid, hours=-hours if earlier else hours)
        self.accept(change, (3, tid))
        text, order = self.fill(
            template,
            task=self.task(tid),
            hours=self.hours(hours),
            verb=TASK_VERBS[tid],
            worker=WORKERS.get(tid, ""),
        )
        return _Clause(text, order, change, 3)

    def robots_change(self) -> _Clause:
        rt = self.rng.choice(list(self.running.robot_types))
        more = self.rng.random() < P_MORE_ROBOTS
        n = self.rng.choice((1, 2)) if more else self.rng.choices((1, 2, 3), (5, 3.5, 1.5))[0]
        change = RobotCount(robot_type=rt, delta=n if more else -n)
        if self.running.count(rt) - (0 if more else n) < 1:
            raise _Unlucky
        self.accept(change, (4, rt, len(self.used)))
        if more:
            options = self.ts.robots_more_one if n == 1 else self.ts.robots_more_many
        else:
            options = self.ts.robots_fewer_one if n == 1 else self.ts.robots_fewer_many
        plural, singular = self.robots(rt)
        text, order = self.fill(
            self.template(options),
            robots=plural,
            robot=f"{article(singular)} {singular}",
            robot_bare=singular,
            n=say_count(n, self.rng.choice(self.ts.count_styles)),
        )
        return _Clause(text, order, change, 4)

    def conflict(self) -> _Clause:
        a, b = self.rng.sample(CONFLICT_TASKS, 2)
        tasks = self.running.tasks
        if a in tasks[b].after or b in tasks[a].after:
            raise _Unlucky
        change = AddConflict(tasks=(a, b))
        self.accept(change, (5, *sorted((a, b))))
        text, order = self.fill(self.template(self.ts.conflict), a=self.task(a), b=self.task(b))
        return _Clause(text, order, change, 5)

    def duplicate(self, clauses: list[_Clause]) -> _Clause:
        """The same change again, word for word or in other words (types 2, 3, 5 only)."""
        again = [c for c in clauses if c.kind in (2, 3, 5)]
        if not again:
            raise _Unlucky
        first = self.rng.choice(again)
        self.running = apply_one(self.running, first.change)
        return first

    # ------------------------------------------------------------- assembly

    def narrative(self, group: int) -> tuple[str, tuple[Change, ...]]:
        makers = (self.dependency, self.duration, self.shift, self.robots_change, self.conflict)
        clauses: list[_Clause] = []
        duplicate = group >= 2 and self.rng.random() < P_DUPLICATE
        for i in range(group):
            if duplicate and i == group - 1:
                clauses.append(self.duplicate(clauses))
            else:
                clauses.append(self.rng.choice(makers)())
        return self.join(clauses), tuple(c.change for c in clauses)

    def join(self, clauses: list[_Clause]) -> str:
        parts: list[str] = []
        for i, c in enumerate(clauses):
            body = c.text
            if not c.order and self.rng.random() < P_FILLER:
                body = f"{self.rng.choice(self.ts.fillers)} {body}"
            if i == 0:
                parts.append(cap(body))
                continue
            parts.append(self.rng.choice(self.ts.connectors) + body)
        text = "".join(parts) + "."
        if self.rng.random() < P_DISTRACTOR:
            distractor = self.rng.choice(self.ts.distractors)
            text = f"{distractor} {text}" if self.rng.random() < 0.5 else f"{text} {distractor}"
        return text


def generate(n: int, seed: int, templates: TemplateSet) -> list[Narrative]:
    """``n`` narratives in five equal groups; the same seed gives the same narratives."""
    project = narrative_project()
    out: list[Narrative] = []
    for k in range(n):
        group = group_of(k, n)
        for attempt in count():
            if attempt >= _ATTEMPTS:
                raise RuntimeError(f"cannot draw narrative {k}")  # pragma: no cover
            rng = random.Random(f"sitetwin-narratives:{seed}:{templates.name}:{k}:{attempt}")
            try:
                text, gold = _Draw(rng, templates, project).narrative(group)
            except _Unlucky:
                continue
            out.append(Narrative(f"{templates.name}-{k:03d}", group, templates.name, text, gold))
            break
    return out
