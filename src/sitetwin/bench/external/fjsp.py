"""Flexible job shop (FJSPLIB ``.fjs``, e.g. Brandimarte mk01-mk10) instances as Projects.

Each machine ``Mk`` becomes a robot type of count 1. Operation ``o`` of job ``j`` is task
``J{j}.{o}``, after ``J{j}.{o-1}``. Its eligible machines are expressed by one capability
per *eligibility class*: ``on:M1|M4`` is held by exactly machines M1 and M4, so operations
with the same eligible set share a capability (fewer capabilities, same teams). The
machine-dependent times go to ``duration_hours_by_type``; ``duration_hours`` is their
maximum, a default no eligible machine ever uses.
"""

from __future__ import annotations

from pathlib import Path

from sitetwin.bench.external.text import ints, read_lines
from sitetwin.domain.models import Project, RobotType, Task
from sitetwin.errors import FileFormatError

__all__ = ["Operation", "load_fjs", "parse_fjs"]

Operation = dict[int, int]
"""Eligible machine (1-based) -> processing time."""


def _operations(row: list[int], machines: int, path: Path, line: int) -> list[Operation]:
    def fail(message: str) -> FileFormatError:
        return FileFormatError(message, path=str(path), line=line)

    if not row:
        raise fail("empty job line")
    ops: list[Operation] = []
    k = 1
    for _ in range(row[0]):
        if k >= len(row) or row[k] < 1:
            raise fail(f"operation {len(ops) + 1}: expected a positive machine count")
        n, pairs = row[k], row[k + 1 : k + 1 + 2 * row[k]]
        if len(pairs) != 2 * n:
            raise fail(f"operation {len(ops) + 1}: expected {n} (machine, time) pairs")
        op: Operation = {}
        for m, p in zip(pairs[::2], pairs[1::2], strict=True):
            if not 1 <= m <= machines or p <= 0:
                raise fail(f"operation {len(ops) + 1}: bad machine {m} or time {p}")
            op[m] = min(p, op.get(m, p))
        ops.append(op)
        k += 1 + 2 * n
    if k != len(row):
        raise fail(f"{len(row) - k} numbers left after {row[0]} operations")
    return ops


def parse_fjs(path: Path) -> tuple[int, list[list[Operation]]]:
    """Machines and, per job, its operations in order."""
    lines = [(k + 1, line) for k, line in enumerate(read_lines(path)) if line.strip()]
    if not lines:
        raise FileFormatError("empty file", path=str(path))
    no, first = lines[0]
    # The third header field (mean machines per operation) may be a float: not needed.
    head = ints(" ".join(first.split()[:2]), path, no, "the header")
    if len(head) < 2 or head[0] < 1 or head[1] < 1:
        raise FileFormatError("expected '#jobs #machines ...'", path=str(path), line=no)
    jobs, machines = head[0], head[1]
    if len(lines) - 1 != jobs:
        raise FileFormatError(f"expected {jobs} job lines, got {len(lines) - 1}", path=str(path))
    return machines, [
        _operations(ints(text, path, no, "a job line"), machines, path, no)
        for no, text in lines[1:]
    ]


def _class(op: Operation) -> str:
    return "on:" + "|".join(f"M{m}" for m in sorted(op))


def load_fjs(path: Path) -> Project:
    """The project of an ``.fjs`` instance (see the module docstring)."""
    machines, jobs = parse_fjs(path)
    held: dict[int, set[str]] = {m: set() for m in range(1, machines + 1)}
    tasks: dict[str, Task] = {}
    for j, ops in enumerate(jobs, start=1):
        for o, op in enumerate(ops, start=1):
            for m in op:
                held[m].add(_class(op))
            tasks[f"J{j}.{o}"] = Task(
                duration_hours=max(op.values()),
                duration_hours_by_type={f"M{m}": p for m, p in sorted(op.items())},
                requires={_class(op): 1},
                after=[f"J{j}.{o - 1}"] if o > 1 else [],
            )
    return Project(
        name=path.stem,
        robot_types={
            f"M{m}": RobotType(name=f"machine {m}", capabilities=sorted(caps), count=1)
            for m, caps in held.items()
            if caps
        },
        tasks=tasks,
    )
