"""The paper's change format: ``{"changes": [{"constraint_type": 1..5, "parameters": [...]}]}``.

1 ``[task_id, successor, "+"|"-"]``  2 ``[task_id, new_duration]``  3 ``[task_id, start_change]``
4 ``[robot_type_id, robot_number_change]``  5 ``[task_id1, task_id2]``.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from sitetwin.changes.vocabulary import (
    AddConflict,
    AddDependency,
    Change,
    ChangeList,
    RemoveDependency,
    RobotCount,
    RobotDown,
    RobotUp,
    SetDuration,
    ShiftStart,
)
from sitetwin.domain.io import read_document
from sitetwin.errors import ChangeError, FileFormatError, InputError

__all__ = ["from_paper", "load_changes", "paper_view", "parse_changes", "to_paper"]


def _number(value: Any, field: str) -> float:
    """A number, also written as a signed string (``"+2.5"``) as the paper's examples do."""
    if isinstance(value, bool):
        raise ChangeError("expected a number", field=field)
    if isinstance(value, int | float):
        return float(value)
    if isinstance(value, str):
        try:
            return float(value.strip())
        except ValueError:
            pass
    raise ChangeError(f"expected a number, got {value!r}", field=field)


def _string(value: Any, field: str) -> str:
    if not isinstance(value, str) or not value:
        raise ChangeError(f"expected an id, got {value!r}", field=field)
    return value


def _arity(params: list[Any], n: int, field: str) -> None:
    if len(params) != n:
        raise ChangeError(f"expected {n} parameters, got {len(params)}", field=field)


def _one_from_paper(entry: Any, field: str) -> Change:
    if not isinstance(entry, dict):
        raise ChangeError("expected an object", field=field)
    kind = entry.get("constraint_type")
    params = entry.get("parameters")
    if not isinstance(params, list):
        raise ChangeError("expected a list", field=f"{field}.parameters")
    pf = f"{field}.parameters"
    try:
        match kind:
            case 1:
                _arity(params, 3, pf)
                task, succ = _string(params[0], f"{pf}[0]"), _string(params[1], f"{pf}[1]")
                sign = str(params[2]).strip()
                if sign == "+":
                    return AddDependency(task=task, successor=succ)
                if sign == "-":
                    return RemoveDependency(task=task, successor=succ)
                raise ChangeError(f"expected '+' or '-', got {params[2]!r}", field=f"{pf}[2]")
            case 2:
                _arity(params, 2, pf)
                return SetDuration(
                    task=_string(params[0], f"{pf}[0]"), hours=_number(params[1], f"{pf}[1]")
                )
            case 3:
                _arity(params, 2, pf)
                return ShiftStart(
                    task=_string(params[0], f"{pf}[0]"), hours=_number(params[1], f"{pf}[1]")
                )
            case 4:
                _arity(params, 2, pf)
                delta = _number(params[1], f"{pf}[1]")
                if delta != int(delta):
                    raise ChangeError("robot number change must be whole", field=f"{pf}[1]")
                return RobotCount(robot_type=_string(params[0], f"{pf}[0]"), delta=int(delta))
            case 5:
                _arity(params, 2, pf)
                return AddConflict(
                    tasks=(_string(params[0], f"{pf}[0]"), _string(params[1], f"{pf}[1]"))
                )
            case _:
                raise ChangeError(
                    f"unknown constraint_type {kind!r}", field=f"{field}.constraint_type"
                )
    except ValidationError as e:
        raise ChangeError(e.errors()[0]["msg"], field=pf) from None


def from_paper(data: Any) -> list[Change]:
    """Changes from the paper's JSON object."""
    if not isinstance(data, dict) or not isinstance(data.get("changes"), list):
        raise ChangeError('expected {"changes": [...]}', field="changes")
    return [_one_from_paper(e, f"changes[{i}]") for i, e in enumerate(data["changes"])]


def _simple(x: float) -> int | float:
    """1.5 stays 1.5, 2.0 becomes 2 — the paper asks for numbers in their simplest form."""
    return int(x) if float(x).is_integer() else x


def _paper_entry(c: Change, robot_type: Callable[[str], str] | None) -> dict[str, Any] | None:
    """One change in the paper's form, or None when its five types cannot express it.

    With ``robot_type`` (robot id -> its type), a robot going down or coming back is the
    paper's robot number change of its type (-1 / +1).
    """
    match c:
        case AddDependency() | RemoveDependency():
            sign = "+" if isinstance(c, AddDependency) else "-"
            return {"constraint_type": 1, "parameters": [c.task, c.successor, sign]}
        case SetDuration():
            return {"constraint_type": 2, "parameters": [c.task, _simple(c.hours)]}
        case ShiftStart():
            return {"constraint_type": 3, "parameters": [c.task, _simple(c.hours)]}
        case RobotCount():
            return {"constraint_type": 4, "parameters": [c.robot_type, c.delta]}
        case AddConflict():
            return {"constraint_type": 5, "parameters": list(c.tasks)}
        case RobotDown() | RobotUp() if robot_type is not None:
            delta = -1 if isinstance(c, RobotDown) else 1
            return {"constraint_type": 4, "parameters": [robot_type(c.robot), delta]}
        case _:
            return None


def to_paper(changes: list[Change]) -> dict[str, Any]:
    """The paper's JSON object; raises for changes the paper's five types cannot express."""
    out: list[dict[str, Any]] = []
    for i, c in enumerate(changes):
        entry = _paper_entry(c, None)
        if entry is None:
            raise ChangeError(
                f"{c.kind!r} has no constraint type in the paper's format", field=f"changes[{i}]"
            )
        out.append(entry)
    return {"changes": out}


def paper_view(changes: list[Change], robot_type: Callable[[str], str]) -> list[dict[str, Any]]:
    """Every change in the paper's form where it has one, else in ours (with ``kind``).

    What a reader of the paper's output expects, without losing the kinds it lacks
    (earliest start, deadline, conflict removal).
    """
    return [_paper_entry(c, robot_type) or c.model_dump(mode="json") for c in changes]


def parse_changes(data: Any) -> list[Change]:
    """Changes in either format: the paper's (``constraint_type``) or ours (``kind``)."""
    entries = data.get("changes") if isinstance(data, dict) else None
    if isinstance(entries, list) and any(
        isinstance(e, dict) and "constraint_type" in e for e in entries
    ):
        return from_paper(data)
    try:
        return list(ChangeList.model_validate(data).changes)
    except ValidationError as e:
        err = e.errors()[0]
        loc = ".".join(str(p) for p in err["loc"] if not str(p).startswith(("add_", "remove_")))
        raise ChangeError(err["msg"], field=loc or "changes") from None


def load_changes(path: str | Path) -> list[Change]:
    """Changes from a JSON or YAML file in either format."""
    _, data = read_document(path)
    try:
        return parse_changes(data)
    except InputError as e:
        raise FileFormatError(str(e.args[0]), path=str(path)) from None
