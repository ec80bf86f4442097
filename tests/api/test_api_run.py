"""The paper's case study runs to completion over the API with the simulated fleet at
maximum speed, on SQLite and PostgreSQL; every adopted plan passes ``plan.check``."""

from __future__ import annotations

from typing import Any

from api.support import ServerThread, all_events, site_config, wait_for
from sitetwin.api.auth import Role
from sitetwin.api.views import task_public
from sitetwin.domain import paper_case_study
from sitetwin.twin.orchestrator import state_digest
from sitetwin.twin.state import fold
from twin.twin_support import audit_plans, disruption_scenario


def test_case_study_completes_over_the_api(db_url: str) -> None:
    config = site_config("case", None, disruption_scenario())
    with ServerThread(db_url, [(config, paper_case_study())]) as server:
        api = server.client(Role.VIEWER)

        def done() -> dict[str, Any] | None:
            site: dict[str, Any] = api.get("/api/sites/case").json()
            return site if site["complete"] and not site["running"] else None

        site = wait_for(done, 120, what="the case study to complete")
        assert site["tasks"] == {"completed": 18}
        assert site["actual_makespan_hours"] > site["planned_makespan_hours"] == 5.25
        assert site["plan_version"] >= 4  # late material, text change, breakdown, repair...
        events = all_events(api, "case")
        assert [e.revision for e in events] == list(range(1, site["revision"] + 1))
        audits = audit_plans(events)
        assert len(audits) == site["plan_version"]
        assert all(not found for _, found in audits), audits
        state = fold(events)
        assert api.get("/api/sites/case/state").json()["digest"] == state_digest(state)
        tasks = api.get("/api/sites/case/tasks").json()
        assert state.project is not None
        assert tasks == [
            task_public(state.project, t).model_dump(mode="json") for t in state.tasks.values()
        ]
        plans = api.get("/api/sites/case/plans").json()
        assert [p["version"] for p in plans] == list(range(1, site["plan_version"] + 1))
        print(
            f"\ncase study over the API: actual makespan {site['actual_makespan_hours']:.3f} h,"
            f" {site['plan_version']} plan versions, {site['revision']} events"
        )
