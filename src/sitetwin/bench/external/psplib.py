"""PSPLIB single-mode RCPSP (``.sm``) files as Projects.

Each renewable resource ``Rk`` becomes a robot type with capability ``{Rk: 1}`` and as many
robots as the resource's availability; a job needing ``d`` units of ``Rk`` requires
``{Rk: d}``, i.e. a team of ``d`` such robots. The zero-duration source and sink (and any
other dummy) are dropped, their precedences passed through. One duration unit is one hour,
so solve with ``time_unit_hours=1``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from sitetwin.bench.external.graph import real_predecessors
from sitetwin.bench.external.text import ints, read_lines
from sitetwin.domain.models import Project, RobotType, Task
from sitetwin.errors import FileFormatError

__all__ = ["SmInstance", "load_sm", "parse_sm"]


@dataclass(frozen=True)
class SmInstance:
    """The parsed file: durations, demands, successors and availabilities (1-based jobs)."""

    durations: dict[int, int]
    demands: dict[int, list[int]]
    successors: dict[int, list[int]]
    capacities: list[int]


def _find(lines: list[str], prefix: str, path: Path) -> int:
    for k, line in enumerate(lines):
        if line.strip().startswith(prefix):
            return k
    raise FileFormatError(f"no {prefix!r} section", path=str(path))


def _header_value(lines: list[str], label: str, path: Path) -> int:
    k = _find(lines, label, path)
    _, _, value = lines[k].partition(":")
    fields = value.split()
    if not fields or not fields[0].isdigit():
        raise FileFormatError(f"expected a number after {label!r}", path=str(path), line=k + 1)
    return int(fields[0])


def _rows(lines: list[str], start: int, path: Path) -> list[tuple[int, str]]:
    """The (line number, text) rows from ``start`` to the next ``****`` line."""
    rows: list[tuple[int, str]] = []
    for k in range(start, len(lines)):
        if lines[k].startswith("*"):
            return rows
        if lines[k].strip():
            rows.append((k + 1, lines[k]))
    raise FileFormatError("section not closed by a '****' line", path=str(path), line=start + 1)


def parse_sm(path: Path) -> SmInstance:
    lines = read_lines(path)
    n_jobs = _header_value(lines, "jobs (incl. supersource/sink", path)
    n_res = _header_value(lines, "- renewable", path)
    if (nonrenewable := _header_value(lines, "- nonrenewable", path)) != 0:
        raise FileFormatError(
            f"{nonrenewable} nonrenewable resources: only single-mode RCPSP is supported",
            path=str(path),
        )
    successors: dict[int, list[int]] = {}
    for no, text in _rows(lines, _find(lines, "PRECEDENCE RELATIONS", path) + 2, path):
        row = ints(text, path, no, "a precedence row")
        if len(row) < 3 or row[1] != 1 or len(row) != 3 + row[2]:
            raise FileFormatError(
                "expected 'job 1 #successors successors...' (single mode)", path=str(path), line=no
            )
        successors[row[0]] = row[3:]
    durations: dict[int, int] = {}
    demands: dict[int, list[int]] = {}
    for no, text in _rows(lines, _find(lines, "REQUESTS/DURATIONS", path) + 3, path):
        row = ints(text, path, no, "a request row")
        if len(row) != 3 + n_res or row[1] != 1:
            raise FileFormatError(
                f"expected 'job 1 duration' and {n_res} demands", path=str(path), line=no
            )
        durations[row[0]], demands[row[0]] = row[2], row[3:]
    k = _find(lines, "RESOURCEAVAILABILITIES", path) + 2
    capacities = ints(lines[k] if k < len(lines) else "", path, k + 1, "the availabilities")
    if len(capacities) != n_res:
        raise FileFormatError(f"expected {n_res} availabilities", path=str(path), line=k + 1)
    jobs = set(range(1, n_jobs + 1))
    for what, got in (("precedence", set(successors)), ("request", set(durations))):
        if got != jobs:
            raise FileFormatError(f"{what} rows do not cover jobs 1..{n_jobs}", path=str(path))
    if bad := sorted({s for ss in successors.values() for s in ss} - jobs):
        raise FileFormatError(f"successor {bad[0]} is not a job", path=str(path))
    return SmInstance(durations, demands, successors, capacities)


def load_sm(path: Path) -> Project:
    """The project of a PSPLIB ``.sm`` file (see the module docstring for the mapping)."""
    sm = parse_sm(path)
    real = {j for j, d in sm.durations.items() if d > 0}
    preds: dict[int, set[int]] = {j: set() for j in sm.durations}
    for j, ss in sm.successors.items():
        for s in ss:
            preds[s].add(j)
    after = real_predecessors(preds, real)
    resources = [f"R{k + 1}" for k in range(len(sm.capacities))]
    return Project(
        name=path.stem,
        robot_types={
            r: RobotType(name=f"resource {r}", capabilities={r: 1}, count=c)
            for r, c in zip(resources, sm.capacities, strict=True)
        },
        tasks={
            f"J{j}": Task(
                duration_hours=sm.durations[j],
                requires={r: q for r, q in zip(resources, sm.demands[j], strict=True) if q > 0},
                after=[f"J{p}" for p in after[j]],
            )
            for j in sorted(real)
        },
    )
