"""The UI's routes over HTTP against a real server: who may fetch what, the headers every
page carries, the command and disruption posts, the transcription proxy."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest

from sitetwin.api.auth import Role
from sitetwin.bench.uiserve import LiveServer, two_sprayer_case_study
from sitetwin.domain import paper_case_study
from sitetwin.ui.static_files import static_url
from ui.support import FakeTranscriber, serve, site

SITE, OTHER = "r", "other"
FORM = {"Content-Type": "application/x-www-form-urlencoded"}


Served = tuple[LiveServer, dict[str, str]]
"""The server and its tokens by role name, plus ``other``: an operator of site OTHER only."""


@pytest.fixture(scope="module")
def served(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Served]:
    db: Path = tmp_path_factory.mktemp("ui-routes") / "ui.db"
    server, tokens = serve(
        db, [(site(SITE, 30.0), two_sprayer_case_study()), (site(OTHER, 30.0), paper_case_study())]
    )
    named = {role.value: token for role, token in tokens.items()}
    named["other"] = server.runtime.tokens.create(Role.OPERATOR, "other only", [OTHER]).token
    with server:
        yield server, named


@pytest.fixture
def http(served: Served) -> Iterator[httpx.Client]:
    with httpx.Client(base_url=served[0].url, timeout=60, follow_redirects=False) as c:
        yield c


def auth(served: Served, who: str) -> dict[str, str]:
    return {"Authorization": f"Bearer {served[1][who]}"}


def test_pages_are_public_but_hold_no_site_data(http: httpx.Client) -> None:
    root = http.get("/")
    assert root.status_code == 307 and root.headers["location"] == "/ui/"
    for path in ("/ui/", f"/ui/sites/{SITE}"):
        r = http.get(path)
        assert r.status_code == 200
        assert r.headers["content-security-policy"].startswith("default-src 'self'")
        assert "script-src 'self'" in r.headers["content-security-policy"]
        assert r.headers["cache-control"] == "no-store"
        assert r.headers["x-frame-options"] == "DENY"
        assert "Paper case study" not in r.text and "T14" not in r.text
    assert http.get("/ui/sites/bad%20id").status_code in (400, 422)


def test_fragments_need_a_token_for_the_site_and_commands_the_operator_role(
    served: Served, http: httpx.Client
) -> None:
    reads = ["dashboard", "panel/summary", "panel/tasks", "panel/robots", "panel/gantt"]
    reads += ["panel/site", "panel/events", "panel/gantt-controls", "panel/disruptions-list"]
    for path in reads:
        url = f"/ui/sites/{SITE}/{path}"
        assert http.get(url).status_code == 401, path
        assert http.get(url, headers=auth(served, "viewer")).status_code == 200, path
        assert http.get(url, headers=auth(served, "other")).status_code == 403, path
    writes = ["interventions", "interventions/x/confirm", "interventions/x/reject", "disruptions"]
    for path in writes:
        url = f"/ui/sites/{SITE}/{path}"
        assert http.post(url, content="text=hi", headers=FORM).status_code == 401, path
        r = http.post(url, content="text=hi", headers={**FORM, **auth(served, "viewer")})
        assert r.status_code == 403, path
        assert "operator" in r.json()["error"]
    forms = http.get(f"/ui/sites/{SITE}/panel/disruptions", headers=auth(served, "viewer"))
    assert forms.status_code == 403
    spec = http.get("/openapi.json").json()
    assert not [p for p in spec["paths"] if p == "/" or p.startswith("/ui")], "UI is not API"


def test_a_viewer_dashboard_has_no_operator_control(served: Served, http: httpx.Client) -> None:
    viewer = http.get(f"/ui/sites/{SITE}/dashboard", headers=auth(served, "viewer")).text
    operator = http.get(f"/ui/sites/{SITE}/dashboard", headers=auth(served, "operator")).text
    for marker in ('id="command"', "/interventions", 'id="tab-disruptions"', '/disruptions"'):
        assert marker not in viewer, marker
    assert 'id="command"' in operator and 'id="tab-disruptions"' in operator
    assert 'id="tasks-body"' in viewer and '<tr id="task-T1"' in viewer


def test_sign_in_answers_who_the_token_is_and_refuses_politely(
    served: Served, http: httpx.Client
) -> None:
    ok = http.post("/ui/signin", json={"token": served[1]["viewer"]})
    assert ok.status_code == 200
    body = ok.json()
    assert body["ok"] and body["role"] == "viewer"
    assert [s["id"] for s in body["sites"]] == [OTHER, SITE]
    scoped = http.post("/ui/signin", json={"token": served[1]["other"]}).json()
    assert [s["url"] for s in scoped["sites"]] == [f"/ui/sites/{OTHER}"]
    bad = http.post("/ui/signin", json={"token": "stk_nope"})
    assert bad.status_code == 200 and bad.json() == {
        "ok": False,
        "message": "This token is unknown or was revoked.",
        "role": None,
        "name": "",
        "sites": [],
    }


def test_static_files_are_cached_by_content_hash(http: httpx.Client) -> None:
    for name in ("htmx.min.js", "sitetwin.js", "sitetwin.css", "favicon.svg"):
        url = static_url(name)
        r = http.get(url)
        assert r.status_code == 200, name
        assert "immutable" in r.headers["cache-control"]
        assert r.headers["x-content-type-options"] == "nosniff"
        assert http.get(url.split("?")[0]).headers["cache-control"] == "no-cache"
    assert http.get(static_url("htmx.min.js")).text.startswith("/*! htmx 2.0.11")
    assert http.get("/ui/static/../app.py").status_code == 404
    assert http.get("/ui/static/nothing.js").status_code == 404


def test_panels_filter_and_refuse_bad_values(served: Served, http: httpx.Client) -> None:
    h = auth(served, "viewer")
    done = http.get(f"/ui/sites/{SITE}/panel/tasks?status=uninitiated&q=wiring", headers=h).text
    assert "T12" in done and "T1<" not in done and "1 of 18 tasks" in done
    assert http.get(f"/ui/sites/{SITE}/panel/tasks?status=nope", headers=h).status_code == 422
    gantt = http.get(f"/ui/sites/{SITE}/panel/gantt?version=1&against=0", headers=h).text
    assert 'data-version="1"' in gantt and "What moved" not in gantt
    r = http.get(f"/ui/sites/{SITE}/panel/gantt?version=99", headers=h)
    assert r.status_code == 422 and "no plan version 99" in r.json()["error"]
    assert http.get(f"/ui/sites/{SITE}/panel/gantt?version=x", headers=h).status_code == 422
    events = http.get(f"/ui/sites/{SITE}/panel/events?group=plans", headers=h).text
    assert "plan v1 adopted" in events and "robot_status" not in events
    assert http.get(f"/ui/sites/{SITE}/panel/events?group=x", headers=h).status_code == 422
    plan = http.get(f"/ui/sites/{SITE}/panel/site", headers=h).text
    assert "schematic (no BIM model)" in plan and 'class="element' in plan


def test_an_update_is_previewed_and_applied_only_on_confirm(
    served: Served, http: httpx.Client
) -> None:
    h = {**FORM, **auth(served, "operator")}
    handle = served[0].runtime.handle(SITE)
    version = handle.site.state.version
    empty = http.post(f"/ui/sites/{SITE}/interventions", content="text=+", headers=h)
    assert empty.status_code == 200 and "Type or speak an update first" in empty.text
    preview = http.post(
        f"/ui/sites/{SITE}/interventions",
        content="text=one+of+the+spray+robots+is+down",
        headers=h,
    )
    assert preview.status_code == 200 and "2 → 1" in preview.text
    iid = preview.text.split('data-intervention="')[1].split('"')[0]
    assert handle.site.state.version == version, "nothing is applied before Confirm"
    confirmed = http.post(f"/ui/sites/{SITE}/interventions/{iid}/confirm", headers=h)
    assert confirmed.status_code == 200 and "adopted" in confirmed.text
    assert handle.site.state.version > version
    again = http.post(f"/ui/sites/{SITE}/interventions/{iid}/confirm", headers=h)
    assert "confirmed already" in again.text
    late = http.post(f"/ui/sites/{SITE}/interventions/{iid}/reject", headers=h)
    assert 'role="alert"' in late.text and "confirmed already" in late.text
    unknown = http.post(f"/ui/sites/{SITE}/interventions/nope/confirm", headers=h)
    assert 'role="alert"' in unknown.text and "unknown intervention" in unknown.text


def test_disruption_reports_name_what_is_wrong(served: Served, http: httpx.Client) -> None:
    url = f"/ui/sites/{OTHER}/disruptions"
    h = {**FORM, **auth(served, "other")}
    assert "choose what happened" in http.post(url, content="kind=x", headers=h).text
    r = http.post(url, content="kind=robot_breakdown&robot=R9-9", headers=h)
    assert "unknown robot" in r.text
    r = http.post(url, content="kind=material_delayed&material=M-T2&until=1%3A75", headers=h)
    assert "not a time like 2:30" in r.text
    r = http.post(url, content="kind=task_slow&task=T12&factor=0", headers=h)
    assert "between 0 and 100" in r.text
    r = http.post(url, content="kind=material_delayed&material=M-T5&until=9%3A30", headers=h)
    assert "M-T5 reported late" in r.text and 'id="disrupt-robot_breakdown"' in r.text
    as_json = {**auth(served, "other"), "Content-Type": "application/json"}
    assert http.post(url, content="{}", headers=as_json).status_code == 422


def test_spoken_updates_go_through_the_configured_transcription_endpoint(
    served: Served,
    http: httpx.Client,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    h = auth(served, "operator")
    url = f"/ui/sites/{SITE}/transcribe"
    audio = {**h, "Content-Type": "audio/webm"}
    monkeypatch.delenv("SITETWIN_TRANSCRIBE_URL", raising=False)
    assert http.post(url, content=b"x", headers=audio).status_code == 404
    dash = http.get(f"/ui/sites/{SITE}/dashboard", headers=h).text
    assert 'data-speech="browser"' in dash
    with FakeTranscriber("one of the spray robots is down") as fake:
        monkeypatch.setenv("SITETWIN_TRANSCRIBE_URL", fake.url + "/")
        monkeypatch.setenv("SITETWIN_TRANSCRIBE_API_KEY", "sk-test")
        r = http.post(url, content=b"RIFF-ish audio", headers=audio)
        assert r.status_code == 200 and r.json() == {"text": "one of the spray robots is down"}
        [upload] = fake.uploads
        assert upload.path == "/v1/audio/transcriptions"
        assert upload.authorization == "Bearer sk-test"
        assert b'name="model"\r\n\r\nwhisper-1' in upload.body
        assert b'filename="speech.webm"\r\nContent-Type: audio/webm' in upload.body
        assert b"RIFF-ish audio" in upload.body
        assert 'data-speech="server"' in http.get(f"/ui/sites/{SITE}/dashboard", headers=h).text
        wrong = http.post(url, content=b"x", headers={**h, "Content-Type": "text/plain"})
        assert wrong.status_code == 415
        viewer = {**auth(served, "viewer"), "Content-Type": "audio/webm"}
        assert http.post(url, content=b"x", headers=viewer).status_code == 403
    monkeypatch.setenv("SITETWIN_TRANSCRIBE_URL", fake.url)
    down = http.post(url, content=b"RIFF-ish audio", headers=audio)
    assert down.status_code == 502 and "unreachable" in down.json()["error"]
