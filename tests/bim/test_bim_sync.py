"""As-run write-back from a real twin run: the model follows the event log."""

from __future__ import annotations

import shutil
from pathlib import Path

from bimtest import DEMO

from sitetwin.bim.asbuilt import element_states, model_revision
from sitetwin.bim.importer import ImportResult
from sitetwin.bim.sync import AsRunModel
from sitetwin.twin.events import Event, TaskFinished
from sitetwin.twin.run import run_site
from sitetwin.twin.store import EventStore


def _run(demo_import: ImportResult, db: Path) -> list[Event]:
    summary = run_site(demo_import.project, f"sqlite:///{db}", site="bim")
    assert summary.complete
    with EventStore(f"sqlite:///{db}") as store:
        return store.events("bim")


def _built(demo_import: ImportResult, finished: set[str]) -> set[str]:
    """Elements all of whose tasks are finished (the as-built rule)."""
    link = demo_import.link
    return {g for g in link.elements if set(link.tasks_of(g)) <= finished}


def test_a_simulated_run_marks_exactly_the_finished_tasks_elements(
    demo_import: ImportResult, tmp_path: Path
) -> None:
    model = tmp_path / "site.ifc"
    shutil.copy(DEMO, model)
    events = _run(demo_import, tmp_path / "twin.db")
    # Halfway through the run: only what had finished by then is as-built.
    half = max(e.at_hours for e in events) / 2
    first_half = [e for e in events if e.at_hours <= half]
    sync = AsRunModel(model, demo_import.project, demo_import.link)
    assert sync.write_all(first_half) > 0
    finished = {e.data.task for e in first_half if isinstance(e.data, TaskFinished)}
    all_tasks = set(demo_import.project.tasks)
    states = element_states(model)
    assert {g for g, s in states.items() if s == "as-built"} == _built(demo_import, finished)
    assert finished and finished != all_tasks
    # The rest of the log; replaying the first half again writes nothing.
    revision = model_revision(model)
    assert sync.write_all(first_half) == 0
    assert model_revision(model) == revision
    sync.write_all(events)
    states = element_states(model)
    assert {g for g, s in states.items() if s == "as-built"} == set(demo_import.link.elements)
    # A fresh follower (a restarted service) replays the whole log to the same model.
    again = tmp_path / "again.ifc"
    shutil.copy(DEMO, again)
    fresh = AsRunModel(again, demo_import.project, demo_import.link, start=sync.start)
    fresh.write_all(events)
    assert element_states(again) == element_states(model)
