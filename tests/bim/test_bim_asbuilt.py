"""As-built write-back after a simulated run: exactly the completed tasks' elements change."""

from __future__ import annotations

import shutil
import threading
from datetime import datetime, timedelta
from pathlib import Path

import pytest
from bimtest import START, Solved, by_identification, ifc2x3_model, ifc4_schedule

from sitetwin.bim._ifc import open_model, pset
from sitetwin.bim.asbuilt import (
    AS_BUILT,
    IN_PROGRESS,
    UNBUILT,
    current_model,
    element_states,
    mark_as_built,
    mark_started,
    model_revision,
    schedule_start,
)
from sitetwin.bim.errors import (
    IfcFileError,
    RevisionConflictError,
    TaskNotInModelError,
    UnsupportedSchemaError,
)
from sitetwin.bim.export import validation_errors
from sitetwin.domain.models import Assignment
from sitetwin.errors import InvalidValueError


@pytest.fixture
def schedule(solved: Solved, tmp_path: Path) -> Path:
    path = tmp_path / "site.ifc"
    shutil.copy(solved.schedule, path)
    return path


def _at(hours: float) -> datetime:
    return START + timedelta(hours=hours)


def _run_until(solved: Solved, path: Path, now: float) -> set[str]:
    """Play the plan to ``now`` (hours): finished tasks marked built, running ones started."""
    done: set[str] = set()
    for a in sorted(solved.plan.tasks, key=lambda a: a.end_hours):
        if a.end_hours <= now:
            mark_as_built(path, a.id, a.robots, _at(a.start_hours), _at(a.end_hours))
            done.add(a.id)
        elif a.start_hours <= now:
            mark_started(path, a.id, a.robots, _at(a.start_hours))
    return done


def test_marks_exactly_the_completed_tasks_elements(solved: Solved, schedule: Path) -> None:
    now = 2.0
    done = _run_until(solved, schedule, now)
    link = solved.imported.link
    assert done and len(done) < len(solved.plan.tasks)
    states = element_states(schedule)
    for gid in link.elements:
        tasks = set(link.tasks_of(gid))
        expected = AS_BUILT if tasks <= done else (IN_PROGRESS if tasks & done else None)
        if expected is None:
            started = {a.id for a in solved.plan.tasks if a.start_hours <= now} & tasks
            expected = IN_PROGRESS if started else UNBUILT
        assert states[gid] == expected, (link.elements[gid].name, tasks, done)
    model = open_model(schedule)
    for a in solved.plan.tasks:
        task = by_identification(model, a.id)
        if a.id in done:
            assert task.Status == "COMPLETED"
            assert task.TaskTime.ActualStart == _at(a.start_hours).isoformat()
            assert task.TaskTime.ActualFinish == _at(a.end_hours).isoformat()
            assert task.TaskTime.Completion == 1.0
        elif a.start_hours <= now:
            assert task.Status == "IN PROGRESS" and task.TaskTime.ActualFinish is None
        else:
            assert task.Status == "NOT STARTED" and task.TaskTime.ActualStart is None
    assert validation_errors(model) == []


def test_whole_run_builds_everything(solved: Solved, schedule: Path) -> None:
    _run_until(solved, schedule, solved.plan.makespan_hours)
    assert set(element_states(schedule).values()) == {AS_BUILT}
    assert model_revision(schedule) == 1 + len(solved.plan.tasks)


def test_element_pset_says_who_and_when(solved: Solved, schedule: Path) -> None:
    a = solved.plan.by_id["T9"]
    for tid in ("T2", "T3", "T8", "T9"):
        b = solved.plan.by_id[tid]
        result = mark_as_built(schedule, tid, b.robots, _at(b.start_hours), _at(b.end_hours))
    (window,) = solved.imported.link.products["T9"]
    assert result.products == {window: AS_BUILT}
    model = open_model(schedule)  # keep the file alive while reading its entities
    props = pset(model.by_guid(window), "Pset_SiteTwinStatus")
    assert props == {
        "State": AS_BUILT,
        "Robot": ", ".join(a.robots),
        "Time": _at(a.end_hours).isoformat(),
        "Task": "T9",
    }


def test_replay_is_idempotent_and_revisions_count(solved: Solved, schedule: Path) -> None:
    a = solved.plan.by_id["T1"]
    assert model_revision(schedule) == 1  # the export
    first = mark_as_built(schedule, "T1", a.robots, _at(a.start_hours), _at(a.end_hours))
    before = schedule.read_bytes()
    again = mark_as_built(schedule, "T1", a.robots, _at(a.start_hours), _at(a.end_hours))
    assert (first.revision, first.changed) == (2, True)
    assert (again.revision, again.changed) == (2, False)
    assert schedule.read_bytes() == before
    later = mark_as_built(schedule, "T1", a.robots, _at(a.start_hours), _at(a.end_hours + 0.1))
    assert (later.revision, later.changed) == (3, True)
    other = mark_as_built(schedule, "T1", ["R1-2"], _at(a.start_hours), _at(a.end_hours + 0.1))
    assert (other.revision, other.changed) == (4, True)
    # replaying an older event of the same element after a newer one is still a no-op
    t2, t3 = solved.plan.by_id["T2"], solved.plan.by_id["T3"]
    mark_as_built(schedule, "T2", t2.robots, _at(t2.start_hours), _at(t2.end_hours))
    mark_as_built(schedule, "T3", t3.robots, _at(t3.start_hours), _at(t3.end_hours))
    replay = mark_as_built(schedule, "T2", t2.robots, _at(t2.start_hours), _at(t2.end_hours))
    assert (replay.revision, replay.changed) == (6, False)


def test_expected_revision_guards_the_write(solved: Solved, schedule: Path) -> None:
    a = solved.plan.by_id["T1"]
    with pytest.raises(RevisionConflictError, match="revision 1, not 7"):
        mark_as_built(schedule, "T1", a.robots, _at(0), _at(1), expected_revision=7)
    assert (
        mark_as_built(schedule, "T1", a.robots, _at(0), _at(1), expected_revision=1).revision == 2
    )


def test_bad_write_backs_change_nothing(schedule: Path, tmp_path: Path) -> None:
    before = schedule.read_bytes()
    with pytest.raises(
        TaskNotInModelError, match=r"site.ifc: no IfcTask with Identification 'T99'"
    ):
        mark_as_built(schedule, "T99", ["R1-1"], _at(0), _at(1))
    with pytest.raises(InvalidValueError, match="before the start"):
        mark_as_built(schedule, "T1", ["R1-1"], _at(1), _at(0))
    assert schedule.read_bytes() == before
    old = tmp_path / "old.ifc"
    ifc2x3_model(old)
    with pytest.raises(UnsupportedSchemaError, match="needs IFC4"):
        mark_as_built(old, "A1", ["R1-1"], _at(0), _at(1))
    leftovers = {p.name for p in tmp_path.iterdir()} - {
        "site.ifc",
        "site.ifc.lock",
        "old.ifc",
        "old.ifc.lock",
    }
    assert leftovers == set()


def test_concurrent_writers_lose_nothing(solved: Solved, schedule: Path) -> None:
    """Threads marking different tasks at once: the lock serialises them, every mark lands."""
    tasks = [solved.plan.by_id[t] for t in ("T1", "T2", "T4", "T5", "T6", "T14")]
    errors: list[BaseException] = []

    def mark(a: Assignment) -> None:
        try:
            mark_as_built(schedule, a.id, a.robots, _at(a.start_hours), _at(a.end_hours))
        except BaseException as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [threading.Thread(target=mark, args=(a,)) for a in tasks]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    model = open_model(schedule)
    assert all(by_identification(model, a.id).Status == "COMPLETED" for a in tasks)
    assert model_revision(schedule) == 1 + len(tasks)


def test_current_model_is_one_consistent_snapshot(solved: Solved, schedule: Path) -> None:
    snap = current_model(schedule)
    assert snap.data == schedule.read_bytes()
    assert snap.revision == 1 and snap.filename == "site.ifc" and len(snap.sha256) == 64
    a = solved.plan.by_id["T1"]
    mark_as_built(schedule, "T1", a.robots, _at(a.start_hours), _at(a.end_hours))
    newer = current_model(schedule)
    assert newer.revision == 2 and newer.sha256 != snap.sha256


def test_write_back_into_a_foreign_schedule(tmp_path: Path) -> None:
    """A model whose schedule came from another tool takes write-backs too (by Identification)."""
    model = tmp_path / "hand.ifc"
    ifc4_schedule(model)
    first = mark_as_built(model, "W.1", ["R1-1"], _at(0), _at(0.25))
    assert list(first.products.values()) == [IN_PROGRESS]  # the wall still needs W.2
    second = mark_as_built(model, "W.2", ["R4-1"], _at(0.25), _at(1.75))
    assert list(second.products.values()) == [AS_BUILT]
    assert (first.revision, second.revision) == (1, 2)
    assert schedule_start(model) is None  # not a sitetwin schedule


def test_schedule_start_and_missing_model(schedule: Path, tmp_path: Path) -> None:
    assert schedule_start(schedule) == START
    with pytest.raises(IfcFileError, match=r"gone\.ifc: no such file"):
        mark_as_built(tmp_path / "gone.ifc", "T1", ["R1-1"], _at(0), _at(1))
    assert not (tmp_path / "gone.ifc.lock").exists()
