"""Operator commands over HTTP: interventions (preview, confirm, reject), typed changes with
idempotency keys, disruptions, replans, plan versions and diffs, and admin site creation."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import httpx
import pytest

from api.support import ServerThread, all_events, site_config, wait_for
from sitetwin.api.auth import Role
from sitetwin.domain import paper_case_study
from twin.twin_support import audit_plans

SITE = "ops"


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[ServerThread]:
    url = f"sqlite:///{tmp_path_factory.mktemp('ops') / 'api.db'}"
    # One site hour per real hour: nothing finishes while the test talks to it.
    with ServerThread(url, [(site_config(SITE, 1.0), paper_case_study())]) as s:
        yield s


def site(api: httpx.Client) -> dict[str, Any]:
    body: dict[str, Any] = api.get(f"/api/sites/{SITE}").json()
    return body


def test_intervention_preview_confirm_and_reject(server: ServerThread) -> None:
    api = server.client(Role.OPERATOR)
    base = f"/api/sites/{SITE}/interventions"
    before = site(api)
    text = "Installing the window frame will take 2 hours."
    made = api.post(base, json={"text": text}, headers={"Idempotency-Key": "frame-1"})
    assert made.status_code == 201, made.text
    preview = made.json()
    assert preview["status"] == "pending"
    assert preview["preview"]["changes"] == [{"kind": "duration", "task": "T8", "hours": 2.0}]
    assert "T8" in preview["preview"]["descriptions"][0]
    assert preview["preview"]["evidence"][0]["text"]
    again = api.post(base, json={"text": text}, headers={"Idempotency-Key": "frame-1"})
    assert again.json()["id"] == preview["id"]
    after_preview = site(api)
    assert after_preview["plan_version"] == before["plan_version"], "a preview applied something"
    project = api.get(f"/api/sites/{SITE}/project").json()
    assert project["tasks"]["T8"]["duration_hours"] == 1.0

    confirmed = api.post(f"{base}/{preview['id']}/confirm")
    assert confirmed.status_code == 200, confirmed.text
    result = confirmed.json()
    assert result["intervention"]["status"] == "confirmed"
    assert result["plan"]["version"] == before["plan_version"] + 1
    assert "T8" in result["plan"]["reason"]
    assert api.get(f"/api/sites/{SITE}/project").json()["tasks"]["T8"]["duration_hours"] == 2.0
    assert api.post(f"{base}/{preview['id']}/confirm").json()["plan"] is None  # idempotent
    assert api.post(f"{base}/{preview['id']}/reject").status_code == 409

    other = api.post(base, json={"text": "Drill Wall will take 3 hours"}).json()
    rejected = api.post(f"{base}/{other['id']}/reject", json={"reason": "not true"})
    assert rejected.json()["status"] == "rejected"
    r = api.post(f"{base}/{other['id']}/confirm")
    assert r.status_code == 409 and r.json()["field"] == "intervention"
    assert [i["id"] for i in api.get(base).json()] == [preview["id"], other["id"]]
    unclear = api.post(base, json={"text": "the weather is nice"}).json()
    r = api.post(f"{base}/{unclear['id']}/confirm")
    assert r.status_code == 409 and "no changes" in r.json()["error"]


def test_typed_changes_replan_and_versions(server: ServerThread) -> None:
    api = server.client(Role.OPERATOR)
    before = site(api)["plan_version"]
    change = {"changes": [{"kind": "duration", "task": "T14", "hours": 1.0}]}
    r = api.post(f"/api/sites/{SITE}/changes", json=change, headers={"Idempotency-Key": "k1"})
    assert r.status_code == 200, r.text
    assert r.json()["duplicate"] is False
    version = r.json()["plan"]["version"]
    assert version == before + 1
    r = api.post(f"/api/sites/{SITE}/changes", json=change, headers={"Idempotency-Key": "k1"})
    assert r.json()["duplicate"] is True and r.json()["plan"]["version"] == version
    replanned = api.post(f"/api/sites/{SITE}/replan", json={"reason": "just checking"})
    assert replanned.status_code == 200, replanned.text
    assert replanned.json()["version"] == version + 1
    assert replanned.json()["reason"] == "just checking"

    plans = api.get(f"/api/sites/{SITE}/plans").json()
    assert [p["version"] for p in plans] == list(range(1, version + 2))
    current = api.get(f"/api/sites/{SITE}/plan").json()
    assert current["version"] == version + 1
    diff = api.get(f"/api/sites/{SITE}/plans/{version}/diff").json()
    assert any(m["task"] == "T14" for m in diff["moved"])
    full = api.get(f"/api/sites/{SITE}/plans/{version}/diff", params={"against": 1}).json()
    assert full["makespan_before_hours"] == plans[0]["makespan_hours"]
    gantt = api.get(f"/api/sites/{SITE}/plan/gantt").json()
    assert {lane["robot"] for lane in gantt["lanes"]} >= {"R1-1", "R2-1", "R6-1"}
    assert gantt["critical_path"] and gantt["after"]["T7"] == ["T1", "T6"]
    audits = audit_plans(all_events(api, SITE))
    assert len(audits) == version + 1
    assert all(not found for _, found in audits), audits
    v1 = api.get(f"/api/sites/{SITE}/plans/1").json()
    assert v1["reason"] == "initial plan" and v1["at_hours"] is None


def test_disruption_goes_to_the_simulation(server: ServerThread) -> None:
    api = server.client(Role.OPERATOR)
    before = site(api)["plan_version"]
    r = api.post(
        f"/api/sites/{SITE}/disruptions", json={"kind": "robot_breakdown", "robot": "R2-1"}
    )
    assert r.status_code == 202, r.text
    assert r.json() == {"accepted_by": "simulation", "plan": None}

    def replanned() -> dict[str, Any] | None:
        robot: dict[str, Any] = api.get(f"/api/sites/{SITE}/robots/R2-1").json()
        return robot if robot["status"] == "error" and site(api)["plan_version"] > before else None

    robot = wait_for(replanned, 30, what="the breakdown to be seen and replanned")
    assert robot["type"] == "R2" and robot["type_name"] == "Heavy precise manipulator"
    disruptions = api.get(f"/api/sites/{SITE}/disruptions").json()
    assert any(d["robot"] == "R2-1" and d["source"] == "fleet" for d in disruptions)
    r = api.post(
        f"/api/sites/{SITE}/disruptions",
        json={"kind": "material_delayed", "material": "M-T4", "until_hours": 0.0},
    )
    assert r.status_code == 422 and r.json()["field"] == "until_hours"
    r = api.post(f"/api/sites/{SITE}/disruptions", json={"kind": "robot_repaired", "robot": "R2-1"})
    assert r.status_code == 202


def test_trackers(server: ServerThread) -> None:
    api = server.client(Role.VIEWER)
    tasks = api.get(f"/api/sites/{SITE}/tasks").json()
    assert len(tasks) == 18
    assert {t["status"] for t in tasks} <= {"uninitiated", "ongoing", "blocked", "completed"}
    t7 = api.get(f"/api/sites/{SITE}/tasks/T7").json()
    assert t7["after"] == ["T1", "T6"] and t7["planned"]["robots"]
    found = api.get(f"/api/sites/{SITE}/tasks", params={"q": "window"}).json()
    assert {t["id"] for t in found} == {"T2", "T3", "T8", "T9", "T2.2", "T3.2", "T8.2", "T9.2"}
    assert len(api.get(f"/api/sites/{SITE}/robots").json()) == 7
    materials = api.get(f"/api/sites/{SITE}/materials").json()
    assert {m["id"] for m in materials} >= {"M-T1", "M-T5"}
    assert api.get(f"/api/sites/{SITE}/materials/M-T1").json()["delivered_by"] == "T1"
    page = api.get(f"/api/sites/{SITE}/events", params={"since": 0, "limit": 5}).json()
    assert [e["revision"] for e in page["events"]] == [1, 2, 3, 4, 5]
    assert page["next_since"] == 5 and page["last_revision"] >= 5
    typed = api.get(
        f"/api/sites/{SITE}/events", params={"types": "plan_adopted,project_loaded"}
    ).json()
    assert {e["data"]["type"] for e in typed["events"]} == {"plan_adopted", "project_loaded"}
    assert api.get("/readyz").json() == {"status": "ready", "sites": [SITE]}
    assert api.get("/healthz").json() == {"status": "ok"}


def test_admin_creates_a_site(server: ServerThread) -> None:
    admin = server.client(Role.ADMIN)
    tasks: dict[str, dict[str, Any]] = {
        "A": {"name": "Bring", "duration_hours": 1, "requires": {"cargo": 1}},
        "B": {"name": "Take", "duration_hours": 1, "requires": {"cargo": 1}, "after": ["A"]},
    }
    project: dict[str, Any] = {
        "name": "Two tasks",
        "robot_types": {"R1": {"name": "Cargo", "capabilities": {"cargo": 1}, "count": 1}},
        "tasks": tasks,
    }
    body = {"id": "small", "project": project, "fleet": {"speed": None}}
    made = admin.post("/api/sites", json=body)
    assert made.status_code == 201, made.text
    assert made.json()["plan_version"] == 1
    assert admin.post("/api/sites", json=body).status_code == 409
    looped = {**project, "tasks": {**tasks, "A": {**tasks["A"], "after": ["B"]}}}
    r = admin.post("/api/sites", json={"id": "loop", "project": looped})
    assert r.status_code == 422 and "cycle" in r.json()["error"], r.text
    r = admin.post("/api/sites", json={"id": "bad id!", "project": project})
    assert r.status_code == 422 and r.json()["field"] == "id"
    wait_for(lambda: True if site_done(admin, "small") else None, 30, what="the small site")
    listed = {s["id"] for s in admin.get("/api/sites").json()}
    assert listed == {SITE, "small"}
    scoped = server.runtime.tokens.create(Role.VIEWER, "small only", ["small"]).token
    assert [s["id"] for s in server.client(token=scoped).get("/api/sites").json()] == ["small"]


def site_done(api: httpx.Client, site_id: str) -> bool:
    s = api.get(f"/api/sites/{site_id}").json()
    return bool(s["complete"]) and not s["running"]
