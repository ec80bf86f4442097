"""Bad input gets a 4xx that names the problem, as ``{"error", "field"}``, and the site's
state does not move (same revision, same digest)."""

from __future__ import annotations

from collections.abc import Iterator

import httpx
import pytest
from pydantic import ValidationError

from api.support import ServerThread, site_config, wait_for
from sitetwin.api import ApiSettings
from sitetwin.api.auth import Role
from sitetwin.domain import paper_case_study

SITE = "case"
LIMIT = 64_000


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[ServerThread]:
    url = f"sqlite:///{tmp_path_factory.mktemp('bad') / 'api.db'}"
    settings = ApiSettings(max_body_bytes=LIMIT, cors_origins=("https://ops.example.com",))
    s = ServerThread(url, [(site_config(SITE, None), paper_case_study())], settings=settings)

    def boom() -> None:
        raise RuntimeError("secret internals /etc/passwd")

    s.app.add_api_route("/boom", boom)
    with s:
        wait_for(lambda: True if not s.runtime.handle(SITE).running else None, 60)
        yield s


def fingerprint(api: httpx.Client) -> tuple[int, str]:
    state = api.get(f"/api/sites/{SITE}/state").json()
    return state["revision"], state["digest"]


def problem(r: httpx.Response, status: int, field: str | None, *words: str) -> None:
    assert r.status_code == status, r.text
    body = r.json()
    assert set(body) == {"error", "field"}, body
    assert body["field"] == field, body
    for word in words:
        assert word in body["error"], body
    assert "Traceback" not in r.text


def test_unknown_ids(server: ServerThread) -> None:
    api = server.client(Role.OPERATOR)
    before = fingerprint(api)
    base = f"/api/sites/{SITE}"
    problem(api.get("/api/sites/nowhere"), 404, "site", "nowhere")
    problem(api.get(f"{base}/tasks/T99"), 404, "task", "T99")
    problem(api.get(f"{base}/robots/R9-9"), 404, "robot", "R9-9")
    problem(api.get(f"{base}/materials/M-X"), 404, "material", "M-X")
    problem(api.get(f"{base}/plans/99"), 404, "version", "99")
    problem(api.get(f"{base}/plans/1/diff", params={"against": 42}), 404, "against")
    problem(api.get(f"{base}/interventions/nope"), 404, "intervention", "nope")
    problem(api.post(f"{base}/interventions/nope/confirm"), 404, "intervention")
    problem(api.get(f"{base}/bim/model.ifc"), 404, "site", "no BIM model")
    changes = {"changes": [{"kind": "duration", "task": "T99", "hours": 1}]}
    r = api.post(f"{base}/changes", json=changes)
    assert r.status_code == 422 and "T99" in r.json()["error"], r.text
    r = api.post(f"{base}/disruptions", json={"kind": "robot_breakdown", "robot": "R9-1"})
    problem(r, 422, "robot", "R9-1")
    r = api.post(f"{base}/disruptions", json={"kind": "task_slow", "task": "T1"})
    problem(r, 422, "factor", "required")
    problem(api.get("/api/nothing-here"), 404, None, "no such route")
    assert fingerprint(api) == before


def test_malformed_and_mistyped_bodies(server: ServerThread) -> None:
    api = server.client(Role.OPERATOR)
    before = fingerprint(api)
    base = f"/api/sites/{SITE}"
    r = api.post(
        f"{base}/changes", content=b'{"changes": [', headers={"content-type": "application/json"}
    )
    problem(r, 400, "body", "malformed JSON")
    r = api.post(f"{base}/changes", json={"changes": [{"kind": "duration", "task": "T1"}]})
    problem(r, 422, "changes.0.duration.hours", "required")
    r = api.post(f"{base}/changes", json={"changes": [{"kind": "teleport", "task": "T1"}]})
    assert r.status_code == 422 and r.json()["field"].startswith("changes.0"), r.text
    problem(api.post(f"{base}/changes", json={"changes": []}), 422, "changes")
    problem(api.post(f"{base}/changes", json={"chnages": []}), 422, "changes")
    problem(api.post(f"{base}/interventions", json={"text": "  "}), 422, None, "text or changes")
    problem(api.get(f"{base}/events", params={"since": -1}), 422, "since")
    problem(api.get(f"{base}/events", params={"types": "task_teleported"}), 422, "types")
    problem(api.get(f"{base}/tasks", params={"status": "sleeping"}), 422, "status")
    problem(api.post(f"{base}/replan", json={"reason": ""}), 422, "reason")
    assert fingerprint(api) == before


def test_a_change_that_makes_a_cycle_is_refused(server: ServerThread) -> None:
    api = server.client(Role.OPERATOR)
    before = fingerprint(api)
    loop = {"changes": [{"kind": "add_dependency", "task": "T13", "successor": "T1"}]}
    r = api.post(f"/api/sites/{SITE}/changes", json=loop)
    assert r.status_code == 422, r.text
    assert "cycle" in r.json()["error"]
    assert r.json()["field"]
    made = api.post(f"/api/sites/{SITE}/interventions", json={"text": "loop", **loop})
    assert made.status_code == 201, made.text
    preview = made.json()["preview"]
    assert preview["changes"] and "cycle" in (preview["error"] or "")
    after_preview = fingerprint(api)
    assert after_preview[0] == before[0] + 1  # the intervention is on record, nothing else
    r = api.post(f"/api/sites/{SITE}/interventions/{made.json()['id']}/confirm")
    assert r.status_code == 422 and "cycle" in r.json()["error"], r.text
    assert fingerprint(api) == after_preview


def test_huge_bodies_get_413(server: ServerThread) -> None:
    api = server.client(Role.OPERATOR)
    before = fingerprint(api)
    url = f"/api/sites/{SITE}/interventions"
    huge = b'{"text": "' + b"x" * (LIMIT + 10) + b'"}'
    r = api.post(url, content=huge, headers={"content-type": "application/json"})
    problem(r, 413, "body", str(LIMIT))

    def chunks() -> Iterator[bytes]:
        yield b'{"text": "'
        for _ in range(10):
            yield b"y" * (LIMIT // 4)
        yield b'"}'

    r = api.post(url, content=chunks(), headers={"content-type": "application/json"})
    problem(r, 413, "body", str(LIMIT))
    assert fingerprint(api) == before


def test_no_internals_leak(server: ServerThread) -> None:
    r = server.client(None).get("/boom")
    problem(r, 500, None, "internal error")
    assert "passwd" not in r.text and "RuntimeError" not in r.text


def test_cors_is_strict(server: ServerThread) -> None:
    anonymous = server.client(None)
    ask = {
        "access-control-request-method": "POST",
        "access-control-request-headers": "authorization",
    }
    ok = anonymous.options(
        f"/api/sites/{SITE}/changes", headers={"origin": "https://ops.example.com", **ask}
    )
    assert ok.status_code == 200
    assert ok.headers["access-control-allow-origin"] == "https://ops.example.com"
    bad = anonymous.options(
        f"/api/sites/{SITE}/changes", headers={"origin": "https://evil.example", **ask}
    )
    problem(bad, 400, "Origin", "CORS")
    assert "access-control-allow-origin" not in bad.headers
    plain = server.client(Role.VIEWER).get("/api/me", headers={"origin": "https://evil.example"})
    assert "access-control-allow-origin" not in plain.headers
    with pytest.raises(ValidationError, match="wildcard"):
        ApiSettings(cors_origins=("*",))
    assert ApiSettings.from_env({"SITETWIN_CORS_ORIGINS": "https://a.example, http://b:8080"})
