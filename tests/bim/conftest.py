"""Fixtures of the BIM tests: the demo building imported, solved and exported once per session."""

from __future__ import annotations

import pytest
from bimtest import CREATED, DEMO, MAPPING, START, Solved

from sitetwin.bim.export import write_schedule
from sitetwin.bim.importer import ImportResult, import_model
from sitetwin.solver import SolveOptions, Status, solve


@pytest.fixture(scope="session")
def demo_import() -> ImportResult:
    return import_model(DEMO, MAPPING)


@pytest.fixture(scope="session")
def solved(demo_import: ImportResult, tmp_path_factory: pytest.TempPathFactory) -> Solved:
    result = solve(demo_import.project, SolveOptions(workers=1, seed=1, time_limit_s=30))
    assert result.status is Status.OPTIMAL and result.plan is not None
    out = tmp_path_factory.mktemp("schedule") / "schedule.ifc"
    write_schedule(
        out,
        demo_import.project,
        result.plan,
        start=START,
        model=DEMO,
        link=demo_import.link,
        created=CREATED,
    )
    return Solved(demo_import, result.plan, out)
